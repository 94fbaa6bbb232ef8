// One UDP datagram of a Livox Mid-360's data protocol (point cloud or IMU),
// decoded and, for tests and recordings, encoded. The layout is the one in
// docs/livox-mid360.md (cited below by section): a 36-byte little-endian
// header (docs/livox-mid360.md §2), then `dot_num` records of the header's
// `data_type` (docs/livox-mid360.md §3).
#ifndef UAVTRACK_LIVOX_PACKET_H_
#define UAVTRACK_LIVOX_PACKET_H_

#include <cstddef>
#include <cstdint>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/types/span.h"

namespace uavtrack::livox {

// docs/livox-mid360.md §2: the header is 36 bytes, version 0.
inline constexpr size_t kHeaderSize = 36;
inline constexpr uint8_t kPacketVersion = 0;
// docs/livox-mid360.md §3: 96 samples per point packet (types 1, 2, 3).
inline constexpr int kPointsPerPacket = 96;
// docs/livox-mid360.md §1.1: the sensor sends point clouds from 56300 to host
// port 56301 (the default), IMU from 56400 to 56401; control commands go to
// 56100.
inline constexpr uint16_t kPointCloudHostPort = 56301;
inline constexpr uint16_t kPointCloudSensorPort = 56300;
inline constexpr uint16_t kControlSensorPort = 56100;

// docs/livox-mid360.md §3, enum LivoxLidarPointDataType.
enum class DataType : uint8_t {
  kImu = 0,             // 24 B records
  kCartesianHigh = 1,   // 14 B: i32 x/y/z in mm, reflectivity, tag
  kCartesianLow = 2,    // 8 B: i16 x/y/z in cm, reflectivity, tag
  kSpherical = 3,       // 10 B: u32 depth mm, u16 theta/phi 0.01 deg
};

// Bytes per record of a data type; 0 for a type this decoder does not know
// (including 0x11, double echo, which the Mid-360's protocol does not list;
// docs/livox-mid360.md §3).
size_t RecordSize(uint8_t data_type);

// The header fields, as on the wire (docs/livox-mid360.md §2).
struct PacketHeader {
  uint8_t version = kPacketVersion;
  uint16_t length = 0;         // whole datagram, header included
  uint16_t time_interval = 0;  // last point minus first, units of 0.1 us
  uint16_t dot_num = 0;
  uint16_t udp_cnt = 0;
  uint8_t frame_cnt = 0;       // invalid in non-repetitive scanning
  uint8_t data_type = 1;
  uint8_t time_type = 0;       // 0 since power-on, 1 PTP, 2 GPS (docs/livox-mid360.md §5)
  uint32_t crc32 = 0;          // over bytes 28 .. length-1 (docs/livox-mid360.md §2, §7)
  uint64_t timestamp_ns = 0;   // time of the first point (docs/livox-mid360.md §5)
};

// A return in the sensor frame, metres (converted from the record's mm / cm
// or spherical units).
struct PacketPoint {
  float x = 0.0f;
  float y = 0.0f;
  float z = 0.0f;
  uint8_t reflectivity = 0;
  uint8_t tag = 0;
};

struct ImuSample {
  float gyro[3] = {0, 0, 0};  // rad/s
  float acc[3] = {0, 0, 0};   // g
};

struct DecodedPacket {
  PacketHeader header;
  std::vector<PacketPoint> points;  // types 1, 2, 3
  std::vector<ImuSample> imu;       // type 0
  // Whether the header's crc32 matches the bytes. The frame assembler drops
  // a mismatch unless told to keep it: no source confirms that the firmware
  // fills the field (docs/livox-mid360.md §7, §9.3).
  bool crc_ok = false;
};

// Why a datagram was refused; each kind is counted separately.
enum class PacketFault {
  kNone = 0,
  kTooShort,         // fewer than 36 bytes: no header
  kWrongVersion,     // version byte not 0
  kTruncated,        // fewer bytes than the length field says
  kLengthMismatch,   // more bytes than the length field says, or a length below 36
  kUnknownDataType,  // data_type not 0, 1, 2 or 3
  kDotNumMismatch,   // length - 36 is not dot_num records of data_type
  kTimestampOutOfRange,  // timestamp >= 2^63 ns: past what a signed ns time (Scan::t_ns) holds
};
inline constexpr int kNumPacketFaults = 8;
// The first timestamp refused (docs/livox-mid360.md §5): 2^63 ns is 292
// years, beyond any clock the sensor may use (since power-on, PTP, GPS).
inline constexpr uint64_t kMaxTimestampNs = (uint64_t{1} << 63) - 1;
const char* PacketFaultName(PacketFault fault);

// Decodes one datagram. InvalidArgument naming what is wrong, with *fault
// (when given) set to its kind; kNone on success. Checks, in this order:
// size >= 36, version, length field == datagram size, data_type known,
// dot_num x record size == length - 36, timestamp <= kMaxTimestampNs (the
// message names the timestamp). The CRC is checked but not a reason to
// refuse here (see DecodedPacket::crc_ok).
absl::StatusOr<DecodedPacket> DecodePacket(absl::Span<const uint8_t> datagram, PacketFault* fault = nullptr);

// The time of point i of a packet, ns: the ROS driver's rule
// (docs/livox-mid360.md §5), timestamp + i * (time_interval * 100 / dot_num),
// i.e. evenly spaced with the span divided by dot_num rather than dot_num - 1
// (left open by the sources, docs/livox-mid360.md §9.6; the difference is under
// 5 us per packet). Unsigned, as the wire's timestamp.
uint64_t PointTimeNs(const PacketHeader& header, int i);

// A packet built from the spec, for tests, seeds and recordings. The
// points are given in metres and rounded to the type's unit (mm for type 1,
// cm for type 2, spherical for 3); `imu` is used for type 0. length,
// dot_num and crc32 are computed; the other header fields are taken as
// given.
std::vector<uint8_t> EncodePacket(const PacketHeader& header, absl::Span<const PacketPoint> points,
                                  absl::Span<const ImuSample> imu = {});

}  // namespace uavtrack::livox

#endif  // UAVTRACK_LIVOX_PACKET_H_
