// DecodeTransforms (decode.h): nav_msgs/Odometry, geometry_msgs/PoseStamped,
// PoseWithCovarianceStamped and TransformStamped as one StampedTransform,
// tf2_msgs/TFMessage (tf/tfMessage) as one per transform; every pose checked
// by CheckPose.
#include "lib/rosmsg/decode.h"

#include <string>
#include <utility>
#include <vector>

#include "absl/strings/str_cat.h"
#include "lib/core/pose.h"
#include "lib/core/status_macros.h"
#include "lib/rosmsg/decode_internal.h"
#include "lib/rosmsg/message_reader.h"

namespace uavtrack::rosmsg {
namespace {

// A Pose-like message: a point/vector field and a quaternion field.
absl::StatusOr<Pose> ReadPose(const MessageRef& message, absl::string_view position_field,
                              absl::string_view orientation_field) {
  UAVTRACK_ASSIGN_OR_RETURN(const MessageRef position, message.Message(position_field));
  UAVTRACK_ASSIGN_OR_RETURN(const MessageRef orientation, message.Message(orientation_field));
  Pose pose;
  constexpr absl::string_view kAxes[] = {"x", "y", "z"};
  for (int i = 0; i < 3; ++i) {
    UAVTRACK_ASSIGN_OR_RETURN(pose.position[i], position.Number(kAxes[i]));
  }
  UAVTRACK_ASSIGN_OR_RETURN(pose.orientation.x(), orientation.Number("x"));
  UAVTRACK_ASSIGN_OR_RETURN(pose.orientation.y(), orientation.Number("y"));
  UAVTRACK_ASSIGN_OR_RETURN(pose.orientation.z(), orientation.Number("z"));
  UAVTRACK_ASSIGN_OR_RETURN(pose.orientation.w(), orientation.Number("w"));
  const absl::Status valid = CheckPose(pose);
  if (!valid.ok()) {
    return absl::InvalidArgumentError(absl::StrCat(message.definition().type, " at ",
                                                   message.path().empty() ? "(message)" : message.path(), ": ",
                                                   valid.message()));
  }
  return pose;
}

// A stamped pose message of `kind`: header, child_frame_id (Odometry,
// TransformStamped) and the pose or transform.
absl::StatusOr<StampedTransform> ReadStamped(const MessageRef& message, MessageKind kind) {
  StampedTransform out;
  UAVTRACK_ASSIGN_OR_RETURN(internal::StampAndFrame header, internal::ReadHeader(message));
  out.t_ns = header.t_ns;
  out.frame_id = std::move(header.frame_id);
  if (kind == MessageKind::kOdometry || kind == MessageKind::kTransformStamped) {
    UAVTRACK_ASSIGN_OR_RETURN(out.child_frame_id, message.String("child_frame_id"));
  }
  if (kind == MessageKind::kTransformStamped) {
    UAVTRACK_ASSIGN_OR_RETURN(const MessageRef transform, message.Message("transform"));
    UAVTRACK_ASSIGN_OR_RETURN(out.pose, ReadPose(transform, "translation", "rotation"));
    return out;
  }
  UAVTRACK_ASSIGN_OR_RETURN(MessageRef pose, message.Message("pose"));
  if (kind != MessageKind::kPoseStamped) {  // PoseWithCovariance: the Pose is pose.pose
    UAVTRACK_ASSIGN_OR_RETURN(pose, pose.Message("pose"));
  }
  UAVTRACK_ASSIGN_OR_RETURN(out.pose, ReadPose(pose, "position", "orientation"));
  return out;
}

}  // namespace

absl::StatusOr<std::vector<StampedTransform>> DecodeTransforms(const MessageSchema& schema,
                                                               absl::Span<const uint8_t> bytes) {
  const MessageKind kind = KindOfType(schema.root().type);
  if (!IsPoseKind(kind)) return absl::InvalidArgumentError(absl::StrCat(schema.type(), " is not a pose type"));
  internal::WalkedMessage walked;
  UAVTRACK_RETURN_IF_ERROR(internal::WalkWhole(schema, bytes, &walked));
  const MessageRef root(schema, walked.bytes, walked.root, "");
  std::vector<StampedTransform> out;
  if (kind != MessageKind::kTfMessage) {
    UAVTRACK_ASSIGN_OR_RETURN(StampedTransform one, ReadStamped(root, kind));
    out.push_back(std::move(one));
    return out;
  }
  UAVTRACK_ASSIGN_OR_RETURN(const std::vector<MessageRef> transforms, root.Messages("transforms"));
  for (const MessageRef& transform : transforms) {
    UAVTRACK_ASSIGN_OR_RETURN(StampedTransform one, ReadStamped(transform, MessageKind::kTransformStamped));
    out.push_back(std::move(one));
  }
  return out;
}

}  // namespace uavtrack::rosmsg
