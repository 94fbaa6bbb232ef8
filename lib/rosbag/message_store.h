// A recording of ROS messages seen as topics and the serialized messages on
// them: a ROS 1 bag (ros1_store.h), a ROS 2 bag folder with sqlite3 or MCAP
// storage (ros2_bag.h) or a lone MCAP file (mcap_store.h). One reader
// (bag_log.h) turns any of them into scans, poses and ground truth; the
// messages themselves are decoded by lib/rosmsg.
#ifndef UAVTRACK_ROSBAG_MESSAGE_STORE_H_
#define UAVTRACK_ROSBAG_MESSAGE_STORE_H_

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/types/span.h"

namespace uavtrack::rosbag {

// How a topic's messages are serialized.
enum class MessageEncoding {
  kRos1,  // ROS 1 serialization (little-endian, packed, uint32 lengths)
  kCdr,   // ROS 2's CDR (OMG XCDR1) behind its 4-byte encapsulation header
};

struct Topic {
  std::string name;
  // As the file names it: "sensor_msgs/PointCloud2" (ROS 1) or
  // "sensor_msgs/msg/PointCloud2" (ROS 2).
  std::string type;
  MessageEncoding encoding = MessageEncoding::kRos1;
  // The message definition the file stores, with its dependencies in the
  // concatenated .msg form ("=====" lines, "MSG: pkg/Type"), as a ROS 1
  // connection header or an MCAP ros1msg / ros2msg schema holds it. Empty
  // when the file stores none (a ROS 2 sqlite3 bag written before Iron).
  std::string definition;
  uint64_t message_count = 0;
  // Log (receive) times of the first and last message; 0 without messages.
  int64_t first_ns = 0;
  int64_t last_ns = 0;
};

// Where one message is, so that it can be read again later: scans are read
// when a tool reaches them, not all when the file is opened.
struct MessageRef {
  size_t topic = 0;  // index into MessageStore::topics()
  int64_t log_time_ns = 0;
  // Store-specific position: a file offset, a chunk's offset and the offset
  // inside it, a row id.
  uint64_t offset = 0;
  uint64_t inner = 0;
  uint32_t size = 0;  // the message's serialized bytes
};

class MessageStore {
 public:
  virtual ~MessageStore() = default;

  // What was opened, for messages.
  virtual const std::string& path() const = 0;
  // "ROS 1 bag", "ROS 2 bag (sqlite3)", "ROS 2 bag (MCAP)" or "MCAP".
  virtual std::string_view format() const = 0;
  virtual const std::vector<Topic>& topics() const = 0;

  // Calls `each` with every message on `topics` (indices into topics()) in
  // log-time order, ties in file order; stops early with the first non-OK
  // status `each` returns. Errors name the file, the topic and the offset.
  using Visitor = std::function<absl::Status(const MessageRef&, absl::Span<const uint8_t>)>;
  virtual absl::Status ForEachMessage(absl::Span<const size_t> topics, const Visitor& each) const = 0;

  // One message's bytes again, from a ref ForEachMessage gave, into `out`
  // (resized; its capacity is reused across calls). Safe to call from
  // several threads.
  virtual absl::Status ReadMessage(const MessageRef& ref, std::vector<uint8_t>& out) const = 0;
};

}  // namespace uavtrack::rosbag

#endif  // UAVTRACK_ROSBAG_MESSAGE_STORE_H_
