// Reads MCAP files (https://mcap.dev/spec, format version 0) written by any
// writer: Foxglove's, rosbag2's storage plugin, ours (mcap_writer.h). It is
// written from the specification, without an MCAP library, because Debian
// ships none.
//
// Open reads the schemas and channels and builds an index of every message
// (channel, log time, where it is), so that messages can be visited in
// log-time order and read again later by location, one at a time, as a tool
// reaches them. The index comes from the summary section when the footer
// points to one that indexes every message: Chunk Index records, each
// chunk's Message Index records, and as many messages as the Statistics
// record counts (fewer means messages outside chunks, which no index
// lists). Otherwise the data section is scanned record by record. A file
// cut short (a recorder that crashed leaves no footer) or damaged in its data
// section still opens when the damage follows the magic and header: the
// messages before the damage are indexed and damage() says where it is.
//
// Chunks: compression "" (none), "zstd" (libzstd) and "lz4" (the LZ4 frame
// format, liblz4). CRCs: a chunk's uncompressed_crc when it is read whole,
// the Data End's data_section_crc when the data section is scanned, the
// Footer's summary_crc and an Attachment's crc, each when non-zero.
// Every length is checked against its record and the file, and a chunk's
// uncompressed size against a cap (kMaxChunkUncompressedSize), so a hostile
// file cannot make the reader allocate more than that. Errors name the
// file, the record by its opcode name, the topic where known and the byte
// offset.
#ifndef UAVTRACK_MCAP_MCAP_READER_H_
#define UAVTRACK_MCAP_MCAP_READER_H_

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "absl/base/thread_annotations.h"
#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "absl/synchronization/mutex.h"
#include "absl/types/span.h"

namespace uavtrack::mcap {

// The largest uncompressed chunk read (writers default to 1-8 MiB chunks; a
// chunk holding one large message is that message's size).
inline constexpr uint64_t kMaxChunkUncompressedSize = uint64_t{512} << 20;

struct Schema {
  uint16_t id = 0;
  std::string name;      // "sensor_msgs/msg/PointCloud2"
  std::string encoding;  // "ros2msg", "ros1msg", "ros2idl", "protobuf", ...
  std::string data;      // the definition's bytes, as stored
};

struct Channel {
  uint16_t id = 0;
  uint16_t schema_id = 0;  // 0: no schema
  std::string topic;
  std::string message_encoding;  // "cdr", "ros1", "json", "protobuf", ...
  std::map<std::string, std::string> metadata;
};

struct ChannelStats {
  uint64_t message_count = 0;
  // Log times of the first and last message; 0 without messages.
  uint64_t first_log_time = 0;
  uint64_t last_log_time = 0;
};

// Where a message is, for ReadMessage. chunk_offset is the file offset of
// the Chunk record holding the message and record_offset the offset of its
// Message record in the chunk's uncompressed records; a Message record
// outside any chunk has chunk_offset 0 (a chunk never starts there: the
// magic does) and record_offset its file offset.
struct MessageLocation {
  uint64_t chunk_offset = 0;
  uint64_t record_offset = 0;
};

struct MessageView {
  uint16_t channel_id = 0;
  uint32_t sequence = 0;
  uint64_t log_time = 0;
  uint64_t publish_time = 0;
  // Valid only during the visitor's call.
  absl::Span<const uint8_t> data;
  MessageLocation location;
};

class ByteSource;
struct Footer;
struct RecordPrefix;

class McapReader {
 public:
  // NotFound when the file cannot be opened; InvalidArgument when it is no
  // MCAP file (no leading magic, no Header first) or its summary section is
  // malformed; DataLoss when the summary fails its CRC. Damage after the
  // Header does not fail Open: see damage().
  static absl::StatusOr<std::unique_ptr<McapReader>> Open(const std::string& path);
  // The same from bytes in memory; `name` stands for the file in messages.
  static absl::StatusOr<std::unique_ptr<McapReader>> FromBuffer(std::vector<uint8_t> bytes,
                                                                std::string name);
  ~McapReader();
  McapReader(const McapReader&) = delete;
  McapReader& operator=(const McapReader&) = delete;

  const std::string& name() const { return name_; }
  const std::string& profile() const { return profile_; }  // the Header's, "ros2" or "ros1" or ""
  // In id order.
  const std::vector<Schema>& schemas() const { return schemas_; }
  const std::vector<Channel>& channels() const { return channels_; }
  const Schema* FindSchema(uint16_t id) const;
  const Channel* FindChannel(uint16_t id) const;
  // Counted from the message index, so it agrees with what ForEachMessage
  // visits.
  ChannelStats StatsOf(uint16_t channel_id) const;
  // OK, or why the data section stopped being readable, naming the file and
  // the offset: DataLoss for a file cut short (no footer, a record running
  // past the end) or a CRC mismatch, InvalidArgument for a malformed
  // record, Unimplemented for an unknown compression. The messages before
  // the damage are indexed.
  const absl::Status& damage() const { return damage_; }
  // Whether the index came from the summary section rather than a scan.
  bool indexed_from_summary() const { return indexed_from_summary_; }

  // Calls `each` with every message on `channel_ids` in log-time order, ties
  // in file order; stops early with the first non-OK status `each` returns.
  // Errors in chunks (CRC, decompression) name the file, the chunk's offset
  // and the message's topic.
  using Visitor = std::function<absl::Status(const MessageView&)>;
  absl::Status ForEachMessage(absl::Span<const uint16_t> channel_ids, const Visitor& each) const;

  // A message's data again, from a location ForEachMessage gave, into `out`
  // (resized; its capacity is reused). The last decompressed chunk is kept,
  // so reading the messages of one chunk one by one decompresses it once; a
  // message of an uncompressed chunk is read alone, without its chunk (its
  // CRC was checked when ForEachMessage read the chunk). Thread-safe.
  absl::Status ReadMessage(const MessageLocation& location, std::vector<uint8_t>& out) const;

 private:
  // One message in the index.
  struct IndexEntry {
    uint64_t log_time = 0;
    MessageLocation location;
    uint16_t channel_id = 0;
  };
  struct SummaryIndexes;
  struct ScanBuffers;
  McapReader(std::unique_ptr<ByteSource> source, std::string name);
  absl::Status Load();
  bool MagicAt(uint64_t offset) const;
  absl::StatusOr<std::pair<uint64_t, uint32_t>> LoadHeader();
  std::optional<std::pair<uint64_t, Footer>> FindFooter(uint64_t data_start) const;
  absl::Status LoadSummary(uint64_t data_start, uint64_t footer_offset, const Footer& footer);
  absl::Status ParseSummaryRecords(absl::Span<const uint8_t> records, uint64_t start, SummaryIndexes& summary);
  absl::Status IndexFromSummary(const SummaryIndexes& summary, uint64_t data_start, uint64_t data_end);
  absl::Status AddMessageIndexes(absl::Span<const uint8_t> records, uint64_t start, uint64_t chunk_offset,
                                 std::vector<IndexEntry>& entries, bool& complete) const;
  void ScanDataSection(uint64_t start, uint64_t end, uint32_t crc);
  absl::Status CheckDataEnd(uint64_t offset, uint32_t crc, absl::Span<const uint8_t> content) const;
  absl::Status ScanRecord(const RecordPrefix& prefix, uint64_t offset, ScanBuffers& buffers);
  absl::Status ScanChunk(uint64_t chunk_offset, uint64_t length, ScanBuffers& buffers);
  absl::Status AddRecord(uint8_t opcode, absl::Span<const uint8_t> content, MessageLocation location);
  void AddSchema(Schema schema);
  void AddChannel(Channel channel);
  void FinishIndex();
  absl::string_view TopicOf(uint16_t channel_id) const;

  std::unique_ptr<ByteSource> source_;
  std::string name_;
  std::string profile_;
  std::vector<Schema> schemas_;
  std::vector<Channel> channels_;
  std::vector<IndexEntry> index_;  // sorted by (log_time, file position)
  std::map<uint16_t, ChannelStats> stats_;
  absl::Status damage_;
  bool indexed_from_summary_ = false;

  struct ChunkCache {
    uint64_t chunk_offset = 0;  // 0: empty
    std::vector<uint8_t> records;
    std::vector<uint8_t> compressed;
  };
  mutable absl::Mutex cache_mutex_;
  mutable ChunkCache cache_ ABSL_GUARDED_BY(cache_mutex_);
};

}  // namespace uavtrack::mcap

#endif  // UAVTRACK_MCAP_MCAP_READER_H_
