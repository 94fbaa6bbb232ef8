#include "lib/sim/lidar_model.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/sim/test_poses.h"
#include "lib/sim/sensor_mount.h"
#include "tests/testing/status_matchers.h"

namespace uavtrack::sim {
namespace {

using ::testing::HasSubstr;
using testing_util::IsOk;
using testing_util::StatusIs;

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

Eigen::Vector3d Local(const LidarPoint& p) { return Eigen::Vector3d(p.x, p.y, p.z); }

// The lidar's next frame; a failure is reported and gives an empty scan.
RenderedScan Render(LidarModel& lidar, const Scene& scene, const Pose& sensor) {
  absl::StatusOr<RenderedScan> out = lidar.Render(scene, sensor, kT);
  EXPECT_THAT(out, IsOk());
  return out.ok() ? *std::move(out) : RenderedScan{};
}

// A unit direction of L at the given elevation and azimuth, degrees.
Eigen::Vector3d DirectionL(double elevation_deg, double azimuth_deg) {
  const double e = elevation_deg * kDegToRad;
  const double a = azimuth_deg * kDegToRad;
  return {std::cos(e) * std::cos(a), std::cos(e) * std::sin(a), std::sin(e)};
}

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
  const RenderedScan out = Render(lidar, GroundScene(reflectivity), sensor);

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
  const RenderedScan out = Render(lidar, GroundScene(0.5), sensor);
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
    for (const LidarPoint& p : Render(lidar, GroundScene(0.8), sensor).scan.points) {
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
  EXPECT_TRUE(Render(lidar, *small, InvertedAt(10.0)).scan.points.empty());
  const auto large = Scene::Create({Sphere{{0, 0, 10}, 0.15, 0.5}}, {});
  const RenderedScan out = Render(lidar, *large, InvertedAt(10.0));
  ASSERT_EQ(out.scan.points.size(), 20000u);
  for (const LidarPoint& p : out.scan.points) ASSERT_NEAR(Range(p), 0.15, 1e-6);
}

TEST(LidarModelTest, BeamsThatHitNothingGiveNoPoint) {
  // Upright 10 m up, the lowest beam (7 degrees down) meets the ground 82 m
  // away, beyond any surface's reach.
  Pose sensor;
  sensor.position = {0, 0, 10};
  LidarModel lidar = Lidar(0.02);
  const RenderedScan out = Render(lidar, GroundScene(0.8), sensor);
  EXPECT_TRUE(out.scan.points.empty());
  EXPECT_TRUE(out.scan.time_offset_ns.empty());
  EXPECT_EQ(out.scan.t_ns, kT);
  EXPECT_EQ(out.scan.sensor_id, "mid360-sim");
}

TEST(LidarModelTest, EveryPointHasItsFiringTime) {
  LidarModel lidar = Lidar(0.02);
  const RenderedScan out = Render(lidar, GroundScene(0.3), InvertedAt(10.0));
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
  const Scan sa = Render(a, ground, InvertedAt(10.0)).scan;
  const Scan sb = Render(b, ground, InvertedAt(10.0)).scan;
  const Scan sc = Render(c, ground, InvertedAt(10.0)).scan;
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
    const RenderedScan out = Render(lidar, *scene, sensor);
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

// The scan of a lidar whose airframe is a wall 0.3 m from the sensor in L,
// on its +x side, between 0 and 0.3 m up, from `sensor` inside a 5 m sphere
// centred on it: every beam not stopped by the airframe ends on the sphere.
Scan AirframeScan(const Pose& sensor) {
  const Box wall{{0.3, 0, 0.15}, {0.01, 0.5, 0.15}, Eigen::Quaterniond::Identity(), 0.4};
  LidarModel lidar = Lidar(0.0, 1, {wall});
  const auto scene = Scene::Create({Sphere{sensor.position, 5.0, 0.5}}, {});
  EXPECT_THAT(scene, IsOk());
  return Render(lidar, *scene, sensor).scan;
}

TEST(LidarModelTest, TheAirframeIsSeenAndHidesWhatIsBehindIt) {
  Pose sensor;
  sensor.position = {0, 0, 1};
  const Scan scan = AirframeScan(sensor);
  ASSERT_EQ(scan.points.size(), 20000u);
  int on_airframe = 0;
  for (const LidarPoint& p : scan.points) {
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

TEST(LidarModelTest, TheAirframeMovesWithTheSensor) {
  // Fixed in L, the airframe stops the same beams at the same points of L
  // however the sensor is turned and wherever it is.
  Pose level;
  level.position = {0, 0, 1};
  const Scan reference = AirframeScan(level);
  const Scan turned = AirframeScan(YawedAndPitched());
  ASSERT_EQ(turned.points.size(), reference.points.size());
  int on_airframe = 0;
  for (size_t i = 0; i < turned.points.size(); ++i) {
    ASSERT_LT((Local(turned.points[i]) - Local(reference.points[i])).norm(), 1e-5) << i;
    ASSERT_EQ(turned.points[i].intensity, reference.points[i].intensity) << i;
    on_airframe += Range(turned.points[i]) < 1.0;
  }
  EXPECT_GT(on_airframe, 100);
}

TEST(LidarModelTest, BeamsLeaveAlongTheRotatedDirections) {
  // From a yawed and pitched sensor exactly the beams whose direction in G,
  // orientation * d_L, reaches the bright ground within 70 m return, and
  // every point, taken to G as orientation * p_L + position, lies on it.
  const Pose sensor = YawedAndPitched();
  LidarModel lidar = Lidar(0.0);
  const RenderedScan out = Render(lidar, GroundScene(0.8), sensor);
  Mid360Pattern pattern;
  int expected = 0;
  for (const PatternDirection& shot : pattern.NextFrame()) {
    const double down = -(sensor.orientation * shot.direction).z();
    expected += down > 0 && sensor.position.z() / down <= MaxRangeForReflectivity(0.8);
  }
  ASSERT_GT(expected, 2500);
  EXPECT_EQ(static_cast<int>(out.scan.points.size()), expected);
  for (const LidarPoint& p : out.scan.points) {
    ASSERT_NEAR(sensor.ToGlobal(Local(p)).z(), 0.0, 1e-4);
  }
}

TEST(LidarModelTest, ASphereIsSeenWhereThePoseSaysItIs) {
  // A 0.5 m sphere 10 m out along L's direction at 40 degrees elevation and
  // 90 degrees azimuth, inside the band. Under the conjugate rotation the
  // beams would have to leave L at 59.9 degrees elevation, outside it.
  const Pose sensor = YawedAndPitched();
  const Eigen::Vector3d toward = DirectionL(40, 90);
  const Eigen::Vector3d centre = sensor.position + sensor.orientation * (10 * toward);
  const auto scene = Scene::Create({Sphere{centre, 0.5, 0.5}}, {});
  ASSERT_THAT(scene, IsOk());
  LidarModel lidar = Lidar(0.0);
  const RenderedScan out = Render(lidar, *scene, sensor);
  ASSERT_GT(out.scan.points.size(), 10u);
  for (const LidarPoint& p : out.scan.points) {
    ASSERT_NEAR((sensor.ToGlobal(Local(p)) - centre).norm(), 0.5, 1e-4);
    // Seen from 10 m the sphere spans 2.9 degrees around `toward`.
    ASSERT_GT(Local(p).normalized().dot(toward), std::cos(3.0 * kDegToRad));
  }
}

TEST(LidarModelTest, RejectsABadPoseWithoutUsingUpAFrame) {
  const Scene ground = GroundScene(0.3);
  const Pose good = InvertedAt(10.0);
  LidarModel lidar = Lidar(0.02, 3);
  Pose stretched = good;
  stretched.orientation.coeffs() *= 1.01;
  EXPECT_THAT(lidar.Render(ground, stretched, kT),
              StatusIs(absl::StatusCode::kInvalidArgument, "sensor pose quaternion is not unit"));
  Pose lost = good;
  lost.position.x() = std::nan("");
  EXPECT_THAT(lidar.Render(ground, lost, kT),
              StatusIs(absl::StatusCode::kInvalidArgument, "sensor pose position is not finite"));
  // The next scan is the first frame and noise of a fresh lidar.
  LidarModel fresh = Lidar(0.02, 3);
  const Scan after = Render(lidar, ground, good).scan;
  const Scan first = Render(fresh, ground, good).scan;
  ASSERT_EQ(after.points.size(), first.points.size());
  for (size_t i = 0; i < after.points.size(); ++i) {
    ASSERT_EQ(Local(after.points[i]), Local(first.points[i])) << i;
  }
}

TEST(LidarModelTest, ANearlyUnitQuaternionIsNormalised) {
  // |q| = 1.0009 passes ValidatePose. Used raw, it would turn and stretch
  // every beam and move the ground points by centimetres.
  const Pose exact = YawedAndPitched();
  Pose loose = exact;
  loose.orientation.coeffs() *= 1.0009;
  LidarModel a = Lidar(0.0);
  LidarModel b = Lidar(0.0);
  const Scan from_exact = Render(a, GroundScene(0.8), exact).scan;
  const Scan from_loose = Render(b, GroundScene(0.8), loose).scan;
  ASSERT_GT(from_exact.points.size(), 2500u);
  ASSERT_EQ(from_loose.points.size(), from_exact.points.size());
  for (size_t i = 0; i < from_exact.points.size(); ++i) {
    ASSERT_LT((Local(from_loose.points[i]) - Local(from_exact.points[i])).norm(), 1e-4) << i;
  }
}

TEST(LidarModelTest, NoiseNeverPutsAPointInTheBlindZone) {
  // Inside a 0.12 m sphere, 2 cm noise brings 15.9 % of the returns (those
  // more than one sigma short) to the 0.1 m blind zone or nearer: dropped.
  const Pose sensor = InvertedAt(10.0);
  const auto near = Scene::Create({Sphere{sensor.position, 0.12, 0.5}}, {});
  ASSERT_THAT(near, IsOk());
  LidarModel lidar = Lidar(0.02);
  const Scan blind = Render(lidar, *near, sensor).scan;
  for (const LidarPoint& p : blind.points) ASSERT_GT(Range(p), 0.1);
  EXPECT_NEAR(blind.points.size() / 20000.0, 0.841, 0.01);

  // With no blind zone, a negative range would put the point behind the
  // sensor: 30.9 % of the returns of a 1 cm sphere, all dropped.
  LidarOptions options;
  options.min_range_m = 0.0;
  LidarModel no_blind_zone = *LidarModel::Create(options);
  const auto tiny = Scene::Create({Sphere{sensor.position, 0.01, 0.5}}, {});
  ASSERT_THAT(tiny, IsOk());
  const Scan scan = Render(no_blind_zone, *tiny, sensor).scan;
  Mid360Pattern pattern;
  const std::vector<PatternDirection> shots = pattern.NextFrame();
  for (size_t i = 0; i < scan.points.size(); ++i) {
    const PatternDirection& shot = shots[scan.time_offset_ns[i] / 5000];
    ASSERT_GT(Local(scan.points[i]).dot(shot.direction), 0.0) << i;
  }
  EXPECT_NEAR(scan.points.size() / 20000.0, 0.691, 0.01);
}

TEST(LidarModelTest, ADroppedReturnIsNotCountedForItsTarget) {
  // The body of an F450 0.11 m ahead of the sensor, just past the blind
  // zone: noise drops about a third of its returns, and the target's count
  // must drop with them. The target is all there is, so every point is its.
  const auto scene = Scene::Create({}, {Target{1, *MakeQuadrotor(1.0), {0.185, 0, 0}, 0.0}});
  ASSERT_THAT(scene, IsOk());
  LidarModel exact = Lidar(0.0);
  LidarModel noisy = Lidar(0.02);
  const RenderedScan all = Render(exact, *scene, Pose());
  const RenderedScan kept = Render(noisy, *scene, Pose());
  ASSERT_EQ(all.returns_per_target[0], static_cast<int>(all.scan.points.size()));
  EXPECT_EQ(kept.returns_per_target[0], static_cast<int>(kept.scan.points.size()));
  EXPECT_LT(kept.scan.points.size(), all.scan.points.size() * 9 / 10);
  for (const LidarPoint& p : kept.scan.points) ASSERT_GT(Range(p), 0.1);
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


// A sphere around the sensor: every beam hits it, so only the dropout can
// take a point away.
Scene Enclosing() { return *Scene::Create({Sphere{{0, 0, 0}, 10.0, 0.5}}, {}); }

LidarModel DroppingLidar(double probability, uint64_t seed = 1) {
  LidarOptions options;
  options.seed = seed;
  options.dropout_probability = probability;
  return *LidarModel::Create(options);
}

TEST(LidarModelTest, DropoutRemovesBeamsAtItsRate) {
  const Pose sensor = Pose{};
  LidarModel none = DroppingLidar(0.0);
  EXPECT_EQ(Render(none, Enclosing(), sensor).scan.points.size(), 20'000u);
  LidarModel all = DroppingLidar(1.0);
  EXPECT_TRUE(Render(all, Enclosing(), sensor).scan.points.empty());
  // Binomial(20,000, 0.9): mean 18,000, standard deviation 42.4; 5 sigma.
  LidarModel some = DroppingLidar(0.1, 7);
  for (int frame = 0; frame < 3; ++frame) {
    const RenderedScan out = Render(some, Enclosing(), sensor);
    EXPECT_NEAR(static_cast<double>(out.scan.points.size()), 18'000.0, 5 * 42.4);
    // Independent per beam: the four emitters lose alike (Binomial(5,000,
    // 0.9) each: 4,500 +- 21.2).
    std::vector<int> per_emitter(4, 0);
    for (const uint32_t offset : out.scan.time_offset_ns) ++per_emitter[(offset / 5'000) % 4];
    for (const int n : per_emitter) EXPECT_NEAR(n, 4'500.0, 5 * 21.2);
  }
}

TEST(LidarModelTest, DropoutDrawsOnlyWhenEnabledAndLeavesTheOtherBeamsAlone) {
  // With 0 the scan is the default one, bit for bit.
  LidarModel plain = Lidar(0.02, 3);
  LidarModel zero = DroppingLidar(0.0, 3);
  const Scene scene = Enclosing();
  const RenderedScan a = Render(plain, scene, Pose{});
  const RenderedScan b = Render(zero, scene, Pose{});
  ASSERT_EQ(a.scan.points.size(), b.scan.points.size());
  for (size_t i = 0; i < a.scan.points.size(); ++i) ASSERT_EQ(a.scan.points[i].x, b.scan.points[i].x);
  // Without range noise, the beams that do return are exactly the plain
  // scan's, at the same firing times.
  LidarModel quiet = Lidar(0.0, 3);
  LidarOptions options;
  options.seed = 3;
  options.range_noise_stddev_m = 0.0;
  options.dropout_probability = 0.3;
  LidarModel dropping = *LidarModel::Create(options);
  const RenderedScan full = Render(quiet, scene, Pose{});
  const RenderedScan thinned = Render(dropping, scene, Pose{});
  size_t j = 0;
  for (size_t i = 0; i < thinned.scan.points.size(); ++i) {
    while (full.scan.time_offset_ns[j] != thinned.scan.time_offset_ns[i]) ++j;
    EXPECT_EQ(full.scan.points[j].x, thinned.scan.points[i].x);
  }
  for (const double bad : {-0.1, 1.5, static_cast<double>(NAN)}) {
    options.dropout_probability = bad;
    EXPECT_THAT(LidarModel::Create(options), StatusIs(absl::StatusCode::kInvalidArgument, "dropout_probability"));
  }
}

}  // namespace
}  // namespace uavtrack::sim
