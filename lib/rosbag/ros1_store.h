// A ROS 1 bag (format 2.0, ROS wiki "Bags/Format/2.0") as a MessageStore:
// what `rosbag record` writes on a Livox ROS driver's topics. Debian's
// librosbag (librosbag-dev) reads the index and the uncompressed chunks;
// bz2 and lz4 chunks are decompressed here (libbz2, liblz4) and their
// message records checked in them. This code checks the file's record
// layout first (librosbag trusts lengths and offsets it reads), turns its
// connections into topics and catches its exceptions, so that none
// crosses this API.
//
// Topics: one per topic name and message type. Connections on the same
// topic with the same type (two publishers, two recordings merged) are one
// topic, its definition from the first connection; a topic name recorded
// with two types gives two topics of that name. Connections without
// messages give no topic.
#ifndef UAVTRACK_ROSBAG_ROS1_STORE_H_
#define UAVTRACK_ROSBAG_ROS1_STORE_H_

#include <memory>
#include <string>

#include "absl/status/statusor.h"
#include "lib/rosbag/message_store.h"

namespace uavtrack::rosbag {

// Whether the file starts with the version line "#ROSBAG V2.0\n" (its
// content, not its name, says what it is).
bool IsRos1Bag(const std::string& path);

// Opens and indexes the bag; format() is "ROS 1 bag". NotFound for a file
// that cannot be opened; InvalidArgument for one that is no 2.0 bag, is
// encrypted or unindexed (a recording cut short: `rosbag reindex` repairs
// it); DataLoss naming the offset for one cut short or corrupt. A
// MessageRef's offset is the chunk's file offset, its inner the connection
// id (high 32 bits) and the message record's offset in the chunk.
absl::StatusOr<std::unique_ptr<MessageStore>> OpenRos1Store(const std::string& path);

}  // namespace uavtrack::rosbag

#endif  // UAVTRACK_ROSBAG_ROS1_STORE_H_
