// Stage 1 of the detector (Sec. III-B1): keep the returns that could belong to
// a target. Drops ground (below h_min relative to the sensor), far field
// (beyond r_max) and the observer's own airframe (a cylinder around the
// sensor); non-finite points and Livox's (0, 0, 0) "no return" points are
// dropped and counted, never passed on.
#ifndef UAVTRACK_DETECT_ROI_FILTER_H_
#define UAVTRACK_DETECT_ROI_FILTER_H_

#include <cmath>
#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "absl/types/span.h"
#include "lib/core/scan.h"
#include "uavtrack/v1/detector_config.pb.h"

namespace uavtrack::detect {

// Every input point is counted exactly once: kept or under the first rule it
// breaks, in the order listed.
struct RoiCounts {
  int64_t non_finite = 0;    // a NaN or Inf coordinate
  int64_t no_return = 0;     // exactly (0, 0, 0): how Livox reports a miss
  int64_t beyond_range = 0;  // farther than r_max
  int64_t self_return = 0;   // inside the exclusion cylinder
  int64_t below_floor = 0;   // lower than h_min relative to the sensor
  int64_t kept = 0;
};

struct RoiResult {
  std::vector<Eigen::Vector3f> points;  // kept points, sensor frame L
  std::vector<uint32_t> source;         // each kept point's index in the input
  RoiCounts counts;
  // Mean range of the scan's valid returns, r in eq. 2: every finite point
  // not at the origin (a Livox "no return" is reported as a zero point),
  // before any ROI rule.
  double mean_range = 0.0;
};

// Whether a return (sensor frame L) lies inside the self-return exclusion
// cylinder about the sensor's z axis: the observer's own airframe.
inline bool InSelfExclusion(const v1::RoiConfig& config, const Eigen::Vector3d& q) {
  return q.x() * q.x() + q.y() * q.y() < config.r_excl() * config.r_excl() &&
         std::abs(q.z()) < config.excl_half_height();
}

// `sensor_to_global` is the ego pose's rotation; height is measured along the
// global frame's z axis so that an inverted or tilted sensor still drops the
// ground and not the sky.
RoiResult ApplyRoiFilter(const v1::RoiConfig& config,
                         absl::Span<const LidarPoint> points,
                         const Eigen::Quaterniond& sensor_to_global);

}  // namespace uavtrack::detect

#endif  // UAVTRACK_DETECT_ROI_FILTER_H_
