#include "lib/sim/point_targets.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "absl/status/status.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/testing/eigen_expect.h"
#include "tests/testing/status_matchers.h"

namespace uavtrack::sim {
namespace {

using testing_util::IsOk;
using testing_util::StatusIs;
using testing_util::ExpectVectorNear;

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

PointTarget SegmentTarget(int64_t id, const SegmentPath& path) {
  PointTarget target;
  target.target_id = id;
  target.kind = PointTarget::Kind::kSegments;
  target.segments = path;
  return target;
}

PointTarget StillTarget(int64_t id, const Eigen::Vector3d& position) {
  SegmentPath path;
  path.position = position;
  return SegmentTarget(id, path);
}

PointTarget WeaveTarget(int64_t id, const WeavePath& path) {
  PointTarget target;
  target.target_id = id;
  target.kind = PointTarget::Kind::kWeave;
  target.weave = path;
  return target;
}

// Starts at (1, 2, 3) with v = (1, 0, 0); a = (1, 0, 0) for 2 s, a zero-length
// segment, a = (0, -2, 0) for 1 s, then constant velocity.
SegmentPath TwoSegmentPath() {
  SegmentPath path;
  path.position = Eigen::Vector3d(1.0, 2.0, 3.0);
  path.velocity = Eigen::Vector3d(1.0, 0.0, 0.0);
  path.segments = {{2.0, Eigen::Vector3d(1.0, 0.0, 0.0)},
                   {0.0, Eigen::Vector3d(0.0, 0.0, 100.0)},
                   {1.0, Eigen::Vector3d(0.0, -2.0, 0.0)}};
  return path;
}

PointSensorModel Sensor(double p_d, double sigma, double clutter) {
  PointSensorModel sensor;
  sensor.detection_probability = p_d;
  sensor.noise_sigma_m = sigma;
  sensor.clutter_per_frame = clutter;
  return sensor;
}

// --- Paths -----------------------------------------------------------------

TEST(SegmentPathTest, MatchesClosedFormAtBoundariesAndInside) {
  const PointTarget target = SegmentTarget(1, TwoSegmentPath());
  struct Expected {
    double t;
    Eigen::Vector3d position;
    Eigen::Vector3d velocity;
  };
  const std::vector<Expected> expected = {
      // Start.
      {0.0, {1.0, 2.0, 3.0}, {1.0, 0.0, 0.0}},
      // First segment: x = 1 + t + t^2 / 2, vx = 1 + t.
      {1.0, {2.5, 2.0, 3.0}, {2.0, 0.0, 0.0}},
      {2.0, {5.0, 2.0, 3.0}, {3.0, 0.0, 0.0}},
      // Second segment from (5, 2, 3), v = (3, 0, 0): x = 5 + 3 tau,
      // y = 2 - tau^2, vy = -2 tau (the zero-length segment has no effect).
      {2.5, {6.5, 1.75, 3.0}, {3.0, -1.0, 0.0}},
      {3.0, {8.0, 1.0, 3.0}, {3.0, -2.0, 0.0}},
      // After the last segment: constant velocity (3, -2, 0).
      {5.0, {14.0, -3.0, 3.0}, {3.0, -2.0, 0.0}},
      {13.0, {38.0, -19.0, 3.0}, {3.0, -2.0, 0.0}},
  };
  for (const Expected& e : expected) {
    SCOPED_TRACE(e.t);
    ExpectVectorNear(TargetPosition(target, e.t), e.position, 1e-12);
    ExpectVectorNear(TargetVelocity(target, e.t), e.velocity, 1e-12);
  }
}

TEST(SegmentPathTest, WithoutSegmentsFliesAtConstantVelocity) {
  SegmentPath path;
  path.position = Eigen::Vector3d(-1.0, 4.0, 12.0);
  path.velocity = Eigen::Vector3d(0.5, -1.5, 0.25);
  const PointTarget target = SegmentTarget(3, path);
  for (const double t : {0.0, 0.7, 10.0}) {
    ExpectVectorNear(TargetPosition(target, t), path.position + t * path.velocity, 1e-12);
    ExpectVectorNear(TargetVelocity(target, t), path.velocity, 0.0);
  }
}

TEST(WeavePathTest, VelocityIsTheDerivativeOfPosition) {
  WeavePath path;
  path.centre = Eigen::Vector3d(3.0, -7.0, 12.0);
  path.drift = Eigen::Vector3d(1.0, -0.5, 0.2);
  path.amplitude = Eigen::Vector3d(2.0, 3.0, -0.5);
  path.period_s = 6.0;
  path.phase = Eigen::Vector3d(0.3, -1.1, 2.0);
  const PointTarget target = WeaveTarget(1, path);
  const double h = 1e-5;
  for (double t = 0.0; t < 13.0; t += 0.37) {
    SCOPED_TRACE(t);
    const Eigen::Vector3d difference =
        (TargetPosition(target, t + h) - TargetPosition(target, t - h)) / (2.0 * h);
    ExpectVectorNear(TargetVelocity(target, t), difference, 1e-6);
  }
  // And the position is the documented formula at t = 0.
  ExpectVectorNear(TargetPosition(target, 0.0),
                   path.centre + Eigen::Vector3d(2.0 * std::sin(0.3), 3.0 * std::sin(-1.1),
                                                 -0.5 * std::sin(2.0)),
                   1e-12);
}

// --- SimulatePointTargets ----------------------------------------------------

TEST(SimulatePointTargetsTest, FrameCountAndTimes) {
  auto frames = SimulatePointTargets({StillTarget(1, {5.0, 0.0, 0.0})},
                                     Sensor(1.0, 0.0, 0.0), 25, 0.1, 1);
  ASSERT_THAT(frames, IsOk());
  ASSERT_EQ(frames->size(), 25u);
  for (size_t k = 0; k < frames->size(); ++k) {
    EXPECT_EQ((*frames)[k].t_ns, static_cast<int64_t>(k) * 100'000'000);
  }
  // A period that is not a whole number of nanoseconds rounds to nearest.
  auto thirds = SimulatePointTargets({}, Sensor(1.0, 0.0, 0.0), 3, 1.0 / 3.0, 1);
  ASSERT_THAT(thirds, IsOk());
  ASSERT_EQ(thirds->size(), 3u);
  EXPECT_EQ((*thirds)[0].t_ns, 0);
  EXPECT_EQ((*thirds)[1].t_ns, 333'333'333);
  EXPECT_EQ((*thirds)[2].t_ns, 666'666'667);
  // Zero frames is valid and empty.
  auto none = SimulatePointTargets({}, Sensor(1.0, 0.0, 0.0), 0, 0.1, 1);
  ASSERT_THAT(none, IsOk());
  EXPECT_TRUE(none->empty());
}

TEST(SimulatePointTargetsTest, TruthIsTheExactPathAtEveryFrame) {
  std::vector<PointTarget> targets = CrossingPair();
  targets.push_back(ManoeuvringTarget());
  targets.back().target_id = 7;
  const double period = 0.1;
  auto frames = SimulatePointTargets(targets, Sensor(0.7, 0.15, 1.0), 120, period, 3);
  ASSERT_THAT(frames, IsOk());
  for (size_t k = 0; k < frames->size(); ++k) {
    const PointFrame& frame = (*frames)[k];
    const double t = static_cast<double>(k) * period;
    ASSERT_EQ(frame.truth.size(), targets.size());
    ASSERT_EQ(frame.truth_velocity.size(), targets.size());
    for (size_t i = 0; i < targets.size(); ++i) {
      EXPECT_EQ(frame.truth[i].t_ns, frame.t_ns);
      EXPECT_EQ(frame.truth[i].target_id, targets[i].target_id);
      EXPECT_TRUE(frame.truth[i].visible);
      EXPECT_EQ(frame.truth[i].position, TargetPosition(targets[i], t));
      EXPECT_EQ(frame.truth_velocity[i], TargetVelocity(targets[i], t));
    }
  }
}

TEST(SimulatePointTargetsTest, DetectionsCarryTheDocumentedFields) {
  auto frames = SimulatePointTargets(CrossingPair(), Sensor(0.8, 0.2, 2.0), 200, 0.1, 5);
  ASSERT_THAT(frames, IsOk());
  for (const PointFrame& frame : *frames) {
    ASSERT_EQ(frame.detections.size(), frame.detection_source.size());
    for (const Detection& d : frame.detections) {
      EXPECT_EQ(d.t_ns, frame.t_ns);
      EXPECT_EQ(d.sensor_id, "sim");
      EXPECT_EQ(d.position_global, d.position_sensor);
      EXPECT_EQ(d.point_count, 1);
      EXPECT_EQ(d.extent, Eigen::Vector3d::Zero());
      EXPECT_DOUBLE_EQ(d.range, d.position_sensor.norm());
    }
  }
}

TEST(SimulatePointTargetsTest, DetectionRateMatchesDetectionProbability) {
  const double p_d = 0.7;
  const std::vector<PointTarget> targets = {StillTarget(1, {10.0, 0.0, 12.0}),
                                            StillTarget(2, {0.0, 10.0, 12.0}),
                                            StillTarget(3, {-10.0, 0.0, 12.0})};
  const int num_frames = 4000;
  auto frames = SimulatePointTargets(targets, Sensor(p_d, 0.15, 0.0), num_frames, 0.1, 11);
  ASSERT_THAT(frames, IsOk());
  int detected = 0;
  for (const PointFrame& frame : *frames) {
    detected += static_cast<int>(frame.detections.size());
  }
  const double trials = static_cast<double>(num_frames) * targets.size();
  const double binomial_sigma = std::sqrt(trials * p_d * (1.0 - p_d));
  EXPECT_NEAR(detected, trials * p_d, 4.0 * binomial_sigma);
}

TEST(SimulatePointTargetsTest, NoiseHasTheConfiguredStandardDeviation) {
  const double sigma = 0.15;
  const std::vector<PointTarget> targets = {StillTarget(1, {10.0, 0.0, 12.0}),
                                            StillTarget(2, {0.0, 10.0, 12.0})};
  auto frames = SimulatePointTargets(targets, Sensor(1.0, sigma, 0.0), 2000, 0.1, 13);
  ASSERT_THAT(frames, IsOk());
  double sum = 0.0;
  double sum_sq = 0.0;
  int n = 0;
  for (const PointFrame& frame : *frames) {
    ASSERT_EQ(frame.detections.size(), 2u);
    for (size_t j = 0; j < frame.detections.size(); ++j) {
      const int64_t source = frame.detection_source[j];
      ASSERT_TRUE(source == 1 || source == 2);
      const Eigen::Vector3d error =
          frame.detections[j].position_sensor - frame.truth[source - 1].position;
      for (int axis = 0; axis < 3; ++axis) {
        sum += error[axis];
        sum_sq += error[axis] * error[axis];
        ++n;
      }
    }
  }
  ASSERT_EQ(n, 12000);
  const double mean = sum / n;
  const double std_dev = std::sqrt(sum_sq / n - mean * mean);
  EXPECT_NEAR(mean, 0.0, 4.0 * sigma / std::sqrt(n));
  EXPECT_NEAR(std_dev, sigma, 0.05 * sigma);
}

TEST(SimulatePointTargetsTest, ClutterIsPoissonAndUniformInTheBox) {
  PointSensorModel sensor = Sensor(0.5, 0.15, 3.5);
  sensor.clutter_volume =
      Eigen::AlignedBox3d(Eigen::Vector3d(-20, -10, 0), Eigen::Vector3d(20, 30, 8));
  const int num_frames = 4000;
  auto frames = SimulatePointTargets({StillTarget(4, {50.0, 50.0, 50.0})}, sensor, num_frames,
                                     0.1, 17);
  ASSERT_THAT(frames, IsOk());
  int clutter = 0;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const PointFrame& frame : *frames) {
    for (size_t j = 0; j < frame.detections.size(); ++j) {
      if (frame.detection_source[j] != 0) continue;
      const Eigen::Vector3d& p = frame.detections[j].position_sensor;
      EXPECT_TRUE(sensor.clutter_volume.contains(p)) << p.transpose();
      sum += p;
      ++clutter;
    }
  }
  const double expected = num_frames * sensor.clutter_per_frame;
  // The total of independent Poisson counts is Poisson: variance = mean.
  EXPECT_NEAR(clutter, expected, 4.0 * std::sqrt(expected));
  // Uniform: the mean point is the box centre, within 4 sigma of a mean of
  // uniforms (variance width^2 / 12 each).
  const Eigen::Vector3d mean = sum / clutter;
  const Eigen::Vector3d width = sensor.clutter_volume.sizes();
  for (int axis = 0; axis < 3; ++axis) {
    EXPECT_NEAR(mean[axis], sensor.clutter_volume.center()[axis],
                4.0 * width[axis] / std::sqrt(12.0 * clutter));
  }
}

TEST(SimulatePointTargetsTest, DetectionSourceAccountsForEveryDetection) {
  const std::vector<PointTarget> targets = {StillTarget(5, {10.0, 0.0, 12.0}),
                                            StillTarget(-2, {0.0, 10.0, 12.0})};
  const double sigma = 0.1;
  auto frames = SimulatePointTargets(targets, Sensor(0.6, sigma, 1.5), 1000, 0.1, 19);
  ASSERT_THAT(frames, IsOk());
  int from_5 = 0;
  int from_minus_2 = 0;
  for (const PointFrame& frame : *frames) {
    ASSERT_EQ(frame.detections.size(), frame.detection_source.size());
    const auto count = [&frame](int64_t id) {
      return std::count(frame.detection_source.begin(), frame.detection_source.end(), id);
    };
    const auto per_target = count(5) + count(-2);
    // At most one detection per target, and everything else is clutter.
    EXPECT_LE(count(5), 1);
    EXPECT_LE(count(-2), 1);
    EXPECT_EQ(count(0) + per_target, static_cast<long>(frame.detections.size()));
    from_5 += static_cast<int>(count(5));
    from_minus_2 += static_cast<int>(count(-2));
    // A target's detection lies near its own truth.
    for (size_t j = 0; j < frame.detections.size(); ++j) {
      const int64_t source = frame.detection_source[j];
      if (source == 0) continue;
      const size_t i = source == 5 ? 0 : 1;
      EXPECT_LT((frame.detections[j].position_sensor - frame.truth[i].position).norm(),
                8.0 * sigma);
    }
  }
  // Both targets are seen in about P_D of the frames.
  EXPECT_NEAR(from_5, 600, 4.0 * std::sqrt(1000 * 0.6 * 0.4));
  EXPECT_NEAR(from_minus_2, 600, 4.0 * std::sqrt(1000 * 0.6 * 0.4));
}

TEST(SimulatePointTargetsTest, DetectionsAreShuffledWithinAFrame) {
  const std::vector<PointTarget> targets = {StillTarget(1, {10.0, 0.0, 12.0}),
                                            StillTarget(2, {0.0, 10.0, 12.0})};
  auto frames = SimulatePointTargets(targets, Sensor(1.0, 0.1, 0.0), 400, 0.1, 23);
  ASSERT_THAT(frames, IsOk());
  int target_1_first = 0;
  for (const PointFrame& frame : *frames) {
    ASSERT_EQ(frame.detection_source.size(), 2u);
    target_1_first += frame.detection_source[0] == 1;
  }
  // A fair shuffle of two puts target 1 first in half the frames.
  EXPECT_NEAR(target_1_first, 200, 4.0 * std::sqrt(400 * 0.25));
}

TEST(SimulatePointTargetsTest, DeterministicFromTheSeed) {
  const std::vector<PointTarget> targets = SeparatedTargets(4, 3.0, 2.0, 1);
  const PointSensorModel sensor = Sensor(0.7, 0.15, 2.0);
  auto a = SimulatePointTargets(targets, sensor, 100, 0.1, 42);
  auto b = SimulatePointTargets(targets, sensor, 100, 0.1, 42);
  auto c = SimulatePointTargets(targets, sensor, 100, 0.1, 43);
  ASSERT_THAT(a, IsOk());
  ASSERT_THAT(b, IsOk());
  ASSERT_THAT(c, IsOk());
  bool any_difference = false;
  for (size_t k = 0; k < a->size(); ++k) {
    const PointFrame& fa = (*a)[k];
    const PointFrame& fb = (*b)[k];
    const PointFrame& fc = (*c)[k];
    EXPECT_EQ(fa.t_ns, fb.t_ns);
    EXPECT_EQ(fa.detection_source, fb.detection_source);
    ASSERT_EQ(fa.detections.size(), fb.detections.size());
    for (size_t j = 0; j < fa.detections.size(); ++j) {
      EXPECT_EQ(fa.detections[j].position_sensor, fb.detections[j].position_sensor);
      EXPECT_EQ(fa.detections[j].range, fb.detections[j].range);
    }
    // Truth does not depend on the seed; the measurements do.
    for (size_t i = 0; i < fa.truth.size(); ++i) {
      EXPECT_EQ(fa.truth[i].position, fc.truth[i].position);
    }
    if (fa.detections.size() != fc.detections.size() ||
        fa.detection_source != fc.detection_source) {
      any_difference = true;
    } else {
      for (size_t j = 0; j < fa.detections.size(); ++j) {
        any_difference |= fa.detections[j].position_sensor != fc.detections[j].position_sensor;
      }
    }
  }
  EXPECT_TRUE(any_difference);
}

TEST(SimulatePointTargetsTest, CertainNoiselessDetectionIsTheTruth) {
  std::vector<PointTarget> targets = CrossingPair();
  targets.push_back(ManoeuvringTarget());
  targets.back().target_id = 3;
  auto frames = SimulatePointTargets(targets, Sensor(1.0, 0.0, 0.0), 150, 0.1, 29);
  ASSERT_THAT(frames, IsOk());
  for (const PointFrame& frame : *frames) {
    ASSERT_EQ(frame.detections.size(), targets.size());
    std::vector<int64_t> sources = frame.detection_source;
    std::sort(sources.begin(), sources.end());
    EXPECT_EQ(sources, (std::vector<int64_t>{1, 2, 3}));
    for (size_t j = 0; j < frame.detections.size(); ++j) {
      const int64_t source = frame.detection_source[j];
      EXPECT_EQ(frame.detections[j].position_sensor, frame.truth[source - 1].position);
    }
  }
}

TEST(SimulatePointTargetsTest, ZeroDetectionProbabilityGivesOnlyClutter) {
  auto frames = SimulatePointTargets(CrossingPair(), Sensor(0.0, 0.15, 1.0), 300, 0.1, 31);
  ASSERT_THAT(frames, IsOk());
  for (const PointFrame& frame : *frames) {
    for (const int64_t source : frame.detection_source) EXPECT_EQ(source, 0);
  }
}

TEST(SimulatePointTargetsTest, InvalidInputsAreRejected) {
  const std::vector<PointTarget> ok_targets = CrossingPair();
  const PointSensorModel ok = Sensor(0.7, 0.15, 1.0);
  const auto run = [](const std::vector<PointTarget>& targets, const PointSensorModel& sensor,
                      int frames = 10, double period = 0.1) {
    return SimulatePointTargets(targets, sensor, frames, period, 1);
  };
  ASSERT_THAT(run(ok_targets, ok), IsOk());
  constexpr auto kInvalid = absl::StatusCode::kInvalidArgument;

  EXPECT_THAT(run(ok_targets, ok, -1), StatusIs(kInvalid, "frames"));
  for (const double period : {0.0, -0.1, kNan, std::numeric_limits<double>::infinity()}) {
    EXPECT_THAT(run(ok_targets, ok, 10, period), StatusIs(kInvalid, "period_s"));
  }
  // 1e9 s per frame for 10^10 frames would overflow int64 nanoseconds.
  EXPECT_THAT(run(ok_targets, ok, 2'000'000'000, 1e10), StatusIs(kInvalid, "overflows"));

  for (const double p_d : {-0.1, 1.1, kNan}) {
    PointSensorModel sensor = ok;
    sensor.detection_probability = p_d;
    EXPECT_THAT(run(ok_targets, sensor), StatusIs(kInvalid, "detection_probability"));
  }
  for (const double sigma : {-0.01, kNan}) {
    PointSensorModel sensor = ok;
    sensor.noise_sigma_m = sigma;
    EXPECT_THAT(run(ok_targets, sensor), StatusIs(kInvalid, "noise_sigma_m"));
  }
  for (const double clutter : {-1.0, kNan}) {
    PointSensorModel sensor = ok;
    sensor.clutter_per_frame = clutter;
    EXPECT_THAT(run(ok_targets, sensor), StatusIs(kInvalid, "clutter_per_frame"));
  }
  {
    PointSensorModel sensor = ok;
    sensor.clutter_volume.setEmpty();
    EXPECT_THAT(run(ok_targets, sensor), StatusIs(kInvalid, "clutter_volume"));
    // Without clutter the volume does not matter.
    sensor.clutter_per_frame = 0.0;
    EXPECT_THAT(run(ok_targets, sensor), IsOk());
  }
  {
    PointSensorModel sensor = ok;
    sensor.clutter_volume.max().x() = kNan;
    EXPECT_THAT(run(ok_targets, sensor), StatusIs(kInvalid, "clutter_volume"));
  }
  {
    std::vector<PointTarget> targets = ok_targets;
    targets[1].target_id = targets[0].target_id;
    EXPECT_THAT(run(targets, ok), StatusIs(kInvalid, "target_id"));
    targets[1].target_id = 0;
    EXPECT_THAT(run(targets, ok), StatusIs(kInvalid, "target_id"));
  }
  {
    std::vector<PointTarget> targets = ok_targets;
    targets[0].weave.period_s = 0.0;
    EXPECT_THAT(run(targets, ok), StatusIs(kInvalid, "weave.period_s"));
    targets[0].weave.period_s = 8.0;
    targets[0].weave.amplitude.y() = kNan;
    EXPECT_THAT(run(targets, ok), StatusIs(kInvalid, "weave"));
  }
  {
    std::vector<PointTarget> targets = {ManoeuvringTarget()};
    targets[0].segments.segments[1].duration_s = -1.0;
    EXPECT_THAT(run(targets, ok), StatusIs(kInvalid, "duration_s"));
    targets[0].segments.segments[1].duration_s = 1.0;
    targets[0].segments.segments[1].acceleration.z() = kNan;
    EXPECT_THAT(run(targets, ok), StatusIs(kInvalid, "acceleration"));
    targets[0].segments.segments[1].acceleration.z() = 0.0;
    targets[0].segments.velocity.x() = kNan;
    EXPECT_THAT(run(targets, ok), StatusIs(kInvalid, "velocity"));
  }
}

// --- Scenario builders -------------------------------------------------------

double Separation(const std::vector<PointTarget>& pair, double t) {
  return (TargetPosition(pair[0], t) - TargetPosition(pair[1], t)).norm();
}

TEST(CrossingPairTest, MeetsAndSpreadsToTheSeparationEachPeriod) {
  const double separation = 6.0;
  const double period = 8.0;
  const std::vector<PointTarget> pair = CrossingPair(separation, period, 1.0);
  ASSERT_EQ(pair.size(), 2u);
  EXPECT_NE(pair[0].target_id, pair[1].target_id);
  double min_separation = std::numeric_limits<double>::infinity();
  double max_separation = 0.0;
  for (double t = 0.0013; t < period; t += 0.01) {
    min_separation = std::min(min_separation, Separation(pair, t));
    max_separation = std::max(max_separation, Separation(pair, t));
  }
  EXPECT_LT(min_separation, 0.1);
  EXPECT_NEAR(max_separation, separation, 1e-3);
  // Exactly at the crossing times the two coincide.
  EXPECT_NEAR(Separation(pair, period / 4.0), 0.0, 1e-9);
  EXPECT_NEAR(Separation(pair, period / 2.0), separation, 1e-9);
  EXPECT_NEAR(Separation(pair, 0.0), separation, 1e-9);
}

TEST(CrossingPairTest, CrossesRepeatedly) {
  const double period = 8.0;
  const std::vector<PointTarget> pair = CrossingPair(6.0, period, 1.0);
  int crossings = 0;
  double previous_dy = 0.0;
  for (double t = 0.0013; t < 2.0 * period; t += 0.01) {
    const double dy = TargetPosition(pair[0], t).y() - TargetPosition(pair[1], t).y();
    if (previous_dy != 0.0 && (dy > 0.0) != (previous_dy > 0.0)) ++crossings;
    previous_dy = dy;
  }
  // Inside (0, 2 period) they cross at period/4, 3 period/4, 5 period/4 and
  // 7 period/4.
  EXPECT_EQ(crossings, 4);
}

TEST(CrossingPairTest, DriftsAlongXAtTheRangeDocumented) {
  const double speed = 1.5;
  const std::vector<PointTarget> pair = CrossingPair(6.0, 8.0, speed);
  for (const PointTarget& target : pair) {
    // Each starts 3 m to its side of the centre line y = 15.
    EXPECT_NEAR(std::abs(TargetPosition(target, 0.0).y() - 15.0), 3.0, 1e-12);
    EXPECT_NEAR(TargetPosition(target, 0.0).z(), 12.0, 1e-12);
    // Where they meet (t = period / 4 = 2 s) they are on the centre line.
    EXPECT_NEAR(TargetPosition(target, 2.0).y(), 15.0, 1e-12);
    for (const double t : {0.0, 1.0, 4.0, 9.5}) {
      EXPECT_DOUBLE_EQ(TargetVelocity(target, t).x(), speed);
      EXPECT_DOUBLE_EQ(TargetVelocity(target, t).z(), 0.0);
      EXPECT_DOUBLE_EQ(TargetPosition(target, t).x(), speed * t);
    }
  }
}

TEST(SeparatedTargetsTest, KeepsTheSpacingAndOneVelocity) {
  const double spacing = 4.0;
  const double speed = 2.0;
  for (const int n : {1, 2, 5, 9}) {
    SCOPED_TRACE(n);
    const std::vector<PointTarget> targets = SeparatedTargets(n, spacing, speed, 7);
    ASSERT_EQ(targets.size(), static_cast<size_t>(n));
    const Eigen::Vector3d velocity = TargetVelocity(targets[0], 0.0);
    EXPECT_NEAR(velocity.norm(), speed, 1e-12);
    EXPECT_EQ(velocity.z(), 0.0);
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    for (size_t i = 0; i < targets.size(); ++i) {
      EXPECT_EQ(targets[i].target_id, static_cast<int64_t>(i) + 1);
      centroid += TargetPosition(targets[i], 0.0) / n;
    }
    // Near the origin (an incomplete last row shifts the centroid).
    EXPECT_LT(centroid.head<2>().norm(), spacing);
    EXPECT_NEAR(centroid.z(), 12.0, 1e-12);
    for (const double t : {0.0, 0.5, 3.0, 20.0}) {
      for (size_t i = 0; i < targets.size(); ++i) {
        EXPECT_EQ(TargetVelocity(targets[i], t), velocity);
        for (size_t j = i + 1; j < targets.size(); ++j) {
          EXPECT_GE((TargetPosition(targets[i], t) - TargetPosition(targets[j], t)).norm(),
                    spacing - 1e-9);
        }
      }
    }
  }
  EXPECT_TRUE(SeparatedTargets(0, spacing, speed, 7).empty());
}

TEST(SeparatedTargetsTest, HeadingComesFromTheSeed) {
  const std::vector<PointTarget> a = SeparatedTargets(4, 3.0, 2.0, 1);
  const std::vector<PointTarget> b = SeparatedTargets(4, 3.0, 2.0, 1);
  const std::vector<PointTarget> c = SeparatedTargets(4, 3.0, 2.0, 2);
  EXPECT_EQ(TargetVelocity(a[0], 0.0), TargetVelocity(b[0], 0.0));
  EXPECT_GT((TargetVelocity(a[0], 0.0) - TargetVelocity(c[0], 0.0)).norm(), 1e-6);
}

TEST(ManoeuvringTargetTest, HoversAcceleratesStopsAndHovers) {
  const double hover = 5.0;
  const double manoeuvre = 2.0;
  const double accel = 4.0;
  const PointTarget target = ManoeuvringTarget(hover, manoeuvre, accel);
  const Eigen::Vector3d start = TargetPosition(target, 0.0);
  for (const double t : {0.0, 1.0, 4.999, 5.0}) {
    EXPECT_EQ(TargetVelocity(target, t), Eigen::Vector3d::Zero()) << t;
    EXPECT_EQ(TargetPosition(target, t), start) << t;
  }
  // Speeding up along +x, then the peak at the turn from accelerating to braking.
  ExpectVectorNear(TargetVelocity(target, hover + 1.0), Eigen::Vector3d(accel, 0, 0), 1e-12);
  ExpectVectorNear(TargetVelocity(target, hover + manoeuvre),
                   Eigen::Vector3d(accel * manoeuvre, 0, 0), 1e-12);
  ExpectVectorNear(TargetVelocity(target, hover + 1.5 * manoeuvre),
                   Eigen::Vector3d(0.5 * accel * manoeuvre, 0, 0), 1e-12);
  // Stopped, accel manoeuvre^2 further along x, and staying there.
  const Eigen::Vector3d end = start + Eigen::Vector3d(accel * manoeuvre * manoeuvre, 0, 0);
  for (const double t : {hover + 2.0 * manoeuvre, hover + 2.0 * manoeuvre + 0.1, 100.0}) {
    ExpectVectorNear(TargetVelocity(target, t), Eigen::Vector3d::Zero(), 1e-12);
    ExpectVectorNear(TargetPosition(target, t), end, 1e-12);
  }
  // The peak speed is the largest along the whole flight.
  double peak = 0.0;
  for (double t = 0.0; t < 20.0; t += 0.01) peak = std::max(peak, TargetVelocity(target, t).norm());
  EXPECT_LE(peak, accel * manoeuvre + 1e-12);
  EXPECT_GT(peak, accel * manoeuvre - 0.05);
}

TEST(ManoeuvringTargetTest, DefaultsStartAtTheDocumentedPlace) {
  const PointTarget target = ManoeuvringTarget();
  EXPECT_EQ(target.target_id, 1);
  ExpectVectorNear(TargetPosition(target, 0.0), Eigen::Vector3d(10.0, 10.0, 12.0), 0.0);
  ExpectVectorNear(TargetVelocity(target, 7.0), Eigen::Vector3d(8.0, 0.0, 0.0), 1e-12);
  ExpectVectorNear(TargetPosition(target, 20.0), Eigen::Vector3d(26.0, 10.0, 12.0), 1e-12);
}

}  // namespace
}  // namespace uavtrack::sim
