#include "lib/sim/point_targets.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <random>
#include <utility>
#include <vector>

#include "absl/container/flat_hash_set.h"
#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "lib/core/status_macros.h"

namespace uavtrack::sim {
namespace {

// Height of the scenario builders' targets above the sensor: a typical
// observer-to-intruder geometry for the sparse-LiDAR use case.
constexpr double kScenarioHeightM = 12.0;

// llround overflows at 2^63 ns; frame times must stay below it.
constexpr double kMaxFrameTimeNs = 9223372036854775808.0;  // 2^63

struct KinematicState {
  Eigen::Vector3d position;
  Eigen::Vector3d velocity;
};

// Integrates the piecewise-constant acceleration in closed form, segment by
// segment: within a segment p += v tau + a tau^2 / 2 and v += a tau exactly,
// so no error accumulates beyond rounding. What is left of t_s after the last
// segment (or all of a negative t_s) is flown at constant velocity.
KinematicState SegmentState(const SegmentPath& path, double t_s) {
  KinematicState state{path.position, path.velocity};
  double remaining_s = t_s;
  for (const AccelerationSegment& segment : path.segments) {
    if (remaining_s <= 0.0) break;
    const double tau = std::min(remaining_s, segment.duration_s);
    state.position += state.velocity * tau + 0.5 * tau * tau * segment.acceleration;
    state.velocity += tau * segment.acceleration;
    remaining_s -= tau;
  }
  state.position += state.velocity * remaining_s;
  return state;
}

double AngularFrequency(const WeavePath& path) { return 2.0 * M_PI / path.period_s; }

Eigen::Vector3d WeavePosition(const WeavePath& path, double t_s) {
  const double omega = AngularFrequency(path);
  Eigen::Vector3d position = path.centre + path.drift * t_s;
  for (int axis = 0; axis < 3; ++axis) {
    position[axis] += path.amplitude[axis] * std::sin(omega * t_s + path.phase[axis]);
  }
  return position;
}

// The exact derivative of WeavePosition.
Eigen::Vector3d WeaveVelocity(const WeavePath& path, double t_s) {
  const double omega = AngularFrequency(path);
  Eigen::Vector3d velocity = path.drift;
  for (int axis = 0; axis < 3; ++axis) {
    velocity[axis] += path.amplitude[axis] * omega * std::cos(omega * t_s + path.phase[axis]);
  }
  return velocity;
}

bool AllFinite(const Eigen::Vector3d& v) { return v.allFinite(); }

absl::Status ValidateTiming(int frames, double period_s) {
  if (frames < 0) {
    return absl::InvalidArgumentError(absl::StrCat("frames = ", frames, ": must be >= 0"));
  }
  if (!std::isfinite(period_s) || period_s <= 0.0) {
    return absl::InvalidArgumentError(
        absl::StrCat("period_s = ", period_s, ": must be finite and > 0"));
  }
  if (frames > 0 && static_cast<double>(frames - 1) * period_s * 1e9 >= kMaxFrameTimeNs) {
    return absl::InvalidArgumentError(absl::StrCat("frames = ", frames, " at period_s = ", period_s,
                                                   ": the last frame time overflows int64 ns"));
  }
  return absl::OkStatus();
}

absl::Status ValidateSensor(const PointSensorModel& sensor) {
  // Written so that NaN fails too.
  if (!(sensor.detection_probability >= 0.0 && sensor.detection_probability <= 1.0)) {
    return absl::InvalidArgumentError(absl::StrCat(
        "detection_probability = ", sensor.detection_probability, ": must be in [0, 1]"));
  }
  if (!std::isfinite(sensor.noise_sigma_m) || sensor.noise_sigma_m < 0.0) {
    return absl::InvalidArgumentError(absl::StrCat(
        "noise_sigma_m = ", sensor.noise_sigma_m, ": must be finite and >= 0"));
  }
  if (!std::isfinite(sensor.clutter_per_frame) || sensor.clutter_per_frame < 0.0) {
    return absl::InvalidArgumentError(absl::StrCat(
        "clutter_per_frame = ", sensor.clutter_per_frame, ": must be finite and >= 0"));
  }
  // The volume only matters when there is clutter to put in it.
  if (sensor.clutter_per_frame > 0.0) {
    const Eigen::AlignedBox3d& box = sensor.clutter_volume;
    if (!AllFinite(box.min()) || !AllFinite(box.max())) {
      return absl::InvalidArgumentError("clutter_volume has a non-finite corner");
    }
    if (box.isEmpty()) {
      return absl::InvalidArgumentError(
          absl::StrCat("clutter_volume is empty (min > max on some axis) with clutter_per_frame = ",
                       sensor.clutter_per_frame));
    }
  }
  return absl::OkStatus();
}

absl::Status ValidateSegmentPath(const SegmentPath& path, int64_t id) {
  if (!AllFinite(path.position) || !AllFinite(path.velocity)) {
    return absl::InvalidArgumentError(
        absl::StrCat("target ", id, ": segments.position/velocity must be finite"));
  }
  for (size_t i = 0; i < path.segments.size(); ++i) {
    const AccelerationSegment& segment = path.segments[i];
    if (!std::isfinite(segment.duration_s) || segment.duration_s < 0.0) {
      return absl::InvalidArgumentError(absl::StrCat("target ", id, ": segments[", i,
                                                     "].duration_s = ", segment.duration_s,
                                                     ": must be finite and >= 0"));
    }
    if (!AllFinite(segment.acceleration)) {
      return absl::InvalidArgumentError(
          absl::StrCat("target ", id, ": segments[", i, "].acceleration must be finite"));
    }
  }
  return absl::OkStatus();
}

absl::Status ValidateWeavePath(const WeavePath& path, int64_t id) {
  if (!std::isfinite(path.period_s) || path.period_s <= 0.0) {
    return absl::InvalidArgumentError(absl::StrCat(
        "target ", id, ": weave.period_s = ", path.period_s, ": must be finite and > 0"));
  }
  if (!AllFinite(path.centre) || !AllFinite(path.drift) || !AllFinite(path.amplitude) ||
      !AllFinite(path.phase)) {
    return absl::InvalidArgumentError(absl::StrCat(
        "target ", id, ": weave.centre/drift/amplitude/phase must be finite"));
  }
  return absl::OkStatus();
}

absl::Status ValidateTargets(const std::vector<PointTarget>& targets) {
  absl::flat_hash_set<int64_t> ids;
  for (const PointTarget& target : targets) {
    if (target.target_id == 0) {
      return absl::InvalidArgumentError("target_id = 0 is reserved for clutter");
    }
    if (!ids.insert(target.target_id).second) {
      return absl::InvalidArgumentError(
          absl::StrCat("duplicate target_id = ", target.target_id));
    }
    if (target.kind == PointTarget::Kind::kSegments) {
      UAVTRACK_RETURN_IF_ERROR(ValidateSegmentPath(target.segments, target.target_id));
    } else {
      UAVTRACK_RETURN_IF_ERROR(ValidateWeavePath(target.weave, target.target_id));
    }
  }
  return absl::OkStatus();
}

// The random draws of one simulation, in one place so that their order is
// visible. Each vector component is drawn in its own statement: the order in
// which function arguments are evaluated is unspecified.
class MeasurementNoise {
 public:
  MeasurementNoise(const PointSensorModel& sensor, uint64_t seed)
      : sensor_(sensor), rng_(seed), detected_(sensor.detection_probability) {}

  bool Detected() { return detected_(rng_); }

  // Standard normals scaled by sigma: sigma = 0 is exact (normal_distribution
  // itself requires sigma > 0).
  Eigen::Vector3d PositionNoise() {
    Eigen::Vector3d noise;
    for (int axis = 0; axis < 3; ++axis) noise[axis] = sensor_.noise_sigma_m * normal_(rng_);
    return noise;
  }

  // poisson_distribution requires a positive mean; a zero mean draws nothing.
  int ClutterCount() {
    if (sensor_.clutter_per_frame <= 0.0) return 0;
    std::poisson_distribution<int> count(sensor_.clutter_per_frame);
    return count(rng_);
  }

  Eigen::Vector3d ClutterPoint() {
    const Eigen::AlignedBox3d& box = sensor_.clutter_volume;
    Eigen::Vector3d point;
    for (int axis = 0; axis < 3; ++axis) {
      point[axis] = box.min()[axis] + (box.max()[axis] - box.min()[axis]) * unit_(rng_);
    }
    return point;
  }

  template <typename T>
  void Shuffle(std::vector<T>& items) {
    std::shuffle(items.begin(), items.end(), rng_);
  }

 private:
  const PointSensorModel& sensor_;
  std::mt19937_64 rng_;
  std::bernoulli_distribution detected_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  std::uniform_real_distribution<double> unit_{0.0, 1.0};
};

Detection MakeDetection(int64_t t_ns, const Eigen::Vector3d& position) {
  Detection detection;
  detection.t_ns = t_ns;
  detection.sensor_id = "sim";
  detection.position_sensor = position;
  detection.position_global = position;
  detection.point_count = 1;
  detection.extent = Eigen::Vector3d::Zero();
  detection.range = position.norm();
  return detection;
}

PointFrame SimulateFrame(const std::vector<PointTarget>& targets, int64_t t_ns, double t_s,
                         MeasurementNoise& noise) {
  PointFrame frame;
  frame.t_ns = t_ns;
  // (position, source id) before the shuffle.
  std::vector<std::pair<Eigen::Vector3d, int64_t>> measured;
  for (const PointTarget& target : targets) {
    const Eigen::Vector3d position = TargetPosition(target, t_s);
    frame.truth.push_back(TargetTruth{t_ns, target.target_id, position, /*visible=*/true});
    frame.truth_velocity.push_back(TargetVelocity(target, t_s));
    if (noise.Detected()) measured.emplace_back(position + noise.PositionNoise(), target.target_id);
  }
  const int clutter = noise.ClutterCount();
  for (int i = 0; i < clutter; ++i) measured.emplace_back(noise.ClutterPoint(), 0);
  // A tracker must not be able to tell targets from clutter by their order.
  noise.Shuffle(measured);

  frame.detections.reserve(measured.size());
  frame.detection_source.reserve(measured.size());
  for (const auto& [position, source] : measured) {
    frame.detections.push_back(MakeDetection(t_ns, position));
    frame.detection_source.push_back(source);
  }
  return frame;
}

PointTarget ConstantVelocityTarget(int64_t id, const Eigen::Vector3d& position,
                                   const Eigen::Vector3d& velocity) {
  PointTarget target;
  target.target_id = id;
  target.kind = PointTarget::Kind::kSegments;
  target.segments.position = position;
  target.segments.velocity = velocity;
  return target;
}

}  // namespace

Eigen::Vector3d TargetPosition(const PointTarget& target, double t_s) {
  if (target.kind == PointTarget::Kind::kWeave) return WeavePosition(target.weave, t_s);
  return SegmentState(target.segments, t_s).position;
}

Eigen::Vector3d TargetVelocity(const PointTarget& target, double t_s) {
  if (target.kind == PointTarget::Kind::kWeave) return WeaveVelocity(target.weave, t_s);
  return SegmentState(target.segments, t_s).velocity;
}

absl::StatusOr<std::vector<PointFrame>> SimulatePointTargets(
    const std::vector<PointTarget>& targets, const PointSensorModel& sensor, int frames,
    double period_s, uint64_t seed) {
  UAVTRACK_RETURN_IF_ERROR(ValidateTiming(frames, period_s));
  UAVTRACK_RETURN_IF_ERROR(ValidateSensor(sensor));
  UAVTRACK_RETURN_IF_ERROR(ValidateTargets(targets));

  MeasurementNoise noise(sensor, seed);
  std::vector<PointFrame> out;
  out.reserve(static_cast<size_t>(frames));
  for (int k = 0; k < frames; ++k) {
    const double t_s = k * period_s;
    out.push_back(SimulateFrame(targets, std::llround(t_s * 1e9), t_s, noise));
  }
  return out;
}

std::vector<PointTarget> CrossingPair(double separation_m, double period_s, double speed_mps) {
  std::vector<PointTarget> pair;
  // Opposite amplitudes rather than a phase of pi: sin(x + pi) is not exactly
  // -sin(x) in floating point, and the crossings should be exact.
  for (const double sign : {1.0, -1.0}) {
    PointTarget target;
    target.target_id = static_cast<int64_t>(pair.size()) + 1;
    target.kind = PointTarget::Kind::kWeave;
    target.weave.centre = Eigen::Vector3d(0.0, 15.0, kScenarioHeightM);
    target.weave.drift = Eigen::Vector3d(speed_mps, 0.0, 0.0);
    target.weave.amplitude = Eigen::Vector3d(0.0, sign * separation_m / 2.0, 0.0);
    target.weave.period_s = period_s;
    // A quarter-period phase: the pair starts at its widest, so that each
    // target's first detections are unambiguous, and first meets at T/4.
    target.weave.phase = Eigen::Vector3d(0.0, M_PI / 2.0, 0.0);
    pair.push_back(std::move(target));
  }
  return pair;
}

std::vector<PointTarget> SeparatedTargets(int n, double spacing_m, double speed_mps,
                                          uint64_t seed) {
  std::vector<PointTarget> targets;
  if (n <= 0) return targets;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> heading(0.0, 2.0 * M_PI);
  const double heading_rad = heading(rng);
  const Eigen::Vector3d velocity =
      speed_mps * Eigen::Vector3d(std::cos(heading_rad), std::sin(heading_rad), 0.0);

  const int columns = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(n))));
  const int rows = (n + columns - 1) / columns;
  // Offsets that put the centre of the full columns x rows grid on the origin.
  const double x0 = -0.5 * (columns - 1) * spacing_m;
  const double y0 = -0.5 * (rows - 1) * spacing_m;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d position(x0 + (i % columns) * spacing_m,
                                   y0 + (i / columns) * spacing_m, kScenarioHeightM);
    targets.push_back(ConstantVelocityTarget(i + 1, position, velocity));
  }
  return targets;
}

PointTarget ManoeuvringTarget(double hover_s, double manoeuvre_s, double accel_mps2) {
  PointTarget target = ConstantVelocityTarget(1, Eigen::Vector3d(10.0, 10.0, kScenarioHeightM),
                                              Eigen::Vector3d::Zero());
  const Eigen::Vector3d accel(accel_mps2, 0.0, 0.0);
  target.segments.segments = {
      {hover_s, Eigen::Vector3d::Zero()},
      {manoeuvre_s, accel},
      {manoeuvre_s, -accel},
  };
  return target;
}

}  // namespace uavtrack::sim
