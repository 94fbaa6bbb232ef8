// Fuzzes lib/rosmsg's decoders, the code that reads message bytes from
// recordings (ROS 2 bags and MCAP files in CDR, ROS 1 bags). Byte 0 picks a
// schema (the built-in definitions of PointCloud2, livox CustomMsg,
// Odometry, TFMessage and PoseStamped in CDR and ROS 1, and a CustomMsg whose
// CustomPoint holds a float64, so that CDR pads elements by their start);
// the rest is one message (with its CDR encapsulation header in CDR).
// DecodeHeaderStampNs and DecodePoints or DecodeTransforms run on it. Checked
// besides crashes and sanitizer reports:
//   - errors are InvalidArgument, or Unimplemented for CDR encapsulation
//     kinds other than plain XCDR1;
//   - a decoded scan has only finite points and either no time offsets or
//     one per point; its t_ns is the stamp DecodeHeaderStampNs reads;
//   - a decoded pose passed CheckPose; single-pose messages give one
//     transform stamped as DecodeHeaderStampNs says.
// A broken property is __builtin_trap(): libFuzzer saves the input.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <vector>

#include "lib/rosmsg/decode.h"
#include "lib/rosmsg/message_schema.h"

namespace uavtrack::fuzz {
namespace {

using rosmsg::Encoding;
using rosmsg::MessageSchema;

[[noreturn]] void Fail(const char* what) {
  std::fprintf(stderr, "ros2_cdr_fuzzer: %s\n", what);
  __builtin_trap();
}

void Require(bool condition, const char* what) {
  if (!condition) Fail(what);
}

constexpr char kReorderedCustomMsg[] =
    "std_msgs/Header header\nuint64 timebase\nuint32 point_num\nuint8 lidar_id\nuint8[3] rsvd\n"
    "CustomPoint[] points\n"
    "================================================================================\n"
    "MSG: std_msgs/Header\nbuiltin_interfaces/Time stamp\nstring frame_id\n"
    "================================================================================\n"
    "MSG: livox_ros_driver2/CustomPoint\n"
    "uint8 line\nfloat64 weight\nuint32 offset_time\nfloat32 x\nfloat32 y\nfloat32 z\nuint8 reflectivity\n";

const std::vector<MessageSchema>& Schemas() {
  static const std::vector<MessageSchema>* schemas = [] {
    struct Spec {
      const char* type;
      const char* definition;
      Encoding encoding;
    };
    const Spec specs[] = {
        {"sensor_msgs/msg/PointCloud2", "", Encoding::kCdr},
        {"livox_ros_driver2/msg/CustomMsg", "", Encoding::kCdr},
        {"livox_ros_driver2/msg/CustomMsg", kReorderedCustomMsg, Encoding::kCdr},
        {"nav_msgs/msg/Odometry", "", Encoding::kCdr},
        {"tf2_msgs/msg/TFMessage", "", Encoding::kCdr},
        {"geometry_msgs/msg/PoseStamped", "", Encoding::kCdr},
        {"sensor_msgs/PointCloud2", "", Encoding::kRos1},
        {"livox_ros_driver/CustomMsg", "", Encoding::kRos1},
        {"tf/tfMessage", "", Encoding::kRos1},
        {"nav_msgs/Odometry", "", Encoding::kRos1},
    };
    auto* out = new std::vector<MessageSchema>();
    for (const Spec& spec : specs) {
      absl::StatusOr<MessageSchema> schema = MessageSchema::Parse(spec.type, spec.definition, spec.encoding);
      if (!schema.ok()) Fail("a built-in schema does not parse");
      out->push_back(*std::move(schema));
    }
    return out;
  }();
  return *schemas;
}

void RequireExpectedError(const absl::Status& status) {
  Require(status.code() == absl::StatusCode::kInvalidArgument || status.code() == absl::StatusCode::kUnimplemented,
          "error other than InvalidArgument / Unimplemented");
}

void CheckPoints(const MessageSchema& schema, absl::Span<const uint8_t> bytes,
                 const absl::StatusOr<int64_t>& stamp) {
  const absl::StatusOr<rosmsg::PointsMessage> m = rosmsg::DecodePoints(schema, bytes);
  if (!m.ok()) return RequireExpectedError(m.status());
  Require(stamp.ok() && *stamp == m->scan.t_ns, "decoded scan without the header's stamp");
  Require(m->scan.time_offset_ns.empty() || m->scan.time_offset_ns.size() == m->scan.points.size(),
          "time offsets not one per point");
  for (const LidarPoint& p : m->scan.points) {
    Require(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z) && std::isfinite(p.intensity),
            "a non-finite point kept");
  }
}

void CheckTransforms(const MessageSchema& schema, absl::Span<const uint8_t> bytes,
                     const absl::StatusOr<int64_t>& stamp) {
  const absl::StatusOr<std::vector<rosmsg::StampedTransform>> t = rosmsg::DecodeTransforms(schema, bytes);
  if (!t.ok()) return RequireExpectedError(t.status());
  for (const rosmsg::StampedTransform& one : *t) Require(CheckPose(one.pose).ok(), "an invalid pose returned");
  if (rosmsg::KindOfType(schema.type()) == rosmsg::MessageKind::kTfMessage) return;
  Require(t->size() == 1, "a stamped pose message gave other than one transform");
  Require(stamp.ok() && *stamp == (*t)[0].t_ns, "decoded pose without the header's stamp");
}

}  // namespace
}  // namespace uavtrack::fuzz

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace uavtrack;
  if (size == 0) return 0;
  const std::vector<rosmsg::MessageSchema>& schemas = fuzz::Schemas();
  const rosmsg::MessageSchema& schema = schemas[data[0] % schemas.size()];
  const absl::Span<const uint8_t> bytes(data + 1, size - 1);
  const absl::StatusOr<int64_t> stamp = rosmsg::DecodeHeaderStampNs(schema, bytes);
  if (!stamp.ok()) fuzz::RequireExpectedError(stamp.status());
  if (rosmsg::IsPointsKind(rosmsg::KindOfType(schema.type()))) {
    fuzz::CheckPoints(schema, bytes, stamp);
  } else {
    fuzz::CheckTransforms(schema, bytes, stamp);
  }
  return 0;
}
