#include "lib/sim/pose_noise.h"

#include <cmath>
#include <vector>

#include <Eigen/Geometry>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "lib/sim/scenario.h"
#include "tests/testing/status_matchers.h"

namespace uavtrack::sim {
namespace {

using testing_util::StatusIs;

constexpr int kScans = 2000;

Pose Somewhere() {
  Pose pose;
  pose.position = Eigen::Vector3d(3.0, -2.0, 12.0);
  pose.orientation = Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX());
  return pose;
}

// The error of each reported pose: position, and the rotation vector that
// takes the true orientation to the reported one (in G).
struct Errors {
  std::vector<Eigen::Vector3d> position;
  std::vector<Eigen::Vector3d> angle;
};

Errors Measure(const PoseNoiseOptions& options, uint64_t seed) {
  PoseNoise noise = *PoseNoise::Create(options, seed);
  const Pose truth = Somewhere();
  Errors errors;
  for (int k = 0; k < kScans; ++k) {
    const Pose reported = noise.Apply(truth, 0.1 * k);
    errors.position.push_back(reported.position - truth.position);
    const Eigen::AngleAxisd turn(reported.orientation * truth.orientation.conjugate());
    errors.angle.push_back(turn.angle() * turn.axis());
  }
  return errors;
}

void ExpectWhite(const std::vector<Eigen::Vector3d>& errors, double sigma) {
  for (int axis = 0; axis < 3; ++axis) {
    double sum = 0.0, sum2 = 0.0;
    for (const Eigen::Vector3d& e : errors) {
      sum += e[axis];
      sum2 += e[axis] * e[axis];
    }
    const double mean = sum / kScans;
    const double std = std::sqrt(sum2 / kScans - mean * mean);
    EXPECT_NEAR(mean, 0.0, 4.0 * sigma / std::sqrt(kScans)) << "axis " << axis;
    // The sample sigma of 2000 normals is within 6 % of sigma at 4 sigma.
    EXPECT_NEAR(std, sigma, 0.065 * sigma) << "axis " << axis;
    // Fresh every scan: successive errors uncorrelated.
    double lag = 0.0;
    for (int k = 1; k < kScans; ++k) lag += errors[k][axis] * errors[k - 1][axis];
    EXPECT_NEAR(lag / (kScans - 1) / (sigma * sigma), 0.0, 0.1) << "axis " << axis;
  }
}

TEST(PoseNoiseTest, WhiteNoiseHasItsSigmaAndNoMean) {
  PoseNoiseOptions options;
  options.position_sigma_m = 0.02;
  options.angle_sigma_rad = 0.002;
  const Errors errors = Measure(options, 4);
  ExpectWhite(errors.position, 0.02);
  ExpectWhite(errors.angle, 0.002);
}

TEST(PoseNoiseTest, TheBiasIsBoundedSlowAndNotConstant) {
  PoseNoiseOptions options;
  options.position_bias_m = 0.05;
  options.angle_bias_rad = 0.0035;
  const Errors errors = Measure(options, 9);
  const PoseNoise noise = *PoseNoise::Create(options, 9);
  for (int axis = 0; axis < 3; ++axis) {
    double lo = 1e9, hi = -1e9, step = 0.0;
    for (int k = 0; k < kScans; ++k) {
      const double e = errors.position[k][axis];
      EXPECT_LE(std::abs(e), 0.05 + 1e-12);
      EXPECT_LE(std::abs(errors.angle[k][axis]), 0.0035 + 1e-9);
      EXPECT_NEAR(e, noise.BiasAt(0.1 * k).first[axis], 1e-12);
      lo = std::min(lo, e);
      hi = std::max(hi, e);
      if (k > 0) step = std::max(step, std::abs(e - errors.position[k - 1][axis]));
    }
    // Periods of 20 s or more: per scan it moves at most 2 pi 0.1 / 20 of
    // its bound; over 200 s it wanders over a good part of it.
    EXPECT_LE(step, 0.05 * 2.0 * M_PI * 0.1 / 20.0 + 1e-12);
    EXPECT_GT(hi - lo, 0.02) << "axis " << axis;
  }
}

TEST(PoseNoiseTest, SeededAndRejectsBadOptions) {
  PoseNoiseOptions options;
  options.position_sigma_m = 0.01;
  options.angle_bias_rad = 0.001;
  const Errors a = Measure(options, 5), b = Measure(options, 5), c = Measure(options, 6);
  EXPECT_EQ(a.position, b.position);
  EXPECT_EQ(a.angle, b.angle);
  EXPECT_NE(a.position, c.position);
  EXPECT_FALSE(PoseNoiseOptions{}.enabled());
  EXPECT_TRUE(options.enabled());
  options.angle_sigma_rad = -1.0;
  EXPECT_THAT(PoseNoise::Create(options, 1), StatusIs(absl::StatusCode::kInvalidArgument, "angle_sigma_rad"));
  options.angle_sigma_rad = NAN;
  EXPECT_THAT(PoseNoise::Create(options, 1), StatusIs(absl::StatusCode::kInvalidArgument, "angle_sigma_rad"));
}

// In a scenario the log gets the noisy pose and the scan stays the one
// rendered from the true pose: the points are those of the same scenario
// without pose noise.
TEST(PoseNoiseTest, AScenarioLogsTheNoisyPoseAndRendersFromTheTrueOne) {
  ScenarioSpec spec;
  spec.name = "noisy";
  spec.num_scans = 150;
  spec.observer = SwayingFlight(FixedPath({0, 0, 12}));
  spec.mount = InvertedUnderBody();
  spec.scenery = {Ground(), Building({10, 0}, {2, 5}, 8)};
  spec.targets = {ScenarioTarget{1, 1.0, 0.0, CirclePath({0, 8, 8}, 3.0, 20.0)}};
  ScenarioSpec noisy = spec;
  noisy.pose_noise.position_sigma_m = 0.03;
  noisy.pose_noise.angle_sigma_rad = 0.2 * M_PI / 180;
  noisy.pose_noise.position_bias_m = 0.05;
  Scenario clean_run = *Scenario::Create(spec, 2);
  Scenario noisy_run = *Scenario::Create(noisy, 2);
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  double sum2 = 0.0;
  for (int k = 0; k < spec.num_scans; ++k) {
    const SimFrame clean = *clean_run.Next();
    const SimFrame frame = *noisy_run.Next();
    EXPECT_EQ(clean.sensor_pose.position, clean.true_sensor_pose.position);
    EXPECT_EQ(frame.true_sensor_pose.position, clean.true_sensor_pose.position);
    ASSERT_EQ(frame.scan.points.size(), clean.scan.points.size());
    for (size_t i = 0; i < frame.scan.points.size(); i += 97) ASSERT_EQ(frame.scan.points[i].z, clean.scan.points[i].z);
    EXPECT_EQ(frame.returns_per_target, clean.returns_per_target);
    EXPECT_EQ(frame.truth[0].position, clean.truth[0].position);
    const Eigen::Vector3d error = frame.sensor_pose.position - frame.true_sensor_pose.position;
    sum += error;
    sum2 += error.squaredNorm();
    EXPECT_LT(error.norm(), 0.05 * std::sqrt(3.0) + 5 * 0.03 * std::sqrt(3.0));
  }
  // Per axis: white 3 cm and a bias within 5 cm.
  const double rms = std::sqrt(sum2 / spec.num_scans / 3);
  EXPECT_GT(rms, 0.03 * 0.9);
  EXPECT_LT(rms, std::sqrt(0.03 * 0.03 + 0.05 * 0.05) * 1.1);
  EXPECT_LT((sum / spec.num_scans).cwiseAbs().maxCoeff(), 0.05 + 4 * 0.03 / std::sqrt(150.0));
}

}  // namespace
}  // namespace uavtrack::sim
