#include "lib/rosmsg/builtin_definitions.h"

#include "absl/strings/str_cat.h"

namespace uavtrack::rosmsg {
namespace {

struct BuiltinType {
  absl::string_view type;
  absl::string_view ros1;  // empty: not a ROS 1 type
  absl::string_view ros2;  // empty: not a ROS 2 type
};

constexpr absl::string_view kCustomMsg =
    "Header header\nuint64 timebase\nuint32 point_num\nuint8 lidar_id\nuint8[3] rsvd\nCustomPoint[] points\n";
constexpr absl::string_view kCustomPoint =
    "uint32 offset_time\nfloat32 x\nfloat32 y\nfloat32 z\nuint8 reflectivity\nuint8 tag\nuint8 line\n";
constexpr absl::string_view kPointCloud2 =
    "Header header\nuint32 height\nuint32 width\nPointField[] fields\nbool is_bigendian\n"
    "uint32 point_step\nuint32 row_step\nuint8[] data\nbool is_dense\n";
constexpr absl::string_view kPointField =
    "uint8 INT8=1\nuint8 UINT8=2\nuint8 INT16=3\nuint8 UINT16=4\nuint8 INT32=5\nuint8 UINT32=6\n"
    "uint8 FLOAT32=7\nuint8 FLOAT64=8\nstring name\nuint32 offset\nuint8 datatype\nuint32 count\n";
constexpr absl::string_view kTransforms = "geometry_msgs/TransformStamped[] transforms\n";

// The ROS 2 forms name std_msgs/Header in full: ROS 2 has no "Header"
// shorthand (the parser accepts it for both).
constexpr BuiltinType kBuiltinTypes[] = {
    {"std_msgs/Header", "uint32 seq\ntime stamp\nstring frame_id\n",
     "builtin_interfaces/Time stamp\nstring frame_id\n"},
    {"builtin_interfaces/Time", "", "int32 sec\nuint32 nanosec\n"},
    {"builtin_interfaces/Duration", "", "int32 sec\nuint32 nanosec\n"},
    {"sensor_msgs/PointCloud2", kPointCloud2, kPointCloud2},
    {"sensor_msgs/PointField", kPointField, kPointField},
    {"nav_msgs/Odometry",
     "Header header\nstring child_frame_id\ngeometry_msgs/PoseWithCovariance pose\n"
     "geometry_msgs/TwistWithCovariance twist\n",
     "std_msgs/Header header\nstring child_frame_id\ngeometry_msgs/PoseWithCovariance pose\n"
     "geometry_msgs/TwistWithCovariance twist\n"},
    {"geometry_msgs/PoseStamped", "Header header\nPose pose\n", "std_msgs/Header header\nPose pose\n"},
    {"geometry_msgs/PoseWithCovarianceStamped", "Header header\nPoseWithCovariance pose\n",
     "std_msgs/Header header\nPoseWithCovariance pose\n"},
    {"geometry_msgs/TransformStamped", "Header header\nstring child_frame_id\nTransform transform\n",
     "std_msgs/Header header\nstring child_frame_id\nTransform transform\n"},
    {"geometry_msgs/PoseWithCovariance", "Pose pose\nfloat64[36] covariance\n",
     "Pose pose\nfloat64[36] covariance\n"},
    {"geometry_msgs/TwistWithCovariance", "Twist twist\nfloat64[36] covariance\n",
     "Twist twist\nfloat64[36] covariance\n"},
    {"geometry_msgs/Pose", "Point position\nQuaternion orientation\n", "Point position\nQuaternion orientation\n"},
    {"geometry_msgs/Twist", "Vector3 linear\nVector3 angular\n", "Vector3 linear\nVector3 angular\n"},
    {"geometry_msgs/Transform", "Vector3 translation\nQuaternion rotation\n",
     "Vector3 translation\nQuaternion rotation\n"},
    {"geometry_msgs/Point", "float64 x\nfloat64 y\nfloat64 z\n", "float64 x\nfloat64 y\nfloat64 z\n"},
    {"geometry_msgs/Vector3", "float64 x\nfloat64 y\nfloat64 z\n", "float64 x\nfloat64 y\nfloat64 z\n"},
    {"geometry_msgs/Quaternion", "float64 x\nfloat64 y\nfloat64 z\nfloat64 w\n",
     "float64 x 0\nfloat64 y 0\nfloat64 z 0\nfloat64 w 1\n"},
    {"tf2_msgs/TFMessage", kTransforms, kTransforms},
    {"tf/tfMessage", kTransforms, ""},
    {"livox_ros_driver/CustomMsg", kCustomMsg, kCustomMsg},
    {"livox_ros_driver/CustomPoint", kCustomPoint, kCustomPoint},
    {"livox_ros_driver2/CustomMsg", kCustomMsg, kCustomMsg},
    {"livox_ros_driver2/CustomPoint", kCustomPoint, kCustomPoint},
};

absl::string_view OwnText(const BuiltinType& builtin, Encoding encoding) {
  return encoding == Encoding::kRos1 ? builtin.ros1 : builtin.ros2;
}

}  // namespace

absl::string_view BuiltinOwnDefinition(absl::string_view type, Encoding encoding) {
  const std::string name = NormalizeTypeName(type);
  for (const BuiltinType& builtin : kBuiltinTypes) {
    if (builtin.type == name) return OwnText(builtin, encoding);
  }
  return {};
}

std::optional<std::string> BuiltinDefinition(absl::string_view type, Encoding encoding) {
  const std::string name = NormalizeTypeName(type);
  const absl::string_view own = BuiltinOwnDefinition(name, encoding);
  if (own.empty()) return std::nullopt;
  std::string text(own);
  for (const BuiltinType& builtin : kBuiltinTypes) {
    const absl::string_view other = OwnText(builtin, encoding);
    if (builtin.type == name || other.empty()) continue;
    absl::StrAppend(&text, std::string(80, '='), "\nMSG: ", builtin.type, "\n", other);
  }
  return text;
}

}  // namespace uavtrack::rosmsg
