// The ego pose a real flight controller or SLAM system reports is not the
// pose the scan was taken from: it jitters from one scan to the next (white
// noise) and wanders off slowly (a bias that drifts over tens of seconds).
// A detector that maps the world in G sees static objects move by both. The
// simulator renders every scan from the true pose and writes the noisy one
// to the log (SimFrame::sensor_pose; the true pose is
// SimFrame::true_sensor_pose).
#ifndef UAVTRACK_SIM_POSE_NOISE_H_
#define UAVTRACK_SIM_POSE_NOISE_H_

#include <array>
#include <cstdint>
#include <random>
#include <utility>

#include "absl/status/statusor.h"
#include "lib/core/pose.h"

namespace uavtrack::sim {

struct PoseNoiseOptions {
  // White noise, fresh every scan: Gaussian, this sigma per axis (x, y, z
  // of the position; rotation vector about G's x, y, z).
  double position_sigma_m = 0.0;
  double angle_sigma_rad = 0.0;
  // The slow bias, per axis, never larger than this: a sum of three
  // sinusoids with periods of 20-200 s and weights 0.5, 0.3, 0.2, periods
  // and phases drawn from the seed.
  double position_bias_m = 0.0;
  double angle_bias_rad = 0.0;

  bool enabled() const {
    return position_sigma_m > 0.0 || angle_sigma_rad > 0.0 || position_bias_m > 0.0 || angle_bias_rad > 0.0;
  }
};

class PoseNoise {
 public:
  // InvalidArgument naming the option unless every one is finite and >= 0.
  // Everything is drawn from `seed` with portable_random.h's mappings: the
  // same seed gives the same noise with every standard library.
  static absl::StatusOr<PoseNoise> Create(const PoseNoiseOptions& options, uint64_t seed);

  const PoseNoiseOptions& options() const { return options_; }

  // The reported pose for the true pose at t_s: translated by the position
  // error, turned by the rotation-vector error (in G, applied on the left).
  // Draws one scan's white noise (three normal variates per sigma above 0):
  // call once per scan, in order.
  Pose Apply(const Pose& true_pose, double t_s);

  // The bias alone at t_s: position (metres) and rotation vector (radians).
  std::pair<Eigen::Vector3d, Eigen::Vector3d> BiasAt(double t_s) const;

 private:
  struct Sinusoids {  // per axis of the six
    std::array<double, 3> period_s;
    std::array<double, 3> phase_rad;
  };
  PoseNoise(PoseNoiseOptions options, std::array<Sinusoids, 6> bias, uint64_t white_seed)
      : options_(options), bias_(bias), rng_(white_seed) {}

  PoseNoiseOptions options_;
  std::array<Sinusoids, 6> bias_;
  std::mt19937_64 rng_;  // the white noise
};

}  // namespace uavtrack::sim

#endif  // UAVTRACK_SIM_POSE_NOISE_H_
