// McapReader's message reads: all of them in log-time order
// (ForEachMessage) and one again by its location (ReadMessage).
#include <algorithm>
#include <utility>

#include "absl/strings/str_cat.h"
#include "lib/core/status_macros.h"
#include "lib/mcap/mcap_format.h"
#include "lib/mcap/mcap_reader.h"
#include "lib/mcap/mcap_records.h"
#include "lib/mcap/mcap_source.h"

namespace uavtrack::mcap {
namespace {

// Chunks kept decompressed while visiting messages: enough for chunks
// whose time ranges overlap a little (a writer flushing per topic), so
// that log-time order does not decompress a chunk once per message.
constexpr size_t kChunksKeptWhileVisiting = 4;

struct DecompressedChunk {
  uint64_t offset = 0;
  uint64_t last_used = 0;
  std::vector<uint8_t> records;
};

// The kept chunks, least recently used replaced first.
class ChunkWindow {
 public:
  ChunkWindow(const ByteSource& source, absl::string_view file) : source_(source), file_(file) {}

  absl::StatusOr<absl::Span<const uint8_t>> Records(uint64_t chunk_offset, absl::string_view topic) {
    ++clock_;
    for (DecompressedChunk& c : kept_) {
      if (c.offset == chunk_offset) {
        c.last_used = clock_;
        return absl::MakeConstSpan(c.records);
      }
    }
    if (kept_.size() < kChunksKeptWhileVisiting) kept_.emplace_back();
    DecompressedChunk& slot = *std::min_element(kept_.begin(), kept_.end(), [](const auto& a, const auto& b) {
      return a.last_used < b.last_used;
    });
    slot.offset = 0;
    UAVTRACK_ASSIGN_OR_RETURN(const ChunkAt chunk, ReadChunkHeader(source_, file_, chunk_offset, topic));
    UAVTRACK_RETURN_IF_ERROR(ReadChunkRecords(source_, file_, chunk, compressed_, slot.records, topic));
    slot.offset = chunk_offset;
    slot.last_used = clock_;
    return absl::MakeConstSpan(slot.records);
  }

 private:
  const ByteSource& source_;
  absl::string_view file_;
  std::vector<DecompressedChunk> kept_;
  std::vector<uint8_t> compressed_;
  uint64_t clock_ = 0;
};

// The Message record at file offset `offset`, which must end by `end`: its
// header into `header` and its data into `data` (resized). `topic`, when
// known, goes into the errors.
absl::Status ReadMessageRecord(const ByteSource& source, absl::string_view file, uint64_t offset, uint64_t end,
                               MessageHeader& header, std::vector<uint8_t>& data, absl::string_view topic = {}) {
  constexpr uint8_t kMessage = static_cast<uint8_t>(Opcode::kMessage);
  absl::StatusOr<RecordPrefix> p = ReadRecordPrefix(source, file, offset, end);
  if (!p.ok() && !topic.empty()) {
    return absl::Status(p.status().code(), absl::StrCat(p.status().message(), " (topic ", topic, ")"));
  }
  if (!p.ok()) return p.status();
  if (p->opcode != kMessage) {
    return RecordError(file, p->opcode, offset, absl::InvalidArgumentError("expected a Message record here"),
                       topic);
  }
  uint8_t fields[kMessageHeaderSize];
  if (p->length < kMessageHeaderSize) {
    return RecordError(file, kMessage, offset,
                       absl::InvalidArgumentError(absl::StrCat("its length ", p->length, " is under the ",
                                                               kMessageHeaderSize, " bytes of its fields")),
                       topic);
  }
  UAVTRACK_RETURN_IF_ERROR(source.ReadAt(p->content_offset, kMessageHeaderSize, fields));
  UAVTRACK_ASSIGN_OR_RETURN(header, ParseMessageHeader(fields));
  data.resize(static_cast<size_t>(p->length - kMessageHeaderSize));
  return source.ReadAt(p->content_offset + kMessageHeaderSize, data.size(), data.data());
}

}  // namespace

absl::Status McapReader::ForEachMessage(absl::Span<const uint16_t> channel_ids, const Visitor& each) const {
  std::vector<bool> wanted(uint32_t{1} << 16, false);
  for (const uint16_t id : channel_ids) wanted[id] = true;
  ChunkWindow window(*source_, name_);
  std::vector<uint8_t> unchunked;
  for (const IndexEntry& e : index_) {
    if (!wanted[e.channel_id]) continue;
    MessageView m;
    if (e.location.chunk_offset == 0) {
      MessageHeader h;
      UAVTRACK_RETURN_IF_ERROR(ReadMessageRecord(*source_, name_, e.location.record_offset, source_->size(), h,
                                                 unchunked, TopicOf(e.channel_id)));
      m = {h.channel_id, h.sequence, h.log_time, h.publish_time, unchunked, e.location};
    } else {
      UAVTRACK_ASSIGN_OR_RETURN(const absl::Span<const uint8_t> records,
                                window.Records(e.location.chunk_offset, TopicOf(e.channel_id)));
      absl::StatusOr<MessageView> in = MessageIn(records, e.location.record_offset);
      if (!in.ok()) {
        return RecordError(name_, static_cast<uint8_t>(Opcode::kChunk), e.location.chunk_offset, in.status(),
                           TopicOf(e.channel_id));
      }
      m = *in;
      m.location = e.location;
    }
    if (m.channel_id != e.channel_id || m.log_time != e.log_time) {
      return RecordError(name_, static_cast<uint8_t>(Opcode::kMessageIndex), FilePosition(e.location),
                         absl::InvalidArgumentError(absl::StrCat(
                             "the message index says channel ", e.channel_id, " at log time ", e.log_time,
                             ", the Message record has channel ", m.channel_id, " and log time ", m.log_time)),
                         TopicOf(e.channel_id));
    }
    UAVTRACK_RETURN_IF_ERROR(each(m));
  }
  return absl::OkStatus();
}

absl::Status McapReader::ReadMessage(const MessageLocation& location, std::vector<uint8_t>& out) const {
  MessageHeader header;
  if (location.chunk_offset == 0) {
    return ReadMessageRecord(*source_, name_, location.record_offset, source_->size(), header, out);
  }
  UAVTRACK_ASSIGN_OR_RETURN(const ChunkAt chunk, ReadChunkHeader(*source_, name_, location.chunk_offset));
  if (chunk.header.compression.empty()) {
    // The record alone, straight from the file: no need for the whole chunk.
    if (location.record_offset > chunk.header.records_size) {
      return RecordError(name_, static_cast<uint8_t>(Opcode::kChunk), location.chunk_offset,
                         absl::InvalidArgumentError(absl::StrCat("no record at offset ", location.record_offset,
                                                                 " of its ", chunk.header.records_size,
                                                                 " bytes of records")));
    }
    return ReadMessageRecord(*source_, name_, chunk.records_offset + location.record_offset,
                             chunk.records_offset + chunk.header.records_size, header, out);
  }
  absl::MutexLock lock(&cache_mutex_);
  if (cache_.chunk_offset != location.chunk_offset) {
    cache_.chunk_offset = 0;
    UAVTRACK_RETURN_IF_ERROR(ReadChunkRecords(*source_, name_, chunk, cache_.compressed, cache_.records));
    cache_.chunk_offset = location.chunk_offset;
  }
  absl::StatusOr<MessageView> m = MessageIn(cache_.records, location.record_offset);
  if (!m.ok()) return RecordError(name_, static_cast<uint8_t>(Opcode::kChunk), location.chunk_offset, m.status());
  out.assign(m->data.begin(), m->data.end());
  return absl::OkStatus();
}

}  // namespace uavtrack::mcap
