#include "lib/sim/scenario.h"

#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/testing/status_matchers.h"

namespace uavtrack::sim {
namespace {

using ::testing::HasSubstr;
using testing_util::StatusIs;

// One target hovering 10 m in front of an upright sensor, nothing else.
ScenarioSpec OneTarget(int num_scans) {
  ScenarioSpec spec;
  spec.name = "test";
  spec.num_scans = num_scans;
  spec.observer = SwayingFlight(FixedPath({0, 0, 10}), HoverSway{.drift_amplitude_m = Eigen::Vector3d::Zero(),
                                                                  .tilt_amplitude_rad = 0.0,
                                                                  .yaw_rate_rad_per_s = 0.0});
  spec.scenery = {Ground()};
  spec.targets = {ScenarioTarget{7, 1.0, 0.0, PatrolPath({6, -2, 10}, {6, 2, 10}, 1.0)}};
  return spec;
}

TEST(ScenarioTest, StampsScansEveryHundredMillisecondsWithTheirTruth) {
  auto scenario = Scenario::Create(OneTarget(12), 3);
  ASSERT_TRUE(scenario.ok()) << scenario.status();
  const TargetPath path = scenario->spec().targets[0].path;
  int returns = 0;
  for (int k = 0; k < 12; ++k) {
    auto frame = scenario->Next();
    ASSERT_TRUE(frame.ok()) << frame.status();
    EXPECT_EQ(frame->scan.t_ns, kScenarioEpochNs + k * 100'000'000LL);
    ASSERT_EQ(frame->truth.size(), 1u);
    EXPECT_EQ(frame->truth[0].target_id, 7);
    EXPECT_EQ(frame->truth[0].t_ns, frame->scan.t_ns);
    EXPECT_LT((frame->truth[0].position - path(0.1 * k)).norm(), 1e-12);
    EXPECT_TRUE(frame->truth[0].visible);
    returns += frame->returns_per_target[0];
    EXPECT_LT((frame->sensor_pose.position - Eigen::Vector3d(0, 0, 10)).norm(), 1e-12);
  }
  // 6 m away, side on, the quadrotor is hit by a beam or two in most frames.
  EXPECT_GT(returns, 12);
  EXPECT_THAT(scenario->Next(), StatusIs(absl::StatusCode::kOutOfRange, "only 12 scans"));
}

TEST(ScenarioTest, TheObserversMotionIsTheEgoPose) {
  ScenarioSpec spec = OneTarget(30);
  spec.observer = SwayingFlight(PatrolPath({-3, 0, 12}, {3, 0, 12}, 0.5));
  spec.mount = InvertedUnderBody();
  const ObserverMotion motion = spec.observer;
  auto scenario = Scenario::Create(spec, 1);
  ASSERT_TRUE(scenario.ok());
  for (int k = 0; k < 30; ++k) {
    auto frame = scenario->Next();
    ASSERT_TRUE(frame.ok());
    const Pose expected = SensorPose(motion(0.1 * k), spec.mount);
    EXPECT_LT((frame->sensor_pose.position - expected.position).norm(), 1e-12);
    EXPECT_NEAR(frame->sensor_pose.orientation.angularDistance(expected.orientation), 0.0, 1e-9);
  }
}

TEST(ScenarioTest, SameSeedSameScansOtherSeedOtherNoise) {
  auto a = Scenario::Create(OneTarget(3), 5);
  auto b = Scenario::Create(OneTarget(3), 5);
  auto c = Scenario::Create(OneTarget(3), 6);
  ASSERT_TRUE(a.ok() && b.ok() && c.ok());
  for (int k = 0; k < 3; ++k) {
    const SimFrame fa = *a->Next(), fb = *b->Next(), fc = *c->Next();
    ASSERT_EQ(fa.scan.points.size(), fb.scan.points.size());
    ASSERT_EQ(fa.scan.points.size(), fc.scan.points.size());
    int differ = 0;
    for (size_t i = 0; i < fa.scan.points.size(); ++i) {
      ASSERT_EQ(fa.scan.points[i].x, fb.scan.points[i].x);
      ASSERT_EQ(fa.scan.points[i].y, fb.scan.points[i].y);
      ASSERT_EQ(fa.scan.points[i].z, fb.scan.points[i].z);
      differ += fa.scan.points[i].z != fc.scan.points[i].z;
    }
    EXPECT_GT(differ, static_cast<int>(fa.scan.points.size()) / 2);
  }
}

TEST(ScenarioTest, PedestriansWalkThroughTheScene) {
  ScenarioSpec spec = OneTarget(1);
  spec.targets.clear();
  spec.scenery.clear();
  // Straight below the sensor, which (upright) cannot see down there, so put
  // the walker in its view: 5 m ahead, 1.75 m tall, sensor at 1 m.
  spec.observer = SwayingFlight(FixedPath({0, 0, 1}), HoverSway{.drift_amplitude_m = Eigen::Vector3d::Zero(),
                                                                 .tilt_amplitude_rad = 0.0,
                                                                 .yaw_rate_rad_per_s = 0.0});
  spec.pedestrians = {Walk{{5, -1}, {5, 1}, 1.0}};
  auto scenario = Scenario::Create(spec, 1);
  ASSERT_TRUE(scenario.ok());
  auto frame = scenario->Next();
  ASSERT_TRUE(frame.ok());
  int on_walker = 0;
  for (const LidarPoint& p : frame->scan.points) on_walker += std::abs(p.x - 4.75f) < 0.3f;
  EXPECT_GT(on_walker, 10);
}

TEST(ScenarioTest, RejectsIncompleteSpecs) {
  EXPECT_THAT(Scenario::Create(OneTarget(0), 1), StatusIs(absl::StatusCode::kInvalidArgument, "num_scans = 0"));
  ScenarioSpec no_observer = OneTarget(1);
  no_observer.observer = nullptr;
  EXPECT_THAT(Scenario::Create(no_observer, 1), StatusIs(absl::StatusCode::kInvalidArgument, "observer"));
  ScenarioSpec no_path = OneTarget(1);
  no_path.targets[0].path = nullptr;
  EXPECT_THAT(Scenario::Create(no_path, 1), StatusIs(absl::StatusCode::kInvalidArgument, "target 7 has no path"));
  ScenarioSpec bad_scale = OneTarget(1);
  bad_scale.targets[0].scale = -1.0;
  EXPECT_EQ(Scenario::Create(bad_scale, 1).status().code(), absl::StatusCode::kInvalidArgument);
  // A path that goes non-finite is caught by the scene at the scan it does.
  ScenarioSpec bad_path = OneTarget(2);
  bad_path.targets[0].path = CirclePath({0, 0, 10}, 2.0, 0.0);
  auto scenario = Scenario::Create(bad_path, 1);
  ASSERT_TRUE(scenario.ok());
  EXPECT_EQ(scenario->Next().status().code(), absl::StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace uavtrack::sim
