#include "lib/wire/scan_codec.h"

#include <cstdint>
#include <cstring>
#include <string>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"

namespace uavtrack::wire {
namespace {

// Little-endian on the wire whatever the host: bytes are assembled by hand.
uint32_t ReadU32(const std::string& bytes, size_t offset) {
  const auto* b = reinterpret_cast<const unsigned char*>(bytes.data() + offset);
  return uint32_t{b[0]} | uint32_t{b[1]} << 8 | uint32_t{b[2]} << 16 | uint32_t{b[3]} << 24;
}

float ReadF32(const std::string& bytes, size_t offset) {
  const uint32_t bits = ReadU32(bytes, offset);
  float value;
  std::memcpy(&value, &bits, sizeof value);
  return value;
}

void AppendU32(std::string& bytes, uint32_t value) {
  const char b[4] = {static_cast<char>(value & 0xff), static_cast<char>(value >> 8 & 0xff),
                     static_cast<char>(value >> 16 & 0xff), static_cast<char>(value >> 24 & 0xff)};
  bytes.append(b, 4);
}

void AppendF32(std::string& bytes, float value) {
  uint32_t bits;
  std::memcpy(&bits, &value, sizeof bits);
  AppendU32(bytes, bits);
}

absl::Status CheckPerPoint(const char* field, const std::string& bytes, size_t points) {
  if (bytes.empty() || bytes.size() == 4 * points) return absl::OkStatus();
  return absl::InvalidArgumentError(
      absl::StrCat(field, " has ", bytes.size(), " bytes: must be empty or 4 per point (", 4 * points, ")"));
}

}  // namespace

absl::StatusOr<DecodedScan> DecodeScan(const v1::ScanMessage& message) {
  const std::string& xyz = message.xyz();
  if (xyz.size() % 12 != 0) {
    return absl::InvalidArgumentError(
        absl::StrCat("xyz has ", xyz.size(), " bytes: must be a multiple of 12 (3 float32 per point)"));
  }
  const size_t n = xyz.size() / 12;
  if (absl::Status s = CheckPerPoint("intensity", message.intensity(), n); !s.ok()) return s;
  if (absl::Status s = CheckPerPoint("time_offset_ns", message.time_offset_ns(), n); !s.ok()) return s;
  if (!message.has_pose()) {
    return absl::InvalidArgumentError("pose: missing; every scan carries its ego pose (L in G at t_ns)");
  }
  Pose pose;
  pose.position = Eigen::Vector3d(message.pose().x(), message.pose().y(), message.pose().z());
  pose.orientation =
      Eigen::Quaterniond(message.pose().qw(), message.pose().qx(), message.pose().qy(), message.pose().qz());
  if (absl::Status valid = CheckPose(pose); !valid.ok()) {
    return absl::InvalidArgumentError(absl::StrCat("pose: ", valid.message()));
  }

  DecodedScan out;
  out.pose = pose;
  out.scan.t_ns = message.t_ns();
  out.scan.sensor_id = message.sensor_id();
  out.scan.points.resize(n);
  const bool with_intensity = !message.intensity().empty();
  for (size_t i = 0; i < n; ++i) {
    LidarPoint& p = out.scan.points[i];
    p.x = ReadF32(xyz, 12 * i);
    p.y = ReadF32(xyz, 12 * i + 4);
    p.z = ReadF32(xyz, 12 * i + 8);
    if (with_intensity) p.intensity = ReadF32(message.intensity(), 4 * i);
  }
  if (!message.time_offset_ns().empty()) {
    out.scan.time_offset_ns.resize(n);
    for (size_t i = 0; i < n; ++i) out.scan.time_offset_ns[i] = ReadU32(message.time_offset_ns(), 4 * i);
  }
  return out;
}

v1::ScanMessage EncodeScan(const Scan& scan, const Pose& pose) {
  v1::ScanMessage message;
  message.set_t_ns(scan.t_ns);
  message.set_sensor_id(scan.sensor_id);
  EncodePose(pose, message.mutable_pose());
  std::string* xyz = message.mutable_xyz();
  xyz->reserve(12 * scan.points.size());
  bool any_intensity = false;
  for (const LidarPoint& point : scan.points) {
    AppendF32(*xyz, point.x);
    AppendF32(*xyz, point.y);
    AppendF32(*xyz, point.z);
    // By bits, so that -0.0 and NaN intensities are sent too.
    uint32_t intensity_bits;
    std::memcpy(&intensity_bits, &point.intensity, sizeof intensity_bits);
    any_intensity = any_intensity || intensity_bits != 0;
  }
  if (any_intensity) {
    std::string* intensity = message.mutable_intensity();
    intensity->reserve(4 * scan.points.size());
    for (const LidarPoint& point : scan.points) AppendF32(*intensity, point.intensity);
  }
  if (!scan.time_offset_ns.empty()) {
    std::string* offsets = message.mutable_time_offset_ns();
    offsets->reserve(4 * scan.time_offset_ns.size());
    for (const uint32_t offset : scan.time_offset_ns) AppendU32(*offsets, offset);
  }
  return message;
}

void EncodePose(const Pose& pose, v1::Pose* p) {
  p->set_x(pose.position.x());
  p->set_y(pose.position.y());
  p->set_z(pose.position.z());
  p->set_qw(pose.orientation.w());
  p->set_qx(pose.orientation.x());
  p->set_qy(pose.orientation.y());
  p->set_qz(pose.orientation.z());
}

}  // namespace uavtrack::wire
