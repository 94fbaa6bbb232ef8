// Mid-360 point packets built from the spec (lib/livox EncodePacket) the way
// the sensor sends them, for the livox and bridge tests: 96 points a packet,
// packets 480 us apart, time_interval 4750 (the third-party measurements of
// docs/livox-mid360.md §4).
#ifndef UAVTRACK_TESTS_LIVOX_PACKET_BUILDER_H_
#define UAVTRACK_TESTS_LIVOX_PACKET_BUILDER_H_

#include <algorithm>
#include <cmath>
#include <string>
#include <cstdint>
#include <vector>

#include "lib/core/scan.h"
#include "lib/livox/packet.h"

namespace uavtrack::livox::testing {

inline constexpr int64_t kPacketStepNs = 480'000;
inline constexpr uint16_t kTimeInterval = 4750;

// A reflectivity byte of a float intensity (clamped: the cast alone is
// undefined out of range).
inline uint8_t Reflectivity(float v) {
  return static_cast<uint8_t>(std::clamp(std::lround(v), 0L, 255L));
}

// Points of `scan` in packets of data type 1 (mm), the first at t0_ns.
// The last packet may hold fewer than 96 points.
inline std::vector<std::vector<uint8_t>> PacketsOf(const std::vector<LidarPoint>& points, int64_t t0_ns,
                                                   uint8_t data_type = 1, uint16_t* udp_cnt = nullptr) {
  std::vector<std::vector<uint8_t>> packets;
  uint16_t counter = udp_cnt != nullptr ? *udp_cnt : 0;
  for (size_t i = 0, k = 0; i < points.size(); i += kPointsPerPacket, ++k) {
    std::vector<PacketPoint> chunk;
    for (size_t j = i; j < points.size() && j < i + kPointsPerPacket; ++j) {
      chunk.push_back(PacketPoint{points[j].x, points[j].y, points[j].z,
                                  Reflectivity(points[j].intensity), 0});
    }
    PacketHeader h;
    h.data_type = data_type;
    h.time_interval = kTimeInterval;
    h.udp_cnt = counter++;
    h.timestamp_ns = static_cast<uint64_t>(t0_ns + static_cast<int64_t>(k) * kPacketStepNs);
    packets.push_back(EncodePacket(h, chunk));
  }
  if (udp_cnt != nullptr) *udp_cnt = counter;
  return packets;
}

// What the decoder makes of a metre value sent as type 1 (integer mm).
inline float AsMillimetres(float metres) {
  return static_cast<float>(std::llround(metres * 1000.0) / 1000.0);
}

// The scan the bridge should assemble from PacketsOf(points, t0): points
// rounded to mm, zero points left out, time offsets from the window start.
inline Scan ExpectedScan(const std::vector<LidarPoint>& points, int64_t t0_ns, int64_t window_ns,
                         const std::string& sensor_id) {
  Scan scan;
  scan.t_ns = window_ns;
  scan.sensor_id = sensor_id;
  for (size_t i = 0; i < points.size(); ++i) {
    const LidarPoint q{AsMillimetres(points[i].x), AsMillimetres(points[i].y), AsMillimetres(points[i].z),
                       static_cast<float>(Reflectivity(points[i].intensity))};
    if (q.x == 0 && q.y == 0 && q.z == 0) continue;
    scan.points.push_back(q);
    const int64_t k = static_cast<int64_t>(i / kPointsPerPacket);
    const int64_t in_packet = static_cast<int64_t>(i % kPointsPerPacket);
    const int64_t dots = std::min<int64_t>(kPointsPerPacket, static_cast<int64_t>(points.size()) - k * kPointsPerPacket);
    scan.time_offset_ns.push_back(static_cast<uint32_t>(t0_ns + k * kPacketStepNs +
                                                        int64_t{kTimeInterval} * 100 * in_packet / dots - window_ns));
  }
  return scan;
}

}  // namespace uavtrack::livox::testing

#endif  // UAVTRACK_TESTS_LIVOX_PACKET_BUILDER_H_
