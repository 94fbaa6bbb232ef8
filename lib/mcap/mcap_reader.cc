#include "lib/mcap/mcap_reader.h"

#include <algorithm>
#include <cstring>
#include <optional>
#include <tuple>
#include <utility>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "lib/core/crc32.h"
#include "lib/core/status_macros.h"
#include "lib/mcap/mcap_format.h"
#include "lib/mcap/mcap_records.h"
#include "lib/mcap/mcap_source.h"

namespace uavtrack::mcap {
namespace {

constexpr size_t kFooterRecordSize = kRecordPrefixSize + kFooterContentSize;

constexpr uint8_t Op(Opcode opcode) { return static_cast<uint8_t>(opcode); }

// Schema records repeat (in chunks, in the summary); the first one counts.
template <typename Record>
void AddOnce(std::vector<Record>& records, Record record) {
  for (const Record& r : records) {
    if (r.id == record.id) return;
  }
  records.push_back(std::move(record));
}

}  // namespace

struct McapReader::SummaryIndexes {
  std::optional<Statistics> statistics;
  std::vector<std::pair<uint64_t, ChunkIndex>> chunk_indexes;  // with their records' offsets
};

McapReader::McapReader(std::unique_ptr<ByteSource> source, std::string name)
    : source_(std::move(source)), name_(std::move(name)) {}

McapReader::~McapReader() = default;

absl::StatusOr<std::unique_ptr<McapReader>> McapReader::Open(const std::string& path) {
  UAVTRACK_ASSIGN_OR_RETURN(std::unique_ptr<ByteSource> source, OpenFileByteSource(path));
  std::unique_ptr<McapReader> reader(new McapReader(std::move(source), path));
  UAVTRACK_RETURN_IF_ERROR(reader->Load());
  return reader;
}

absl::StatusOr<std::unique_ptr<McapReader>> McapReader::FromBuffer(std::vector<uint8_t> bytes, std::string name) {
  std::unique_ptr<McapReader> reader(new McapReader(MakeBufferByteSource(std::move(bytes)), std::move(name)));
  UAVTRACK_RETURN_IF_ERROR(reader->Load());
  return reader;
}

const Schema* McapReader::FindSchema(uint16_t id) const {
  for (const Schema& s : schemas_) {
    if (s.id == id) return &s;
  }
  return nullptr;
}

const Channel* McapReader::FindChannel(uint16_t id) const {
  for (const Channel& c : channels_) {
    if (c.id == id) return &c;
  }
  return nullptr;
}

absl::string_view McapReader::TopicOf(uint16_t channel_id) const {
  const Channel* c = FindChannel(channel_id);
  return c == nullptr ? absl::string_view() : absl::string_view(c->topic);
}

ChannelStats McapReader::StatsOf(uint16_t channel_id) const {
  const auto it = stats_.find(channel_id);
  return it == stats_.end() ? ChannelStats{} : it->second;
}

void McapReader::AddSchema(Schema schema) { AddOnce(schemas_, std::move(schema)); }
void McapReader::AddChannel(Channel channel) { AddOnce(channels_, std::move(channel)); }

bool McapReader::MagicAt(uint64_t offset) const {
  uint8_t bytes[kMagicSize];
  if (offset > source_->size() || source_->size() - offset < kMagicSize) return false;
  if (!source_->ReadAt(offset, kMagicSize, bytes).ok()) return false;
  return std::memcmp(bytes, kMagic, kMagicSize) == 0;
}

// Reads the magic and the Header (MCAP spec, Header: the first record);
// returns where the data section's records start and the CRC-32 of the
// bytes before them, with which the data section's CRC begins.
absl::StatusOr<std::pair<uint64_t, uint32_t>> McapReader::LoadHeader() {
  if (!MagicAt(0)) {
    return absl::InvalidArgumentError(
        absl::StrCat(name_, ": not an MCAP file: no magic \\x89MCAP0\\r\\n at offset 0"));
  }
  absl::StatusOr<RecordPrefix> p = ReadRecordPrefix(*source_, name_, kMagicSize, source_->size());
  if (!p.ok()) return absl::InvalidArgumentError(p.status().message());
  if (p->opcode != Op(Opcode::kHeader)) {
    return RecordError(name_, p->opcode, kMagicSize,
                       absl::InvalidArgumentError("the first record must be a Header"));
  }
  std::vector<uint8_t> bytes(static_cast<size_t>(p->content_offset + p->length));
  UAVTRACK_RETURN_IF_ERROR(source_->ReadAt(0, bytes.size(), bytes.data()));
  absl::StatusOr<std::string> profile =
      ParseHeaderProfile(absl::MakeConstSpan(bytes).subspan(static_cast<size_t>(p->content_offset)));
  if (!profile.ok()) return RecordError(name_, Op(Opcode::kHeader), kMagicSize, profile.status());
  profile_ = *std::move(profile);
  return std::make_pair(uint64_t{bytes.size()}, Crc32(bytes));
}

// The Footer, when the file ends with it and the magic (MCAP spec, Footer:
// the last record, fixed size); nullopt when it does not.
std::optional<std::pair<uint64_t, Footer>> McapReader::FindFooter(uint64_t data_start) const {
  const uint64_t size = source_->size();
  if (size < data_start + kFooterRecordSize + kMagicSize || !MagicAt(size - kMagicSize)) return std::nullopt;
  const uint64_t at = size - kMagicSize - kFooterRecordSize;
  uint8_t bytes[kFooterRecordSize];
  if (!source_->ReadAt(at, kFooterRecordSize, bytes).ok() || bytes[0] != Op(Opcode::kFooter)) return std::nullopt;
  absl::StatusOr<Footer> footer = ParseFooter(absl::MakeConstSpan(bytes).subspan(kRecordPrefixSize));
  if (!footer.ok()) return std::nullopt;
  return std::make_pair(at, *footer);
}

absl::Status McapReader::Load() {
  UAVTRACK_ASSIGN_OR_RETURN(const auto data_start_and_crc, LoadHeader());
  const uint64_t data_start = data_start_and_crc.first;
  const std::optional<std::pair<uint64_t, Footer>> footer = FindFooter(data_start);
  if (footer && footer->second.summary_start != 0) {
    UAVTRACK_RETURN_IF_ERROR(LoadSummary(data_start, footer->first, footer->second));
  }
  if (!indexed_from_summary_) {
    ScanDataSection(data_start, footer ? footer->first : source_->size(), data_start_and_crc.second);
    if (!footer && damage_.ok()) {
      damage_ = absl::DataLossError(absl::StrCat(
          name_, ": no Footer and trailing magic before the end of the file at offset ", source_->size(),
          " (a recording cut short?); the messages before it are read"));
    }
  }
  FinishIndex();
  return absl::OkStatus();
}

// MCAP spec, Footer: summary_crc covers the summary section and the Footer
// up to summary_crc itself.
absl::Status McapReader::LoadSummary(uint64_t data_start, uint64_t footer_offset, const Footer& footer) {
  const uint64_t start = footer.summary_start;
  if (start < data_start || start > footer_offset) {
    return RecordError(name_, Op(Opcode::kFooter), footer_offset,
                       absl::InvalidArgumentError(absl::StrCat("summary_start ", start, " is outside ", data_start,
                                                               "..", footer_offset)));
  }
  std::vector<uint8_t> bytes(static_cast<size_t>(footer_offset + kFooterRecordSize - 4 - start));
  UAVTRACK_RETURN_IF_ERROR(source_->ReadAt(start, bytes.size(), bytes.data()));
  if (footer.summary_crc != 0 && Crc32(bytes) != footer.summary_crc) {
    return RecordError(name_, Op(Opcode::kFooter), footer_offset,
                       absl::DataLossError(absl::StrFormat("summary_crc 0x%08X does not match the summary's "
                                                           "CRC-32 0x%08X",
                                                           footer.summary_crc, Crc32(bytes))));
  }
  SummaryIndexes summary;
  UAVTRACK_RETURN_IF_ERROR(ParseSummaryRecords(
      absl::MakeConstSpan(bytes).subspan(0, static_cast<size_t>(footer_offset - start)), start, summary));
  return IndexFromSummary(summary, data_start, start);
}

absl::Status McapReader::ParseSummaryRecords(absl::Span<const uint8_t> records, uint64_t start,
                                             SummaryIndexes& summary) {
  uint64_t at = 0;
  while (at < records.size()) {
    absl::StatusOr<RecordPrefix> p = RecordPrefixIn(records, at);
    if (!p.ok()) return absl::InvalidArgumentError(absl::StrCat(name_, ": summary section at offset ", start + at,
                                                                ": ", p.status().message()));
    const auto content = records.subspan(static_cast<size_t>(p->content_offset), static_cast<size_t>(p->length));
    absl::Status parsed = absl::OkStatus();
    if (p->opcode == Op(Opcode::kSchema)) {
      absl::StatusOr<Schema> s = ParseSchema(content);
      if (s.ok()) AddSchema(*std::move(s));
      parsed = s.status();
    } else if (p->opcode == Op(Opcode::kChannel)) {
      absl::StatusOr<Channel> c = ParseChannel(content);
      if (c.ok()) AddChannel(*std::move(c));
      parsed = c.status();
    } else if (p->opcode == Op(Opcode::kStatistics)) {
      absl::StatusOr<Statistics> s = ParseStatistics(content);
      if (s.ok()) summary.statistics = *s;
      parsed = s.status();
    } else if (p->opcode == Op(Opcode::kChunkIndex)) {
      absl::StatusOr<ChunkIndex> c = ParseChunkIndex(content);
      if (c.ok()) summary.chunk_indexes.emplace_back(start + at, *std::move(c));
      parsed = c.status();
    }
    if (!parsed.ok()) return RecordError(name_, p->opcode, start + at, absl::InvalidArgumentError(parsed.message()));
    at = p->content_offset + p->length;
  }
  return absl::OkStatus();
}

// Every message from the Message Index records after each chunk (MCAP
// spec, Chunk Index: message_index_length), without decompressing a chunk.
// Leaves indexed_from_summary_ false (so that the data section is scanned)
// when the summary cannot account for every message: no chunk indexes, a
// chunk without message indexes, a message count short of the Statistics'
// (messages outside chunks), or a message on a channel it does not list.
absl::Status McapReader::IndexFromSummary(const SummaryIndexes& summary, uint64_t data_start, uint64_t data_end) {
  if (summary.chunk_indexes.empty()) {
    indexed_from_summary_ = summary.statistics && summary.statistics->message_count == 0;
    return absl::OkStatus();
  }
  std::vector<IndexEntry> entries;
  std::vector<uint8_t> bytes;
  for (const auto& [index_offset, ci] : summary.chunk_indexes) {
    const uint64_t index_start = ci.chunk_start_offset + ci.chunk_length;
    const bool inside = ci.chunk_start_offset >= data_start && ci.chunk_length <= data_end &&
                        ci.chunk_start_offset <= data_end - ci.chunk_length &&
                        ci.message_index_length <= data_end - index_start;
    if (!inside) {
      return RecordError(name_, Op(Opcode::kChunkIndex), index_offset,
                         absl::InvalidArgumentError(absl::StrCat(
                             "the chunk (", ci.chunk_start_offset, ", ", ci.chunk_length, " bytes) or its ",
                             ci.message_index_length, " bytes of message indexes lie outside the data section ",
                             data_start, "..", data_end)));
    }
    if (ci.message_index_length == 0) return absl::OkStatus();
    bytes.resize(static_cast<size_t>(ci.message_index_length));
    UAVTRACK_RETURN_IF_ERROR(source_->ReadAt(index_start, bytes.size(), bytes.data()));
    bool complete = true;
    UAVTRACK_RETURN_IF_ERROR(AddMessageIndexes(bytes, index_start, ci.chunk_start_offset, entries, complete));
    if (!complete) return absl::OkStatus();
  }
  if (summary.statistics && summary.statistics->message_count != entries.size()) return absl::OkStatus();
  index_ = std::move(entries);
  indexed_from_summary_ = true;
  return absl::OkStatus();
}

absl::Status McapReader::AddMessageIndexes(absl::Span<const uint8_t> records, uint64_t start,
                                           uint64_t chunk_offset, std::vector<IndexEntry>& entries,
                                           bool& complete) const {
  uint64_t at = 0;
  while (at < records.size()) {
    absl::StatusOr<RecordPrefix> p = RecordPrefixIn(records, at);
    if (!p.ok()) return absl::InvalidArgumentError(absl::StrCat(name_, ": message indexes at offset ", start + at,
                                                                ": ", p.status().message()));
    if (p->opcode == Op(Opcode::kMessageIndex)) {
      absl::StatusOr<MessageIndex> m = ParseMessageIndex(
          records.subspan(static_cast<size_t>(p->content_offset), static_cast<size_t>(p->length)));
      if (!m.ok()) return RecordError(name_, p->opcode, start + at, absl::InvalidArgumentError(m.status().message()));
      if (FindChannel(m->channel_id) == nullptr) complete = false;
      for (const auto& [log_time, offset] : m->log_time_and_offset) {
        entries.push_back({log_time, {chunk_offset, offset}, m->channel_id});
      }
    }
    at = p->content_offset + p->length;
  }
  return absl::OkStatus();
}

void McapReader::FinishIndex() {
  std::sort(index_.begin(), index_.end(), [](const IndexEntry& a, const IndexEntry& b) {
    return std::make_tuple(a.log_time, FilePosition(a.location), a.location.record_offset) <
           std::make_tuple(b.log_time, FilePosition(b.location), b.location.record_offset);
  });
  for (const IndexEntry& e : index_) {
    ChannelStats& s = stats_[e.channel_id];
    if (s.message_count == 0) s.first_log_time = e.log_time;
    s.last_log_time = e.log_time;
    ++s.message_count;
  }
  std::sort(schemas_.begin(), schemas_.end(), [](const Schema& a, const Schema& b) { return a.id < b.id; });
  std::sort(channels_.begin(), channels_.end(), [](const Channel& a, const Channel& b) { return a.id < b.id; });
}

}  // namespace uavtrack::mcap
