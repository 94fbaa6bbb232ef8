#include "lib/mcap/mcap_writer.h"

#include <zstd.h>

#include <algorithm>
#include <cerrno>
#include <limits>
#include <utility>

#include "absl/strings/str_cat.h"
#include "lib/core/crc32.h"
#include "lib/core/status_macros.h"
#include "lib/mcap/mcap_format.h"

namespace uavtrack::mcap {
namespace writer_impl {

// The fields of MCAP records, little-endian (spec: "Serialization"): a
// String is a uint32 byte length and the bytes, a Map a uint32 byte length
// and its key-value pairs.
class FieldWriter {
 public:
  FieldWriter& U8(uint8_t v) { return Little(v, 1); }
  FieldWriter& U16(uint16_t v) { return Little(v, 2); }
  FieldWriter& U32(uint32_t v) { return Little(v, 4); }
  FieldWriter& U64(uint64_t v) { return Little(v, 8); }
  FieldWriter& Raw(absl::string_view bytes) {
    out_.append(bytes.data(), bytes.size());
    return *this;
  }
  FieldWriter& String(absl::string_view s) { return U32(static_cast<uint32_t>(s.size())).Raw(s); }
  FieldWriter& StringMap(const std::map<std::string, std::string>& map) {
    FieldWriter pairs;
    for (const auto& [key, value] : map) pairs.String(key).String(value);
    return String(pairs.out());
  }
  const std::string& out() const { return out_; }

 private:
  FieldWriter& Little(uint64_t v, int bytes) {
    for (int i = 0; i < bytes; ++i) out_.push_back(static_cast<char>((v >> (8 * i)) & 0xFF));
    return *this;
  }
  std::string out_;
};

// opcode, uint64 content length, content (spec: "Records").
std::string McapRecord(Opcode opcode, absl::string_view content) {
  FieldWriter record;
  record.U8(static_cast<uint8_t>(opcode)).U64(content.size()).Raw(content);
  return record.out();
}

uint32_t CrcOf(absl::string_view bytes) {
  return Crc32(absl::Span<const uint8_t>(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size()));
}

absl::StatusOr<std::string> ZstdCompress(absl::string_view bytes, const std::string& path) {
  std::string out(ZSTD_compressBound(bytes.size()), '\0');
  const size_t size = ZSTD_compress(out.data(), out.size(), bytes.data(), bytes.size(), /*level=*/3);
  if (ZSTD_isError(size)) {
    return absl::InternalError(absl::StrCat(path, ": zstd: ", ZSTD_getErrorName(size)));
  }
  out.resize(size);
  return out;
}

}  // namespace writer_impl

struct McapWriter::ChunkInProgress {
  std::string records;  // uncompressed, as the Chunk's `records` field
  uint64_t start_time = std::numeric_limits<uint64_t>::max();
  uint64_t end_time = 0;
  // Per channel: (log time, offset of the message in `records`), the
  // entries of its Message Index record.
  std::map<uint16_t, std::vector<std::pair<uint64_t, uint64_t>>> index;
};

struct McapWriter::Summary {
  std::vector<std::string> schemas;  // whole records, for the summary
  std::vector<std::string> channels;
  std::vector<std::string> chunk_indexes;
  std::map<uint16_t, uint64_t> channel_messages;  // by channel id: count
  uint64_t message_start = std::numeric_limits<uint64_t>::max();
  uint64_t message_end = 0;
};

McapWriter::McapWriter(const std::string& path, std::FILE* file, const WriterOptions& options)
    : path_(path),
      file_(file),
      options_(options),
      chunk_(std::make_unique<ChunkInProgress>()),
      summary_(std::make_unique<Summary>()) {}

McapWriter::~McapWriter() { (void)Close(); }

absl::StatusOr<std::unique_ptr<McapWriter>> McapWriter::Open(const std::string& path,
                                                            const WriterOptions& options) {
  std::FILE* file = std::fopen(path.c_str(), "wb");
  if (file == nullptr) {
    return absl::ErrnoToStatus(errno, absl::StrCat("cannot create ", path));
  }
  std::unique_ptr<McapWriter> writer(new McapWriter(path, file, options));
  writer_impl::FieldWriter header;
  header.String(options.profile).String(options.library);
  UAVTRACK_RETURN_IF_ERROR(
      writer->Append(absl::string_view(reinterpret_cast<const char*>(kMagic), kMagicSize)));
  UAVTRACK_RETURN_IF_ERROR(writer->Append(writer_impl::McapRecord(Opcode::kHeader, header.out())));
  return writer;
}

absl::Status McapWriter::FileError(absl::string_view what) const {
  return absl::ErrnoToStatus(errno, absl::StrCat(path_, ": ", what));
}

absl::Status McapWriter::Append(absl::string_view bytes) {
  if (std::fwrite(bytes.data(), 1, bytes.size(), file_) != bytes.size()) return FileError("write failed");
  data_crc_ = Crc32Update(data_crc_, absl::Span<const uint8_t>(
                                         reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size()));
  counts_.bytes += bytes.size();
  return absl::OkStatus();
}

absl::StatusOr<uint16_t> McapWriter::AddSchema(absl::string_view name, absl::string_view encoding,
                                               absl::string_view data) {
  if (closed_) return absl::FailedPreconditionError(absl::StrCat(path_, ": closed"));
  if (summary_->schemas.size() >= std::numeric_limits<uint16_t>::max()) {
    return absl::ResourceExhaustedError(absl::StrCat(path_, ": too many schemas"));
  }
  const auto id = static_cast<uint16_t>(summary_->schemas.size() + 1);
  writer_impl::FieldWriter schema;
  schema.U16(id).String(name).String(encoding).String(data);
  summary_->schemas.push_back(writer_impl::McapRecord(Opcode::kSchema, schema.out()));
  UAVTRACK_RETURN_IF_ERROR(Append(summary_->schemas.back()));
  if (std::fflush(file_) != 0) return FileError("write failed");
  return id;
}

absl::StatusOr<uint16_t> McapWriter::AddChannel(uint16_t schema_id, absl::string_view topic,
                                                absl::string_view message_encoding,
                                                const std::map<std::string, std::string>& metadata) {
  if (closed_) return absl::FailedPreconditionError(absl::StrCat(path_, ": closed"));
  if (schema_id > summary_->schemas.size()) {
    return absl::InvalidArgumentError(absl::StrCat(path_, ": channel ", topic, ": no schema ", schema_id));
  }
  if (summary_->channels.size() >= std::numeric_limits<uint16_t>::max()) {
    return absl::ResourceExhaustedError(absl::StrCat(path_, ": too many channels"));
  }
  const auto id = static_cast<uint16_t>(summary_->channels.size() + 1);
  writer_impl::FieldWriter channel;
  channel.U16(id).U16(schema_id).String(topic).String(message_encoding).StringMap(metadata);
  summary_->channels.push_back(writer_impl::McapRecord(Opcode::kChannel, channel.out()));
  summary_->channel_messages[id] = 0;
  UAVTRACK_RETURN_IF_ERROR(Append(summary_->channels.back()));
  if (std::fflush(file_) != 0) return FileError("write failed");
  return id;
}

absl::Status McapWriter::WriteMessage(uint16_t channel_id, uint64_t log_time_ns, uint64_t publish_time_ns,
                                      absl::string_view data) {
  if (closed_) return absl::FailedPreconditionError(absl::StrCat(path_, ": closed"));
  auto count = summary_->channel_messages.find(channel_id);
  if (count == summary_->channel_messages.end()) {
    return absl::InvalidArgumentError(absl::StrCat(path_, ": no channel ", channel_id));
  }
  writer_impl::FieldWriter message;
  message.U16(channel_id).U32(static_cast<uint32_t>(count->second)).U64(log_time_ns).U64(publish_time_ns).Raw(data);
  chunk_->index[channel_id].emplace_back(log_time_ns, chunk_->records.size());
  chunk_->records += writer_impl::McapRecord(Opcode::kMessage, message.out());
  chunk_->start_time = std::min(chunk_->start_time, log_time_ns);
  chunk_->end_time = std::max(chunk_->end_time, log_time_ns);
  ++count->second;
  ++counts_.messages;
  summary_->message_start = std::min(summary_->message_start, log_time_ns);
  summary_->message_end = std::max(summary_->message_end, log_time_ns);
  const bool spans_enough =
      options_.chunk_span_ns > 0 && chunk_->end_time - chunk_->start_time >= options_.chunk_span_ns;
  if (chunk_->records.size() >= options_.chunk_size || spans_enough) return WriteChunk();
  return absl::OkStatus();
}

// The Chunk record, then one Message Index record per channel in it
// (spec: "Chunk", "Message Index"), and the Chunk Index kept for the
// summary (spec: "Chunk Index"); flushed so a crash keeps the whole chunk.
absl::Status McapWriter::WriteChunk() {
  ChunkInProgress& chunk = *chunk_;
  if (chunk.records.empty()) return absl::OkStatus();
  const bool zstd = options_.compression == ChunkCompression::kZstd;
  std::string compressed;
  if (zstd) {
    UAVTRACK_ASSIGN_OR_RETURN(compressed, writer_impl::ZstdCompress(chunk.records, path_));
  }
  const std::string& stored = zstd ? compressed : chunk.records;
  const absl::string_view compression = zstd ? "zstd" : "";
  writer_impl::FieldWriter content;
  content.U64(chunk.start_time).U64(chunk.end_time).U64(chunk.records.size());
  content.U32(writer_impl::CrcOf(chunk.records)).String(compression).U64(stored.size()).Raw(stored);
  const uint64_t chunk_start = counts_.bytes;
  UAVTRACK_RETURN_IF_ERROR(Append(writer_impl::McapRecord(Opcode::kChunk, content.out())));
  const uint64_t chunk_length = counts_.bytes - chunk_start;

  std::map<uint16_t, uint64_t> index_offsets;
  for (auto& [channel_id, entries] : chunk.index) {
    std::stable_sort(entries.begin(), entries.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
    writer_impl::FieldWriter pairs;
    for (const auto& [time, offset] : entries) pairs.U64(time).U64(offset);
    writer_impl::FieldWriter index;
    index.U16(channel_id).String(pairs.out());
    index_offsets[channel_id] = counts_.bytes;
    UAVTRACK_RETURN_IF_ERROR(Append(writer_impl::McapRecord(Opcode::kMessageIndex, index.out())));
  }
  writer_impl::FieldWriter offsets;
  for (const auto& [channel_id, offset] : index_offsets) offsets.U16(channel_id).U64(offset);
  writer_impl::FieldWriter chunk_index;
  chunk_index.U64(chunk.start_time).U64(chunk.end_time).U64(chunk_start).U64(chunk_length);
  chunk_index.String(offsets.out()).U64(counts_.bytes - chunk_start - chunk_length);
  chunk_index.String(compression).U64(stored.size()).U64(chunk.records.size());
  summary_->chunk_indexes.push_back(writer_impl::McapRecord(Opcode::kChunkIndex, chunk_index.out()));
  ++counts_.chunks;
  *chunk_ = ChunkInProgress();
  if (std::fflush(file_) != 0) return FileError("write failed");
  return absl::OkStatus();
}

// Data End, the summary section (schemas, channels, statistics, chunk
// indexes: spec "Summary Section"), one Summary Offset per group, the
// Footer with the CRC of the summary through the footer's offsets
// (spec: "Footer"), and the magic.
absl::Status McapWriter::WriteSummaryAndFooter() {
  writer_impl::FieldWriter data_end;
  data_end.U32(data_crc_);
  UAVTRACK_RETURN_IF_ERROR(Append(writer_impl::McapRecord(Opcode::kDataEnd, data_end.out())));
  const Summary& s = *summary_;
  writer_impl::FieldWriter counts;
  for (const auto& [channel_id, n] : s.channel_messages) counts.U16(channel_id).U64(n);
  writer_impl::FieldWriter statistics;
  statistics.U64(counts_.messages).U16(static_cast<uint16_t>(s.schemas.size()));
  statistics.U32(static_cast<uint32_t>(s.channels.size())).U32(0).U32(0).U32(counts_.chunks);
  statistics.U64(counts_.messages == 0 ? 0 : s.message_start).U64(s.message_end).String(counts.out());
  const std::vector<std::string> statistics_group = {writer_impl::McapRecord(Opcode::kStatistics, statistics.out())};

  const uint64_t summary_start = counts_.bytes;
  std::string summary;
  std::string offsets_section;
  auto add_group = [&](Opcode opcode, const std::vector<std::string>& records) {
    if (records.empty()) return;
    const uint64_t group_start = summary_start + summary.size();
    for (const std::string& r : records) summary += r;
    writer_impl::FieldWriter offset;
    offset.U8(static_cast<uint8_t>(opcode)).U64(group_start).U64(summary_start + summary.size() - group_start);
    offsets_section += writer_impl::McapRecord(Opcode::kSummaryOffset, offset.out());
  };
  add_group(Opcode::kSchema, s.schemas);
  add_group(Opcode::kChannel, s.channels);
  add_group(Opcode::kStatistics, statistics_group);
  add_group(Opcode::kChunkIndex, s.chunk_indexes);
  const uint64_t summary_offset_start = summary_start + summary.size();
  summary += offsets_section;
  writer_impl::FieldWriter footer;
  footer.U8(static_cast<uint8_t>(Opcode::kFooter)).U64(8 + 8 + 4).U64(summary_start).U64(summary_offset_start);
  summary += footer.out();
  writer_impl::FieldWriter crc;
  crc.U32(writer_impl::CrcOf(summary)).Raw(absl::string_view(reinterpret_cast<const char*>(kMagic), kMagicSize));
  summary += crc.out();
  return Append(summary);
}

absl::Status McapWriter::Close() {
  if (closed_) return absl::OkStatus();
  absl::Status status = WriteChunk();
  if (status.ok()) status = WriteSummaryAndFooter();
  closed_ = true;
  if (std::fclose(file_) != 0 && status.ok()) status = FileError("close failed");
  file_ = nullptr;
  return status;
}

}  // namespace uavtrack::mcap
