// A Chunk's records decompressed (MCAP spec, Chunk; the compression names
// are the spec's "Well-known compression formats"): "" (stored as they
// are), "zstd" (a Zstandard frame, libzstd) and "lz4" (an LZ4 frame,
// liblz4's LZ4F API, not a raw LZ4 block). For mcap_reader.h, and for the
// ROS 1 store's lz4 chunks (lib/rosbag/ros1_store.cc), which roslz4 writes
// as LZ4 frames too.
#ifndef UAVTRACK_MCAP_MCAP_CHUNK_H_
#define UAVTRACK_MCAP_MCAP_CHUNK_H_

#include <cstdint>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/string_view.h"
#include "absl/types/span.h"

namespace uavtrack::mcap {

// Whether `compression` is one DecompressChunk knows.
bool IsKnownCompression(absl::string_view compression);

// Checks uncompressed_size against kMaxChunkUncompressedSize and against
// what `compressed_size` bytes can expand to, before anything is allocated.
absl::Status CheckChunkSizes(absl::string_view compression, uint64_t compressed_size, uint64_t uncompressed_size);

// Decompresses `compressed` into `out` (resized to uncompressed_size, its
// capacity reused), which it must fill exactly. Errors without the file or
// offset: the caller adds them.
absl::Status DecompressChunk(absl::string_view compression, absl::Span<const uint8_t> compressed,
                             uint64_t uncompressed_size, std::vector<uint8_t>& out);

}  // namespace uavtrack::mcap

#endif  // UAVTRACK_MCAP_MCAP_CHUNK_H_
