// An MCAP file (lib/mcap/mcap_reader.h) as a MessageStore: what
// `ros2 bag record -s mcap` writes (read through ros2_bag.h, which names the
// format "ROS 2 bag (MCAP)"), Foxglove's and other recorders' .mcap files.
//
// Topics: one per MCAP channel, in channel id order, channels without
// messages included (message_count 0). name = the channel's topic; type =
// its schema's name ("sensor_msgs/msg/PointCloud2"); encoding kCdr for
// message_encoding "cdr", kRos1 for "ros1"; definition = the schema's text
// for schema encodings "ros2msg" and "ros1msg" (the concatenated .msg form
// both use), empty for any other ("ros2idl": an IDL text lib/rosmsg does
// not parse).
//
// Channels in any other message encoding (json, protobuf, flatbuffer, ...)
// are listed so that a listing shows them, but cannot be decoded as ROS
// messages: their type is the encoding, a colon and the schema name
// ("protobuf:foxglove.PointCloud"), which no ROS type name matches (ROS
// names have no colon), their definition is empty and their encoding field
// means nothing. IsRosEncodedTopic tells them apart.
//
// A file cut short or damaged in its data section opens; ForEachMessage
// visits the messages before the damage, then returns the DataLoss error
// naming the file and the offset. A MessageRef's offset is the MCAP
// Chunk's file offset (0 for a message outside chunks), inner the Message
// record's offset in the chunk's uncompressed records (or in the file).
#ifndef UAVTRACK_ROSBAG_MCAP_STORE_H_
#define UAVTRACK_ROSBAG_MCAP_STORE_H_

#include <memory>
#include <string>
#include <string_view>

#include "absl/status/statusor.h"
#include "lib/rosbag/message_store.h"

namespace uavtrack::rosbag {

// Whether the file starts with MCAP's magic "\x89MCAP0\r\n".
bool IsMcapFile(const std::string& path);

// Opens the file and indexes its messages; format() is `format`. NotFound
// for a file that cannot be opened; InvalidArgument for one that is no MCAP
// file or whose summary is corrupt.
absl::StatusOr<std::unique_ptr<MessageStore>> OpenMcapStore(const std::string& path,
                                                            std::string_view format = "MCAP");

// False for an MCAP topic in a non-ROS message encoding (see above).
bool IsRosEncodedTopic(const Topic& topic);

}  // namespace uavtrack::rosbag

#endif  // UAVTRACK_ROSBAG_MCAP_STORE_H_
