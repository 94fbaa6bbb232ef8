// A minimal MCAP parser for the tests of what uavtrack writes, written from
// the specification (https://mcap.dev/spec) apart from lib/mcap so that
// the writer is not checked against itself: it walks every record, checks
// every CRC (chunk, data section, summary), that each Message Index entry
// points at a message of its channel and time, that each Chunk Index
// describes its chunk, that the statistics count what the chunks hold and
// that the footer and summary offsets point where they say. Its CRC-32 is
// bitwise, not lib/core's table. Header-only: the MCAP, viz, tool and
// client tests include it.
#ifndef UAVTRACK_TESTS_MCAP_MCAP_TEST_PARSER_H_
#define UAVTRACK_TESTS_MCAP_MCAP_TEST_PARSER_H_

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/string_view.h"

namespace uavtrack::mcap_test {

inline uint32_t BitwiseCrc32(absl::string_view bytes) {
  uint32_t crc = 0xFFFFFFFFu;
  for (char c : bytes) {
    crc ^= static_cast<uint8_t>(c);
    for (int k = 0; k < 8; ++k) crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
  }
  return crc ^ 0xFFFFFFFFu;
}

// Little-endian fields; a read past the end sets ok() to false.
class FieldReader {
 public:
  explicit FieldReader(absl::string_view bytes) : bytes_(bytes) {}
  uint64_t Uint(int size) {
    if (!Has(size)) return 0;
    uint64_t v = 0;
    for (int i = 0; i < size; ++i) v |= uint64_t{static_cast<uint8_t>(bytes_[pos_ + i])} << (8 * i);
    pos_ += size;
    return v;
  }
  absl::string_view Bytes(uint64_t size) {
    if (!Has(size)) return {};
    absl::string_view out = bytes_.substr(pos_, size);
    pos_ += size;
    return out;
  }
  std::string String() { return std::string(Bytes(Uint(4))); }
  std::map<std::string, std::string> StringMap() {
    FieldReader pairs(Bytes(Uint(4)));
    std::map<std::string, std::string> map;
    while (pairs.ok() && !pairs.done()) {
      std::string key = pairs.String();
      map[key] = pairs.String();
    }
    ok_ = ok_ && pairs.ok();
    return map;
  }
  bool Has(uint64_t size) {
    if (pos_ + size > bytes_.size()) ok_ = false;
    return ok_;
  }
  bool ok() const { return ok_; }
  bool done() const { return pos_ == bytes_.size(); }
  uint64_t position() const { return pos_; }

 private:
  absl::string_view bytes_;
  uint64_t pos_ = 0;
  bool ok_ = true;
};

struct TestSchema {
  std::string name, encoding, data;
};
struct TestChannel {
  uint16_t schema_id = 0;
  std::string topic, message_encoding;
  std::map<std::string, std::string> metadata;
};
struct TestMessage {
  uint16_t channel_id = 0;
  uint32_t sequence = 0;
  uint64_t log_time = 0, publish_time = 0;
  std::string data;
};
struct TestChunk {
  uint64_t offset = 0, length = 0, start_time = 0, end_time = 0;
  uint64_t uncompressed_size = 0, stored_size = 0;
  std::string compression;
  std::map<uint16_t, uint64_t> message_index_offsets;  // from the records after it
  uint64_t message_index_length = 0;
};
struct TestStatistics {
  uint64_t message_count = 0;
  uint16_t schema_count = 0;
  uint32_t channel_count = 0, attachment_count = 0, metadata_count = 0, chunk_count = 0;
  uint64_t message_start = 0, message_end = 0;
  std::map<uint16_t, uint64_t> channel_messages;
};

struct ParsedMcap {
  std::string profile, library;
  std::map<uint16_t, TestSchema> schemas;    // of the data section
  std::map<uint16_t, TestChannel> channels;
  std::vector<TestMessage> messages;         // in file order
  std::vector<TestChunk> chunks;
  bool complete = false;                     // Data End, summary, footer and magic read
  uint32_t data_section_crc = 0;
  uint32_t summary_crc = 0;
  int summary_schemas = 0, summary_channels = 0;
  TestStatistics statistics;

  // Messages of the channel with this topic.
  std::vector<const TestMessage*> OnTopic(const std::string& topic) const {
    std::vector<const TestMessage*> out;
    for (const TestMessage& m : messages) {
      auto c = channels.find(m.channel_id);
      if (c != channels.end() && c->second.topic == topic) out.push_back(&m);
    }
    return out;
  }
};

// Gives a chunk's records from its stored bytes for a compression (not "").
using Decompressor = std::function<absl::StatusOr<std::string>(const std::string& compression,
                                                              absl::string_view stored, uint64_t size)>;

namespace parser_impl {

inline constexpr char kMagic[] = "\x89MCAP0\r\n";

inline absl::Status Bad(uint64_t offset, absl::string_view what) {
  return absl::DataLossError(absl::StrCat("offset ", offset, ": ", what));
}

// Schema, Channel and Message records: in the data section or a chunk.
inline absl::Status TakeDataRecord(uint8_t opcode, absl::string_view content, ParsedMcap* out,
                                   std::map<uint64_t, size_t>* message_at, uint64_t offset) {
  FieldReader r(content);
  if (opcode == 0x03) {
    const auto id = static_cast<uint16_t>(r.Uint(2));
    TestSchema s;
    s.name = r.String();
    s.encoding = r.String();
    s.data = r.String();
    out->schemas[id] = s;
  } else if (opcode == 0x04) {
    const auto id = static_cast<uint16_t>(r.Uint(2));
    TestChannel c;
    c.schema_id = static_cast<uint16_t>(r.Uint(2));
    c.topic = r.String();
    c.message_encoding = r.String();
    c.metadata = r.StringMap();
    if (c.schema_id != 0 && out->schemas.count(c.schema_id) == 0) return Bad(offset, "channel before its schema");
    out->channels[id] = c;
  } else if (opcode == 0x05) {
    TestMessage m;
    m.channel_id = static_cast<uint16_t>(r.Uint(2));
    m.sequence = static_cast<uint32_t>(r.Uint(4));
    m.log_time = r.Uint(8);
    m.publish_time = r.Uint(8);
    if (out->channels.count(m.channel_id) == 0) return Bad(offset, "message before its channel");
    m.data = std::string(r.Bytes(content.size() - r.position()));
    if (message_at != nullptr) (*message_at)[offset] = out->messages.size();
    out->messages.push_back(std::move(m));
  }
  return r.ok() ? absl::OkStatus() : Bad(offset, "record too short");
}

inline absl::Status TakeChunk(absl::string_view content, uint64_t offset, const Decompressor& decompress,
                              ParsedMcap* out, std::map<uint64_t, size_t>* message_at) {
  FieldReader r(content);
  TestChunk chunk;
  chunk.offset = offset;
  chunk.length = 9 + content.size();
  chunk.start_time = r.Uint(8);
  chunk.end_time = r.Uint(8);
  chunk.uncompressed_size = r.Uint(8);
  const auto crc = static_cast<uint32_t>(r.Uint(4));
  chunk.compression = r.String();
  chunk.stored_size = r.Uint(8);
  const absl::string_view stored = r.Bytes(chunk.stored_size);
  if (!r.ok() || !r.done()) return Bad(offset, "chunk record malformed");
  std::string records(stored);
  if (!chunk.compression.empty()) {
    if (!decompress) return Bad(offset, "compressed chunk and no decompressor");
    absl::StatusOr<std::string> d = decompress(chunk.compression, stored, chunk.uncompressed_size);
    if (!d.ok()) return d.status();
    records = *std::move(d);
  }
  if (records.size() != chunk.uncompressed_size) return Bad(offset, "chunk uncompressed size");
  if (crc != BitwiseCrc32(records)) return Bad(offset, "chunk CRC");
  FieldReader inner(records);
  message_at->clear();
  while (!inner.done()) {
    const uint64_t at = inner.position();
    const auto opcode = static_cast<uint8_t>(inner.Uint(1));
    const absl::string_view body = inner.Bytes(inner.Uint(8));
    if (!inner.ok()) return Bad(offset, "chunk records malformed");
    if (absl::Status s = TakeDataRecord(opcode, body, out, message_at, at); !s.ok()) return s;
    if (opcode == 0x05) {
      const TestMessage& m = out->messages.back();
      if (m.log_time < chunk.start_time || m.log_time > chunk.end_time) {
        return Bad(offset, "message outside chunk times");
      }
    }
  }
  out->chunks.push_back(chunk);
  return absl::OkStatus();
}

// A Message Index: every entry is a message of its channel at its time.
inline absl::Status TakeMessageIndex(absl::string_view content, uint64_t offset, ParsedMcap* out,
                                     const std::map<uint64_t, size_t>& message_at) {
  if (out->chunks.empty()) return Bad(offset, "message index before any chunk");
  FieldReader r(content);
  const auto channel = static_cast<uint16_t>(r.Uint(2));
  FieldReader entries(r.Bytes(r.Uint(4)));
  while (entries.ok() && !entries.done()) {
    const uint64_t time = entries.Uint(8);
    const uint64_t at = entries.Uint(8);
    auto m = message_at.find(at);
    if (m == message_at.end()) return Bad(offset, absl::StrCat("index entry at ", at, ": no message there"));
    const TestMessage& message = out->messages[m->second];
    if (message.channel_id != channel || message.log_time != time) return Bad(offset, "index entry mismatch");
  }
  if (!r.ok() || !entries.ok()) return Bad(offset, "message index malformed");
  TestChunk& chunk = out->chunks.back();
  chunk.message_index_offsets[channel] = offset;
  chunk.message_index_length += 9 + content.size();
  return absl::OkStatus();
}

inline absl::Status CheckChunkIndex(absl::string_view content, uint64_t offset, const ParsedMcap& out) {
  FieldReader r(content);
  const uint64_t start = r.Uint(8), end = r.Uint(8), chunk_offset = r.Uint(8), length = r.Uint(8);
  FieldReader offsets(r.Bytes(r.Uint(4)));
  std::map<uint16_t, uint64_t> index_offsets;
  while (offsets.ok() && !offsets.done()) {
    const auto channel = static_cast<uint16_t>(offsets.Uint(2));
    index_offsets[channel] = offsets.Uint(8);
  }
  const uint64_t index_length = r.Uint(8);
  const std::string compression = r.String();
  const uint64_t stored = r.Uint(8), uncompressed = r.Uint(8);
  if (!r.ok() || !offsets.ok()) return Bad(offset, "chunk index malformed");
  for (const TestChunk& c : out.chunks) {
    if (c.offset != chunk_offset) continue;
    if (c.start_time != start || c.end_time != end || c.length != length || c.compression != compression ||
        c.stored_size != stored || c.uncompressed_size != uncompressed || c.message_index_offsets != index_offsets ||
        c.message_index_length != index_length) {
      return Bad(offset, "chunk index does not describe its chunk");
    }
    return absl::OkStatus();
  }
  return Bad(offset, "chunk index of no chunk");
}

inline absl::Status TakeStatistics(absl::string_view content, uint64_t offset, ParsedMcap* out) {
  FieldReader r(content);
  TestStatistics& s = out->statistics;
  s.message_count = r.Uint(8);
  s.schema_count = static_cast<uint16_t>(r.Uint(2));
  s.channel_count = static_cast<uint32_t>(r.Uint(4));
  s.attachment_count = static_cast<uint32_t>(r.Uint(4));
  s.metadata_count = static_cast<uint32_t>(r.Uint(4));
  s.chunk_count = static_cast<uint32_t>(r.Uint(4));
  s.message_start = r.Uint(8);
  s.message_end = r.Uint(8);
  FieldReader counts(r.Bytes(r.Uint(4)));
  while (counts.ok() && !counts.done()) {
    const auto channel = static_cast<uint16_t>(counts.Uint(2));
    s.channel_messages[channel] = counts.Uint(8);
  }
  if (!r.ok() || !counts.ok()) return Bad(offset, "statistics malformed");
  std::map<uint16_t, uint64_t> counted;
  for (const auto& [id, c] : out->channels) counted[id] = 0;
  for (const TestMessage& m : out->messages) ++counted[m.channel_id];
  if (s.message_count != out->messages.size() || s.chunk_count != out->chunks.size() ||
      s.channel_messages != counted || s.schema_count != out->schemas.size() ||
      s.channel_count != out->channels.size()) {
    return Bad(offset, "statistics do not count what the file holds");
  }
  return absl::OkStatus();
}

// The summary and summary offset sections up to the footer, then the
// footer's offsets and CRC and the closing magic.
inline absl::Status TakeSummary(const std::string& bytes, uint64_t summary_start, ParsedMcap* out) {
  FieldReader r(absl::string_view(bytes).substr(summary_start));
  uint64_t first_offset_record = 0;
  while (true) {
    const uint64_t at = summary_start + r.position();
    const auto opcode = static_cast<uint8_t>(r.Uint(1));
    const absl::string_view content = r.Bytes(r.Uint(8));
    if (!r.ok()) return Bad(at, "summary truncated");
    absl::Status s = absl::OkStatus();
    if (opcode == 0x03) ++out->summary_schemas;
    if (opcode == 0x04) ++out->summary_channels;
    if (opcode == 0x08) s = CheckChunkIndex(content, at, *out);
    if (opcode == 0x0B) s = TakeStatistics(content, at, out);
    if (opcode == 0x0E && first_offset_record == 0) first_offset_record = at;
    if (!s.ok()) return s;
    if (opcode != 0x02) continue;
    FieldReader footer(content);
    const uint64_t start = footer.Uint(8), offsets_start = footer.Uint(8);
    out->summary_crc = static_cast<uint32_t>(footer.Uint(4));
    if (start != summary_start) return Bad(at, "footer summary_start");
    if (offsets_start != first_offset_record) return Bad(at, "footer summary_offset_start");
    const uint64_t crc_end = at + 9 + 16;
    if (out->summary_crc != BitwiseCrc32(absl::string_view(bytes).substr(start, crc_end - start))) {
      return Bad(at, "summary CRC");
    }
    if (r.Bytes(8) != absl::string_view(kMagic, 8) || !r.done()) return Bad(at, "no closing magic");
    out->complete = true;
    return absl::OkStatus();
  }
}

}  // namespace parser_impl

// Parses a whole file. With `allow_truncated`, a file that stops inside a
// record (a writer that died) is parsed up to the last whole record and
// comes back with complete == false; without, that is an error.
inline absl::StatusOr<ParsedMcap> ParseMcap(const std::string& bytes, const Decompressor& decompress = nullptr,
                                            bool allow_truncated = false) {
  using namespace parser_impl;
  if (bytes.compare(0, 8, kMagic, 8) != 0) return Bad(0, "no leading magic");
  ParsedMcap out;
  FieldReader r(absl::string_view(bytes).substr(8));
  std::map<uint64_t, size_t> message_at;  // offset in the last chunk's records -> message
  bool first = true;
  while (true) {
    const uint64_t at = 8 + r.position();
    const auto opcode = static_cast<uint8_t>(r.Uint(1));
    const absl::string_view content = r.Bytes(r.Uint(8));
    if (!r.ok()) {
      if (allow_truncated) return out;
      return Bad(at, "file ends inside a record");
    }
    if (first != (opcode == 0x01)) return Bad(at, "the header must be the first record, once");
    first = false;
    absl::Status s = absl::OkStatus();
    if (opcode == 0x01) {
      FieldReader h(content);
      out.profile = h.String();
      out.library = h.String();
    } else if (opcode == 0x06) {
      s = TakeChunk(content, at, decompress, &out, &message_at);
    } else if (opcode == 0x07) {
      s = TakeMessageIndex(content, at, &out, message_at);
    } else if (opcode == 0x0F) {
      out.data_section_crc = static_cast<uint32_t>(FieldReader(content).Uint(4));
      if (out.data_section_crc != BitwiseCrc32(absl::string_view(bytes).substr(0, at))) {
        return Bad(at, "data section CRC");
      }
      absl::Status summary = TakeSummary(bytes, at + 9 + content.size(), &out);
      if (!summary.ok() && !allow_truncated) return summary;
      return out;
    } else {
      s = TakeDataRecord(opcode, content, &out, nullptr, at);
    }
    if (!s.ok()) return s;
  }
}

}  // namespace uavtrack::mcap_test

#endif  // UAVTRACK_TESTS_MCAP_MCAP_TEST_PARSER_H_
