// One LiDAR frame as the sensor delivers it: points in the sensor frame L.
#ifndef UAVTRACK_CORE_SCAN_H_
#define UAVTRACK_CORE_SCAN_H_

#include <cstdint>
#include <string>
#include <vector>

namespace uavtrack {

// A return in the sensor frame L, metres. Intensity is the sensor's
// reflectivity value (0-255 on a Mid-360); the detector does not use it.
struct LidarPoint {
  float x = 0.0f;
  float y = 0.0f;
  float z = 0.0f;
  float intensity = 0.0f;
};

struct Scan {
  // Reference time of the frame, nanoseconds; the ego pose is taken at it.
  int64_t t_ns = 0;
  // Which sensor produced the frame (a session may fuse several observers).
  std::string sensor_id;
  std::vector<LidarPoint> points;
  // Either empty or one entry per point: the point's time after t_ns. A
  // Mid-360 frame spans 100 ms, so the offsets are below 1e8 ns.
  std::vector<uint32_t> time_offset_ns;
};

}  // namespace uavtrack

#endif  // UAVTRACK_CORE_SCAN_H_
