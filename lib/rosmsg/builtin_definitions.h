// Definitions of the message types uavtrack reads, for recordings that name a
// type but store no definition (an MCAP channel with an empty schema, a ROS 2
// sqlite3 bag, which keeps type names only). Both forms: ROS 1's
// std_msgs/Header has "uint32 seq" and "time stamp" (two uint32), ROS 2's has
// no seq and a builtin_interfaces/Time stamp (int32 sec, uint32 nanosec).
// Types: sensor_msgs/PointCloud2 and PointField, std_msgs/Header,
// nav_msgs/Odometry, geometry_msgs/PoseStamped, PoseWithCovarianceStamped,
// TransformStamped and their dependencies, tf2_msgs/TFMessage,
// tf/tfMessage (ROS 1), livox_ros_driver/CustomMsg and
// livox_ros_driver2/CustomMsg with their CustomPoint, builtin_interfaces/Time
// and Duration (ROS 2). The texts follow the packages' .msg files (field
// names, types and order; comments left out).
#ifndef UAVTRACK_ROSMSG_BUILTIN_DEFINITIONS_H_
#define UAVTRACK_ROSMSG_BUILTIN_DEFINITIONS_H_

#include <optional>
#include <string>

#include "absl/strings/string_view.h"

#include "lib/rosmsg/message_schema.h"

namespace uavtrack::rosmsg {

// The concatenated definition of `type` ("pkg/Name" or "pkg/msg/Name") in
// the form MessageSchema::Parse reads: its own fields, then its dependencies
// (and the other built-in types, which the parser skips as unreferenced).
// nullopt for a type not built in.
std::optional<std::string> BuiltinDefinition(absl::string_view type, Encoding encoding);

// Only the fields of `type` ("pkg/Name"), no dependencies; empty when not
// built in.
absl::string_view BuiltinOwnDefinition(absl::string_view type, Encoding encoding);

}  // namespace uavtrack::rosmsg

#endif  // UAVTRACK_ROSMSG_BUILTIN_DEFINITIONS_H_
