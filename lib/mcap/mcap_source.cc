#include "lib/mcap/mcap_source.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <utility>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "lib/core/crc32.h"
#include "lib/core/status_macros.h"
#include "lib/mcap/mcap_chunk.h"
#include "lib/mcap/mcap_format.h"

namespace uavtrack::mcap {
namespace {

class FileByteSource : public ByteSource {
 public:
  FileByteSource(int fd, uint64_t size) : fd_(fd) { size_ = size; }
  ~FileByteSource() override { close(fd_); }
  FileByteSource(const FileByteSource&) = delete;
  FileByteSource& operator=(const FileByteSource&) = delete;

  absl::Status ReadAt(uint64_t offset, size_t n, uint8_t* out) const override {
    while (n > 0) {
      const ssize_t got = pread(fd_, out, n, static_cast<off_t>(offset));
      if (got < 0 && errno == EINTR) continue;
      if (got <= 0) {
        return absl::DataLossError(absl::StrCat("read failed at offset ", offset, ": ",
                                                got < 0 ? std::strerror(errno) : "the file got shorter"));
      }
      out += got;
      offset += static_cast<uint64_t>(got);
      n -= static_cast<size_t>(got);
    }
    return absl::OkStatus();
  }

 private:
  int fd_;
};

class BufferByteSource : public ByteSource {
 public:
  explicit BufferByteSource(std::vector<uint8_t> bytes) : bytes_(std::move(bytes)) { size_ = bytes_.size(); }
  absl::Status ReadAt(uint64_t offset, size_t n, uint8_t* out) const override {
    if (n > 0) std::memcpy(out, bytes_.data() + offset, n);
    return absl::OkStatus();
  }

 private:
  std::vector<uint8_t> bytes_;
};

uint64_t LoadLittleEndianAt(const uint8_t* p, size_t n) {
  uint64_t value = 0;
  for (size_t i = 0; i < n; ++i) value |= uint64_t{p[i]} << (8 * i);
  return value;
}

}  // namespace

absl::StatusOr<std::unique_ptr<ByteSource>> OpenFileByteSource(const std::string& path) {
  const int fd = open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return absl::NotFoundError(absl::StrCat(path, ": cannot open: ", std::strerror(errno)));
  struct stat st;
  if (fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    close(fd);
    return absl::InvalidArgumentError(absl::StrCat(path, ": not a regular file"));
  }
  return std::make_unique<FileByteSource>(fd, static_cast<uint64_t>(st.st_size));
}

std::unique_ptr<ByteSource> MakeBufferByteSource(std::vector<uint8_t> bytes) {
  return std::make_unique<BufferByteSource>(std::move(bytes));
}

absl::Status RecordError(absl::string_view file, uint8_t opcode, uint64_t offset, const absl::Status& cause,
                         absl::string_view topic) {
  std::string where = absl::StrCat(file, ": ", OpcodeName(opcode), " record at offset ", offset);
  if (!topic.empty()) absl::StrAppend(&where, " (topic ", topic, ")");
  return absl::Status(cause.code(), absl::StrCat(where, ": ", cause.message()));
}

absl::StatusOr<RecordPrefix> ReadRecordPrefix(const ByteSource& source, absl::string_view file, uint64_t offset,
                                              uint64_t end) {
  if (offset > end || end - offset < kRecordPrefixSize) {
    return absl::DataLossError(absl::StrCat(file, ": the record at offset ", offset, " is cut short: ",
                                            end - std::min(offset, end), " bytes left of its 9-byte prefix"));
  }
  uint8_t bytes[kRecordPrefixSize];
  UAVTRACK_RETURN_IF_ERROR(source.ReadAt(offset, kRecordPrefixSize, bytes));
  RecordPrefix p{bytes[0], LoadLittleEndianAt(bytes + 1, 8), offset + kRecordPrefixSize};
  if (p.length > end - p.content_offset) {
    return RecordError(file, p.opcode, offset,
                       absl::DataLossError(absl::StrCat("its length ", p.length, " runs past the end (",
                                                        end - p.content_offset, " bytes left)")));
  }
  return p;
}

absl::StatusOr<RecordPrefix> RecordPrefixIn(absl::Span<const uint8_t> records, uint64_t offset) {
  if (offset > records.size() || records.size() - offset < kRecordPrefixSize) {
    return absl::DataLossError(absl::StrCat("the record at offset ", offset, " of the chunk's ", records.size(),
                                            " uncompressed bytes is cut short"));
  }
  RecordPrefix p{records[offset], LoadLittleEndianAt(records.data() + offset + 1, 8), offset + kRecordPrefixSize};
  if (p.length > records.size() - p.content_offset) {
    return absl::DataLossError(absl::StrCat(OpcodeName(p.opcode), " record at offset ", offset,
                                            " in the chunk: its length ", p.length, " runs past the chunk's ",
                                            records.size(), " uncompressed bytes"));
  }
  return p;
}

absl::StatusOr<ChunkAt> ReadChunkHeader(const ByteSource& source, absl::string_view file, uint64_t chunk_offset,
                                        absl::string_view topic) {
  constexpr uint8_t kChunk = static_cast<uint8_t>(Opcode::kChunk);
  UAVTRACK_ASSIGN_OR_RETURN(const RecordPrefix p, ReadRecordPrefix(source, file, chunk_offset, source.size()));
  if (p.opcode != kChunk) {
    return RecordError(file, p.opcode, chunk_offset, absl::InvalidArgumentError("expected a Chunk record here"),
                       topic);
  }
  // The compression name's length sits at byte 28 of the content.
  std::vector<uint8_t> prefix(static_cast<size_t>(std::min<uint64_t>(p.length, kChunkFixedHeaderSize)));
  UAVTRACK_RETURN_IF_ERROR(source.ReadAt(p.content_offset, prefix.size(), prefix.data()));
  if (prefix.size() == kChunkFixedHeaderSize) {
    const uint64_t name_length = LoadLittleEndianAt(prefix.data() + 28, 4);
    prefix.resize(static_cast<size_t>(std::min<uint64_t>(p.length, kChunkFixedHeaderSize + name_length)));
    UAVTRACK_RETURN_IF_ERROR(source.ReadAt(p.content_offset, prefix.size(), prefix.data()));
  }
  absl::StatusOr<ChunkHeader> header = ParseChunkHeader(prefix, p.length);
  if (!header.ok()) return RecordError(file, kChunk, chunk_offset, header.status(), topic);
  ChunkAt chunk{chunk_offset, *std::move(header), 0};
  chunk.records_offset = p.content_offset + chunk.header.records_start;
  return chunk;
}

namespace {

absl::Status CheckChunkCrc(absl::string_view file, uint64_t chunk_offset, const ChunkHeader& header,
                           absl::Span<const uint8_t> records, absl::string_view topic) {
  if (header.uncompressed_crc == 0) return absl::OkStatus();  // MCAP spec, Chunk: 0 means not computed
  const uint32_t crc = Crc32(records);
  if (crc == header.uncompressed_crc) return absl::OkStatus();
  return RecordError(file, static_cast<uint8_t>(Opcode::kChunk), chunk_offset,
                     absl::DataLossError(absl::StrFormat(
                         "the CRC-32 of the uncompressed records is 0x%08X, uncompressed_crc says 0x%08X", crc,
                         header.uncompressed_crc)),
                     topic);
}

}  // namespace

absl::Status InflateChunk(absl::string_view file, uint64_t chunk_offset, const ChunkHeader& header,
                          absl::Span<const uint8_t> stored, std::vector<uint8_t>& records, absl::string_view topic) {
  absl::Status inflated = DecompressChunk(header.compression, stored, header.uncompressed_size, records);
  if (!inflated.ok()) return RecordError(file, static_cast<uint8_t>(Opcode::kChunk), chunk_offset, inflated, topic);
  return CheckChunkCrc(file, chunk_offset, header, records, topic);
}

absl::Status ReadChunkRecords(const ByteSource& source, absl::string_view file, const ChunkAt& chunk,
                              std::vector<uint8_t>& compressed, std::vector<uint8_t>& records,
                              absl::string_view topic) {
  const ChunkHeader& h = chunk.header;
  // Sizes first, so that a hostile uncompressed_size allocates nothing.
  absl::Status sizes = CheckChunkSizes(h.compression, h.records_size, h.uncompressed_size);
  if (!sizes.ok()) return RecordError(file, static_cast<uint8_t>(Opcode::kChunk), chunk.offset, sizes, topic);
  if (h.compression.empty()) {
    records.resize(static_cast<size_t>(h.records_size));
    UAVTRACK_RETURN_IF_ERROR(source.ReadAt(chunk.records_offset, records.size(), records.data()));
    return CheckChunkCrc(file, chunk.offset, h, records, topic);
  }
  compressed.resize(static_cast<size_t>(h.records_size));
  UAVTRACK_RETURN_IF_ERROR(source.ReadAt(chunk.records_offset, compressed.size(), compressed.data()));
  return InflateChunk(file, chunk.offset, h, compressed, records, topic);
}

absl::StatusOr<MessageView> MessageIn(absl::Span<const uint8_t> records, uint64_t offset) {
  UAVTRACK_ASSIGN_OR_RETURN(const RecordPrefix p, RecordPrefixIn(records, offset));
  if (p.opcode != static_cast<uint8_t>(Opcode::kMessage)) {
    return absl::InvalidArgumentError(absl::StrCat("expected a Message record at offset ", offset,
                                                   " in the chunk, found ", OpcodeName(p.opcode)));
  }
  const auto content = records.subspan(static_cast<size_t>(p.content_offset), static_cast<size_t>(p.length));
  absl::StatusOr<MessageHeader> h = ParseMessageHeader(content);
  if (!h.ok()) {
    return absl::Status(h.status().code(),
                        absl::StrCat("Message record at offset ", offset, " in the chunk: ", h.status().message()));
  }
  MessageView m;
  m.channel_id = h->channel_id;
  m.sequence = h->sequence;
  m.log_time = h->log_time;
  m.publish_time = h->publish_time;
  m.data = content.subspan(kMessageHeaderSize);
  return m;
}

}  // namespace uavtrack::mcap
