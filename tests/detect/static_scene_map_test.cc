#include "lib/detect/static_scene_map.h"

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "gtest/gtest.h"
#include "lib/core/pose.h"
#include "lib/detect/range_image.h"
#include "tests/testing/test_constants.h"

namespace uavtrack::detect {
namespace {

using CellState = StaticSceneMap::CellState;

using testing_util::kScanNs;
constexpr double kRMax = 40.0;

Pose At(const Eigen::Vector3d& position) {
  Pose p;
  p.position = position;
  return p;
}

// One scan to the map as the detector gives it: returns in G (as the
// reported pose places them), the range image from the sensor-frame returns.
void Feed(StaticSceneMap& map, const std::vector<Eigen::Vector3d>& global, const Pose& pose, int64_t t_ns,
          const std::vector<Eigen::Vector3d>& detections = {}) {
  std::vector<Eigen::Vector3f> local;
  local.reserve(global.size());
  for (const Eigen::Vector3d& g : global) local.push_back((pose.orientation.inverse() * (g - pose.position)).cast<float>());
  RangeImage image;
  image.Build(local, pose);
  StaticSceneMap::ScanReturns returns;
  returns.points = global;
  map.Locate(returns);
  map.Learn(returns, image, t_ns, detections);
}

// Returns on the plane x = `x`, y in [y0, y1], z in [z0, z1], with 2 cm of
// range noise.
void AddWall(std::mt19937_64& rng, double x, double y0, double y1, double z0, double z1, int n,
             std::vector<Eigen::Vector3d>& out) {
  std::uniform_real_distribution<double> y(y0, y1), z(z0, z1);
  std::normal_distribution<double> noise(0.0, 0.02);
  for (int i = 0; i < n; ++i) out.emplace_back(x + noise(rng), y(rng), z(rng));
}

// A hovering UAV of the sparse regime: no return in a quarter of the scans,
// two in a sixth, scattered 10 cm about `centre`.
void AddHoveringTarget(std::mt19937_64& rng, const Eigen::Vector3d& centre, std::vector<Eigen::Vector3d>& out) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> jitter(0.0, 0.1);
  const double draw = u(rng);
  const int returns = draw < 0.25 ? 0 : draw < 0.83 ? 1 : 2;
  for (int i = 0; i < returns; ++i) out.push_back(centre + Eigen::Vector3d(jitter(rng), jitter(rng), jitter(rng)));
}

TEST(StaticSceneMapTest, LearnsAWallAndExplainsItsReturnsButNotAPointAMetreInFront) {
  StaticSceneMap map(v1::StaticMapConfig(), kRMax);
  std::mt19937_64 rng(1);
  const Pose pose = At({0, 0, 10});
  for (int k = 0; k < 100; ++k) {
    std::vector<Eigen::Vector3d> scan;
    AddWall(rng, 20.0, -6.0, 6.0, 0.0, 8.0, 400, scan);
    Feed(map, scan, pose, k * kScanNs);
  }
  std::vector<Eigen::Vector3d> fresh;
  AddWall(rng, 20.0, -5.5, 5.5, 0.5, 7.5, 1000, fresh);
  int explained = 0;
  for (const Eigen::Vector3d& p : fresh) explained += map.Explains(p);
  EXPECT_GE(explained, 990);
  EXPECT_EQ(map.ReportAt({20.0, 0.5, 4.5}, 100 * kScanNs).state, CellState::kStatic);
  for (double y = -5.0; y <= 5.0; y += 0.25) {
    for (double z = 1.0; z <= 7.0; z += 0.25) {
      EXPECT_FALSE(map.Explains({19.0, y, z})) << "y " << y << " z " << z;
    }
  }
}

// The wall's returns and, from 20 s on, a UAV hovering `gap` in front of it
// for three minutes: the map learns the UAV (stationary, so not masked) but
// never as structure. (A UAV that hovers within a metre of a wall before the
// map has learned the wall can share a cell with it and be learned as part
// of it: docs/static_scene_model.md.)
class HoverTest : public ::testing::TestWithParam<double> {};

TEST_P(HoverTest, AUavHoveringForMinutesInFrontOfAWallStaysForeground) {
  const double gap = GetParam();
  StaticSceneMap map(v1::StaticMapConfig(), kRMax);
  std::mt19937_64 rng(2);
  const Pose pose = At({0, 0, 10});
  const Eigen::Vector3d target(20.0 - gap, 1.3, 4.6);
  constexpr int kArrives = 200, kScans = 2000;
  int target_returns = 0, explained = 0;
  for (int k = 0; k < kScans; ++k) {
    std::vector<Eigen::Vector3d> scan;
    AddWall(rng, 20.0, -6.0, 6.0, 0.0, 8.0, 400, scan);
    std::vector<Eigen::Vector3d> detections;  // what a detector reports
    if (k >= kArrives) {
      AddHoveringTarget(rng, target, scan);
      if (scan.size() > 400) detections.push_back(target);
      for (size_t i = 400; i < scan.size(); ++i) explained += map.Explains(scan[i]);
      target_returns += static_cast<int>(scan.size()) - 400;
    }
    Feed(map, scan, pose, k * kScanNs, detections);
    if (k > kArrives && k % 100 == 99) {
      const int64_t t = k * kScanNs;
      EXPECT_FALSE(map.Explains(target)) << "after " << (k + 1) / 10 << " s";
      // Its cell nearer the sensor; at 1 m the wall's returns share the
      // cell of its centre.
      EXPECT_NE(map.ReportAt(target - Eigen::Vector3d(0.3, 0, 0), t).state, CellState::kStatic)
          << "after " << (k + 1) / 10 << " s";
    }
  }
  EXPECT_GT(target_returns, 1500);
  // A return at 4 sigma of the jitter, 0.6 m from the wall, is one in 30,000.
  EXPECT_LE(explained, 2);
  const int64_t end = (kScans - 1) * kScanNs;
  EXPECT_EQ(map.ReportAt({20.0, -3.5, 2.5}, end).state, CellState::kStatic);
}

INSTANTIATE_TEST_SUITE_P(Gaps, HoverTest, ::testing::Values(1.0, 2.0, 5.0));

// A truck's side (4 m by 2 m, 12 m from a sensor 2 m up) in front of a wall
// 30 m away: the returns on the wall behind it from the rays it blocks.
std::vector<Eigen::Vector3d> TruckScan(std::mt19937_64& rng, bool truck_there) {
  std::vector<Eigen::Vector3d> wall;
  AddWall(rng, 30.0, -12.0, 12.0, 0.0, 8.0, 1500, wall);
  const Eigen::Vector3d sensor(0, 0, 2);
  std::vector<Eigen::Vector3d> scan;
  for (const Eigen::Vector3d& w : wall) {
    const Eigen::Vector3d ray = w - sensor;
    const Eigen::Vector3d on_truck = sensor + ray * (12.0 / ray.x());
    const bool blocked = std::abs(on_truck.y()) <= 2.0 && on_truck.z() >= 0.0 && on_truck.z() <= 2.0;
    scan.push_back(truck_there && blocked ? on_truck : w);
  }
  return scan;
}

TEST(StaticSceneMapTest, AParkedTruckThatDrivesOffIsForgottenBySeeingThroughItsPlace) {
  StaticSceneMap map(v1::StaticMapConfig(), kRMax);
  std::mt19937_64 rng(3);
  const Pose pose = At({0, 0, 2});
  const Eigen::Vector3d side(12.0, 0.6, 1.2);
  int k = 0;
  for (; k < 300; ++k) Feed(map, TruckScan(rng, true), pose, k * kScanNs);
  ASSERT_EQ(map.ReportAt(side, k * kScanNs).state, CellState::kStatic);
  ASSERT_TRUE(map.Explains(side));
  // Gone after two seconds, long before a static cell's forget_s (120 s)
  // or even idle_s (10 s): the rays through its place say so.
  for (const int stop = k + 20; k < stop; ++k) Feed(map, TruckScan(rng, false), pose, k * kScanNs);
  EXPECT_EQ(map.ReportAt(side, k * kScanNs).state, CellState::kNone);
  EXPECT_FALSE(map.Explains(side));
  EXPECT_GT(map.stats().freed_cells, 0);
  EXPECT_EQ(map.ReportAt({30.0, 6.5, 1.5}, k * kScanNs).state, CellState::kStatic);
}

// An observer flying past the wall at 2 m/s whose reported pose errs by
// `position_sigma` metres and `angle_sigma` degrees (white, per axis): the
// map lives in G, so the wall must stay where it is.
struct PoseNoise {
  double position_sigma = 0.0;
  double angle_sigma_deg = 0.0;
};

class MovingObserverTest : public ::testing::TestWithParam<PoseNoise> {};

TEST_P(MovingObserverTest, ExplainsTheWallItPassesDespitePoseNoise) {
  const PoseNoise noise = GetParam();
  StaticSceneMap map(v1::StaticMapConfig(), kRMax);
  std::mt19937_64 rng(4);
  std::normal_distribution<double> position(0.0, noise.position_sigma), angle(0.0, noise.angle_sigma_deg * M_PI / 180.0);
  // Counted on the part of the wall in view for 5 s or more: a part that
  // just came into view is background only after persist_s (3 s).
  int explained = 0, wall_returns = 0, in_front = 0;
  for (int k = 0; k < 200; ++k) {
    const Pose truth = At({0.0, -20.0 + 0.2 * k, 10.0});
    Pose reported = At(truth.position + Eigen::Vector3d(position(rng), position(rng), position(rng)));
    reported.orientation = Eigen::AngleAxisd(angle(rng), Eigen::Vector3d::UnitX()) *
                           Eigen::AngleAxisd(angle(rng), Eigen::Vector3d::UnitY()) *
                           Eigen::AngleAxisd(angle(rng), Eigen::Vector3d::UnitZ());
    // The wall's part within 30 m of the sensor, where the sensor sees it.
    std::vector<Eigen::Vector3d> truth_scan;
    const double y = truth.position.y();
    AddWall(rng, 20.0, y - 20.0, y + 20.0, 0.0, 8.0, 600, truth_scan);
    std::vector<Eigen::Vector3d> scan;  // as the reported pose places them
    for (const Eigen::Vector3d& g : truth_scan) scan.push_back(reported.ToGlobal(g - truth.position));
    if (k >= 100) {
      for (size_t i = 0; i < scan.size(); ++i) {
        if (truth_scan[i].y() > y + 10.0) continue;
        explained += map.Explains(scan[i]);
        ++wall_returns;
      }
      for (double z = 1.0; z <= 7.0; z += 1.0) in_front += map.Explains({18.5, y, z});
    }
    Feed(map, scan, reported, k * kScanNs);
  }
  EXPECT_GE(explained, 0.99 * wall_returns);
  EXPECT_EQ(in_front, 0);
}

INSTANTIATE_TEST_SUITE_P(Noise, MovingObserverTest,
                         ::testing::Values(PoseNoise{0.0, 0.0}, PoseNoise{0.03, 0.2}, PoseNoise{0.06, 0.4}),
                         [](const ::testing::TestParamInfo<PoseNoise>& info) {
                           return "cm" + std::to_string(static_cast<int>(std::lround(info.param.position_sigma * 100))) +
                                  "_decideg" +
                                  std::to_string(static_cast<int>(std::lround(info.param.angle_sigma_deg * 10)));
                         });

TEST(StaticSceneMapTest, TheSameScansGiveTheSameMap) {
  StaticSceneMap a(v1::StaticMapConfig(), kRMax), b(v1::StaticMapConfig(), kRMax);
  std::mt19937_64 rng_a(5), rng_b(5);
  const Pose pose = At({0, 0, 10});
  for (int k = 0; k < 200; ++k) {
    std::vector<Eigen::Vector3d> scan_a, scan_b;
    AddWall(rng_a, 20.0, -6.0, 6.0, 0.0, 8.0, 400, scan_a);
    AddHoveringTarget(rng_a, {15.0, 0.0, 5.0}, scan_a);
    AddWall(rng_b, 20.0, -6.0, 6.0, 0.0, 8.0, 400, scan_b);
    AddHoveringTarget(rng_b, {15.0, 0.0, 5.0}, scan_b);
    Feed(a, scan_a, pose, k * kScanNs);
    Feed(b, scan_b, pose, k * kScanNs);
  }
  EXPECT_EQ(a.stats().cells, b.stats().cells);
  EXPECT_EQ(a.stats().static_cells, b.stats().static_cells);
  EXPECT_EQ(a.stats().compact_cells, b.stats().compact_cells);
  for (double y = -6.0; y <= 6.0; y += 0.1) {
    for (double z = 0.0; z <= 8.0; z += 0.1) {
      const Eigen::Vector3d p(20.05, y, z);
      ASSERT_EQ(a.Explains(p), b.Explains(p));
      ASSERT_EQ(a.ReportAt(p, 199 * kScanNs).weight, b.ReportAt(p, 199 * kScanNs).weight);
    }
  }
}

// Returns scattered through the whole ball the map covers, every one in a
// new place: the worst case for memory.
std::vector<Eigen::Vector3d> VolumeScan(std::mt19937_64& rng, int n) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Eigen::Vector3d> scan;
  while (static_cast<int>(scan.size()) < n) {
    const Eigen::Vector3d p(u(rng), u(rng), u(rng));
    if (p.norm() < 1.0) scan.push_back(p * (kRMax + 10.0) * 0.99);
  }
  return scan;
}

TEST(StaticSceneMapTest, MakesNoMoreThanMaxCells) {
  v1::StaticMapConfig config;
  config.set_max_cells(1000);
  StaticSceneMap map(config, kRMax);
  std::mt19937_64 rng(6);
  for (int k = 0; k < 3; ++k) Feed(map, VolumeScan(rng, 5000), At({0, 0, 0}), k * kScanNs);
  EXPECT_LE(map.stats().cells, 1000);
  EXPECT_GT(map.stats().refused_points, 0);
}

TEST(StaticSceneMapTest, HoldsAtMostSixtyFourMegabytesAtTheDefaultBound) {
  StaticSceneMap map(v1::StaticMapConfig(), kRMax);
  std::mt19937_64 rng(7);
  for (int k = 0; k < 60; ++k) Feed(map, VolumeScan(rng, 20000), At({0, 0, 0}), k * kScanNs);
  const StaticMapStats stats = map.stats();
  // At the bound (a few dropped by the sweep as just past the keep radius).
  EXPECT_GE(stats.cells, 0.99 * v1::StaticMapConfig().max_cells());
  EXPECT_GT(stats.refused_points, 0);
  EXPECT_LE(stats.bytes, int64_t{64} << 20);
}

}  // namespace
}  // namespace uavtrack::detect
