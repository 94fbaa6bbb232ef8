// The decoders' common part: message kinds by type name, the header stamp
// read on its own, and the whole-message walk and header read that the point
// (decode_points.cc) and pose (decode_poses.cc) decoders share.
#include "lib/rosmsg/decode.h"

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "absl/strings/str_cat.h"
#include "lib/core/status_macros.h"
#include "lib/rosmsg/decode_internal.h"
#include "lib/rosmsg/message_reader.h"

namespace uavtrack::rosmsg {
namespace {

struct KindEntry {
  absl::string_view type;
  MessageKind kind;
};

constexpr KindEntry kKindsByType[] = {
    {"sensor_msgs/PointCloud2", MessageKind::kPointCloud2},
    {"livox_ros_driver/CustomMsg", MessageKind::kLivoxCustomMsg},
    {"livox_ros_driver2/CustomMsg", MessageKind::kLivoxCustomMsg},
    {"nav_msgs/Odometry", MessageKind::kOdometry},
    {"geometry_msgs/PoseStamped", MessageKind::kPoseStamped},
    {"geometry_msgs/PoseWithCovarianceStamped", MessageKind::kPoseWithCovarianceStamped},
    {"geometry_msgs/TransformStamped", MessageKind::kTransformStamped},
    {"tf2_msgs/TFMessage", MessageKind::kTfMessage},
    {"tf/tfMessage", MessageKind::kTfMessage},
};

}  // namespace

namespace internal {

absl::Status WalkWhole(const MessageSchema& schema, absl::Span<const uint8_t> raw, WalkedMessage* out,
                       size_t max_root_fields) {
  UAVTRACK_ASSIGN_OR_RETURN(out->bytes, OpenMessage(schema, raw));
  UAVTRACK_ASSIGN_OR_RETURN(out->root, WalkMessage(schema, out->bytes, max_root_fields));
  return absl::OkStatus();
}

absl::StatusOr<StampAndFrame> ReadHeader(const MessageRef& message) {
  UAVTRACK_ASSIGN_OR_RETURN(const MessageRef header, message.Message("header"));
  StampAndFrame out;
  UAVTRACK_ASSIGN_OR_RETURN(out.t_ns, header.TimeNs("stamp"));
  UAVTRACK_ASSIGN_OR_RETURN(out.frame_id, header.String("frame_id"));
  return out;
}

}  // namespace internal

MessageKind KindOfType(std::string_view type) {
  const std::string name = NormalizeTypeName(absl::string_view(type.data(), type.size()));
  for (const KindEntry& entry : kKindsByType) {
    if (entry.type == name) return entry.kind;
  }
  return MessageKind::kOther;
}

std::string_view KindName(MessageKind kind) {
  switch (kind) {
    case MessageKind::kPointCloud2: return "points (PointCloud2)";
    case MessageKind::kLivoxCustomMsg: return "points (livox CustomMsg)";
    case MessageKind::kOdometry: return "pose (Odometry)";
    case MessageKind::kPoseStamped: return "pose (PoseStamped)";
    case MessageKind::kPoseWithCovarianceStamped: return "pose (PoseWithCovarianceStamped)";
    case MessageKind::kTransformStamped: return "pose (TransformStamped)";
    case MessageKind::kTfMessage: return "pose (TFMessage)";
    case MessageKind::kOther: break;
  }
  return "other";
}

bool IsPointsKind(MessageKind kind) {
  return kind == MessageKind::kPointCloud2 || kind == MessageKind::kLivoxCustomMsg;
}

bool IsPoseKind(MessageKind kind) { return kind != MessageKind::kOther && !IsPointsKind(kind); }

absl::StatusOr<int64_t> DecodeHeaderStampNs(const MessageSchema& schema, absl::Span<const uint8_t> bytes) {
  const MessageDefinition& root = schema.root();
  if (root.fields.empty() || root.fields[0].type != FieldType::kMessage ||
      root.fields[0].array != ArrayKind::kNone || schema.message(root.fields[0].message).type != "std_msgs/Header") {
    return absl::InvalidArgumentError(absl::StrCat(root.type, ": the first field is not a std_msgs/Header"));
  }
  internal::WalkedMessage walked;
  UAVTRACK_RETURN_IF_ERROR(internal::WalkWhole(schema, bytes, &walked, 1));
  const MessageRef message(schema, walked.bytes, walked.root, "");
  UAVTRACK_ASSIGN_OR_RETURN(const MessageRef header, message.Message(root.fields[0].name));
  return header.TimeNs("stamp");
}

}  // namespace uavtrack::rosmsg
