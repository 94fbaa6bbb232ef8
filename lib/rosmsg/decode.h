// The ROS messages uavtrack takes from recordings, decoded from their parsed
// definitions (message_schema.h) in ROS 1 or CDR encoding: point clouds
// (sensor_msgs/PointCloud2, livox CustomMsg) as Scans, and poses
// (nav_msgs/Odometry, geometry_msgs Pose/Transform messages, tf) as
// StampedTransforms. Fields are found by name, so field order and extra
// fields may differ between driver versions; the point data is converted
// without a per-point walk of the schema (a PointCloud2 `data` blob is read
// by its PointFields, a CustomPoint[] with a precomputed element layout).
// Every error is a Status naming the type, the field and, for bytes, the
// offset.
#ifndef UAVTRACK_ROSMSG_DECODE_H_
#define UAVTRACK_ROSMSG_DECODE_H_

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/types/span.h"
#include "lib/core/pose.h"
#include "lib/core/scan.h"
#include "lib/rosmsg/message_schema.h"

namespace uavtrack::rosmsg {

enum class MessageKind {
  kOther,
  kPointCloud2,
  kLivoxCustomMsg,
  kOdometry,
  kPoseStamped,
  kPoseWithCovarianceStamped,
  kTransformStamped,
  kTfMessage,
};

// From the type name in ROS 1 or ROS 2 spelling ("sensor_msgs/PointCloud2",
// "sensor_msgs/msg/PointCloud2"): tf2_msgs/TFMessage and ROS 1's
// tf/tfMessage are kTfMessage; livox_ros_driver and livox_ros_driver2
// CustomMsg are kLivoxCustomMsg.
MessageKind KindOfType(std::string_view type);
// "points (PointCloud2)", "pose (Odometry)", ..., "other".
std::string_view KindName(MessageKind kind);
bool IsPointsKind(MessageKind kind);
bool IsPoseKind(MessageKind kind);

struct PointsMessage {
  std::string frame_id;
  Scan scan;  // scan.t_ns = header.stamp in ns; sensor_id empty
};

// header.stamp, in ns, of a message whose first field is a std_msgs/Header;
// reads only the header. InvalidArgument when the first field is no Header.
absl::StatusOr<int64_t> DecodeHeaderStampNs(const MessageSchema& schema, absl::Span<const uint8_t> bytes);

// sensor_msgs/PointCloud2 or livox CustomMsg as a Scan.
//
// PointCloud2: fields x, y, z (FLOAT32 or FLOAT64) required; intensity from
// "intensity" or else "reflectivity", any numeric type (0 without either);
// the point's time from "offset_time" or "t" (integer ns after the stamp;
// the Livox drivers, Ouster), "time" (float seconds after the stamp,
// Velodyne) or "timestamp" (FLOAT64 absolute ns, livox_ros_driver2's
// PointXYZRTLT). Big-endian clouds (is_bigendian) are byte-swapped.
// height * row_step must fit `data` and width * point_step fit row_step;
// each field read must lie within point_step (other fields are skipped).
//
// livox CustomMsg: header, timebase (ns) and points, each CustomPoint with
// offset_time (ns after timebase), x, y, z and reflectivity (the intensity),
// found by name in the stored definition; t_ns = header.stamp and a point's
// time is timebase + offset_time.
//
// Non-finite points are dropped (organized clouds mark "no return" with
// NaN). time_offset_ns is one per kept point when the cloud has a time
// field and every kept point's time lies in [t_ns, t_ns + 2^32 - 1 ns]
// (4.29 s); it is left empty otherwise (a time field that puts points
// before the stamp, as drivers stamping the end of a sweep do, has no
// offset a Scan can hold).
// For "timestamp" (float64, 256 ns resolution at today's epoch) times up to
// 1 us before the stamp count as the stamp.
absl::StatusOr<PointsMessage> DecodePoints(const MessageSchema& schema, absl::Span<const uint8_t> bytes);

struct StampedTransform {
  int64_t t_ns = 0;
  std::string frame_id;        // parent (header.frame_id)
  std::string child_frame_id;  // empty for PoseStamped / PoseWithCovarianceStamped
  Pose pose;                   // child in parent
};

// nav_msgs/Odometry (pose.pose, child_frame_id), geometry_msgs/PoseStamped,
// PoseWithCovarianceStamped (pose.pose), TransformStamped: one element;
// tf2_msgs/TFMessage and tf/tfMessage: each of its transforms. Every pose
// passes CheckPose (finite, unit quaternion within 1e-3), else
// InvalidArgument naming the field.
absl::StatusOr<std::vector<StampedTransform>> DecodeTransforms(const MessageSchema& schema,
                                                               absl::Span<const uint8_t> bytes);

}  // namespace uavtrack::rosmsg

#endif  // UAVTRACK_ROSMSG_DECODE_H_
