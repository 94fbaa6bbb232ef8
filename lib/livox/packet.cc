#include "lib/livox/packet.h"

#include <cmath>

#include "absl/strings/str_cat.h"
#include "lib/core/crc32.h"
#include "lib/livox/byte_order.h"
#include "lib/livox/crc.h"

namespace uavtrack::livox {
namespace {

// Header offsets, docs/livox-mid360.md §2.
constexpr size_t kOffVersion = 0;
constexpr size_t kOffLength = 1;
constexpr size_t kOffTimeInterval = 3;
constexpr size_t kOffDotNum = 5;
constexpr size_t kOffUdpCnt = 7;
constexpr size_t kOffFrameCnt = 9;
constexpr size_t kOffDataType = 10;
constexpr size_t kOffTimeType = 11;
constexpr size_t kOffCrc32 = 24;
constexpr size_t kOffTimestamp = 28;

constexpr double kDegToRad = M_PI / 180.0;

absl::Status Fail(PacketFault kind, PacketFault* fault, const std::string& message) {
  if (fault != nullptr) *fault = kind;
  return absl::InvalidArgumentError(absl::StrCat("livox packet: ", message));
}

// Saturating rounding into a signed field of `bits`: a point outside the
// type's range is clamped rather than wrapped (encoder only).
int64_t RoundClamp(double v, int bits) {
  const double lo = -std::ldexp(1.0, bits - 1);
  const double hi = std::ldexp(1.0, bits - 1) - 1;
  if (!(v >= lo)) return static_cast<int64_t>(lo);  // NaN too
  if (v > hi) return static_cast<int64_t>(hi);
  return static_cast<int64_t>(std::llround(v));
}

}  // namespace

size_t RecordSize(uint8_t data_type) {
  switch (data_type) {
    case 0: return 24;
    case 1: return 14;
    case 2: return 8;
    case 3: return 10;
    default: return 0;
  }
}

const char* PacketFaultName(PacketFault fault) {
  switch (fault) {
    case PacketFault::kNone: return "none";
    case PacketFault::kTooShort: return "too_short";
    case PacketFault::kWrongVersion: return "wrong_version";
    case PacketFault::kTruncated: return "truncated";
    case PacketFault::kLengthMismatch: return "length_mismatch";
    case PacketFault::kUnknownDataType: return "unknown_data_type";
    case PacketFault::kDotNumMismatch: return "dot_num_mismatch";
    case PacketFault::kTimestampOutOfRange: return "timestamp_out_of_range";
  }
  return "unknown";
}

namespace {

// The header fields of a datagram of at least kHeaderSize bytes.
PacketHeader ReadHeader(const uint8_t* p) {
  PacketHeader h;
  h.version = p[kOffVersion];
  h.length = LoadU16(p + kOffLength);
  h.time_interval = LoadU16(p + kOffTimeInterval);
  h.dot_num = LoadU16(p + kOffDotNum);
  h.udp_cnt = LoadU16(p + kOffUdpCnt);
  h.frame_cnt = p[kOffFrameCnt];
  h.data_type = p[kOffDataType];
  h.time_type = p[kOffTimeType];
  h.crc32 = LoadU32(p + kOffCrc32);
  h.timestamp_ns = LoadU64(p + kOffTimestamp);
  return h;
}

// That the header describes a datagram of `size` bytes: version, length,
// data type and record count.
absl::Status CheckHeader(const PacketHeader& h, size_t size, PacketFault* fault) {
  if (h.version != kPacketVersion) {
    return Fail(PacketFault::kWrongVersion, fault,
                absl::StrCat("wrong version ", int{h.version}, " (the Mid-360's is 0)"));
  }
  // The length field counts the whole datagram from `version` (docs/livox-mid360.md §2).
  if (h.length < kHeaderSize) {
    return Fail(PacketFault::kLengthMismatch, fault,
                absl::StrCat("length field ", h.length, " is shorter than the 36-byte header"));
  }
  if (size < h.length) {
    return Fail(PacketFault::kTruncated, fault,
                absl::StrCat("truncated: ", size, " bytes received, the length field says ", h.length));
  }
  if (size > h.length) {
    return Fail(PacketFault::kLengthMismatch, fault,
                absl::StrCat("length field ", h.length, " but the datagram has ", size, " bytes"));
  }
  const size_t record = RecordSize(h.data_type);
  if (record == 0) {
    return Fail(PacketFault::kUnknownDataType, fault, absl::StrCat("unknown data_type ", int{h.data_type}));
  }
  const size_t payload = h.length - kHeaderSize;
  if (size_t{h.dot_num} * record != payload) {
    return Fail(PacketFault::kDotNumMismatch, fault,
                absl::StrCat("dot_num ", h.dot_num, " records of data_type ", int{h.data_type}, " are ",
                             size_t{h.dot_num} * record, " bytes, the payload has ", payload));
  }
  // Refused rather than wrapped into a negative Scan::t_ns.
  if (h.timestamp_ns > kMaxTimestampNs) {
    return Fail(PacketFault::kTimestampOutOfRange, fault,
                absl::StrCat("timestamp ", h.timestamp_ns, " ns is 2^63 ns or more (the largest taken is ",
                             kMaxTimestampNs, ")"));
  }
  return absl::OkStatus();
}

// One point record of data_type 1, 2 or 3.
PacketPoint DecodePoint(uint8_t data_type, const uint8_t* r) {
  PacketPoint q;
  switch (data_type) {
    case 1:  // docs/livox-mid360.md §3.1: i32 mm
      q.x = static_cast<float>(static_cast<int32_t>(LoadU32(r)) / 1000.0);
      q.y = static_cast<float>(static_cast<int32_t>(LoadU32(r + 4)) / 1000.0);
      q.z = static_cast<float>(static_cast<int32_t>(LoadU32(r + 8)) / 1000.0);
      q.reflectivity = r[12];
      q.tag = r[13];
      break;
    case 2:  // docs/livox-mid360.md §3.2: i16 cm
      q.x = static_cast<float>(static_cast<int16_t>(LoadU16(r)) / 100.0);
      q.y = static_cast<float>(static_cast<int16_t>(LoadU16(r + 2)) / 100.0);
      q.z = static_cast<float>(static_cast<int16_t>(LoadU16(r + 4)) / 100.0);
      q.reflectivity = r[6];
      q.tag = r[7];
      break;
    default: {  // 3, docs/livox-mid360.md §3.3, the ROS driver's conversion
      const double range = LoadU32(r) / 1000.0;
      const double theta = LoadU16(r + 4) / 100.0 * kDegToRad;
      const double phi = LoadU16(r + 6) / 100.0 * kDegToRad;
      q.x = static_cast<float>(range * std::sin(theta) * std::cos(phi));
      q.y = static_cast<float>(range * std::sin(theta) * std::sin(phi));
      q.z = static_cast<float>(range * std::cos(theta));
      q.reflectivity = r[8];
      q.tag = r[9];
      break;
    }
  }
  return q;
}

}  // namespace

absl::StatusOr<DecodedPacket> DecodePacket(absl::Span<const uint8_t> datagram, PacketFault* fault) {
  if (fault != nullptr) *fault = PacketFault::kNone;
  const size_t size = datagram.size();
  const uint8_t* p = datagram.data();
  if (size < kHeaderSize) {
    return Fail(PacketFault::kTooShort, fault, absl::StrCat("too short: ", size, " bytes, the header alone is 36"));
  }
  DecodedPacket out;
  out.header = ReadHeader(p);
  const PacketHeader& h = out.header;
  if (absl::Status s = CheckHeader(h, size, fault); !s.ok()) return s;
  // docs/livox-mid360.md §2: crc32 covers timestamp + data, bytes 28 .. length-1.
  out.crc_ok = Crc32(datagram.subspan(kOffTimestamp)) == h.crc32;

  const size_t record = RecordSize(h.data_type);
  const uint8_t* r = p + kHeaderSize;
  if (h.data_type == 0) {
    out.imu.resize(h.dot_num);
    for (ImuSample& s : out.imu) {
      for (int k = 0; k < 3; ++k) s.gyro[k] = LoadF32(r + 4 * k);
      for (int k = 0; k < 3; ++k) s.acc[k] = LoadF32(r + 12 + 4 * k);
      r += record;
    }
    return out;
  }
  out.points.resize(h.dot_num);
  for (PacketPoint& q : out.points) {
    q = DecodePoint(h.data_type, r);
    r += record;
  }
  return out;
}

uint64_t PointTimeNs(const PacketHeader& header, int i) {
  if (header.dot_num == 0 || i <= 0) return header.timestamp_ns;
  const uint64_t span_ns = uint64_t{header.time_interval} * 100;
  return header.timestamp_ns + span_ns * static_cast<uint64_t>(i) / header.dot_num;
}

std::vector<uint8_t> EncodePacket(const PacketHeader& header, absl::Span<const PacketPoint> points,
                                  absl::Span<const ImuSample> imu) {
  const bool is_imu = header.data_type == 0;
  const size_t count = is_imu ? imu.size() : points.size();
  const size_t record = RecordSize(header.data_type);
  std::vector<uint8_t> out(kHeaderSize, 0);
  out.reserve(kHeaderSize + count * record);
  out[kOffVersion] = header.version;
  StoreLe(&out[kOffTimeInterval], header.time_interval, 2);
  StoreLe(&out[kOffDotNum], count, 2);
  StoreLe(&out[kOffUdpCnt], header.udp_cnt, 2);
  out[kOffFrameCnt] = header.frame_cnt;
  out[kOffDataType] = header.data_type;
  out[kOffTimeType] = header.time_type;
  StoreLe(&out[kOffTimestamp], header.timestamp_ns, 8);
  if (is_imu) {
    for (const ImuSample& s : imu) {
      for (float g : s.gyro) AppendF32(out, g);
      for (float a : s.acc) AppendF32(out, a);
    }
  } else {
    for (const PacketPoint& q : points) {
      switch (header.data_type) {
        case 1:
          AppendLe(out, static_cast<uint64_t>(RoundClamp(q.x * 1000.0, 32)), 4);
          AppendLe(out, static_cast<uint64_t>(RoundClamp(q.y * 1000.0, 32)), 4);
          AppendLe(out, static_cast<uint64_t>(RoundClamp(q.z * 1000.0, 32)), 4);
          out.push_back(q.reflectivity);
          out.push_back(q.tag);
          break;
        case 2:
          AppendLe(out, static_cast<uint64_t>(RoundClamp(q.x * 100.0, 16)), 2);
          AppendLe(out, static_cast<uint64_t>(RoundClamp(q.y * 100.0, 16)), 2);
          AppendLe(out, static_cast<uint64_t>(RoundClamp(q.z * 100.0, 16)), 2);
          out.push_back(q.reflectivity);
          out.push_back(q.tag);
          break;
        case 3: {
          const double x = q.x, y = q.y, z = q.z;
          const double range = std::sqrt(x * x + y * y + z * z);
          const double theta = range > 0 ? std::acos(z / range) / kDegToRad : 0.0;
          double phi = std::atan2(y, x) / kDegToRad;
          if (phi < 0) phi += 360.0;
          AppendLe(out, static_cast<uint64_t>(std::llround(range * 1000.0)), 4);
          AppendLe(out, static_cast<uint64_t>(std::llround(theta * 100.0)), 2);
          AppendLe(out, static_cast<uint64_t>(std::llround(phi * 100.0)) % 36000, 2);
          out.push_back(q.reflectivity);
          out.push_back(q.tag);
          break;
        }
        default:
          break;  // an unknown type: a header with no records (tests)
      }
    }
  }
  StoreLe(&out[kOffLength], out.size(), 2);
  StoreLe(&out[kOffCrc32], Crc32(absl::MakeConstSpan(out).subspan(kOffTimestamp)), 4);
  return out;
}

}  // namespace uavtrack::livox
