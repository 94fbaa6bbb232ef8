// A ROS 2 bag as a MessageStore: what `ros2 bag record` writes, a folder
// with metadata.yaml and the storage files it lists, sqlite3 (.db3, read by
// sqlite_store.h) or MCAP (read by mcap_store.h). Of metadata.yaml (rosbag2
// docs, "metadata.yaml"; rosbag2_storage's YAML layout) only what finds and
// checks the files is read, by a small strict reader of those keys:
// storage_identifier, relative_file_paths, compression_format.
#ifndef UAVTRACK_ROSBAG_ROS2_BAG_H_
#define UAVTRACK_ROSBAG_ROS2_BAG_H_

#include <memory>
#include <string>

#include "absl/status/statusor.h"
#include "lib/rosbag/message_store.h"

namespace uavtrack::rosbag {

// Whether OpenRos2Bag is the reader for `path`: a folder holding
// metadata.yaml, a file named metadata.yaml, or a file starting with
// sqlite3's magic ("SQLite format 3\0": a lone .db3).
bool IsRos2BagDir(const std::string& path);

// Opens the bag at `path`: its folder, its metadata.yaml, or a lone .db3
// file (no metadata). A split bag of several .db3 files is read as one when
// its files follow one another in time; a split MCAP bag is refused.
// NotFound naming metadata.yaml or a storage file that is missing;
// InvalidArgument for metadata that is not rosbag2's, an unknown storage or
// a compressed bag (compression_format set); the stores' errors otherwise.
absl::StatusOr<std::unique_ptr<MessageStore>> OpenRos2Bag(const std::string& path);

}  // namespace uavtrack::rosbag

#endif  // UAVTRACK_ROSBAG_ROS2_BAG_H_
