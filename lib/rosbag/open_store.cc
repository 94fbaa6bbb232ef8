#include "lib/rosbag/open_store.h"

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "lib/rosbag/mcap_store.h"
#include "lib/rosbag/ros1_store.h"
#include "lib/rosbag/ros2_bag.h"

namespace uavtrack::rosbag {

StoreKind DetectStoreKind(const std::string& path) {
  if (IsRos1Bag(path)) return StoreKind::kRos1Bag;
  if (IsMcapFile(path)) return StoreKind::kMcap;
  if (IsRos2BagDir(path)) return StoreKind::kRos2Bag;
  return StoreKind::kNone;
}

absl::StatusOr<std::unique_ptr<MessageStore>> OpenMessageStore(const std::string& path) {
  switch (DetectStoreKind(path)) {
    case StoreKind::kRos1Bag:
      return OpenRos1Store(path);
    case StoreKind::kMcap:
      return OpenMcapStore(path);
    case StoreKind::kRos2Bag:
      return OpenRos2Bag(path);
    case StoreKind::kNone:
      break;
  }
  return absl::InvalidArgumentError(
      absl::StrCat(path, ": not a ROS 1 bag, a ROS 2 bag or an MCAP file"));
}

}  // namespace uavtrack::rosbag
