// Fuzzes lib/wire's scan codec, the first code that touches a client's bytes.
// Each input is decoded twice: as a serialized ScanMessage (protobuf's own
// parsing, then DecodeScan), and as a ScanMessage assembled from slices of
// the raw bytes, because random bytes rarely parse into a message with
// point data, and it is DecodeScan's byte-length and pose checks that are
// ours to get right. Checked on every input:
//   - DecodeScan succeeds exactly when its documented rules hold (byte
//     lengths, finite pose, unit quaternion away from the tolerance's edge),
//     and fails only with InvalidArgument;
//   - what it decodes re-encodes (EncodeScan) to the same point count, the
//     same bytes for finite values, the same class for non-finite ones, the
//     same time offsets and pose, and decodes again to the same scan.
// A broken property is __builtin_trap(): libFuzzer saves the input.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>

#include "fuzz/fuzz_input.h"
#include "lib/core/pose.h"
#include "lib/wire/scan_codec.h"
#include "uavtrack/v1/perception_service.pb.h"

namespace uavtrack::fuzz {
namespace {

[[noreturn]] void Fail(const char* what) {
  std::fprintf(stderr, "scan_decoder_fuzzer: %s\n", what);
  __builtin_trap();
}

void Require(bool condition, const char* what) {
  if (!condition) Fail(what);
}

bool AllZeroBytes(const std::string& bytes) {
  for (const char c : bytes) {
    if (c != 0) return false;
  }
  return true;
}

// The value at `offset` as the wire holds it (little-endian float32).
float WireFloat(const std::string& bytes, size_t offset) {
  const auto* b = reinterpret_cast<const unsigned char*>(bytes.data() + offset);
  const uint32_t bits = uint32_t{b[0]} | uint32_t{b[1]} << 8 | uint32_t{b[2]} << 16 | uint32_t{b[3]} << 24;
  float value;
  std::memcpy(&value, &bits, sizeof value);
  return value;
}

// Finite floats must come back byte for byte; a NaN may change payload
// through a register on some targets, so only its class is compared.
void RequireSameFloats(const std::string& sent, const std::string& back, const char* what) {
  Require(sent.size() == back.size(), what);
  for (size_t i = 0; i + 4 <= sent.size(); i += 4) {
    const float a = WireFloat(sent, i);
    const float b = WireFloat(back, i);
    if (std::isfinite(a)) {
      Require(std::memcmp(sent.data() + i, back.data() + i, 4) == 0, what);
    } else {
      Require(std::isnan(a) == std::isnan(b) && std::isinf(a) == std::isinf(b) &&
                  std::signbit(a) == std::signbit(b),
              what);
    }
  }
}

// What DecodeScan must answer, from its documented rules alone. Nothing
// when the quaternion's norm lies so close to the tolerance's edge that
// rounding may go either way.
enum class Expect { kOk, kError, kEither };

Expect Expected(const v1::ScanMessage& m) {
  const size_t n = m.xyz().size() / 12;
  if (m.xyz().size() % 12 != 0) return Expect::kError;
  if (!m.intensity().empty() && m.intensity().size() != 4 * n) return Expect::kError;
  if (!m.time_offset_ns().empty() && m.time_offset_ns().size() != 4 * n) return Expect::kError;
  const v1::Pose& p = m.pose();
  const double values[] = {p.x(), p.y(), p.z(), p.qw(), p.qx(), p.qy(), p.qz()};
  for (const double v : values) {
    if (!std::isfinite(v)) return Expect::kError;
  }
  // The squares may overflow to infinity: then the norm is far off 1.
  const double norm = std::sqrt(p.qw() * p.qw() + p.qx() * p.qx() + p.qy() * p.qy() + p.qz() * p.qz());
  const double off = std::abs(norm - 1.0);
  if (off < 0.999 * kQuaternionNormTolerance) return Expect::kOk;
  if (off > 1.001 * kQuaternionNormTolerance) return Expect::kError;
  return Expect::kEither;
}

void Check(const v1::ScanMessage& message) {
  const absl::StatusOr<wire::DecodedScan> decoded = wire::DecodeScan(message);
  const Expect expect = Expected(message);
  if (!decoded.ok()) {
    Require(decoded.status().code() == absl::StatusCode::kInvalidArgument, "error other than InvalidArgument");
    Require(expect != Expect::kOk, "a valid message was refused");
    return;
  }
  Require(expect != Expect::kError, "an invalid message was accepted");

  const size_t n = message.xyz().size() / 12;
  Require(decoded->scan.points.size() == n, "point count");
  Require(decoded->scan.t_ns == message.t_ns(), "t_ns");
  Require(decoded->scan.sensor_id == message.sensor_id(), "sensor_id");
  Require(decoded->scan.time_offset_ns.empty() ? message.time_offset_ns().empty()
                                               : decoded->scan.time_offset_ns.size() == n,
          "time offset count");

  const v1::ScanMessage back = wire::EncodeScan(decoded->scan, decoded->pose);
  Require(back.t_ns() == message.t_ns(), "round trip: t_ns");
  Require(back.sensor_id() == message.sensor_id(), "round trip: sensor_id");
  RequireSameFloats(message.xyz(), back.xyz(), "round trip: xyz");
  // EncodeScan leaves out intensities that are all +0.0.
  if (back.intensity().empty()) {
    Require(AllZeroBytes(message.intensity()), "round trip: intensity dropped");
  } else {
    RequireSameFloats(message.intensity(), back.intensity(), "round trip: intensity");
  }
  Require(back.time_offset_ns() == message.time_offset_ns(), "round trip: time_offset_ns");
  const v1::Pose& p = message.pose();
  const v1::Pose& q = back.pose();
  Require(p.x() == q.x() && p.y() == q.y() && p.z() == q.z() && p.qw() == q.qw() && p.qx() == q.qx() &&
              p.qy() == q.qy() && p.qz() == q.qz(),
          "round trip: pose");

  const absl::StatusOr<wire::DecodedScan> again = wire::DecodeScan(back);
  Require(again.ok(), "round trip: the re-encoded scan does not decode");
  Require(again->scan.points.size() == n, "round trip: point count");
  Require(again->scan.time_offset_ns == decoded->scan.time_offset_ns, "round trip: time offsets");
}

// A pose from the input: exact identity, float32 or float64 components as
// raw bits, or a unit quaternion nudged by up to about twice the tolerance,
// so that both sides of the norm check are reached.
void ReadPose(FuzzInput& in, uint8_t how, v1::Pose* pose) {
  switch (how % 4) {
    case 0:
      pose->set_qw(1.0);
      return;
    case 1: {
      pose->set_x(in.F32());
      pose->set_y(in.F32());
      pose->set_z(in.F32());
      pose->set_qw(in.F32());
      pose->set_qx(in.F32());
      pose->set_qy(in.F32());
      pose->set_qz(in.F32());
      return;
    }
    case 2: {
      pose->set_x(in.F64());
      pose->set_y(in.F64());
      pose->set_z(in.F64());
      pose->set_qw(in.F64());
      pose->set_qx(in.F64());
      pose->set_qy(in.F64());
      pose->set_qz(in.F64());
      return;
    }
    default: {
      const double half_angle = in.U16() * (M_PI / 65536.0);
      const double scale = 1.0 + static_cast<int8_t>(in.U8()) * (2 * kQuaternionNormTolerance / 128.0);
      pose->set_qw(std::cos(half_angle) * scale);
      pose->set_qz(std::sin(half_angle) * scale);
      return;
    }
  }
}

// A per-point field: empty, exactly 4 bytes per point, or a slice of any
// length (mostly wrong).
std::string ReadPerPoint(FuzzInput& in, uint8_t how, size_t points) {
  switch (how % 4) {
    case 0:
      return "";
    case 1:
    case 2:
      return in.Bytes(4 * points);
    default:
      return in.Bytes(in.U16() % (4 * points + 9));
  }
}

// Layout: flags byte (pose kind, intensity kind, offsets kind, whether xyz
// is whole points), t_ns (8), a sensor id length byte and its bytes, the
// pose, a point count (2), then the slices.
v1::ScanMessage FromSlices(FuzzInput& in) {
  v1::ScanMessage message;
  const uint8_t flags = in.U8();
  message.set_t_ns(static_cast<int64_t>(in.U64()));
  message.set_sensor_id(in.Bytes(in.U8() % 16));
  ReadPose(in, flags, message.mutable_pose());
  const size_t wanted = in.U16() % 512;
  std::string xyz = in.Bytes(12 * wanted);
  if ((flags & 0x40) == 0) xyz.resize(xyz.size() - xyz.size() % 12);
  const size_t points = xyz.size() / 12;
  message.set_xyz(std::move(xyz));
  message.set_intensity(ReadPerPoint(in, flags >> 2, points));
  message.set_time_offset_ns(ReadPerPoint(in, flags >> 4, points));
  return message;
}

}  // namespace
}  // namespace uavtrack::fuzz

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using uavtrack::fuzz::Check;
  uavtrack::v1::ScanMessage parsed;
  if (parsed.ParseFromArray(data, static_cast<int>(size))) Check(parsed);
  uavtrack::fuzz::FuzzInput in(data, size);
  Check(uavtrack::fuzz::FromSlices(in));
  return 0;
}
