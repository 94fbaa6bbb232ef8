#include "lib/mcap/mcap_records.h"

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "lib/core/crc32.h"
#include "lib/core/status_macros.h"
#include "lib/mcap/mcap_format.h"

namespace uavtrack::mcap {

std::string OpcodeName(uint8_t opcode) {
  static constexpr const char* kNames[] = {
      "opcode 0x00", "Header",           "Footer",   "Schema",         "Channel",
      "Message",     "Chunk",            "Message Index", "Chunk Index",  "Attachment",
      "Attachment Index", "Statistics",  "Metadata", "Metadata Index", "Summary Offset",
      "Data End"};
  if (opcode < sizeof(kNames) / sizeof(kNames[0]) && opcode != 0) return kNames[opcode];
  return absl::StrFormat("opcode 0x%02X", opcode);
}

absl::Status FieldReader::Take(const char* field, uint64_t n, absl::Span<const uint8_t>& bytes) {
  if (n > content_.size() - position_) {
    return absl::InvalidArgumentError(absl::StrCat("field ", field, " (", n, " bytes at byte ", position_,
                                                   ") runs past the record's ", content_.size(), " bytes"));
  }
  bytes = content_.subspan(position_, static_cast<size_t>(n));
  position_ += static_cast<size_t>(n);
  return absl::OkStatus();
}

namespace {

uint64_t LoadLittleEndian(absl::Span<const uint8_t> bytes) {
  uint64_t value = 0;
  for (size_t i = 0; i < bytes.size(); ++i) value |= uint64_t{bytes[i]} << (8 * i);
  return value;
}

}  // namespace

absl::Status FieldReader::U8(const char* field, uint8_t& value) {
  absl::Span<const uint8_t> b;
  UAVTRACK_RETURN_IF_ERROR(Take(field, 1, b));
  value = b[0];
  return absl::OkStatus();
}

absl::Status FieldReader::U16(const char* field, uint16_t& value) {
  absl::Span<const uint8_t> b;
  UAVTRACK_RETURN_IF_ERROR(Take(field, 2, b));
  value = static_cast<uint16_t>(LoadLittleEndian(b));
  return absl::OkStatus();
}

absl::Status FieldReader::U32(const char* field, uint32_t& value) {
  absl::Span<const uint8_t> b;
  UAVTRACK_RETURN_IF_ERROR(Take(field, 4, b));
  value = static_cast<uint32_t>(LoadLittleEndian(b));
  return absl::OkStatus();
}

absl::Status FieldReader::U64(const char* field, uint64_t& value) {
  absl::Span<const uint8_t> b;
  UAVTRACK_RETURN_IF_ERROR(Take(field, 8, b));
  value = LoadLittleEndian(b);
  return absl::OkStatus();
}

absl::Status FieldReader::Bytes32(const char* field, absl::Span<const uint8_t>& value) {
  uint32_t n = 0;
  UAVTRACK_RETURN_IF_ERROR(U32(field, n));
  return Take(field, n, value);
}

absl::Status FieldReader::Bytes64(const char* field, absl::Span<const uint8_t>& value) {
  uint64_t n = 0;
  UAVTRACK_RETURN_IF_ERROR(U64(field, n));
  return Take(field, n, value);
}

absl::Status FieldReader::String(const char* field, std::string& value) {
  absl::Span<const uint8_t> b;
  UAVTRACK_RETURN_IF_ERROR(Bytes32(field, b));
  value.assign(reinterpret_cast<const char*>(b.data()), b.size());
  return absl::OkStatus();
}

absl::Status FieldReader::StringMap(const char* field, std::map<std::string, std::string>& value) {
  absl::Span<const uint8_t> b;
  UAVTRACK_RETURN_IF_ERROR(Bytes32(field, b));
  FieldReader entries(b);
  while (entries.position() < b.size()) {
    std::string key, text;
    UAVTRACK_RETURN_IF_ERROR(entries.String(field, key));
    UAVTRACK_RETURN_IF_ERROR(entries.String(field, text));
    value[key] = std::move(text);
  }
  return absl::OkStatus();
}

absl::StatusOr<Schema> ParseSchema(absl::Span<const uint8_t> content) {
  FieldReader in(content);
  Schema s;
  absl::Span<const uint8_t> data;
  UAVTRACK_RETURN_IF_ERROR(in.U16("id", s.id));
  UAVTRACK_RETURN_IF_ERROR(in.String("name", s.name));
  UAVTRACK_RETURN_IF_ERROR(in.String("encoding", s.encoding));
  UAVTRACK_RETURN_IF_ERROR(in.Bytes32("data", data));
  s.data.assign(reinterpret_cast<const char*>(data.data()), data.size());
  // MCAP spec, Schema: id 0 is reserved for channels without a schema.
  if (s.id == 0) return absl::InvalidArgumentError("schema id 0 is reserved");
  return s;
}

absl::StatusOr<Channel> ParseChannel(absl::Span<const uint8_t> content) {
  FieldReader in(content);
  Channel c;
  UAVTRACK_RETURN_IF_ERROR(in.U16("id", c.id));
  UAVTRACK_RETURN_IF_ERROR(in.U16("schema_id", c.schema_id));
  UAVTRACK_RETURN_IF_ERROR(in.String("topic", c.topic));
  UAVTRACK_RETURN_IF_ERROR(in.String("message_encoding", c.message_encoding));
  UAVTRACK_RETURN_IF_ERROR(in.StringMap("metadata", c.metadata));
  return c;
}

absl::StatusOr<MessageHeader> ParseMessageHeader(absl::Span<const uint8_t> content) {
  FieldReader in(content);
  MessageHeader m;
  UAVTRACK_RETURN_IF_ERROR(in.U16("channel_id", m.channel_id));
  UAVTRACK_RETURN_IF_ERROR(in.U32("sequence", m.sequence));
  UAVTRACK_RETURN_IF_ERROR(in.U64("log_time", m.log_time));
  UAVTRACK_RETURN_IF_ERROR(in.U64("publish_time", m.publish_time));
  return m;
}

absl::StatusOr<ChunkHeader> ParseChunkHeader(absl::Span<const uint8_t> prefix, uint64_t content_size) {
  FieldReader in(prefix);
  ChunkHeader c;
  UAVTRACK_RETURN_IF_ERROR(in.U64("message_start_time", c.message_start_time));
  UAVTRACK_RETURN_IF_ERROR(in.U64("message_end_time", c.message_end_time));
  UAVTRACK_RETURN_IF_ERROR(in.U64("uncompressed_size", c.uncompressed_size));
  UAVTRACK_RETURN_IF_ERROR(in.U32("uncompressed_crc", c.uncompressed_crc));
  UAVTRACK_RETURN_IF_ERROR(in.String("compression", c.compression));
  UAVTRACK_RETURN_IF_ERROR(in.U64("records length", c.records_size));
  c.records_start = in.position();
  if (c.records_size > content_size - c.records_start) {
    return absl::InvalidArgumentError(absl::StrCat("records length ", c.records_size, " runs past the record's ",
                                                   content_size, " bytes"));
  }
  return c;
}

absl::StatusOr<ChunkIndex> ParseChunkIndex(absl::Span<const uint8_t> content) {
  FieldReader in(content);
  ChunkIndex c;
  absl::Span<const uint8_t> offsets;
  UAVTRACK_RETURN_IF_ERROR(in.U64("message_start_time", c.message_start_time));
  UAVTRACK_RETURN_IF_ERROR(in.U64("message_end_time", c.message_end_time));
  UAVTRACK_RETURN_IF_ERROR(in.U64("chunk_start_offset", c.chunk_start_offset));
  UAVTRACK_RETURN_IF_ERROR(in.U64("chunk_length", c.chunk_length));
  UAVTRACK_RETURN_IF_ERROR(in.Bytes32("message_index_offsets", offsets));
  UAVTRACK_RETURN_IF_ERROR(in.U64("message_index_length", c.message_index_length));
  UAVTRACK_RETURN_IF_ERROR(in.String("compression", c.compression));
  UAVTRACK_RETURN_IF_ERROR(in.U64("compressed_size", c.compressed_size));
  UAVTRACK_RETURN_IF_ERROR(in.U64("uncompressed_size", c.uncompressed_size));
  FieldReader entries(offsets);
  while (entries.position() < offsets.size()) {
    std::pair<uint16_t, uint64_t> entry;
    UAVTRACK_RETURN_IF_ERROR(entries.U16("message_index_offsets", entry.first));
    UAVTRACK_RETURN_IF_ERROR(entries.U64("message_index_offsets", entry.second));
    c.message_index_offsets.push_back(entry);
  }
  return c;
}

absl::StatusOr<MessageIndex> ParseMessageIndex(absl::Span<const uint8_t> content) {
  FieldReader in(content);
  MessageIndex m;
  absl::Span<const uint8_t> records;
  UAVTRACK_RETURN_IF_ERROR(in.U16("channel_id", m.channel_id));
  UAVTRACK_RETURN_IF_ERROR(in.Bytes32("records", records));
  if (records.size() % 16 != 0) {
    return absl::InvalidArgumentError(absl::StrCat("records: ", records.size(), " bytes, not a multiple of 16"));
  }
  m.log_time_and_offset.reserve(records.size() / 16);
  for (size_t at = 0; at < records.size(); at += 16) {
    m.log_time_and_offset.emplace_back(LoadLittleEndian(records.subspan(at, 8)),
                                       LoadLittleEndian(records.subspan(at + 8, 8)));
  }
  return m;
}

absl::StatusOr<Statistics> ParseStatistics(absl::Span<const uint8_t> content) {
  FieldReader in(content);
  Statistics s;
  uint16_t schema_count = 0;
  uint32_t count = 0;
  UAVTRACK_RETURN_IF_ERROR(in.U64("message_count", s.message_count));
  UAVTRACK_RETURN_IF_ERROR(in.U16("schema_count", schema_count));
  UAVTRACK_RETURN_IF_ERROR(in.U32("channel_count", count));
  UAVTRACK_RETURN_IF_ERROR(in.U32("attachment_count", count));
  UAVTRACK_RETURN_IF_ERROR(in.U32("metadata_count", count));
  UAVTRACK_RETURN_IF_ERROR(in.U32("chunk_count", s.chunk_count));
  return s;
}

absl::StatusOr<Footer> ParseFooter(absl::Span<const uint8_t> content) {
  FieldReader in(content);
  Footer f;
  UAVTRACK_RETURN_IF_ERROR(in.U64("summary_start", f.summary_start));
  UAVTRACK_RETURN_IF_ERROR(in.U64("summary_offset_start", f.summary_offset_start));
  UAVTRACK_RETURN_IF_ERROR(in.U32("summary_crc", f.summary_crc));
  return f;
}

absl::StatusOr<std::string> ParseHeaderProfile(absl::Span<const uint8_t> content) {
  FieldReader in(content);
  std::string profile, library;
  UAVTRACK_RETURN_IF_ERROR(in.String("profile", profile));
  UAVTRACK_RETURN_IF_ERROR(in.String("library", library));
  return profile;
}

absl::StatusOr<uint32_t> ParseDataEnd(absl::Span<const uint8_t> content) {
  FieldReader in(content);
  uint32_t crc = 0;
  UAVTRACK_RETURN_IF_ERROR(in.U32("data_section_crc", crc));
  return crc;
}

absl::Status CheckAttachment(absl::Span<const uint8_t> content) {
  FieldReader in(content);
  uint64_t time = 0;
  std::string text;
  absl::Span<const uint8_t> data;
  UAVTRACK_RETURN_IF_ERROR(in.U64("log_time", time));
  UAVTRACK_RETURN_IF_ERROR(in.U64("create_time", time));
  UAVTRACK_RETURN_IF_ERROR(in.String("name", text));
  UAVTRACK_RETURN_IF_ERROR(in.String("media_type", text));
  UAVTRACK_RETURN_IF_ERROR(in.Bytes64("data", data));
  const size_t crc_at = in.position();
  uint32_t crc = 0;
  UAVTRACK_RETURN_IF_ERROR(in.U32("crc", crc));
  if (crc != 0 && crc != Crc32(content.subspan(0, crc_at))) {
    return absl::DataLossError(absl::StrFormat("crc 0x%08X does not match its fields' CRC-32 0x%08X", crc,
                                               Crc32(content.subspan(0, crc_at))));
  }
  return absl::OkStatus();
}

}  // namespace uavtrack::mcap
