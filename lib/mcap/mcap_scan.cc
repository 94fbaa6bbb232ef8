// McapReader's scan of the data section, record by record, for files whose
// summary does not index every message (or that have none).
#include <utility>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "lib/core/crc32.h"
#include "lib/core/status_macros.h"
#include "lib/mcap/mcap_format.h"
#include "lib/mcap/mcap_reader.h"
#include "lib/mcap/mcap_records.h"
#include "lib/mcap/mcap_source.h"

namespace uavtrack::mcap {
namespace {

constexpr uint8_t ScanOp(Opcode opcode) { return static_cast<uint8_t>(opcode); }

}  // namespace

struct McapReader::ScanBuffers {
  std::vector<uint8_t> content;  // of the record being scanned
  std::vector<uint8_t> records;  // a chunk's, decompressed
};

// Stops at Data End (MCAP spec: it ends the data section) or a Footer, and
// at the first damage, which goes to damage_. The data section's CRC-32
// runs from the file's first byte to the Data End record (MCAP spec, Data
// End); `crc` holds it for the bytes before `start`.
void McapReader::ScanDataSection(uint64_t start, uint64_t end, uint32_t crc) {
  ScanBuffers buffers;
  uint64_t at = start;
  while (at < end) {
    absl::StatusOr<RecordPrefix> p = ReadRecordPrefix(*source_, name_, at, end);
    if (!p.ok()) {
      damage_ = p.status();
      return;
    }
    buffers.content.resize(static_cast<size_t>(p->length));
    absl::Status read = source_->ReadAt(p->content_offset, buffers.content.size(), buffers.content.data());
    if (!read.ok()) {
      damage_ = RecordError(name_, p->opcode, at, read);
      return;
    }
    if (p->opcode == ScanOp(Opcode::kDataEnd)) {
      damage_ = CheckDataEnd(at, crc, buffers.content);
      return;
    }
    uint8_t prefix[kRecordPrefixSize] = {p->opcode};
    for (size_t i = 0; i < 8; ++i) prefix[1 + i] = static_cast<uint8_t>(p->length >> (8 * i));
    crc = Crc32Update(Crc32Update(crc, prefix), buffers.content);
    if (absl::Status s = ScanRecord(*p, at, buffers); !s.ok()) {
      damage_ = s;
      return;
    }
    if (p->opcode == ScanOp(Opcode::kFooter)) return;
    at = p->content_offset + p->length;
  }
}

absl::Status McapReader::CheckDataEnd(uint64_t offset, uint32_t crc, absl::Span<const uint8_t> content) const {
  absl::StatusOr<uint32_t> stored = ParseDataEnd(content);
  if (!stored.ok()) return RecordError(name_, ScanOp(Opcode::kDataEnd), offset, stored.status());
  if (*stored != 0 && *stored != crc) {
    return RecordError(name_, ScanOp(Opcode::kDataEnd), offset,
                       absl::DataLossError(absl::StrFormat(
                           "data_section_crc 0x%08X does not match the data section's CRC-32 0x%08X", *stored, crc)));
  }
  return absl::OkStatus();
}

absl::Status McapReader::ScanRecord(const RecordPrefix& p, uint64_t offset, ScanBuffers& buffers) {
  const absl::Span<const uint8_t> content = buffers.content;
  absl::Status s = absl::OkStatus();
  switch (static_cast<Opcode>(p.opcode)) {
    case Opcode::kSchema:
    case Opcode::kChannel:
    case Opcode::kMessage:
      s = AddRecord(p.opcode, content, {0, offset});
      break;
    case Opcode::kChunk:
      return ScanChunk(offset, p.length, buffers);
    case Opcode::kAttachment:
      s = CheckAttachment(content);
      break;
    default:  // MCAP spec: readers skip records they do not need or know
      break;
  }
  return s.ok() ? s : RecordError(name_, p.opcode, offset, s);
}

// A Schema, Channel or Message record of the data section or a chunk; a
// message's location is given, the other two ignore it.
absl::Status McapReader::AddRecord(uint8_t opcode, absl::Span<const uint8_t> content, MessageLocation location) {
  if (opcode == ScanOp(Opcode::kSchema)) {
    UAVTRACK_ASSIGN_OR_RETURN(Schema schema, ParseSchema(content));
    AddSchema(std::move(schema));
  } else if (opcode == ScanOp(Opcode::kChannel)) {
    UAVTRACK_ASSIGN_OR_RETURN(Channel channel, ParseChannel(content));
    AddChannel(std::move(channel));
  } else if (opcode == ScanOp(Opcode::kMessage)) {
    UAVTRACK_ASSIGN_OR_RETURN(const MessageHeader m, ParseMessageHeader(content));
    // MCAP spec, Message: the Channel record comes before its messages.
    if (FindChannel(m.channel_id) == nullptr) {
      return absl::InvalidArgumentError(absl::StrCat("a message on channel ", m.channel_id,
                                                     ", which no Channel record before it defines"));
    }
    index_.push_back({m.log_time, location, m.channel_id});
  }
  return absl::OkStatus();
}

absl::Status McapReader::ScanChunk(uint64_t chunk_offset, uint64_t length, ScanBuffers& buffers) {
  constexpr uint8_t kChunk = ScanOp(Opcode::kChunk);
  absl::StatusOr<ChunkHeader> h = ParseChunkHeader(buffers.content, length);
  if (!h.ok()) return RecordError(name_, kChunk, chunk_offset, h.status());
  const auto stored = absl::MakeConstSpan(buffers.content)
                          .subspan(static_cast<size_t>(h->records_start), static_cast<size_t>(h->records_size));
  UAVTRACK_RETURN_IF_ERROR(InflateChunk(name_, chunk_offset, *h, stored, buffers.records));
  const absl::Span<const uint8_t> records = buffers.records;
  uint64_t at = 0;
  while (at < records.size()) {
    absl::StatusOr<RecordPrefix> p = RecordPrefixIn(records, at);
    if (!p.ok()) return RecordError(name_, kChunk, chunk_offset, p.status());
    const auto content = records.subspan(static_cast<size_t>(p->content_offset), static_cast<size_t>(p->length));
    absl::Status added = AddRecord(p->opcode, content, {chunk_offset, at});
    if (!added.ok()) {
      return RecordError(name_, kChunk, chunk_offset,
                         absl::Status(added.code(), absl::StrCat(OpcodeName(p->opcode), " record at offset ", at,
                                                                 " in the chunk: ", added.message())));
    }
    at = p->content_offset + p->length;
  }
  return absl::OkStatus();
}

}  // namespace uavtrack::mcap
