// The fields of MCAP's records (MCAP spec, "Records"), parsed from a
// record's content with every length checked against the content, for
// mcap_reader.h. The parsers' errors say which field is wrong and where
// inside the record; the reader adds the file, the record's opcode name and
// its offset.
#ifndef UAVTRACK_MCAP_MCAP_RECORDS_H_
#define UAVTRACK_MCAP_MCAP_RECORDS_H_

#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "absl/types/span.h"
#include "lib/mcap/mcap_reader.h"

namespace uavtrack::mcap {

// "Chunk", "Message Index", ...; "opcode 0x42" for one the spec does not name.
std::string OpcodeName(uint8_t opcode);

// Little-endian fields off the front of a record's content; a read past
// the end fails and names the field.
class FieldReader {
 public:
  explicit FieldReader(absl::Span<const uint8_t> content) : content_(content) {}

  absl::Status U8(const char* field, uint8_t& value);
  absl::Status U16(const char* field, uint16_t& value);
  absl::Status U32(const char* field, uint32_t& value);
  absl::Status U64(const char* field, uint64_t& value);
  // A uint32 byte length and the bytes.
  absl::Status String(const char* field, std::string& value);
  absl::Status Bytes32(const char* field, absl::Span<const uint8_t>& value);
  // A uint64 byte length and the bytes.
  absl::Status Bytes64(const char* field, absl::Span<const uint8_t>& value);
  // A uint32 byte length and that many bytes of (string key, string value).
  absl::Status StringMap(const char* field, std::map<std::string, std::string>& value);

  size_t position() const { return position_; }
  absl::Span<const uint8_t> Rest() const { return content_.subspan(position_); }

 private:
  absl::Status Take(const char* field, uint64_t n, absl::Span<const uint8_t>& bytes);

  absl::Span<const uint8_t> content_;
  size_t position_ = 0;
};

absl::StatusOr<Schema> ParseSchema(absl::Span<const uint8_t> content);
absl::StatusOr<Channel> ParseChannel(absl::Span<const uint8_t> content);

// channel_id, sequence, log_time, publish_time; the data follows.
inline constexpr size_t kMessageHeaderSize = 2 + 4 + 8 + 8;
struct MessageHeader {
  uint16_t channel_id = 0;
  uint32_t sequence = 0;
  uint64_t log_time = 0;
  uint64_t publish_time = 0;
};
absl::StatusOr<MessageHeader> ParseMessageHeader(absl::Span<const uint8_t> content);

// A Chunk's fields before its records, parsed from the first bytes of its
// content (the records need not be read): message_start_time (8),
// message_end_time (8), uncompressed_size (8), uncompressed_crc (4),
// compression (4 + n), records length (8).
inline constexpr size_t kChunkFixedHeaderSize = 8 + 8 + 8 + 4 + 4 + 8;
struct ChunkHeader {
  uint64_t message_start_time = 0;
  uint64_t message_end_time = 0;
  uint64_t uncompressed_size = 0;
  uint32_t uncompressed_crc = 0;
  std::string compression;
  uint64_t records_start = 0;  // offset of the records in the content
  uint64_t records_size = 0;
};
// `prefix` is the start of a content of `content_size` bytes; the records'
// length is checked against content_size.
absl::StatusOr<ChunkHeader> ParseChunkHeader(absl::Span<const uint8_t> prefix, uint64_t content_size);

struct ChunkIndex {
  uint64_t message_start_time = 0;
  uint64_t message_end_time = 0;
  uint64_t chunk_start_offset = 0;
  uint64_t chunk_length = 0;
  std::vector<std::pair<uint16_t, uint64_t>> message_index_offsets;
  uint64_t message_index_length = 0;
  std::string compression;
  uint64_t compressed_size = 0;
  uint64_t uncompressed_size = 0;
};
absl::StatusOr<ChunkIndex> ParseChunkIndex(absl::Span<const uint8_t> content);

struct MessageIndex {
  uint16_t channel_id = 0;
  std::vector<std::pair<uint64_t, uint64_t>> log_time_and_offset;
};
absl::StatusOr<MessageIndex> ParseMessageIndex(absl::Span<const uint8_t> content);

struct Statistics {
  uint64_t message_count = 0;
  uint32_t chunk_count = 0;
};
absl::StatusOr<Statistics> ParseStatistics(absl::Span<const uint8_t> content);

struct Footer {
  uint64_t summary_start = 0;
  uint64_t summary_offset_start = 0;
  uint32_t summary_crc = 0;
};
inline constexpr size_t kFooterContentSize = 8 + 8 + 4;
absl::StatusOr<Footer> ParseFooter(absl::Span<const uint8_t> content);

// The Header's profile (its library is not needed).
absl::StatusOr<std::string> ParseHeaderProfile(absl::Span<const uint8_t> content);

// Data End's data_section_crc.
absl::StatusOr<uint32_t> ParseDataEnd(absl::Span<const uint8_t> content);

// An Attachment's crc, when non-zero, against the CRC-32 of its fields
// before it (MCAP spec, Attachment).
absl::Status CheckAttachment(absl::Span<const uint8_t> content);

}  // namespace uavtrack::mcap

#endif  // UAVTRACK_MCAP_MCAP_RECORDS_H_
