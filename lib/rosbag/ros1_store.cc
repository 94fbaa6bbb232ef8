#include "lib/rosbag/ros1_store.h"

#include <fcntl.h>
#include <rosbag/bag.h>
#include <rosbag/message_instance.h>
#include <rosbag/view.h>
#include <unistd.h>

#include <algorithm>
#include <cstring>
#include <exception>
#include <functional>
#include <map>
#include <string_view>
#include <utility>
#include <vector>

#include "absl/base/thread_annotations.h"
#include "absl/strings/str_cat.h"
#include "absl/synchronization/mutex.h"
#include "lib/core/status_macros.h"

namespace uavtrack::rosbag {
namespace {

// The bag's record layout (ROS wiki "Bags/Format/2.0"), checked before
// librosbag reads the file: librosbag allocates whatever record length it
// reads and follows offsets without bounds checks, so a cut or corrupt bag
// would crash it. Every top-level record must fit in the file, the index
// must point at records of the kinds it names, and an index entry's
// offset must fall inside its chunk.
constexpr std::string_view kRos1VersionLine = "#ROSBAG V2.0\n";
constexpr uint8_t kRos1OpMessageData = 0x02;
constexpr uint8_t kRos1OpFileHeader = 0x03;
constexpr uint8_t kRos1OpIndexData = 0x04;
constexpr uint8_t kRos1OpChunk = 0x05;
constexpr uint8_t kRos1OpChunkInfo = 0x06;
constexpr uint8_t kRos1OpConnection = 0x07;

struct Ros1Chunk {
  bool uncompressed = false;
  uint64_t data_pos = 0;      // file offset of the chunk's (compressed) data
  uint32_t size = 0;          // its uncompressed size
};

struct Ros1Layout {
  std::map<uint64_t, Ros1Chunk> chunks;  // by the chunk record's file offset
};

using Ros1Fields = std::map<std::string, std::string, std::less<>>;

bool Ros1ReadAt(int fd, uint64_t at, void* out, size_t n) {
  auto* p = static_cast<char*>(out);
  while (n > 0) {
    const ssize_t got = ::pread(fd, p, n, static_cast<off_t>(at));
    if (got <= 0) return false;
    p += got;
    at += static_cast<uint64_t>(got);
    n -= static_cast<size_t>(got);
  }
  return true;
}

// A header is a run of fields, each a little-endian uint32 length and then
// "name=value" (Bags/Format/2.0, "Headers"). False when malformed.
bool ParseRos1Header(std::string_view header, Ros1Fields* fields) {
  while (!header.empty()) {
    uint32_t length = 0;
    if (header.size() < 4) return false;
    std::memcpy(&length, header.data(), 4);
    header.remove_prefix(4);
    if (length > header.size()) return false;
    const std::string_view field = header.substr(0, length);
    header.remove_prefix(length);
    const size_t equals = field.find('=');
    if (equals == std::string_view::npos) return false;
    (*fields)[std::string(field.substr(0, equals))] = std::string(field.substr(equals + 1));
  }
  return true;
}

// A fixed-size little-endian field; false when missing or of another size.
template <typename T>
bool Ros1Field(const Ros1Fields& fields, std::string_view name, T* value) {
  const auto it = fields.find(name);
  if (it == fields.end() || it->second.size() != sizeof(T)) return false;
  std::memcpy(value, it->second.data(), sizeof(T));
  return true;
}

struct Ros1Record {
  uint64_t pos = 0;
  uint8_t op = 0;
  Ros1Fields fields;
  uint32_t data_len = 0;
  uint64_t data_pos = 0;
  uint64_t next = 0;
};

// The record at `pos` of a region ending at `end` (the file, or a chunk's
// data at file offset `base`); `where` names it in errors.
absl::StatusOr<Ros1Record> ReadRos1Record(int fd, uint64_t pos, uint64_t end, const std::string& where) {
  Ros1Record r;
  r.pos = pos;
  uint32_t header_len = 0;
  if (end - pos < 8 || !Ros1ReadAt(fd, pos, &header_len, 4) || header_len > end - pos - 8) {
    return absl::DataLossError(absl::StrCat(where, ": record at offset ", pos, " runs past the end (", end, ")"));
  }
  std::string header(header_len, '\0');
  if (!Ros1ReadAt(fd, pos + 4, header.data(), header_len) || !ParseRos1Header(header, &r.fields) ||
      !Ros1Field(r.fields, "op", &r.op)) {
    return absl::DataLossError(absl::StrCat(where, ": record at offset ", pos, ": malformed header"));
  }
  r.data_pos = pos + 4 + header_len + 4;
  if (!Ros1ReadAt(fd, r.data_pos - 4, &r.data_len, 4) || r.data_len > end - r.data_pos) {
    return absl::DataLossError(absl::StrCat(where, ": record at offset ", pos, " (op ", int{r.op},
                                            ") runs past the end (", end, ")"));
  }
  r.next = r.data_pos + r.data_len;
  return r;
}

bool HasRos1VersionLine(int fd) {
  char line[kRos1VersionLine.size()];
  return Ros1ReadAt(fd, 0, line, sizeof line) && std::string_view(line, sizeof line) == kRos1VersionLine;
}

bool HasRos1VersionLine(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return false;
  const bool yes = HasRos1VersionLine(fd);
  ::close(fd);
  return yes;
}

// What the walk over the top-level records collects, to check the index
// against the records once all are seen.
struct Ros1Walk {
  uint64_t index_pos = 0;
  uint32_t connection_count = 0;
  uint32_t chunk_count = 0;
  bool index_pos_is_record = false;
  uint64_t records_from_index = 0;
  std::vector<uint64_t> chunk_info_positions;
  std::vector<uint32_t> indexed_connections;
  std::vector<uint32_t> connections;
};

absl::Status CheckRos1FileHeader(const Ros1Record& r, const std::string& path, Ros1Walk* walk) {
  if (r.op != kRos1OpFileHeader || !Ros1Field(r.fields, "index_pos", &walk->index_pos) ||
      !Ros1Field(r.fields, "conn_count", &walk->connection_count) ||
      !Ros1Field(r.fields, "chunk_count", &walk->chunk_count)) {
    return absl::DataLossError(absl::StrCat(path, ": no bag file header record at offset ", r.pos));
  }
  if (const auto e = r.fields.find("encryptor"); e != r.fields.end() && !e->second.empty()) {
    return absl::InvalidArgumentError(absl::StrCat(path, ": encrypted ROS 1 bag (", e->second, ") not supported"));
  }
  if (walk->index_pos == 0) {
    return absl::InvalidArgumentError(
        absl::StrCat(path, ": unindexed ROS 1 bag (recording not closed); `rosbag reindex` repairs it"));
  }
  return absl::OkStatus();
}

// A connection record's data is the connection header, in the header
// format (Bags/Format/2.0, "Connection"); librosbag parses it with
// ros::Header::parse, which trusts the field lengths.
bool Ros1ConnectionHeaderWellFormed(int fd, const Ros1Record& r) {
  std::string header(r.data_len, '\0');
  Ros1Fields fields;
  return Ros1ReadAt(fd, r.data_pos, header.data(), r.data_len) && ParseRos1Header(header, &fields);
}

absl::Status AddRos1Record(int fd, const Ros1Record& r, const std::string& path, Ros1Walk* walk,
                           Ros1Layout* layout) {
  const std::string at = absl::StrCat(path, ": record at offset ", r.pos);
  uint32_t count = 0, version = 0, connection = 0;
  if (r.pos == walk->index_pos) walk->index_pos_is_record = true;
  if (r.pos >= walk->index_pos) ++walk->records_from_index;
  switch (r.op) {
    case kRos1OpChunk: {
      Ros1Chunk chunk;
      const auto compression = r.fields.find("compression");
      if (compression == r.fields.end() || !Ros1Field(r.fields, "size", &chunk.size)) {
        return absl::DataLossError(absl::StrCat(at, ": chunk without compression or size"));
      }
      if (compression->second != "none" && compression->second != "bz2" && compression->second != "lz4") {
        return absl::InvalidArgumentError(absl::StrCat(at, ": chunk compression '", compression->second,
                                                       "' (none, bz2 and lz4 are read)"));
      }
      chunk.uncompressed = compression->second == "none";
      if (chunk.uncompressed && chunk.size != r.data_len) {
        return absl::DataLossError(absl::StrCat(at, ": uncompressed chunk of ", r.data_len, " bytes says ", chunk.size));
      }
      chunk.data_pos = r.data_pos;
      layout->chunks[r.pos] = chunk;
      return absl::OkStatus();
    }
    case kRos1OpIndexData:
      if (!Ros1Field(r.fields, "ver", &version) || version != 1 || !Ros1Field(r.fields, "conn", &connection) ||
          !Ros1Field(r.fields, "count", &count) || uint64_t{count} * 12 != r.data_len) {
        return absl::DataLossError(absl::StrCat(at, ": malformed index data record"));
      }
      walk->indexed_connections.push_back(connection);
      return absl::OkStatus();
    case kRos1OpChunkInfo: {
      uint64_t chunk_pos = 0;
      if (!Ros1Field(r.fields, "ver", &version) || version != 1 || !Ros1Field(r.fields, "chunk_pos", &chunk_pos) ||
          !Ros1Field(r.fields, "count", &count) || uint64_t{count} * 8 != r.data_len) {
        return absl::DataLossError(absl::StrCat(at, ": malformed chunk info record"));
      }
      walk->chunk_info_positions.push_back(chunk_pos);
      return absl::OkStatus();
    }
    case kRos1OpConnection:
      if (!Ros1Field(r.fields, "conn", &connection) || !Ros1ConnectionHeaderWellFormed(fd, r)) {
        return absl::DataLossError(absl::StrCat(at, ": malformed connection record"));
      }
      walk->connections.push_back(connection);
      return absl::OkStatus();
    default:
      return absl::OkStatus();  // message data outside chunks; unknown ops are skipped, as librosbag does
  }
}

absl::Status CheckRos1Index(const Ros1Walk& walk, const Ros1Layout& layout, const std::string& path) {
  if (!walk.index_pos_is_record) {
    return absl::DataLossError(absl::StrCat(path, ": the index position ", walk.index_pos,
                                            " is no record (bag cut short?)"));
  }
  if (walk.records_from_index < uint64_t{walk.connection_count} + walk.chunk_count ||
      walk.chunk_info_positions.size() != walk.chunk_count) {
    return absl::DataLossError(absl::StrCat(path, ": the index at offset ", walk.index_pos, " names ",
                                            walk.connection_count, " connections and ", walk.chunk_count,
                                            " chunks; the file has ", walk.chunk_info_positions.size(),
                                            " chunk info records"));
  }
  for (uint64_t chunk_pos : walk.chunk_info_positions) {
    if (layout.chunks.count(chunk_pos) == 0) {
      return absl::DataLossError(absl::StrCat(path, ": chunk info names offset ", chunk_pos, ", no chunk record"));
    }
  }
  for (uint32_t connection : walk.indexed_connections) {
    if (std::find(walk.connections.begin(), walk.connections.end(), connection) == walk.connections.end()) {
      return absl::DataLossError(absl::StrCat(path, ": index data for connection ", connection,
                                              ", which has no connection record"));
    }
  }
  return absl::OkStatus();
}

absl::StatusOr<Ros1Layout> ReadRos1Layout(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return absl::NotFoundError(absl::StrCat(path, ": cannot open: ", std::strerror(errno)));
  struct FdCloser {
    int fd;
    ~FdCloser() { ::close(fd); }
  } closer{fd};
  const off_t end = ::lseek(fd, 0, SEEK_END);
  if (end < 0 || !HasRos1VersionLine(fd)) {
    return absl::InvalidArgumentError(absl::StrCat(path, ": not a ROS 1 bag (no \"#ROSBAG V2.0\" line)"));
  }
  const uint64_t size = static_cast<uint64_t>(end);
  Ros1Walk walk;
  Ros1Layout layout;
  UAVTRACK_ASSIGN_OR_RETURN(Ros1Record header, ReadRos1Record(fd, kRos1VersionLine.size(), size, path));
  UAVTRACK_RETURN_IF_ERROR(CheckRos1FileHeader(header, path, &walk));
  if (walk.index_pos >= size) {
    return absl::DataLossError(absl::StrCat(path, ": the index at offset ", walk.index_pos, " is past the end (",
                                            size, " bytes): bag cut short"));
  }
  for (uint64_t pos = header.next; pos < size;) {
    UAVTRACK_ASSIGN_OR_RETURN(Ros1Record r, ReadRos1Record(fd, pos, size, path));
    UAVTRACK_RETURN_IF_ERROR(AddRos1Record(fd, r, path, &walk, &layout));
    pos = r.next;
  }
  UAVTRACK_RETURN_IF_ERROR(CheckRos1Index(walk, layout, path));
  return layout;
}

// An index entry must point inside its chunk, room for a record's lengths.
absl::Status CheckRos1IndexEntry(const Ros1Layout& layout, uint64_t chunk_pos, uint32_t offset,
                                 const std::string& path) {
  const auto chunk = layout.chunks.find(chunk_pos);
  if (chunk == layout.chunks.end() || uint64_t{offset} + 8 > chunk->second.size) {
    return absl::DataLossError(absl::StrCat(path, ": index entry at chunk offset ", chunk_pos, " + ", offset,
                                            " is outside every chunk"));
  }
  return absl::OkStatus();
}

// In an uncompressed chunk the message record is checked on the file before
// librosbag reads it; a compressed chunk's records are only in librosbag's
// buffer, out of reach (they are trusted).
absl::Status CheckRos1MessageRecord(const Ros1Layout& layout, int fd, uint64_t chunk_pos, uint32_t offset,
                                    const std::string& where) {
  const Ros1Chunk& chunk = layout.chunks.at(chunk_pos);
  if (!chunk.uncompressed) return absl::OkStatus();
  UAVTRACK_ASSIGN_OR_RETURN(Ros1Record r,
                            ReadRos1Record(fd, chunk.data_pos + offset, chunk.data_pos + chunk.size, where));
  if (r.op != kRos1OpMessageData) {
    return absl::DataLossError(absl::StrCat(where, ": op ", int{r.op}, " where a message record should be"));
  }
  return absl::OkStatus();
}


// librosbag's View keeps, per connection, the range of the bag's index it
// selects (protected ranges_) and makes MessageInstances from index entries
// (protected newMessageInstance): the index as librosbag read it, and a way
// to read one message again from its position without a new query.
class Ros1IndexView : public ::rosbag::View {
 public:
  explicit Ros1IndexView(const ::rosbag::Bag& bag) : ::rosbag::View(bag) {}
  using ::rosbag::View::newMessageInstance;
  const std::vector<::rosbag::MessageRange*>& ranges() const { return ranges_; }
};

// What MessageInstance::write needs of a stream: the next n bytes to fill.
struct Ros1VectorStream {
  std::vector<uint8_t>* out;
  uint8_t* advance(uint32_t n) {
    const size_t at = out->size();
    out->resize(at + n);
    return out->data() + at;
  }
};

struct Ros1Entry {
  int64_t time_ns = 0;
  uint64_t chunk_pos = 0;
  uint32_t offset = 0;  // of the message record in the decompressed chunk
  uint32_t connection = 0;
  size_t topic = 0;
};

bool Ros1FileOrder(const Ros1Entry& a, const Ros1Entry& b) {
  if (a.time_ns != b.time_ns) return a.time_ns < b.time_ns;
  if (a.chunk_pos != b.chunk_pos) return a.chunk_pos < b.chunk_pos;
  return a.offset < b.offset;
}

class Ros1Store final : public MessageStore {
 public:
  Ros1Store(std::string path, Ros1Layout layout) : path_(std::move(path)), layout_(std::move(layout)) {}
  ~Ros1Store() override;

  // Opens the bag with librosbag and indexes it; librosbag's exceptions
  // become statuses.
  absl::Status Open();

  const std::string& path() const override { return path_; }
  std::string_view format() const override { return "ROS 1 bag"; }
  const std::vector<Topic>& topics() const override { return topics_; }
  absl::Status ForEachMessage(absl::Span<const size_t> topics, const Visitor& each) const override;
  absl::Status ReadMessage(const MessageRef& ref, std::vector<uint8_t>& out) const override;

 private:
  void IndexConnections() ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);
  size_t TopicFor(const ::rosbag::ConnectionInfo& connection);
  absl::Status ReadEntry(const Ros1Entry& entry, std::vector<uint8_t>& out) const;
  std::string Where(const Ros1Entry& entry) const;

  const std::string path_;
  const Ros1Layout layout_;
  int fd_ = -1;  // for the layout checks before librosbag reads a record
  std::vector<Topic> topics_;
  std::vector<Ros1Entry> entries_;  // log-time order, ties in file order
  std::map<uint32_t, size_t> topic_of_connection_;
  std::map<uint32_t, const ::rosbag::ConnectionInfo*> connections_;

  // A Bag keeps one file position and one decompressed chunk (the last
  // one read, which it reuses): one reader at a time.
  mutable absl::Mutex mu_;
  std::unique_ptr<::rosbag::Bag> bag_ ABSL_GUARDED_BY(mu_);
  std::unique_ptr<Ros1IndexView> view_ ABSL_GUARDED_BY(mu_);
};

Ros1Store::~Ros1Store() {
  {
    absl::MutexLock lock(&mu_);
    view_.reset();
    bag_.reset();
  }
  if (fd_ >= 0) ::close(fd_);
}

absl::Status Ros1Store::Open() {
  fd_ = ::open(path_.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd_ < 0) return absl::NotFoundError(absl::StrCat(path_, ": cannot open: ", std::strerror(errno)));
  absl::MutexLock lock(&mu_);
  try {
    // Opened after construction, not by the constructor: when open throws,
    // the Bag's destructor still runs and frees the connections read so far.
    bag_ = std::make_unique<::rosbag::Bag>();
    bag_->open(path_, ::rosbag::bagmode::Read);
    view_ = std::make_unique<Ros1IndexView>(*bag_);
    IndexConnections();
  } catch (const std::exception& e) {
    return absl::DataLossError(absl::StrCat(path_, ": ROS 1 bag: ", e.what()));
  } catch (...) {
    return absl::DataLossError(absl::StrCat(path_, ": ROS 1 bag: unknown error from librosbag"));
  }
  std::sort(entries_.begin(), entries_.end(), Ros1FileOrder);
  for (const Ros1Entry& e : entries_) {
    UAVTRACK_RETURN_IF_ERROR(CheckRos1IndexEntry(layout_, e.chunk_pos, e.offset, path_));
    Topic& topic = topics_[e.topic];
    if (topic.message_count == 0) topic.first_ns = e.time_ns;
    topic.last_ns = e.time_ns;
    ++topic.message_count;
  }
  return absl::OkStatus();
}

size_t Ros1Store::TopicFor(const ::rosbag::ConnectionInfo& connection) {
  for (size_t i = 0; i < topics_.size(); ++i) {
    if (topics_[i].name == connection.topic && topics_[i].type == connection.datatype) return i;
  }
  Topic topic;
  topic.name = connection.topic;
  topic.type = connection.datatype;
  topic.encoding = MessageEncoding::kRos1;
  topic.definition = connection.msg_def;
  topics_.push_back(std::move(topic));
  return topics_.size() - 1;
}

void Ros1Store::IndexConnections() {
  for (const ::rosbag::MessageRange* range : view_->ranges()) {
    const ::rosbag::ConnectionInfo& connection = *range->connection_info;
    const size_t topic = TopicFor(connection);
    topic_of_connection_[connection.id] = topic;
    connections_[connection.id] = &connection;
    for (auto it = range->begin; it != range->end; ++it) {
      entries_.push_back(Ros1Entry{static_cast<int64_t>(it->time.toNSec()), it->chunk_pos, it->offset,
                                   connection.id, topic});
    }
  }
}

std::string Ros1Store::Where(const Ros1Entry& e) const {
  return absl::StrCat(path_, ": topic ", topics_[e.topic].name, ": message at chunk offset ", e.chunk_pos, " + ",
                      e.offset);
}

absl::Status Ros1Store::ReadEntry(const Ros1Entry& e, std::vector<uint8_t>& out) const {
  UAVTRACK_RETURN_IF_ERROR(CheckRos1MessageRecord(layout_, fd_, e.chunk_pos, e.offset, Where(e)));
  out.clear();
  absl::MutexLock lock(&mu_);
  try {
    ::rosbag::IndexEntry index;
    index.time.fromNSec(static_cast<uint64_t>(e.time_ns));
    index.chunk_pos = e.chunk_pos;
    index.offset = e.offset;
    const std::unique_ptr<::rosbag::MessageInstance> message(
        view_->newMessageInstance(connections_.at(e.connection), index, *bag_));
    Ros1VectorStream stream{&out};
    message->write(stream);
  } catch (const std::exception& ex) {
    return absl::DataLossError(absl::StrCat(Where(e), ": ", ex.what()));
  } catch (...) {
    return absl::DataLossError(absl::StrCat(Where(e), ": unknown error from librosbag"));
  }
  return absl::OkStatus();
}

absl::Status Ros1Store::ForEachMessage(absl::Span<const size_t> topics, const Visitor& each) const {
  std::vector<bool> chosen(topics_.size(), false);
  for (size_t t : topics) {
    if (t >= topics_.size()) {
      return absl::InvalidArgumentError(absl::StrCat(path_, ": no topic ", t, " (", topics_.size(), " topics)"));
    }
    chosen[t] = true;
  }
  std::vector<uint8_t> bytes;
  for (const Ros1Entry& e : entries_) {
    if (!chosen[e.topic]) continue;
    UAVTRACK_RETURN_IF_ERROR(ReadEntry(e, bytes));
    MessageRef ref;
    ref.topic = e.topic;
    ref.log_time_ns = e.time_ns;
    ref.offset = e.chunk_pos;
    ref.inner = uint64_t{e.connection} << 32 | e.offset;
    ref.size = static_cast<uint32_t>(bytes.size());
    UAVTRACK_RETURN_IF_ERROR(each(ref, bytes));
  }
  return absl::OkStatus();
}

absl::Status Ros1Store::ReadMessage(const MessageRef& ref, std::vector<uint8_t>& out) const {
  Ros1Entry e;
  e.time_ns = ref.log_time_ns;
  e.chunk_pos = ref.offset;
  e.offset = static_cast<uint32_t>(ref.inner);
  e.connection = static_cast<uint32_t>(ref.inner >> 32);
  e.topic = ref.topic;
  const auto topic = topic_of_connection_.find(e.connection);
  if (topic == topic_of_connection_.end() || topic->second != ref.topic) {
    return absl::InvalidArgumentError(absl::StrCat(path_, ": message ref (topic ", ref.topic, ", connection ",
                                                   e.connection, ") is not from this bag"));
  }
  UAVTRACK_RETURN_IF_ERROR(CheckRos1IndexEntry(layout_, e.chunk_pos, e.offset, path_));
  UAVTRACK_RETURN_IF_ERROR(ReadEntry(e, out));
  if (out.size() != ref.size) {
    return absl::DataLossError(absl::StrCat(Where(e), ": ", out.size(), " bytes where the ref says ", ref.size));
  }
  return absl::OkStatus();
}

}  // namespace

bool IsRos1Bag(const std::string& path) { return HasRos1VersionLine(path); }

absl::StatusOr<std::unique_ptr<MessageStore>> OpenRos1Store(const std::string& path) {
  UAVTRACK_ASSIGN_OR_RETURN(Ros1Layout layout, ReadRos1Layout(path));
  auto store = std::make_unique<Ros1Store>(path, std::move(layout));
  UAVTRACK_RETURN_IF_ERROR(store->Open());
  return store;
}

}  // namespace uavtrack::rosbag
