// The ROS 1 bag store: librosbag opens the bag checked by ReadRos1Layout
// (ros1_bag_records.h), its connections become topics and its index entries
// the messages, read one at a time under a lock, with librosbag's exceptions
// caught as statuses.
#include "lib/rosbag/ros1_store.h"

#include <bzlib.h>
#include <fcntl.h>
#include <rosbag/bag.h>
#include <rosbag/message_instance.h>
#include <rosbag/view.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <exception>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "absl/base/thread_annotations.h"
#include "absl/strings/str_cat.h"
#include "absl/synchronization/mutex.h"
#include "lib/core/status_macros.h"
#include "lib/core/status_prefix.h"
#include "lib/mcap/mcap_chunk.h"
#include "lib/mcap/mcap_reader.h"
#include "lib/rosbag/ros1_bag_records.h"

namespace uavtrack::rosbag {
namespace {

// Decompresses a bz2 chunk (libbz2) into `out`, which it must fill exactly:
// `size` bytes, as the chunk's header says, at most MCAP's chunk cap (a
// bz2 stream can expand a millionfold, so its length bounds nothing).
absl::Status DecompressBz2(absl::Span<const uint8_t> compressed, uint32_t size, std::vector<uint8_t>& out) {
  if (size > mcap::kMaxChunkUncompressedSize) {
    return absl::DataLossError(absl::StrCat("says ", size, " bytes uncompressed, more than the cap of ",
                                            mcap::kMaxChunkUncompressedSize));
  }
  out.resize(size);
  unsigned int produced = size;
  // libbz2 only reads its source, but declares it char*.
  char* source = const_cast<char*>(reinterpret_cast<const char*>(compressed.data()));
  const int rc = BZ2_bzBuffToBuffDecompress(reinterpret_cast<char*>(out.data()), &produced, source,
                                            static_cast<unsigned int>(compressed.size()), /*small=*/0,
                                            /*verbosity=*/0);
  if (rc == BZ_OUTBUFF_FULL) {
    return absl::DataLossError(absl::StrCat("decompresses to more than the ", size, " bytes its header says"));
  }
  if (rc != BZ_OK) return absl::DataLossError(absl::StrCat("is no valid bz2 stream (libbz2 error ", rc, ")"));
  if (produced != size) {
    return absl::DataLossError(absl::StrCat("decompresses to ", produced, " bytes, its header says ", size));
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

  // A compressed chunk read here (liblz4, libbz2), not through librosbag:
  // librosbag parses the records of a chunk it decompressed without
  // checking their lengths against the chunk (a bz2 chunk's message header
  // whose field runs past the chunk read past librosbag's buffer), and its
  // roslz4 stream and copies cost as much again as the decompression. The
  // message record is checked in the decompressed chunk; the last chunk is
  // kept, as librosbag keeps its last.
  absl::Status ReadFromCompressedChunk(const Ros1Entry& entry, const Ros1Chunk& chunk,
                                       std::vector<uint8_t>& out) const;
  mutable absl::Mutex chunk_mu_;
  mutable uint64_t chunk_pos_ ABSL_GUARDED_BY(chunk_mu_) = UINT64_MAX;
  mutable std::vector<uint8_t> compressed_ ABSL_GUARDED_BY(chunk_mu_);
  mutable std::vector<uint8_t> chunk_ ABSL_GUARDED_BY(chunk_mu_);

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

absl::Status Ros1Store::ReadFromCompressedChunk(const Ros1Entry& e, const Ros1Chunk& chunk,
                                                std::vector<uint8_t>& out) const {
  absl::MutexLock lock(&chunk_mu_);
  if (chunk_pos_ != e.chunk_pos) {
    chunk_pos_ = UINT64_MAX;
    const std::string what = absl::StrCat(Where(e), ": ", chunk.compression, " chunk");
    compressed_.resize(chunk.data_len);
    const ssize_t got = ::pread(fd_, compressed_.data(), chunk.data_len, static_cast<off_t>(chunk.data_pos));
    if (got != static_cast<ssize_t>(chunk.data_len)) {
      return absl::DataLossError(absl::StrCat(what, " of ", chunk.data_len, " bytes cut short"));
    }
    if (chunk.compression == "bz2") {
      UAVTRACK_RETURN_IF_ERROR(WithPrefix(what, DecompressBz2(compressed_, chunk.size, chunk_)));
    } else {
      UAVTRACK_RETURN_IF_ERROR(WithPrefix(what, mcap::CheckChunkSizes("lz4", chunk.data_len, chunk.size)));
      UAVTRACK_RETURN_IF_ERROR(WithPrefix(what, mcap::DecompressChunk("lz4", compressed_, chunk.size, chunk_)));
    }
    chunk_pos_ = e.chunk_pos;
  }
  UAVTRACK_ASSIGN_OR_RETURN(const absl::Span<const uint8_t> data,
                            Ros1MessageDataInChunk(chunk_, e.offset, e.connection, Where(e)));
  out.assign(data.begin(), data.end());
  return absl::OkStatus();
}

absl::Status Ros1Store::ReadEntry(const Ros1Entry& e, std::vector<uint8_t>& out) const {
  const auto chunk = layout_.chunks.find(e.chunk_pos);
  if (chunk == layout_.chunks.end()) return absl::DataLossError(absl::StrCat(Where(e), ": no chunk there"));
  if (chunk->second.compression == "lz4" || chunk->second.compression == "bz2") {
    return ReadFromCompressedChunk(e, chunk->second, out);
  }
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
