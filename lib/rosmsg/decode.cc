#include "lib/rosmsg/decode.h"

#include <cmath>
#include <cstring>
#include <limits>
#include <optional>
#include <utility>

#include "absl/strings/str_cat.h"
#include "lib/core/status_macros.h"
#include "lib/rosmsg/message_reader.h"

namespace uavtrack::rosmsg {
namespace {

// The point fast paths copy little-endian bytes straight into floats.
static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "the point decoders assume a little-endian host");
static_assert(sizeof(LidarPoint) == 16 && offsetof(LidarPoint, intensity) == 12);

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

// The message walked in full, with the accessor on its root. Holds what the
// accessor points into, so it is neither copied nor moved.
struct WalkedMessage {
  MessageBytes bytes;
  MessageNode root;
};

absl::Status WalkWhole(const MessageSchema& schema, absl::Span<const uint8_t> raw, WalkedMessage* out,
                       size_t max_root_fields = std::numeric_limits<size_t>::max()) {
  UAVTRACK_ASSIGN_OR_RETURN(out->bytes, OpenMessage(schema, raw));
  UAVTRACK_ASSIGN_OR_RETURN(out->root, WalkMessage(schema, out->bytes, max_root_fields));
  return absl::OkStatus();
}

struct StampAndFrame {
  int64_t t_ns = 0;
  std::string frame_id;
};

absl::StatusOr<StampAndFrame> ReadHeader(const MessageRef& message) {
  UAVTRACK_ASSIGN_OR_RETURN(const MessageRef header, message.Message("header"));
  StampAndFrame out;
  UAVTRACK_ASSIGN_OR_RETURN(out.t_ns, header.TimeNs("stamp"));
  UAVTRACK_ASSIGN_OR_RETURN(out.frame_id, header.String("frame_id"));
  return out;
}

// --- per-point time --------------------------------------------------------

enum class TimeUnit { kNone, kOffsetNs, kOffsetSeconds, kAbsoluteNs };

// Collects one offset per point while every one fits a Scan's offsets.
class TimeOffsets {
 public:
  TimeOffsets(TimeUnit unit, int64_t t_ns, size_t points) : unit_(unit), t_ns_(t_ns) {
    if (unit != TimeUnit::kNone) offsets_.reserve(points);
  }
  void Add(double value) {
    if (!valid()) return;
    const double ns = unit_ == TimeUnit::kOffsetSeconds ? value * 1e9 : value;
    // Beyond +-2^62 no conversion to int64 is defined, and no offset fits.
    if (!(std::abs(ns) < 0x1p62)) return AddNs(-1);
    int64_t offset = std::llround(ns);
    if (unit_ == TimeUnit::kAbsoluteNs) {
      // A float64 of ~1.7e18 ns holds multiples of 256 ns: the first point
      // may round to just before the stamp it equals.
      offset -= t_ns_;
      if (offset < 0 && offset >= -1000) offset = 0;
    }
    AddNs(offset);
  }
  void AddNs(int64_t offset) {
    if (offset < 0 || offset > int64_t{std::numeric_limits<uint32_t>::max()}) {
      unit_ = TimeUnit::kNone;
      offsets_.clear();
      return;
    }
    offsets_.push_back(static_cast<uint32_t>(offset));
  }
  bool valid() const { return unit_ != TimeUnit::kNone; }
  std::vector<uint32_t> Take() && { return valid() ? std::move(offsets_) : std::vector<uint32_t>(); }

 private:
  TimeUnit unit_;
  int64_t t_ns_;
  std::vector<uint32_t> offsets_;
};

bool Finite(const LidarPoint& p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z) && std::isfinite(p.intensity);
}

// --- sensor_msgs/PointCloud2 ----------------------------------------------

struct PointChannel {
  bool present = false;
  FieldType type = FieldType::kFloat32;
  uint32_t offset = 0;
};

struct CloudLayout {
  uint32_t height = 0, width = 0, point_step = 0, row_step = 0;
  bool big_endian = false;
  PrimitiveArray data;
  PointChannel x, y, z, intensity, time;
  TimeUnit time_unit = TimeUnit::kNone;
};

// sensor_msgs/PointField datatype constants 1-8 (INT8 .. FLOAT64).
std::optional<FieldType> PointFieldType(int64_t datatype) {
  constexpr FieldType kTypes[] = {FieldType::kInt8,  FieldType::kUint8,  FieldType::kInt16,   FieldType::kUint16,
                                  FieldType::kInt32, FieldType::kUint32, FieldType::kFloat32, FieldType::kFloat64};
  if (datatype < 1 || datatype > 8) return std::nullopt;
  return kTypes[datatype - 1];
}

// Which channel a PointField fills; the first of "intensity"/"reflectivity"
// and of the time names wins in the order listed in decode.h.
PointChannel* ChannelNamed(CloudLayout* cloud, absl::string_view name, int* time_rank) {
  if (name == "x") return &cloud->x;
  if (name == "y") return &cloud->y;
  if (name == "z") return &cloud->z;
  if (name == "intensity") return &cloud->intensity;
  if (name == "reflectivity") return cloud->intensity.present ? nullptr : &cloud->intensity;
  constexpr std::pair<absl::string_view, TimeUnit> kTimeNames[] = {{"offset_time", TimeUnit::kOffsetNs},
                                                                  {"t", TimeUnit::kOffsetNs},
                                                                  {"time", TimeUnit::kOffsetSeconds},
                                                                  {"timestamp", TimeUnit::kAbsoluteNs}};
  for (int rank = 0; rank < 4; ++rank) {
    if (name != kTimeNames[rank].first || rank >= *time_rank) continue;
    *time_rank = rank;
    cloud->time_unit = kTimeNames[rank].second;
    return &cloud->time;
  }
  return nullptr;
}

absl::Status ReadPointFields(const MessageRef& root, CloudLayout* cloud) {
  UAVTRACK_ASSIGN_OR_RETURN(const std::vector<MessageRef> fields, root.Messages("fields"));
  int time_rank = 4;
  for (const MessageRef& field : fields) {
    UAVTRACK_ASSIGN_OR_RETURN(const std::string name, field.String("name"));
    UAVTRACK_ASSIGN_OR_RETURN(const int64_t offset, field.Integer("offset"));
    UAVTRACK_ASSIGN_OR_RETURN(const int64_t datatype, field.Integer("datatype"));
    PointChannel* channel = ChannelNamed(cloud, name, &time_rank);
    if (channel == nullptr) continue;
    const std::optional<FieldType> type = PointFieldType(datatype);
    const std::string where = absl::StrCat(root.definition().type, ": ", field.path(), " ('", name, "')");
    if (!type) return absl::InvalidArgumentError(absl::StrCat(where, ": unknown datatype ", datatype));
    if (offset < 0 || offset + int64_t{PrimitiveSize(*type)} > int64_t{cloud->point_step}) {
      return absl::InvalidArgumentError(absl::StrCat(where, ": offset ", offset, " + size ", PrimitiveSize(*type),
                                                     " lies outside point_step ", cloud->point_step));
    }
    *channel = {true, *type, static_cast<uint32_t>(offset)};
  }
  for (const auto& [channel, name] : {std::pair{&cloud->x, "x"}, {&cloud->y, "y"}, {&cloud->z, "z"}}) {
    if (!channel->present || (channel->type != FieldType::kFloat32 && channel->type != FieldType::kFloat64)) {
      return absl::InvalidArgumentError(
          absl::StrCat(root.definition().type, ": fields: no FLOAT32 or FLOAT64 point field '", name, "'"));
    }
  }
  return absl::OkStatus();
}

absl::StatusOr<CloudLayout> ReadCloudLayout(const MessageRef& root) {
  CloudLayout cloud;
  const std::string& type = root.definition().type;
  UAVTRACK_ASSIGN_OR_RETURN(const int64_t height, root.Integer("height"));
  UAVTRACK_ASSIGN_OR_RETURN(const int64_t width, root.Integer("width"));
  UAVTRACK_ASSIGN_OR_RETURN(const int64_t point_step, root.Integer("point_step"));
  UAVTRACK_ASSIGN_OR_RETURN(const int64_t row_step, root.Integer("row_step"));
  UAVTRACK_ASSIGN_OR_RETURN(const int64_t big_endian, root.Integer("is_bigendian"));
  UAVTRACK_ASSIGN_OR_RETURN(cloud.data, root.Array("data"));
  if (PrimitiveSize(cloud.data.type) != 1) {
    return absl::InvalidArgumentError(absl::StrCat(type, ": field data is not an array of bytes"));
  }
  for (const auto& [value, name] : {std::pair{height, "height"}, {width, "width"}, {point_step, "point_step"},
                                    {row_step, "row_step"}}) {
    if (value < 0 || value > int64_t{std::numeric_limits<uint32_t>::max()}) {
      return absl::InvalidArgumentError(absl::StrCat(type, ": field ", name, " = ", value, " is not a uint32"));
    }
  }
  cloud.height = static_cast<uint32_t>(height), cloud.width = static_cast<uint32_t>(width);
  cloud.point_step = static_cast<uint32_t>(point_step), cloud.row_step = static_cast<uint32_t>(row_step);
  cloud.big_endian = big_endian != 0;
  // uint32 products fit int64: no overflow.
  if (width * point_step > row_step) {
    return absl::InvalidArgumentError(absl::StrCat(type, ": width ", width, " x point_step ", point_step,
                                                   " exceeds row_step ", row_step));
  }
  if (height * row_step > int64_t{cloud.data.count}) {
    return absl::InvalidArgumentError(absl::StrCat(type, ": height ", height, " x row_step ", row_step,
                                                   " exceeds the ", cloud.data.count, " bytes of data"));
  }
  if (width > 0 && height > 0 && point_step == 0) {
    return absl::InvalidArgumentError(absl::StrCat(type, ": point_step 0 with ", width * height, " points"));
  }
  UAVTRACK_RETURN_IF_ERROR(ReadPointFields(root, &cloud));
  return cloud;
}

// The common layouts (x y z intensity as float32 at 0, 4, 8, 12: the Livox
// drivers, PCL's PointXYZI) copy each point's first 16 bytes as a LidarPoint.
bool IsLidarPointPrefix(const CloudLayout& c) {
  auto float32_at = [](const PointChannel& ch, uint32_t offset) {
    return ch.present && ch.type == FieldType::kFloat32 && ch.offset == offset;
  };
  return !c.big_endian && float32_at(c.x, 0) && float32_at(c.y, 4) && float32_at(c.z, 8) &&
         float32_at(c.intensity, 12);
}

float LoadFloat(const PointChannel& channel, const uint8_t* point, bool big_endian) {
  if (!channel.present) return 0.0f;
  if (channel.type == FieldType::kFloat32 && !big_endian) {
    float value;
    std::memcpy(&value, point + channel.offset, sizeof value);
    return value;
  }
  return static_cast<float>(LoadNumber(channel.type, point + channel.offset, big_endian));
}

double LoadTime(const PointChannel& channel, const uint8_t* point, bool big_endian) {
  if (channel.type == FieldType::kUint32 && !big_endian) {
    uint32_t value;
    std::memcpy(&value, point + channel.offset, sizeof value);
    return value;
  }
  return LoadNumber(channel.type, point + channel.offset, big_endian);
}

void ConvertCloud(const CloudLayout& cloud, Scan* scan) {
  const size_t points = size_t{cloud.width} * cloud.height;
  scan->points.reserve(points);
  TimeOffsets times(cloud.time.present ? cloud.time_unit : TimeUnit::kNone, scan->t_ns, points);
  const bool prefix = IsLidarPointPrefix(cloud);
  for (uint32_t row = 0; row < cloud.height; ++row) {
    const uint8_t* point = cloud.data.data + size_t{row} * cloud.row_step;
    for (uint32_t column = 0; column < cloud.width; ++column, point += cloud.point_step) {
      LidarPoint p;
      if (prefix) {
        std::memcpy(&p, point, sizeof p);
      } else {
        p = {LoadFloat(cloud.x, point, cloud.big_endian), LoadFloat(cloud.y, point, cloud.big_endian),
             LoadFloat(cloud.z, point, cloud.big_endian), LoadFloat(cloud.intensity, point, cloud.big_endian)};
      }
      if (!Finite(p)) continue;
      scan->points.push_back(p);
      if (times.valid()) times.Add(LoadTime(cloud.time, point, cloud.big_endian));
    }
  }
  scan->time_offset_ns = std::move(times).Take();
}

absl::StatusOr<PointsMessage> DecodePointCloud2(const MessageRef& root) {
  PointsMessage out;
  UAVTRACK_ASSIGN_OR_RETURN(StampAndFrame header, ReadHeader(root));
  out.frame_id = std::move(header.frame_id);
  out.scan.t_ns = header.t_ns;
  UAVTRACK_ASSIGN_OR_RETURN(const CloudLayout cloud, ReadCloudLayout(root));
  ConvertCloud(cloud, &out.scan);
  return out;
}

// --- livox CustomMsg -------------------------------------------------------

struct CustomPointFields {
  int offset_time = -1, x = -1, y = -1, z = -1, reflectivity = -1;
};

absl::StatusOr<CustomPointFields> FindCustomPointFields(const MessageSchema& schema, int element) {
  CustomPointFields out;
  const MessageDefinition& definition = schema.message(element);
  for (auto [index, name] : {std::pair{&out.offset_time, "offset_time"}, {&out.x, "x"}, {&out.y, "y"},
                             {&out.z, "z"}, {&out.reflectivity, "reflectivity"}}) {
    *index = schema.FieldIndex(element, name);
    const bool numeric = *index >= 0 && IsNumeric(definition.fields[static_cast<size_t>(*index)].type) &&
                         definition.fields[static_cast<size_t>(*index)].array == ArrayKind::kNone;
    if (!numeric) {
      return absl::InvalidArgumentError(absl::StrCat(schema.root().type, ": points element ", definition.type,
                                                     " has no numeric field ", name));
    }
  }
  return out;
}

// One layout per start phase (offset mod 8): CDR pads an element by where it
// starts; ROS 1 packs them.
class CustomPointReader {
 public:
  CustomPointReader(const MessageSchema& schema, int element, const CustomPointFields& fields, bool big_endian)
      : schema_(schema), element_(element), fields_(fields), big_endian_(big_endian) {
    const MessageDefinition& definition = schema.message(element);
    auto type = [&](int index) { return definition.fields[static_cast<size_t>(index)].type; };
    fast_ = !big_endian && type(fields.x) == FieldType::kFloat32 && type(fields.y) == FieldType::kFloat32 &&
            type(fields.z) == FieldType::kFloat32 && type(fields.offset_time) == FieldType::kUint32 &&
            type(fields.reflectivity) == FieldType::kUint8;
  }

  const FixedLayout& LayoutAt(uint64_t offset) {
    const size_t phase = offset % 8;
    if (layouts_[phase].field_offsets.empty()) {
      layouts_[phase] = LayoutFixedMessage(schema_, element_, static_cast<uint32_t>(phase));
    }
    return layouts_[phase];
  }

  // One point and its offset_time, from the element starting at `element`.
  void Read(const FixedLayout& layout, const uint8_t* element, LidarPoint* p, double* offset_time) const {
    const auto at = [&](int field) { return element + layout.field_offsets[static_cast<size_t>(field)]; };
    if (fast_) {
      uint32_t offset;
      std::memcpy(&p->x, at(fields_.x), 4);
      std::memcpy(&p->y, at(fields_.y), 4);
      std::memcpy(&p->z, at(fields_.z), 4);
      p->intensity = *at(fields_.reflectivity);
      std::memcpy(&offset, at(fields_.offset_time), 4);
      *offset_time = offset;
      return;
    }
    const MessageDefinition& definition = schema_.message(element_);
    const auto load = [&](int field) {
      return LoadNumber(definition.fields[static_cast<size_t>(field)].type, at(field), big_endian_);
    };
    *p = {static_cast<float>(load(fields_.x)), static_cast<float>(load(fields_.y)),
          static_cast<float>(load(fields_.z)), static_cast<float>(load(fields_.reflectivity))};
    *offset_time = load(fields_.offset_time);
  }

 private:
  const MessageSchema& schema_;
  int element_;
  CustomPointFields fields_;
  bool big_endian_;
  bool fast_ = false;
  FixedLayout layouts_[8];
};

absl::StatusOr<PointsMessage> DecodeCustomMsg(const MessageSchema& schema, const MessageBytes& bytes,
                                              const MessageRef& root) {
  PointsMessage out;
  UAVTRACK_ASSIGN_OR_RETURN(StampAndFrame header, ReadHeader(root));
  out.frame_id = std::move(header.frame_id);
  out.scan.t_ns = header.t_ns;
  UAVTRACK_ASSIGN_OR_RETURN(const int64_t timebase, root.Integer("timebase"));
  UAVTRACK_ASSIGN_OR_RETURN(const FixedMessageArray points, root.FixedMessages("points"));
  UAVTRACK_ASSIGN_OR_RETURN(const CustomPointFields fields, FindCustomPointFields(schema, points.message));
  CustomPointReader reader(schema, points.message, fields, bytes.big_endian);
  // offset_time counts from timebase; a Scan's offsets from the stamp.
  TimeOffsets times(TimeUnit::kOffsetNs, 0, points.count);
  // timebase - stamp in int64 (no float rounding of ~1.7e18 ns), then a
  // double, exact below 2^53; an overflow or larger difference is NaN, which
  // no offset fits.
  int64_t base_ns = 0;
  const bool base_fits = !__builtin_sub_overflow(timebase, out.scan.t_ns, &base_ns) &&
                         base_ns < (int64_t{1} << 53) && base_ns > -(int64_t{1} << 53);
  const double base = base_fits ? static_cast<double>(base_ns) : std::numeric_limits<double>::quiet_NaN();
  out.scan.points.reserve(points.count);
  uint64_t at = points.offset;  // the walk checked that every element fits
  for (uint32_t i = 0; i < points.count; ++i) {
    const FixedLayout& layout = reader.LayoutAt(at);
    LidarPoint p;
    double offset_time = 0.0;
    reader.Read(layout, bytes.body.data() + at, &p, &offset_time);
    at += layout.stride;
    if (!Finite(p)) continue;
    out.scan.points.push_back(p);
    if (times.valid()) times.Add(base + offset_time);
  }
  out.scan.time_offset_ns = std::move(times).Take();
  return out;
}

// --- poses -----------------------------------------------------------------

// A Pose-like message: a point/vector field and a quaternion field.
absl::StatusOr<Pose> ReadPose(const MessageRef& message, absl::string_view position_field,
                              absl::string_view orientation_field) {
  UAVTRACK_ASSIGN_OR_RETURN(const MessageRef position, message.Message(position_field));
  UAVTRACK_ASSIGN_OR_RETURN(const MessageRef orientation, message.Message(orientation_field));
  Pose pose;
  for (int i = 0; i < 3; ++i) {
    UAVTRACK_ASSIGN_OR_RETURN(pose.position[i], position.Number(absl::string_view("xyz" + i, 1)));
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
  UAVTRACK_ASSIGN_OR_RETURN(StampAndFrame header, ReadHeader(message));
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
  WalkedMessage walked;
  UAVTRACK_RETURN_IF_ERROR(WalkWhole(schema, bytes, &walked, 1));
  const MessageRef message(schema, walked.bytes, walked.root, "");
  UAVTRACK_ASSIGN_OR_RETURN(const MessageRef header, message.Message(root.fields[0].name));
  return header.TimeNs("stamp");
}

absl::StatusOr<PointsMessage> DecodePoints(const MessageSchema& schema, absl::Span<const uint8_t> bytes) {
  const MessageKind kind = KindOfType(schema.root().type);
  if (!IsPointsKind(kind)) {
    return absl::InvalidArgumentError(absl::StrCat(schema.type(), " is not a point cloud type"));
  }
  WalkedMessage walked;
  UAVTRACK_RETURN_IF_ERROR(WalkWhole(schema, bytes, &walked));
  const MessageRef root(schema, walked.bytes, walked.root, "");
  if (kind == MessageKind::kPointCloud2) return DecodePointCloud2(root);
  return DecodeCustomMsg(schema, walked.bytes, root);
}

absl::StatusOr<std::vector<StampedTransform>> DecodeTransforms(const MessageSchema& schema,
                                                               absl::Span<const uint8_t> bytes) {
  const MessageKind kind = KindOfType(schema.root().type);
  if (!IsPoseKind(kind)) return absl::InvalidArgumentError(absl::StrCat(schema.type(), " is not a pose type"));
  WalkedMessage walked;
  UAVTRACK_RETURN_IF_ERROR(WalkWhole(schema, bytes, &walked));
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
