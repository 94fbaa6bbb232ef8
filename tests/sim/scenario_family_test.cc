#include "lib/sim/scenario_family.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "lib/sim/mid360_pattern.h"
#include "lib/sim/scenario_stats.h"
#include "lib/sim/scene.h"
#include "lib/sim/sensor_mount.h"
#include "tests/testing/status_matchers.h"

namespace uavtrack::sim {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using testing_util::StatusIs;

constexpr int kSeeds = 50;

FamilyOptions TestFamilyOptions(int num_scans = 0) {
  FamilyOptions options;
  options.mocap_dir = UAVTRACK_SIM_MOCAP_DIR;
  options.num_scans = num_scans;
  return options;
}

FamilyScenario Draw(const std::string& family, uint64_t seed) {
  absl::StatusOr<FamilyScenario> drawn = DrawFamilyScenario(family, seed, TestFamilyOptions());
  EXPECT_TRUE(drawn.ok()) << family << " seed " << seed << ": " << drawn.status();
  return drawn.ok() ? *std::move(drawn) : FamilyScenario{};
}

Eigen::Vector3d SensorAt(const ScenarioSpec& spec, double t_s) {
  return SensorPose(spec.observer(t_s), spec.mount).position;
}

double DistanceToBox(const Eigen::Vector3d& p, const Box& box) {
  const Eigen::Vector3d local = box.rotation.conjugate() * (p - box.center);
  return (local.cwiseAbs() - box.half_extents).cwiseMax(0.0).norm();
}

TEST(ScenarioFamilyTest, NamesAndErrors) {
  EXPECT_THAT(ScenarioFamilyNames(), ElementsAre("urban", "park", "patrol", "mast"));
  for (const std::string& name : ScenarioFamilyNames()) EXPECT_FALSE(DescribeScenarioFamily(name).empty());
  EXPECT_THAT(MakeFamilyScenario("desert", 1, TestFamilyOptions()),
              StatusIs(absl::StatusCode::kNotFound, "known families: urban, park, patrol, mast"));
  EXPECT_THAT(MakeFamilyScenario("urban", 1, TestFamilyOptions(-1)), StatusIs(absl::StatusCode::kInvalidArgument, "num_scans"));
  // A draw that replays a recorded flight needs the recordings.
  FamilyOptions no_data = TestFamilyOptions();
  no_data.mocap_dir = "/nonexistent";
  int not_found = 0;
  for (uint64_t seed = 1; seed <= 10; ++seed) {
    not_found += MakeFamilyScenario("park", seed, no_data).status().code() == absl::StatusCode::kNotFound;
  }
  EXPECT_GT(not_found, 0);
}

TEST(ScenarioFamilyTest, NamesLengthAndPrefix) {
  const FamilyScenario full = Draw("urban", 7);
  EXPECT_EQ(full.spec.name, "urban-s7");
  EXPECT_EQ(full.spec.num_scans, kFamilyScans);
  EXPECT_THAT(full.spec.description, ::testing::StartsWith("inverted Mid-360 hovering"));
  EXPECT_EQ(full.spec.description.find('\n'), std::string::npos);
  // A prefix is the same draw.
  absl::StatusOr<ScenarioSpec> prefix = MakeFamilyScenario("urban", 7, TestFamilyOptions(30));
  ASSERT_TRUE(prefix.ok());
  EXPECT_EQ(prefix->num_scans, 30);
  EXPECT_EQ(prefix->description, full.spec.description);
}

// Every field of two specs, the functions sampled over the scenario.
void ExpectSameSpec(const ScenarioSpec& a, const ScenarioSpec& b) {
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.description, b.description);
  EXPECT_EQ(a.num_scans, b.num_scans);
  EXPECT_EQ(a.mount.inverted, b.mount.inverted);
  EXPECT_EQ(a.mount.offset, b.mount.offset);
  EXPECT_EQ(a.airframe.size(), b.airframe.size());
  ASSERT_EQ(a.scenery.size(), b.scenery.size());
  for (size_t i = 0; i < a.scenery.size(); ++i) {
    EXPECT_EQ(a.scenery[i].index(), b.scenery[i].index());
    EXPECT_EQ(BoundsOf(a.scenery[i]).has_value(), BoundsOf(b.scenery[i]).has_value());
    if (BoundsOf(a.scenery[i])) {
      EXPECT_EQ(BoundsOf(a.scenery[i])->center, BoundsOf(b.scenery[i])->center);
      EXPECT_EQ(BoundsOf(a.scenery[i])->radius, BoundsOf(b.scenery[i])->radius);
    }
  }
  ASSERT_EQ(a.crowns.size(), b.crowns.size());
  for (size_t i = 0; i < a.crowns.size(); ++i) {
    EXPECT_EQ(a.crowns[i].options().center, b.crowns[i].options().center);
    EXPECT_EQ(a.crowns[i].options().seed, b.crowns[i].options().seed);
    EXPECT_EQ(a.crowns[i].num_clumps(), b.crowns[i].num_clumps());
  }
  ASSERT_EQ(a.vehicles.size(), b.vehicles.size());
  for (size_t i = 0; i < a.vehicles.size(); ++i) {
    EXPECT_EQ(a.vehicles[i].road_from, b.vehicles[i].road_from);
    EXPECT_EQ(a.vehicles[i].arrive_s, b.vehicles[i].arrive_s);
    EXPECT_EQ(a.vehicles[i].park_s, b.vehicles[i].park_s);
  }
  ASSERT_EQ(a.pedestrians.size(), b.pedestrians.size());
  for (size_t i = 0; i < a.pedestrians.size(); ++i) {
    EXPECT_EQ(a.pedestrians[i].from, b.pedestrians[i].from);
    EXPECT_EQ(a.pedestrians[i].to, b.pedestrians[i].to);
  }
  ASSERT_EQ(a.targets.size(), b.targets.size());
  for (size_t i = 0; i < a.targets.size(); ++i) {
    EXPECT_EQ(a.targets[i].id, b.targets[i].id);
    EXPECT_EQ(a.targets[i].scale, b.targets[i].scale);
    EXPECT_EQ(a.targets[i].yaw_rad, b.targets[i].yaw_rad);
    for (double t = 0.0; t < 120.0; t += 7.3) EXPECT_EQ(a.targets[i].path(t), b.targets[i].path(t));
  }
  for (double t = 0.0; t < 120.0; t += 7.3) {
    EXPECT_EQ(a.observer(t).position, b.observer(t).position);
    EXPECT_EQ(a.observer(t).orientation.coeffs(), b.observer(t).orientation.coeffs());
  }
  EXPECT_EQ(a.ray_dropout_probability, b.ray_dropout_probability);
  EXPECT_EQ(a.pose_noise.position_sigma_m, b.pose_noise.position_sigma_m);
  EXPECT_EQ(a.pose_noise.angle_bias_rad, b.pose_noise.angle_bias_rad);
}

TEST(ScenarioFamilyTest, SameSeedSameScenarioOtherSeedOtherScenario) {
  for (const std::string& family : ScenarioFamilyNames()) {
    SCOPED_TRACE(family);
    absl::StatusOr<ScenarioSpec> a = MakeFamilyScenario(family, 11, TestFamilyOptions(3));
    absl::StatusOr<ScenarioSpec> b = MakeFamilyScenario(family, 11, TestFamilyOptions(3));
    absl::StatusOr<ScenarioSpec> c = MakeFamilyScenario(family, 12, TestFamilyOptions(3));
    ASSERT_TRUE(a.ok() && b.ok() && c.ok());
    ExpectSameSpec(*a, *b);
    EXPECT_NE(a->description, c->description);
    EXPECT_NE(a->targets[0].path(0.0), c->targets[0].path(0.0));
    absl::StatusOr<Scenario> play_a = Scenario::Create(*a, 11);
    absl::StatusOr<Scenario> play_b = Scenario::Create(*b, 11);
    ASSERT_TRUE(play_a.ok() && play_b.ok());
    for (int k = 0; k < 2; ++k) {
      absl::StatusOr<SimFrame> fa = play_a->Next();
      absl::StatusOr<SimFrame> fb = play_b->Next();
      ASSERT_TRUE(fa.ok() && fb.ok()) << fa.status() << fb.status();
      ASSERT_EQ(fa->scan.points.size(), fb->scan.points.size());
      for (size_t i = 0; i < fa->scan.points.size(); ++i) {
        ASSERT_EQ(fa->scan.points[i].x, fb->scan.points[i].x);
        ASSERT_EQ(fa->scan.points[i].y, fb->scan.points[i].y);
        ASSERT_EQ(fa->scan.points[i].z, fb->scan.points[i].z);
      }
      EXPECT_EQ(fa->sensor_pose.position, fb->sensor_pose.position);
      EXPECT_EQ(fa->returns_per_target, fb->returns_per_target);
    }
  }
  // The families draw from streams of their own: one seed, four scenes.
  EXPECT_NE(Draw("urban", 5).spec.targets[0].path(0.0), Draw("park", 5).spec.targets[0].path(0.0));
}

// The static scenery, crowns as solid balls: what may hide a target.
Scene Occluders(const ScenarioSpec& spec) {
  std::vector<Shape> shapes = spec.scenery;
  for (const SwayingCrown& crown : spec.crowns) shapes.push_back(Sphere{crown.options().center, crown.options().radius_m});
  return *Scene::Create(std::move(shapes), {});
}

// What every family promises of its targets, checked on the spec itself.
void ExpectTargetsKeepTheirPromises(const std::string& family, const FamilyScenario& drawn, double z_lo,
                                    double z_hi) {
  const ScenarioSpec& spec = drawn.spec;
  const Scene occluders = Occluders(spec);
  ASSERT_GE(spec.targets.size(), 1u);
  ASSERT_LE(spec.targets.size(), 5u);
  ASSERT_EQ(drawn.draw.targets.size(), spec.targets.size());
  for (size_t i = 0; i < spec.targets.size(); ++i) {
    const ScenarioTarget& target = spec.targets[i];
    SCOPED_TRACE(absl::StrCat(spec.name, " target ", target.id));
    EXPECT_THAT((std::set<double>{0.56, 1.0, 1.22}), ::testing::Contains(target.scale));
    EXPECT_EQ(drawn.draw.targets[i].scale, target.scale);
    const double start = (target.path(0.0) - SensorAt(spec, 0.0)).norm();
    // 40 m for the 550 mm class, in proportion to the size below it.
    const double farthest = target.scale == 1.22 ? 40.0 : target.scale == 1.0 ? 40.0 / 1.22 : 40.0 * 0.56 / 1.22;
    EXPECT_GE(start, 5.0);
    EXPECT_LE(start, farthest);
    EXPECT_GE(drawn.draw.targets[i].centre_range_m, 5.0);
    EXPECT_LE(drawn.draw.targets[i].centre_range_m, farthest);
    int in_view = 0;
    int hidden = 0;
    for (int k = 0; k < kFamilyScans; k += 5) {
      const double t = 0.1 * k;
      const Eigen::Vector3d p = target.path(t);
      const Pose sensor = SensorPose(spec.observer(t), spec.mount);
      const double range = (p - sensor.position).norm();
      ASSERT_GE(range, 3.0) << "t " << t;
      ASSERT_LE(range, farthest + 5.0) << "t " << t;
      ASSERT_GE(p.z(), z_lo) << "t " << t;
      ASSERT_LE(p.z(), z_hi) << "t " << t;
      in_view += InMid360FieldOfView(sensor.orientation.conjugate() * (p - sensor.position));
      hidden += occluders.RayCast(Ray{sensor.position, (p - sensor.position) / range}, 0.0, range - 0.5).has_value();
    }
    EXPECT_GE(in_view, 0.75 * kFamilyScans / 5);
    EXPECT_LE(hidden, 0.5 * kFamilyScans / 5);
    for (const FamilyHover& hover : drawn.draw.targets[i].hovers) {
      EXPECT_GE(hover.duration_s, 10.0);
      EXPECT_LE(hover.duration_s, 60.0);
      EXPECT_GE(hover.start_s - kHoverRampS, 0.0);
      EXPECT_LE(hover.start_s + hover.duration_s + kHoverRampS, 120.0);
      // It does hover there: within the jitter of the hover point.
      const Eigen::Vector3d at = target.path(hover.start_s);
      for (double t = hover.start_s; t <= hover.start_s + hover.duration_s; t += 0.5) {
        ASSERT_LT((target.path(t) - at).norm(), 0.1) << family << " t " << t;
      }
    }
  }
}

// What each family promises (scenario_family.h), as ranges.
struct Promises {
  double min_height, max_height;  // of the observer
  int min_buildings, max_buildings;
  double max_building_height;
  int min_walls, max_walls;
  int min_trees, max_trees;
  size_t min_cars;
  double noise_scale;
};

Promises PromisesOf(const std::string& family) {
  if (family == "urban") return {8, 16, 3, 6, 20, 1, 2, 2, 5, 0, 1};
  if (family == "park") return {6, 14, 0, 1, 6, 0, 0, 4, 10, 1, 1};
  if (family == "patrol") return {8, 15, 2, 5, 20, 0, 1, 3, 7, 0, 2};
  return {1.5, 4, 2, 5, 20, 0, 0, 2, 6, 0, 1};  // mast
}

bool InScenery(const ScenarioSpec& spec, const Box& box) {
  return std::any_of(spec.scenery.begin(), spec.scenery.end(), [&](const Shape& shape) {
    const Box* b = std::get_if<Box>(&shape);
    return b != nullptr && b->center == box.center && b->half_extents == box.half_extents;
  });
}

void ExpectObserverKeepsItsPromises(const std::string& family, const FamilyScenario& drawn) {
  const ScenarioSpec& spec = drawn.spec;
  const Promises p = PromisesOf(family);
  const bool mast = family == "mast";
  const double height = drawn.draw.observer_height_m;
  EXPECT_GE(height, p.min_height);
  EXPECT_LE(height, p.max_height);
  EXPECT_NEAR(spec.observer(33.0).position.z(), height, mast ? 1e-9 : 0.21);
  EXPECT_EQ(spec.mount.inverted, !mast);  // the mast upright, the others the paper's way
  EXPECT_EQ(spec.airframe.empty(), mast);
  double travelled = 0.0;
  for (double t = 0.0; t < 120.0; t += 1.0) {
    travelled = std::max(travelled, (spec.observer(t).position - spec.observer(0.0).position).head<2>().norm());
  }
  if (family == "patrol") {
    EXPECT_GT(travelled, 5.0);
  } else {
    EXPECT_LT(travelled, 1.0);
  }
}

void ExpectBuildingsAndWallsKeepTheirPromises(const std::string& family, const FamilyScenario& drawn) {
  const ScenarioSpec& spec = drawn.spec;
  const Promises p = PromisesOf(family);
  EXPECT_GE(static_cast<int>(drawn.draw.buildings.size()), p.min_buildings);
  EXPECT_LE(static_cast<int>(drawn.draw.buildings.size()), p.max_buildings);
  for (const Box& b : drawn.draw.buildings) {
    EXPECT_TRUE(InScenery(spec, b));
    const double distance = (b.center.head<2>() - spec.observer(0.0).position.head<2>()).norm();
    EXPECT_GE(distance, 10.0);
    EXPECT_LE(distance, 36.0);
    EXPECT_GE(2 * b.half_extents.z(), family == "park" ? 3.0 : 6.0);
    EXPECT_LE(2 * b.half_extents.z(), p.max_building_height);
  }
  EXPECT_GE(static_cast<int>(drawn.draw.walls.size()), p.min_walls);
  EXPECT_LE(static_cast<int>(drawn.draw.walls.size()), p.max_walls);
  for (const FamilyWall& wall : drawn.draw.walls) {
    EXPECT_TRUE(InScenery(spec, wall.box));
    EXPECT_NEAR(wall.box.half_extents.y(), 0.15, 1e-12);
    EXPECT_GE(2 * wall.box.half_extents.x(), 8.0);
    EXPECT_LE(2 * wall.box.half_extents.x(), 20.0);
    EXPECT_GE(2 * wall.box.half_extents.z(), 4.0);
    EXPECT_LE(2 * wall.box.half_extents.z(), 12.0);
    // Measured here, from the spec: the target's nearest approach over the
    // scan times.
    double nearest = 1e9;
    for (int k = 0; k < kFamilyScans; ++k) {
      nearest = std::min(nearest, DistanceToBox(spec.targets[wall.target_id - 1].path(0.1 * k), wall.box));
    }
    EXPECT_GE(nearest, 1.0);
    EXPECT_LE(nearest, 3.0);
    EXPECT_NEAR(nearest, wall.min_distance_m, 1e-9);
  }
}

void ExpectSmallThingsKeepTheirPromises(const std::string& family, const FamilyScenario& drawn) {
  const ScenarioSpec& spec = drawn.spec;
  const Promises p = PromisesOf(family);
  EXPECT_GE(drawn.draw.trees, p.min_trees);
  EXPECT_LE(drawn.draw.trees, p.max_trees);
  EXPECT_EQ(static_cast<int>(spec.crowns.size()), drawn.draw.trees);
  EXPECT_GE(drawn.draw.poles, 2);
  EXPECT_LE(drawn.draw.poles, 8);
  EXPECT_GE(spec.pedestrians.size(), 2u);
  EXPECT_LE(spec.pedestrians.size(), 8u);
  EXPECT_GE(spec.vehicles.size(), p.min_cars);
  EXPECT_LE(spec.vehicles.size(), 2u);
  for (const ParkingVehicle& car : spec.vehicles) {
    EXPECT_GE(car.speed_mps, 4.0);
    EXPECT_LE(car.speed_mps, 10.0);
    EXPECT_GE(car.park_s, 20.0);
    EXPECT_LE(car.park_s, 40.0);
    // Parked in sight, gone before the end.
    const std::optional<Box> parked = car.At(car.arrive_s + 1.0);
    ASSERT_TRUE(parked.has_value());
    const double distance = (parked->center.head<2>() - spec.observer(0.0).position.head<2>()).norm();
    EXPECT_GE(distance, 9.9);
    EXPECT_LE(distance, 30.1);
    EXPECT_GE(car.arrive_s, -15.0);
    EXPECT_LE(car.arrive_s + car.park_s, 90.0);
    EXPECT_FALSE(car.At(car.arrive_s + car.park_s + 40.0).has_value());
  }
  if (family == "mast") {
    EXPECT_LT(drawn.draw.background_fraction, 0.2);
  }
  // The faults.
  EXPECT_GE(spec.ray_dropout_probability, 0.0);
  EXPECT_LE(spec.ray_dropout_probability, 0.15);
  EXPECT_LE(spec.pose_noise.position_sigma_m, 0.03 * p.noise_scale);
  EXPECT_LE(spec.pose_noise.angle_sigma_rad, 0.2 * p.noise_scale * kDegToRad);
  EXPECT_LE(spec.pose_noise.position_bias_m, 0.05 * p.noise_scale);
  EXPECT_LE(spec.pose_noise.angle_bias_rad, 0.2 * p.noise_scale * kDegToRad);
}

TEST(ScenarioFamilyTest, EveryDrawnParameterIsInItsRange) {
  for (const std::string& family : ScenarioFamilyNames()) {
    int with_hover = 0;
    double largest_noise = 0.0;
    for (uint64_t seed = 1; seed <= kSeeds; ++seed) {
      const FamilyScenario drawn = Draw(family, seed);
      SCOPED_TRACE(drawn.spec.name);
      const bool mast = family == "mast";
      ExpectObserverKeepsItsPromises(family, drawn);
      ExpectTargetsKeepTheirPromises(family, drawn, mast ? 3.0 : 1.5,
                                     mast ? 25.0 : drawn.draw.observer_height_m + 3.0);
      ExpectBuildingsAndWallsKeepTheirPromises(family, drawn);
      ExpectSmallThingsKeepTheirPromises(family, drawn);
      bool hovers = false;
      for (const FamilyTarget& t : drawn.draw.targets) hovers |= !t.hovers.empty();
      with_hover += hovers;
      largest_noise = std::max(largest_noise, drawn.spec.pose_noise.position_sigma_m);
    }
    // With probability 0.8: 40 of 50 on average, 33-46 in 99.8 % of runs.
    EXPECT_GE(with_hover, 30) << family;
    EXPECT_LE(with_hover, 48) << family;
    // patrol draws up to twice the others' pose noise, and uses it.
    EXPECT_GT(largest_noise, 0.03 * PromisesOf(family).noise_scale * 0.8) << family;
  }
}

// Every family renders, and what it renders is sparse: targets far and
// small give a return in only some scans.
TEST(ScenarioFamilyTest, EveryFamilyRenders) {
  for (const std::string& family : ScenarioFamilyNames()) {
    absl::StatusOr<ScenarioSpec> spec = MakeFamilyScenario(family, 3, TestFamilyOptions(20));
    ASSERT_TRUE(spec.ok()) << spec.status();
    absl::StatusOr<Scenario> scenario = Scenario::Create(*spec, 3);
    ASSERT_TRUE(scenario.ok()) << scenario.status();
    ScenarioStats stats;
    for (int k = 0; k < scenario->num_scans(); ++k) {
      absl::StatusOr<SimFrame> frame = scenario->Next();
      ASSERT_TRUE(frame.ok()) << frame.status();
      EXPECT_GT(frame->scan.points.size(), 2000u) << family;
      stats.Add(*frame);
    }
    ASSERT_EQ(stats.targets().size(), spec->targets.size());
  }
}

}  // namespace
}  // namespace uavtrack::sim
