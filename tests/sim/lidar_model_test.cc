#include "lib/sim/lidar_model.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "lib/sim/sensor_mount.h"

namespace uavtrack::sim {
namespace {

using ::testing::HasSubstr;

constexpr int64_t kT = 1'000'000'000;

LidarModel Lidar(double noise, uint64_t seed = 1, std::vector<Shape> airframe = {}) {
  LidarOptions options;
  options.seed = seed;
  options.range_noise_stddev_m = noise;
  options.airframe = std::move(airframe);
  return *LidarModel::Create(options);
}

Scene GroundScene(double reflectivity) {
  return *Scene::Create({HorizontalPlane{0.0, reflectivity}}, {});
}

// An inverted sensor `height` metres above the ground: its beams reach the
// ground from 7 degrees above the horizon to 52 below it.
Pose InvertedAt(double height) {
  Pose body;
  body.position = {0, 0, height};
  return SensorPose(body, SensorMount{Eigen::Vector3d::Zero(), true});
}

double Range(const LidarPoint& p) { return std::sqrt(p.x * p.x + p.y * p.y + p.z * p.z); }

TEST(LidarModelTest, MaxRangeFollowsTheDataSheet) {
  EXPECT_NEAR(MaxRangeForReflectivity(0.1), 40.0, 1e-9);
  EXPECT_NEAR(MaxRangeForReflectivity(0.8), 70.0, 1e-9);
  EXPECT_EQ(MaxRangeForReflectivity(0.0), 0.0);
  EXPECT_GT(MaxRangeForReflectivity(0.5), MaxRangeForReflectivity(0.4));
  // The power law between the two points: 40 * 2^0.269 at 20 %.
  EXPECT_NEAR(MaxRangeForReflectivity(0.2), 40.0 * std::pow(2.0, std::log(1.75) / std::log(8.0)),
              1e-9);
}

// The ground returns exactly the beams that reach it within the range its
// reflectivity allows.
void ExpectGroundCutAt(double reflectivity) {
  const double max_range = MaxRangeForReflectivity(reflectivity);
  const Pose sensor = InvertedAt(10.0);
  LidarModel lidar = Lidar(0.0);
  const RenderedScan out = lidar.Render(GroundScene(reflectivity), sensor, kT);

  Mid360Pattern pattern;
  int expected = 0;
  for (const PatternDirection& shot : pattern.NextFrame()) {
    const double down = -(sensor.orientation * shot.direction).z();
    expected += down > 0 && 10.0 / down <= max_range;
  }
  EXPECT_EQ(static_cast<int>(out.scan.points.size()), expected);
  double farthest = 0;
  for (const LidarPoint& p : out.scan.points) farthest = std::max(farthest, Range(p));
  EXPECT_LE(farthest, max_range + 1e-4);
  EXPECT_GT(farthest, max_range - 0.5);
}

TEST(LidarModelTest, DarkGroundIsCutAt40m) { ExpectGroundCutAt(0.1); }
TEST(LidarModelTest, BrightGroundIsCutAt70m) { ExpectGroundCutAt(0.8); }

TEST(LidarModelTest, PointsLieOnTheSurfaceTheyHit) {
  const Pose sensor = InvertedAt(10.0);
  LidarModel lidar = Lidar(0.0);
  const RenderedScan out = lidar.Render(GroundScene(0.5), sensor, kT);
  ASSERT_GT(out.scan.points.size(), 10000u);
  for (const LidarPoint& p : out.scan.points) {
    const Eigen::Vector3d global = sensor.ToGlobal(Eigen::Vector3d(p.x, p.y, p.z));
    ASSERT_NEAR(global.z(), 0.0, 1e-4);
    ASSERT_FLOAT_EQ(p.intensity, 0.5f * 255.0f);
  }
}

TEST(LidarModelTest, RangeNoiseIsGaussianTwoCentimetres) {
  const Pose sensor = InvertedAt(10.0);
  LidarModel lidar = Lidar(0.02);
  std::vector<double> errors;
  for (int frame = 0; frame < 3; ++frame) {
    for (const LidarPoint& p : lidar.Render(GroundScene(0.8), sensor, kT).scan.points) {
      // The true range along the point's own direction, to the plane z = 0.
      const Eigen::Vector3d local(p.x, p.y, p.z);
      const double down = -(sensor.orientation * local.normalized()).z();
      errors.push_back(local.norm() - 10.0 / down);
    }
  }
  ASSERT_GT(errors.size(), 30000u);
  double mean = 0;
  for (double e : errors) mean += e;
  mean /= errors.size();
  double variance = 0;
  int beyond_two_sigma = 0;
  for (double e : errors) {
    variance += (e - mean) * (e - mean);
    beyond_two_sigma += std::abs(e) > 0.04;
  }
  const double sigma = std::sqrt(variance / (errors.size() - 1));
  EXPECT_NEAR(mean, 0.0, 0.0005);
  EXPECT_NEAR(sigma, 0.02, 0.0005);
  // A Gaussian puts 4.55 % beyond two sigma.
  EXPECT_NEAR(beyond_two_sigma / static_cast<double>(errors.size()), 0.0455, 0.005);
}

TEST(LidarModelTest, NothingNearerThanTheMinimumRange) {
  // A small sphere around the sensor lies inside the blind zone and is not
  // seen; a larger one is, everywhere at its radius (the beams leave it).
  LidarModel lidar = Lidar(0.0);
  const auto small = Scene::Create({Sphere{{0, 0, 10}, 0.05, 0.5}}, {});
  EXPECT_TRUE(lidar.Render(*small, InvertedAt(10.0), kT).scan.points.empty());
  const auto large = Scene::Create({Sphere{{0, 0, 10}, 0.15, 0.5}}, {});
  const RenderedScan out = lidar.Render(*large, InvertedAt(10.0), kT);
  ASSERT_EQ(out.scan.points.size(), 20000u);
  for (const LidarPoint& p : out.scan.points) ASSERT_NEAR(Range(p), 0.15, 1e-6);
}

TEST(LidarModelTest, BeamsThatHitNothingGiveNoPoint) {
  // Upright 10 m up, the lowest beam (7 degrees down) meets the ground 82 m
  // away, beyond any surface's reach.
  Pose sensor;
  sensor.position = {0, 0, 10};
  LidarModel lidar = Lidar(0.02);
  const RenderedScan out = lidar.Render(GroundScene(0.8), sensor, kT);
  EXPECT_TRUE(out.scan.points.empty());
  EXPECT_TRUE(out.scan.time_offset_ns.empty());
  EXPECT_EQ(out.scan.t_ns, kT);
  EXPECT_EQ(out.scan.sensor_id, "mid360-sim");
}

TEST(LidarModelTest, EveryPointHasItsFiringTime) {
  LidarModel lidar = Lidar(0.02);
  const RenderedScan out = lidar.Render(GroundScene(0.3), InvertedAt(10.0), kT);
  ASSERT_EQ(out.scan.time_offset_ns.size(), out.scan.points.size());
  for (size_t i = 0; i < out.scan.time_offset_ns.size(); ++i) {
    ASSERT_EQ(out.scan.time_offset_ns[i] % 5000, 0u);
    ASSERT_LT(out.scan.time_offset_ns[i], 100'000'000u);
    if (i > 0) {
      ASSERT_GT(out.scan.time_offset_ns[i], out.scan.time_offset_ns[i - 1]);
    }
  }
}

TEST(LidarModelTest, SameSeedSameScanOtherSeedOtherNoise) {
  const Scene ground = GroundScene(0.3);
  LidarModel a = Lidar(0.02, 5);
  LidarModel b = Lidar(0.02, 5);
  LidarModel c = Lidar(0.02, 6);
  const Scan sa = a.Render(ground, InvertedAt(10.0), kT).scan;
  const Scan sb = b.Render(ground, InvertedAt(10.0), kT).scan;
  const Scan sc = c.Render(ground, InvertedAt(10.0), kT).scan;
  ASSERT_EQ(sa.points.size(), sb.points.size());
  ASSERT_EQ(sa.points.size(), sc.points.size());
  int differ = 0;
  for (size_t i = 0; i < sa.points.size(); ++i) {
    ASSERT_EQ(sa.points[i].x, sb.points[i].x);
    ASSERT_EQ(sa.points[i].y, sb.points[i].y);
    ASSERT_EQ(sa.points[i].z, sb.points[i].z);
    differ += sa.points[i].x != sc.points[i].x;
  }
  EXPECT_GT(differ, static_cast<int>(sa.points.size()) * 9 / 10);
}

TEST(LidarModelTest, CountsTheReturnsOfEachTarget) {
  // Two F450s 8 m below an inverted sensor, 13 and 20 m from it: every
  // point near a target is one of its returns (there is nothing else), and
  // the counts say so.
  const auto f450 = MakeQuadrotor(1.0);
  const std::vector<Eigen::Vector3d> centres = {{10, 0, 2}, {0, 18, 2}};
  const auto scene =
      Scene::Create({}, {Target{10, *f450, centres[0], 0.0}, Target{20, *f450, centres[1], 0.3}});
  ASSERT_TRUE(scene.ok());
  const Pose sensor = InvertedAt(10.0);
  LidarModel lidar = Lidar(0.0);
  std::vector<int> totals(2, 0);
  for (int frame = 0; frame < 20; ++frame) {
    const RenderedScan out = lidar.Render(*scene, sensor, kT);
    ASSERT_EQ(out.returns_per_target.size(), 2u);
    std::vector<int> near(2, 0);
    for (const LidarPoint& p : out.scan.points) {
      const Eigen::Vector3d global = sensor.ToGlobal(Eigen::Vector3d(p.x, p.y, p.z));
      for (int t = 0; t < 2; ++t) near[t] += (global - centres[t]).norm() < 0.4;
    }
    EXPECT_EQ(out.returns_per_target, near);
    totals[0] += near[0];
    totals[1] += near[1];
  }
  // The nearer target, seen more from above, shows more area.
  EXPECT_GT(totals[0], totals[1]);
  EXPECT_GT(totals[1], 0);
}

TEST(LidarModelTest, TheAirframeIsSeenAndHidesWhatIsBehindIt) {
  // A wall 0.3 m from the sensor in L, on its +x side, between 0 and 0.3 m up.
  const Box wall{{0.3, 0, 0.15}, {0.01, 0.5, 0.15}, Eigen::Quaterniond::Identity(), 0.4};
  LidarModel lidar = Lidar(0.0, 1, {wall});
  Pose sensor;
  sensor.position = {0, 0, 1};
  // In G a sphere encloses the sensor at 5 m: every beam not stopped by the
  // airframe ends there.
  const auto scene = Scene::Create({Sphere{{0, 0, 1}, 5.0, 0.5}}, {});
  const RenderedScan out = lidar.Render(*scene, sensor, kT);
  ASSERT_EQ(out.scan.points.size(), 20000u);
  int on_airframe = 0;
  for (const LidarPoint& p : out.scan.points) {
    const double range = Range(p);
    if (range < 1.0) {
      ++on_airframe;
      EXPECT_NEAR(p.x, 0.29f, 1e-5);
      EXPECT_FLOAT_EQ(p.intensity, 0.4f * 255.0f);
    } else {
      EXPECT_NEAR(range, 5.0, 1e-5);
    }
  }
  EXPECT_GT(on_airframe, 100);
}

TEST(LidarModelTest, RejectsBadOptionsNamingThem) {
  LidarOptions noise;
  noise.range_noise_stddev_m = -0.1;
  EXPECT_THAT(LidarModel::Create(noise).status().message(), HasSubstr("range_noise_stddev_m"));
  LidarOptions blind;
  blind.min_range_m = std::nan("");
  EXPECT_THAT(LidarModel::Create(blind).status().message(), HasSubstr("min_range_m"));
  LidarOptions airframe;
  airframe.airframe = {Sphere{{0, 0, 0}, -1.0, 0.5}};
  EXPECT_THAT(LidarModel::Create(airframe).status().message(),
              HasSubstr("airframe: static shape 0: sphere radius"));
}

}  // namespace
}  // namespace uavtrack::sim
