// The bytes of an MCAP file and the record-level reads mcap_reader.h is
// built from: a record's prefix, a Chunk's header without its records, a
// Chunk's records decompressed and checked, and a Message record inside
// uncompressed records. Every offset and length is checked against the file
// (or the records) before it is read; errors name the file, the record by
// its opcode name and the offset.
#ifndef UAVTRACK_MCAP_MCAP_SOURCE_H_
#define UAVTRACK_MCAP_MCAP_SOURCE_H_

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "absl/types/span.h"
#include "lib/mcap/mcap_reader.h"
#include "lib/mcap/mcap_records.h"

namespace uavtrack::mcap {

// Random access to a file's bytes: pread on a descriptor, so that several
// threads can read at once, or a buffer in memory.
class ByteSource {
 public:
  virtual ~ByteSource() = default;
  uint64_t size() const { return size_; }
  // Exactly `n` bytes at `offset`; the caller has checked offset + n <= size().
  virtual absl::Status ReadAt(uint64_t offset, size_t n, uint8_t* out) const = 0;

 protected:
  uint64_t size_ = 0;
};

// File order of two messages: a chunk's messages sit at its offset.
inline uint64_t FilePosition(const MessageLocation& l) {
  return l.chunk_offset != 0 ? l.chunk_offset : l.record_offset;
}

// NotFound when the file cannot be opened.
absl::StatusOr<std::unique_ptr<ByteSource>> OpenFileByteSource(const std::string& path);
std::unique_ptr<ByteSource> MakeBufferByteSource(std::vector<uint8_t> bytes);

// "<file>: Chunk record at offset 1234 (topic /livox/lidar): <cause>",
// with the code of `cause`.
absl::Status RecordError(absl::string_view file, uint8_t opcode, uint64_t offset, const absl::Status& cause,
                         absl::string_view topic = {});

// A record's opcode and content length, and where its content starts.
struct RecordPrefix {
  uint8_t opcode = 0;
  uint64_t length = 0;
  uint64_t content_offset = 0;
};
// The prefix at `offset` of a record that must end by `end`.
absl::StatusOr<RecordPrefix> ReadRecordPrefix(const ByteSource& source, absl::string_view file, uint64_t offset,
                                              uint64_t end);
// The same inside uncompressed chunk records (offsets relative to them).
absl::StatusOr<RecordPrefix> RecordPrefixIn(absl::Span<const uint8_t> records, uint64_t offset);

// A Chunk record's fields before its records, read from the file.
struct ChunkAt {
  uint64_t offset = 0;  // of the record
  ChunkHeader header;
  uint64_t records_offset = 0;  // file offset of the (compressed) records
};
// `topic`, when known, goes into the errors.
absl::StatusOr<ChunkAt> ReadChunkHeader(const ByteSource& source, absl::string_view file, uint64_t chunk_offset,
                                        absl::string_view topic = {});

// A chunk's stored (compressed) records decompressed into `records` and
// checked against uncompressed_crc when it is non-zero.
absl::Status InflateChunk(absl::string_view file, uint64_t chunk_offset, const ChunkHeader& header,
                          absl::Span<const uint8_t> stored, std::vector<uint8_t>& records,
                          absl::string_view topic = {});

// The same, reading the stored records from the file; `compressed` is
// scratch space.
absl::Status ReadChunkRecords(const ByteSource& source, absl::string_view file, const ChunkAt& chunk,
                              std::vector<uint8_t>& compressed, std::vector<uint8_t>& records,
                              absl::string_view topic = {});

// The Message record at `offset` in uncompressed chunk records; the view's
// data points into `records`. Errors without the file (the caller adds it).
absl::StatusOr<MessageView> MessageIn(absl::Span<const uint8_t> records, uint64_t offset);

}  // namespace uavtrack::mcap

#endif  // UAVTRACK_MCAP_MCAP_SOURCE_H_
