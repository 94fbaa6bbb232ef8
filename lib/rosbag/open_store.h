// Which ROS recording a path is, told by content (not by name), and the
// MessageStore that reads it: a ROS 1 bag (ros1_store.h), a ROS 2 bag folder
// or its metadata.yaml or a lone .db3 (ros2_bag.h), or an MCAP file
// (mcap_store.h).
#ifndef UAVTRACK_ROSBAG_OPEN_STORE_H_
#define UAVTRACK_ROSBAG_OPEN_STORE_H_

#include <memory>
#include <string>

#include "absl/status/statusor.h"
#include "lib/rosbag/message_store.h"

namespace uavtrack::rosbag {

enum class StoreKind { kNone, kRos1Bag, kRos2Bag, kMcap };

StoreKind DetectStoreKind(const std::string& path);

// InvalidArgument naming the path when it is none of the three.
absl::StatusOr<std::unique_ptr<MessageStore>> OpenMessageStore(const std::string& path);

}  // namespace uavtrack::rosbag

#endif  // UAVTRACK_ROSBAG_OPEN_STORE_H_
