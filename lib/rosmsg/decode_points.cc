// DecodePoints (decode.h): sensor_msgs/PointCloud2 read through its
// PointFields and livox CustomMsg through a precomputed CustomPoint layout,
// each into a Scan by way of a point sink that drops non-finite points and
// keeps the per-point time offsets while all of them fit.
#include "lib/rosmsg/decode.h"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "absl/strings/str_cat.h"
#include "lib/core/status_macros.h"
#include "lib/rosmsg/decode_internal.h"
#include "lib/rosmsg/message_reader.h"

namespace uavtrack::rosmsg {
namespace {

// The point fast paths copy little-endian bytes straight into floats.
static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "the point decoders assume a little-endian host");
static_assert(sizeof(LidarPoint) == 16 && offsetof(LidarPoint, intensity) == 12);

// --- per-point time --------------------------------------------------------

enum class TimeUnit { kNone, kOffsetNs, kOffsetSeconds, kAbsoluteNs };

// A point's time field value as nanoseconds after the stamp `t_ns`; -1
// when it is no offset a Scan can hold (before the stamp, 2^32 ns or more
// after it, not finite).
int64_t OffsetNs(TimeUnit unit, double value, int64_t t_ns) {
  const double ns = unit == TimeUnit::kOffsetSeconds ? value * 1e9 : value;
  // Beyond +-2^62 no conversion to int64 is defined, and no offset fits.
  if (!(std::abs(ns) < 0x1p62)) return -1;
  int64_t offset = static_cast<int64_t>(ns < 0 ? ns - 0.5 : ns + 0.5);  // rounded, without a libm call
  if (unit == TimeUnit::kAbsoluteNs) {
    if (__builtin_sub_overflow(offset, t_ns, &offset)) return -1;
    // A float64 of ~1.7e18 ns holds multiples of 256 ns: the first point
    // may round to just before the stamp it equals.
    if (offset < 0 && offset >= -1000) offset = 0;
  }
  return offset <= int64_t{std::numeric_limits<uint32_t>::max()} ? offset : -1;
}

// The point buffers of a decode: points written by index (no per-point
// push_back), offsets kept while every one is valid. A point is checked
// before it is stored: reading back a point just stored field by field
// stalls on store forwarding.
class PointSink {
 public:
  PointSink(Scan* scan, size_t capacity, bool timed) : scan_(scan), timed_(timed) {
    scan->points.resize(capacity);
    if (timed) offsets_.resize(capacity);
  }
  // Keeps `p` when finite, with its time offset (-1: none valid).
  void Add(const LidarPoint& p, int64_t offset_ns) {
    if (!Finite(p.x, p.y, p.z, p.intensity)) return;
    scan_->points[kept_] = p;
    KeepOffset(offset_ns);
  }
  // The same for 16 bytes laid out as a LidarPoint, copied as they are.
  void AddRaw(const uint8_t* point, int64_t offset_ns) {
    float v[4];
    std::memcpy(v, point, sizeof v);
    if (!Finite(v[0], v[1], v[2], v[3])) return;
    std::memcpy(&scan_->points[kept_], point, sizeof(LidarPoint));
    KeepOffset(offset_ns);
  }
  bool timed() const { return timed_; }
  void Finish() {
    scan_->points.resize(kept_);
    if (!timed_) return;
    offsets_.resize(kept_);
    scan_->time_offset_ns = std::move(offsets_);
  }

 private:
  void KeepOffset(int64_t offset_ns) {
    if (timed_ && offset_ns < 0) timed_ = false;
    if (timed_) offsets_[kept_] = static_cast<uint32_t>(offset_ns);
    ++kept_;
  }
  // NaN compares false: no separate isnan.
  static bool Finite(float x, float y, float z, float intensity) {
    constexpr float kMax = std::numeric_limits<float>::max();
    return std::abs(x) <= kMax && std::abs(y) <= kMax && std::abs(z) <= kMax && std::abs(intensity) <= kMax;
  }

  Scan* scan_;
  bool timed_;
  size_t kept_ = 0;
  std::vector<uint32_t> offsets_;
};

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
  // Products of two uint32 fit uint64 (not int64).
  if (uint64_t{cloud.width} * cloud.point_step > cloud.row_step) {
    return absl::InvalidArgumentError(absl::StrCat(type, ": width ", width, " x point_step ", point_step,
                                                   " exceeds row_step ", row_step));
  }
  if (uint64_t{cloud.height} * cloud.row_step > cloud.data.count) {
    return absl::InvalidArgumentError(absl::StrCat(type, ": height ", height, " x row_step ", row_step,
                                                   " exceeds the ", cloud.data.count, " bytes of data"));
  }
  if (width > 0 && height > 0 && point_step == 0) {
    return absl::InvalidArgumentError(
        absl::StrCat(type, ": point_step 0 with ", uint64_t{cloud.width} * cloud.height, " points"));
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

// A double beyond float's range converts to an infinity (dropped as
// non-finite), not to the undefined behaviour of a plain conversion.
float NarrowToFloat(double value) {
  constexpr double kMax = std::numeric_limits<float>::max();
  if (value > kMax) return std::numeric_limits<float>::infinity();
  if (value < -kMax) return -std::numeric_limits<float>::infinity();
  return static_cast<float>(value);  // NaN stays NaN
}

float LoadFloat(const PointChannel& channel, const uint8_t* point, bool big_endian) {
  if (!channel.present) return 0.0f;
  if (channel.type == FieldType::kFloat32 && !big_endian) {
    float value;
    std::memcpy(&value, point + channel.offset, sizeof value);
    return value;
  }
  if (channel.type == FieldType::kFloat64 && !big_endian) {
    double value;
    std::memcpy(&value, point + channel.offset, sizeof value);
    return NarrowToFloat(value);
  }
  return NarrowToFloat(LoadNumber(channel.type, point + channel.offset, big_endian));
}

double LoadTime(const PointChannel& channel, const uint8_t* point, bool big_endian) {
  if (channel.type == FieldType::kUint32 && !big_endian) {
    uint32_t value;
    std::memcpy(&value, point + channel.offset, sizeof value);
    return value;
  }
  if (channel.type == FieldType::kFloat64 && !big_endian) {
    double value;
    std::memcpy(&value, point + channel.offset, sizeof value);
    return value;
  }
  return LoadNumber(channel.type, point + channel.offset, big_endian);
}

// The per-point loop, compiled once per layout kind and time unit so that
// neither costs a branch per point.
template <bool kLidarPointPrefix, TimeUnit kUnit>
void ConvertPoints(const CloudLayout& cloud, int64_t t_ns, PointSink* sink) {
  const bool swap = cloud.big_endian;
  for (uint32_t row = 0; row < cloud.height; ++row) {
    const uint8_t* point = cloud.data.data + size_t{row} * cloud.row_step;
    for (uint32_t column = 0; column < cloud.width; ++column, point += cloud.point_step) {
      int64_t offset_ns = 0;
      if constexpr (kUnit != TimeUnit::kNone) {
        if (sink->timed()) offset_ns = OffsetNs(kUnit, LoadTime(cloud.time, point, swap), t_ns);
      }
      if constexpr (kLidarPointPrefix) {
        sink->AddRaw(point, offset_ns);
      } else {
        sink->Add({LoadFloat(cloud.x, point, swap), LoadFloat(cloud.y, point, swap), LoadFloat(cloud.z, point, swap),
                   LoadFloat(cloud.intensity, point, swap)},
                  offset_ns);
      }
    }
  }
}

template <bool kLidarPointPrefix>
void ConvertPointsTimed(const CloudLayout& cloud, int64_t t_ns, PointSink* sink) {
  switch (cloud.time.present ? cloud.time_unit : TimeUnit::kNone) {
    case TimeUnit::kNone: return ConvertPoints<kLidarPointPrefix, TimeUnit::kNone>(cloud, t_ns, sink);
    case TimeUnit::kOffsetNs: return ConvertPoints<kLidarPointPrefix, TimeUnit::kOffsetNs>(cloud, t_ns, sink);
    case TimeUnit::kOffsetSeconds: return ConvertPoints<kLidarPointPrefix, TimeUnit::kOffsetSeconds>(cloud, t_ns, sink);
    case TimeUnit::kAbsoluteNs: return ConvertPoints<kLidarPointPrefix, TimeUnit::kAbsoluteNs>(cloud, t_ns, sink);
  }
}

void ConvertCloud(const CloudLayout& cloud, Scan* scan) {
  PointSink sink(scan, size_t{cloud.width} * cloud.height, cloud.time.present);
  if (cloud.width == 0) {  // no points, however many empty rows
    sink.Finish();
    return;
  }
  if (IsLidarPointPrefix(cloud)) {
    ConvertPointsTimed<true>(cloud, scan->t_ns, &sink);
  } else {
    ConvertPointsTimed<false>(cloud, scan->t_ns, &sink);
  }
  sink.Finish();
}

absl::StatusOr<PointsMessage> DecodePointCloud2(const MessageRef& root) {
  PointsMessage out;
  UAVTRACK_ASSIGN_OR_RETURN(internal::StampAndFrame header, internal::ReadHeader(root));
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

// Where the five fields read lie in an element, and where the next element
// starts.
struct CustomPointOffsets {
  uint32_t offset_time = 0, x = 0, y = 0, z = 0, reflectivity = 0, stride = 0;
};

// One layout per start phase (offset mod 8), computed up front: CDR pads an
// element by where it starts; ROS 1 packs them (one layout, phase ignored).
class CustomPointReader {
 public:
  CustomPointReader(const MessageSchema& schema, int element, const CustomPointFields& fields, bool big_endian)
      : definition_(schema.message(element)), fields_(fields), big_endian_(big_endian),
        phase_mask_(schema.encoding() == Encoding::kCdr ? 7 : 0) {
    auto type = [&](int index) { return definition_.fields[static_cast<size_t>(index)].type; };
    fast_ = !big_endian && type(fields.x) == FieldType::kFloat32 && type(fields.y) == FieldType::kFloat32 &&
            type(fields.z) == FieldType::kFloat32 && type(fields.offset_time) == FieldType::kUint32 &&
            type(fields.reflectivity) == FieldType::kUint8;
    for (uint32_t phase = 0; phase <= phase_mask_; ++phase) {
      const FixedLayout layout = LayoutFixedMessage(schema, element, phase);
      const auto at = [&](int field) { return layout.field_offsets[static_cast<size_t>(field)]; };
      offsets_[phase] = {at(fields.offset_time), at(fields.x), at(fields.y), at(fields.z), at(fields.reflectivity),
                         layout.stride};
    }
  }

  // Whether every element from body offset `start` on has the same layout
  // (the phases it reaches agree; CustomPoint's 20-byte CDR stride keeps
  // its uint32 4-aligned): then one layout serves the whole array.
  bool SameLayoutFrom(uint64_t start) const {
    const CustomPointOffsets& first = offsets_[start & phase_mask_];
    uint64_t phase = start & phase_mask_;
    for (int step = 0; step < 8; ++step) {
      const CustomPointOffsets& o = offsets_[phase];
      if (o.offset_time != first.offset_time || o.x != first.x || o.y != first.y || o.z != first.z ||
          o.reflectivity != first.reflectivity || o.stride != first.stride) {
        return false;
      }
      phase = (phase + o.stride) & phase_mask_;
    }
    return true;
  }
  const CustomPointOffsets& OffsetsAt(uint64_t at) const { return offsets_[at & phase_mask_]; }

  // One point and its offset_time from the element at `element`, laid out
  // as `o` says.
  void Read(const CustomPointOffsets& o, const uint8_t* element, LidarPoint* p, double* offset_time) const {
    if (fast_) {
      uint32_t offset;
      std::memcpy(&p->x, element + o.x, 4);
      std::memcpy(&p->y, element + o.y, 4);
      std::memcpy(&p->z, element + o.z, 4);
      p->intensity = element[o.reflectivity];
      std::memcpy(&offset, element + o.offset_time, 4);
      *offset_time = offset;
      return;
    }
    const auto load = [&](int field, uint32_t offset) {
      return LoadNumber(definition_.fields[static_cast<size_t>(field)].type, element + offset, big_endian_);
    };
    *p = {NarrowToFloat(load(fields_.x, o.x)), NarrowToFloat(load(fields_.y, o.y)), NarrowToFloat(load(fields_.z, o.z)),
          NarrowToFloat(load(fields_.reflectivity, o.reflectivity))};
    *offset_time = load(fields_.offset_time, o.offset_time);
  }

 private:
  const MessageDefinition& definition_;
  CustomPointFields fields_;
  bool big_endian_;
  uint32_t phase_mask_;
  bool fast_ = false;
  CustomPointOffsets offsets_[8];
};

absl::StatusOr<PointsMessage> DecodeCustomMsg(const MessageSchema& schema, const MessageBytes& bytes,
                                              const MessageRef& root) {
  PointsMessage out;
  UAVTRACK_ASSIGN_OR_RETURN(internal::StampAndFrame header, internal::ReadHeader(root));
  out.frame_id = std::move(header.frame_id);
  out.scan.t_ns = header.t_ns;
  UAVTRACK_ASSIGN_OR_RETURN(const int64_t timebase, root.Integer("timebase"));
  UAVTRACK_ASSIGN_OR_RETURN(const FixedMessageArray points, root.FixedMessages("points"));
  UAVTRACK_ASSIGN_OR_RETURN(const CustomPointFields fields, FindCustomPointFields(schema, points.message));
  CustomPointReader reader(schema, points.message, fields, bytes.big_endian);
  // offset_time counts from timebase; a Scan's offsets from the stamp.
  // timebase - stamp in int64 (no float rounding of ~1.7e18 ns), then a
  // double, exact below 2^53; an overflow or larger difference is NaN, which
  // no offset fits.
  int64_t base_ns = 0;
  const bool base_fits = !__builtin_sub_overflow(timebase, out.scan.t_ns, &base_ns) &&
                         base_ns < (int64_t{1} << 53) && base_ns > -(int64_t{1} << 53);
  const double base = base_fits ? static_cast<double>(base_ns) : std::numeric_limits<double>::quiet_NaN();
  PointSink sink(&out.scan, points.count, true);
  uint64_t at = points.offset;  // the walk checked that every element fits
  const bool same_layout = reader.SameLayoutFrom(at);
  const CustomPointOffsets first = reader.OffsetsAt(at);
  for (uint32_t i = 0; i < points.count; ++i) {
    const CustomPointOffsets& o = same_layout ? first : reader.OffsetsAt(at);
    LidarPoint p;
    double offset_time = 0.0;
    reader.Read(o, bytes.body.data() + at, &p, &offset_time);
    at += o.stride;
    sink.Add(p, sink.timed() ? OffsetNs(TimeUnit::kOffsetNs, base + offset_time, 0) : 0);
  }
  sink.Finish();
  return out;
}

}  // namespace

absl::StatusOr<PointsMessage> DecodePoints(const MessageSchema& schema, absl::Span<const uint8_t> bytes) {
  const MessageKind kind = KindOfType(schema.root().type);
  if (!IsPointsKind(kind)) {
    return absl::InvalidArgumentError(absl::StrCat(schema.type(), " is not a point cloud type"));
  }
  internal::WalkedMessage walked;
  UAVTRACK_RETURN_IF_ERROR(internal::WalkWhole(schema, bytes, &walked));
  const MessageRef root(schema, walked.bytes, walked.root, "");
  if (kind == MessageKind::kPointCloud2) return DecodePointCloud2(root);
  return DecodeCustomMsg(schema, walked.bytes, root);
}

}  // namespace uavtrack::rosmsg
