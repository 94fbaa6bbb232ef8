// Measurement-level simulation: what the detector would hand the tracker
// (3D positions in G, missed detections, clutter), without rendering LiDAR
// scans. The tracker's tests and benchmarks use it where the question is
// about association and filtering, not about the detector; the end-to-end
// experiments (lib/experiment) use the full LiDAR simulator instead.
//
// Target paths are analytic (closed-form position and velocity at any time),
// so the truth is exact at every frame time. Everything is deterministic from
// the seed (for a given C++ standard library: the <random> distributions and
// std::shuffle are implementation-defined, so libstdc++ and libc++ differ).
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
// segments in order, then keeps the final velocity. Zero-length segments are
// allowed and have no effect; before t = 0 the path extrapolates at the
// initial velocity.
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
  int64_t target_id = 1;  // nonzero: 0 marks clutter in detection_source
  enum class Kind { kSegments, kWeave } kind = Kind::kSegments;
  SegmentPath segments;
  WeavePath weave;
};

// Exact state of a target at t_s >= 0 (SegmentPath: O(segments) per call).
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
  std::vector<TargetTruth> truth;        // every target in input order, visible
  std::vector<Eigen::Vector3d> truth_velocity;  // parallel to truth
  std::vector<Detection> detections;     // targets' and clutter, shuffled
  // Parallel to detections: the target id it came from, 0 for clutter.
  std::vector<int64_t> detection_source;
};

// `frames` frames every `period_s` starting at t = 0 (t_ns = round(k period 1e9));
// truth and detections are at t = k period exactly. Detections carry t_ns,
// sensor_id "sim", position_global = position_sensor (the sensor at the
// origin, identity pose), point_count 1, extent zero, range = |p|.
// One std::mt19937_64 seeded with `seed` draws, per frame: for each target in
// input order, detected or not and then (if detected) its 3 noise samples;
// then the clutter count and the clutter points; then the shuffle.
// InvalidArgument for frames < 0, period <= 0, a last frame time beyond the
// int64 nanosecond range, P_D outside [0, 1], negative noise or clutter, an
// empty clutter volume with clutter, target id 0 or duplicate target ids, a
// weave period <= 0, a negative segment duration, and any non-finite number.
absl::StatusOr<std::vector<PointFrame>> SimulatePointTargets(
    const std::vector<PointTarget>& targets, const PointSensorModel& sensor, int frames,
    double period_s, uint64_t seed);

// Scenario builders.
// Two targets (ids 1 and 2) weaving in y across the line y = 15 m, 12 m
// above the origin (19.2 m range where they meet):
// y = 15 +- (separation_m / 2) cos(2 pi t / period_s), so that they start at
// their widest and meet every half `period_s`, first at period_s / 4, while
// both drift along +x at `speed_mps`; closest approach 0 m, widest
// `separation_m`.
std::vector<PointTarget> CrossingPair(double separation_m = 6.0, double period_s = 8.0,
                                      double speed_mps = 1.0);
// n targets (ids 1..n) on a square grid `spacing_m` apart, ceil(sqrt(n))
// columns filled row by row, the full grid centred on the origin in x and y,
// 12 m above it, all flying straight at `speed_mps` in one horizontal
// direction drawn from the seed, so that their separation stays spacing_m.
// No targets for n <= 0.
std::vector<PointTarget> SeparatedTargets(int n, double spacing_m, double speed_mps,
                                          uint64_t seed);
// One target (id 1) starting at (10, 10, 12): hover for `hover_s`,
// accelerate at `accel_mps2` along +x for `manoeuvre_s`, then decelerate to
// a stop over the same time and hover, accel_mps2 manoeuvre_s^2 further on.
PointTarget ManoeuvringTarget(double hover_s = 5.0, double manoeuvre_s = 2.0,
                              double accel_mps2 = 4.0);

}  // namespace uavtrack::sim

#endif  // UAVTRACK_SIM_POINT_TARGETS_H_
