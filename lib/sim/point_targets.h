// Measurement-level simulation: what the detector would hand the tracker
// (3D positions in G, missed detections, clutter), without rendering LiDAR
// scans. The tracker's tests and benchmarks use it where the question is
// about association and filtering, not about the detector; issue-level
// experiments use the full LiDAR simulator instead.
//
// Target paths are analytic (closed-form position and velocity at any time),
// so the truth is exact at every frame time. Everything is deterministic from
// the seed.
#ifndef UAVTRACK_SIM_POINT_TARGETS_H_
#define UAVTRACK_SIM_POINT_TARGETS_H_

#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "absl/status/statusor.h"
#include "lib/core/detection.h"
#include "lib/core/ground_truth.h"

namespace uavtrack::sim {

// One stretch of constant acceleration.
struct AccelerationSegment {
  double duration_s = 0.0;
  Eigen::Vector3d acceleration = Eigen::Vector3d::Zero();
};

// A path that starts at (position, velocity) at t = 0 and follows its
// segments in order, then keeps the final velocity.
struct SegmentPath {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  std::vector<AccelerationSegment> segments;
};

// centre + drift t + amplitude * sin(2 pi t / period + phase), per axis:
// weaving targets whose paths cross repeatedly.
struct WeavePath {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  Eigen::Vector3d drift = Eigen::Vector3d::Zero();  // m/s
  Eigen::Vector3d amplitude = Eigen::Vector3d::Zero();
  double period_s = 10.0;
  Eigen::Vector3d phase = Eigen::Vector3d::Zero();  // radians, per axis
};

struct PointTarget {
  int64_t target_id = 1;
  enum class Kind { kSegments, kWeave } kind = Kind::kSegments;
  SegmentPath segments;
  WeavePath weave;
};

// Exact state of a target at t_s >= 0.
Eigen::Vector3d TargetPosition(const PointTarget& target, double t_s);
Eigen::Vector3d TargetVelocity(const PointTarget& target, double t_s);

struct PointSensorModel {
  double detection_probability = 0.7;  // P_D per target per frame
  double noise_sigma_m = 0.15;         // isotropic Gaussian position noise
  // Clutter: Poisson-distributed count per frame with this mean, uniform in
  // clutter_volume.
  double clutter_per_frame = 0.0;
  Eigen::AlignedBox3d clutter_volume{Eigen::Vector3d(-30, -30, -5), Eigen::Vector3d(30, 30, 15)};
};

struct PointFrame {
  int64_t t_ns = 0;
  std::vector<TargetTruth> truth;        // every target, visible = 1
  std::vector<Eigen::Vector3d> truth_velocity;  // parallel to truth
  std::vector<Detection> detections;     // targets' and clutter, shuffled
  // Parallel to detections: the target id it came from, 0 for clutter.
  std::vector<int64_t> detection_source;
};

// `frames` frames every `period_s` starting at t = 0 (t_ns = round(k period 1e9)).
// Detections carry t_ns, sensor_id "sim", position_global = position_sensor
// (the sensor at the origin, identity pose), point_count 1, range = |p|.
// InvalidArgument for frames < 0, period <= 0, P_D outside [0, 1], negative
// noise or clutter, an empty clutter volume with clutter, duplicate target ids.
absl::StatusOr<std::vector<PointFrame>> SimulatePointTargets(
    const std::vector<PointTarget>& targets, const PointSensorModel& sensor, int frames,
    double period_s, uint64_t seed);

// Scenario builders.
// Two targets at 15 m from the origin, 12 m above it, weaving across each
// other so that their paths cross every half `period_s` while both drift
// along x at `speed_mps`; closest approach 0 m, widest `separation_m`.
std::vector<PointTarget> CrossingPair(double separation_m = 6.0, double period_s = 8.0,
                                      double speed_mps = 1.0);
// n targets on a square grid `spacing_m` apart, 12 m above the origin, all
// flying straight at `speed_mps` in one horizontal direction drawn from the
// seed, so that their separation stays spacing_m.
std::vector<PointTarget> SeparatedTargets(int n, double spacing_m, double speed_mps,
                                          uint64_t seed);
// One target: hover for `hover_s`, accelerate at `accel_mps2` along x for
// `manoeuvre_s`, then decelerate to a stop over the same time and hover.
PointTarget ManoeuvringTarget(double hover_s = 5.0, double manoeuvre_s = 2.0,
                              double accel_mps2 = 4.0);

}  // namespace uavtrack::sim

#endif  // UAVTRACK_SIM_POINT_TARGETS_H_
