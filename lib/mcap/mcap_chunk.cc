#include "lib/mcap/mcap_chunk.h"

#include <lz4frame.h>
#include <zstd.h>

#include <memory>

#include "absl/strings/str_cat.h"
#include "lib/mcap/mcap_reader.h"

namespace uavtrack::mcap {
namespace {

// Neither format can expand a byte to more than this: a Zstandard RLE block
// turns 4 bytes (3 of block header, 1 repeated) into at most its 128 KiB
// block size (RFC 8878, 3.1.1.2), 32768:1; an LZ4 block's ratio is bounded
// near 255:1 by its length encoding (one extra byte per 255 of match).
constexpr uint64_t kMaxCompressionRatio = 32768;

struct Lz4ContextFree {
  void operator()(LZ4F_dctx* context) const { LZ4F_freeDecompressionContext(context); }
};

struct ZstdContextFree {
  void operator()(ZSTD_DCtx* context) const { ZSTD_freeDCtx(context); }
};

// A Zstandard frame may declare its content size (RFC 8878, 3.1.1.1.4;
// libzstd writes it when the size is known, as for an MCAP chunk): a chunk
// that is one frame declaring another size than uncompressed_size is
// refused before anything is allocated.
absl::Status CheckZstdFrameSize(absl::Span<const uint8_t> compressed, uint64_t uncompressed_size) {
  const unsigned long long declared = ZSTD_getFrameContentSize(compressed.data(), compressed.size());
  if (declared == ZSTD_CONTENTSIZE_ERROR) return absl::DataLossError("zstd: not a Zstandard frame");
  if (declared == ZSTD_CONTENTSIZE_UNKNOWN || declared == uncompressed_size) return absl::OkStatus();
  const size_t first_frame = ZSTD_findFrameCompressedSize(compressed.data(), compressed.size());
  if (ZSTD_isError(first_frame) || first_frame != compressed.size()) return absl::OkStatus();  // several frames
  return absl::DataLossError(absl::StrCat("zstd: the frame holds ", declared, " bytes, not the uncompressed_size ",
                                          uncompressed_size));
}

absl::Status DecompressZstd(absl::Span<const uint8_t> compressed, std::vector<uint8_t>& out) {
  // One context per thread, reused: ZSTD_decompress would create and free
  // one (and its window) for every chunk.
  thread_local const std::unique_ptr<ZSTD_DCtx, ZstdContextFree> context(ZSTD_createDCtx());
  if (context == nullptr) return absl::ResourceExhaustedError("zstd: cannot create a decompression context");
  const size_t written =
      ZSTD_decompressDCtx(context.get(), out.data(), out.size(), compressed.data(), compressed.size());
  if (ZSTD_isError(written)) return absl::DataLossError(absl::StrCat("zstd: ", ZSTD_getErrorName(written)));
  if (written != out.size()) {
    return absl::DataLossError(
        absl::StrCat("zstd gave ", written, " bytes, not the uncompressed_size ", out.size()));
  }
  return absl::OkStatus();
}

absl::Status DecompressLz4Frame(absl::Span<const uint8_t> compressed, std::vector<uint8_t>& out) {
  LZ4F_dctx* raw = nullptr;
  if (LZ4F_isError(LZ4F_createDecompressionContext(&raw, LZ4F_VERSION))) {
    return absl::ResourceExhaustedError("lz4: cannot create a decompression context");
  }
  const std::unique_ptr<LZ4F_dctx, Lz4ContextFree> context(raw);
  size_t in_at = 0, out_at = 0;
  size_t hint = 1;  // LZ4F_decompress's "bytes expected next"; 0 once the frame has ended
  while (hint != 0 && in_at < compressed.size()) {
    size_t in_size = compressed.size() - in_at;
    size_t out_size = out.size() - out_at;
    hint = LZ4F_decompress(context.get(), out.data() + out_at, &out_size, compressed.data() + in_at, &in_size,
                           nullptr);
    if (LZ4F_isError(hint)) return absl::DataLossError(absl::StrCat("lz4: ", LZ4F_getErrorName(hint)));
    in_at += in_size;
    out_at += out_size;
    if (in_size == 0 && out_size == 0) break;  // output full with input left: too much data
  }
  if (hint != 0) return absl::DataLossError("lz4: the frame is cut short or holds more than uncompressed_size");
  if (out_at != out.size()) {
    return absl::DataLossError(
        absl::StrCat("lz4 gave ", out_at, " bytes, not the uncompressed_size ", out.size()));
  }
  return absl::OkStatus();
}

}  // namespace

bool IsKnownCompression(absl::string_view compression) {
  return compression.empty() || compression == "zstd" || compression == "lz4";
}

absl::Status CheckChunkSizes(absl::string_view compression, uint64_t compressed_size, uint64_t uncompressed_size) {
  if (!IsKnownCompression(compression)) {
    return absl::UnimplementedError(absl::StrCat("unknown compression \"", compression,
                                                 "\" (known: \"\", \"zstd\", \"lz4\")"));
  }
  if (uncompressed_size > kMaxChunkUncompressedSize) {
    return absl::InvalidArgumentError(absl::StrCat("uncompressed_size ", uncompressed_size, " is over the cap of ",
                                                   kMaxChunkUncompressedSize, " bytes"));
  }
  if (compression.empty() && compressed_size != uncompressed_size) {
    return absl::InvalidArgumentError(absl::StrCat("uncompressed_size ", uncompressed_size,
                                                   " differs from the ", compressed_size,
                                                   " bytes of an uncompressed chunk"));
  }
  if (uncompressed_size / kMaxCompressionRatio > compressed_size) {
    return absl::InvalidArgumentError(absl::StrCat("uncompressed_size ", uncompressed_size, " from ",
                                                   compressed_size, " compressed bytes is beyond ", compression,
                                                   "'s ratio"));
  }
  return absl::OkStatus();
}

absl::Status DecompressChunk(absl::string_view compression, absl::Span<const uint8_t> compressed,
                             uint64_t uncompressed_size, std::vector<uint8_t>& out) {
  if (absl::Status sizes = CheckChunkSizes(compression, compressed.size(), uncompressed_size); !sizes.ok()) {
    return sizes;
  }
  if (compression == "zstd") {
    if (absl::Status frame = CheckZstdFrameSize(compressed, uncompressed_size); !frame.ok()) return frame;
  }
  out.resize(static_cast<size_t>(uncompressed_size));
  if (compression.empty()) {
    if (!compressed.empty()) std::copy(compressed.begin(), compressed.end(), out.begin());
    return absl::OkStatus();
  }
  if (compression == "zstd") return DecompressZstd(compressed, out);
  return DecompressLz4Frame(compressed, out);
}

}  // namespace uavtrack::mcap
