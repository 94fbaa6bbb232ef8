#include "lib/sim/pose_noise.h"

#include <cmath>

#include <Eigen/Geometry>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/string_view.h"
#include "lib/sim/portable_random.h"

namespace uavtrack::sim {
namespace {

constexpr double kBiasWeight[3] = {0.5, 0.3, 0.2};  // sum 1: the bias stays within its bound
constexpr double kMinBiasPeriodS = 20.0;
constexpr double kMaxBiasPeriodS = 200.0;

absl::Status CheckNonNegative(absl::string_view name, double value) {
  if (value >= 0.0 && std::isfinite(value)) return absl::OkStatus();
  return absl::InvalidArgumentError(absl::StrCat("pose noise ", name, " = ", value, ": must be finite and >= 0"));
}

// The rotation by rotation vector v.
Eigen::Quaterniond Rotation(const Eigen::Vector3d& v) {
  const double angle = v.norm();
  if (angle == 0.0) return Eigen::Quaterniond::Identity();
  return Eigen::Quaterniond(Eigen::AngleAxisd(angle, v / angle));
}

}  // namespace

absl::StatusOr<PoseNoise> PoseNoise::Create(const PoseNoiseOptions& options, uint64_t seed) {
  for (const auto& [name, value] : {std::pair<absl::string_view, double>{"position_sigma_m", options.position_sigma_m},
                                    {"angle_sigma_rad", options.angle_sigma_rad},
                                    {"position_bias_m", options.position_bias_m},
                                    {"angle_bias_rad", options.angle_bias_rad}}) {
    if (absl::Status status = CheckNonNegative(name, value); !status.ok()) return status;
  }
  std::mt19937_64 rng(DeriveSeed(seed, kPoseBiasStream));
  std::array<Sinusoids, 6> bias;
  for (Sinusoids& axis : bias) {
    for (int k = 0; k < 3; ++k) {
      axis.period_s[k] = Uniform(rng, kMinBiasPeriodS, kMaxBiasPeriodS);
      axis.phase_rad[k] = Uniform(rng, 0.0, 2.0 * M_PI);
    }
  }
  return PoseNoise(options, bias, DeriveSeed(seed, kPoseWhiteNoiseStream));
}

std::pair<Eigen::Vector3d, Eigen::Vector3d> PoseNoise::BiasAt(double t_s) const {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector3d angle = Eigen::Vector3d::Zero();
  for (int axis = 0; axis < 6; ++axis) {
    double sum = 0.0;
    for (int k = 0; k < 3; ++k) {
      sum += kBiasWeight[k] * std::sin(2.0 * M_PI * t_s / bias_[axis].period_s[k] + bias_[axis].phase_rad[k]);
    }
    if (axis < 3) {
      position[axis] = options_.position_bias_m * sum;
    } else {
      angle[axis - 3] = options_.angle_bias_rad * sum;
    }
  }
  return {position, angle};
}

Pose PoseNoise::Apply(const Pose& true_pose, double t_s) {
  auto [position_error, angle_error] = BiasAt(t_s);
  if (options_.position_sigma_m > 0.0) {
    for (int axis = 0; axis < 3; ++axis) position_error[axis] += options_.position_sigma_m * StandardNormal(rng_);
  }
  if (options_.angle_sigma_rad > 0.0) {
    for (int axis = 0; axis < 3; ++axis) angle_error[axis] += options_.angle_sigma_rad * StandardNormal(rng_);
  }
  Pose reported;
  reported.position = true_pose.position + position_error;
  reported.orientation = (Rotation(angle_error) * true_pose.orientation).normalized();
  return reported;
}

}  // namespace uavtrack::sim
