#include "lib/sim/foliage.h"

#include <cmath>
#include <optional>
#include <random>
#include <set>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "lib/sim/lidar_model.h"
#include "lib/sim/mid360_pattern.h"
#include "lib/sim/portable_random.h"
#include "lib/sim/scene.h"
#include "lib/sim/scenery.h"
#include "tests/testing/status_matchers.h"

namespace uavtrack::sim {
namespace {

using testing_util::StatusIs;

CrownOptions Crown(double depth = 1.0, uint64_t seed = 7) {
  CrownOptions options;
  options.center = Eigen::Vector3d(10.0, 0.0, 4.0);
  options.radius_m = 2.5;
  options.optical_depth = depth;
  options.seed = seed;
  return options;
}

Foliage FoliageAt(const CrownOptions& options, double t_s) {
  absl::StatusOr<SwayingCrown> crown = SwayingCrown::Create(options);
  EXPECT_TRUE(crown.ok()) << crown.status();
  absl::StatusOr<Foliage> foliage = crown->At(t_s);
  EXPECT_TRUE(foliage.ok()) << foliage.status();
  return *foliage;
}

// The reference: every clump tested, the nearest crossing kept.
std::optional<double> BruteForce(const LeafClumps& leaves, const Ray& ray, double t_min, double t_max) {
  std::optional<double> best;
  for (const Sphere& clump : leaves.clumps()) {
    const std::optional<double> t = Intersect(ray, clump, t_min, best ? *best : t_max);
    if (t) best = t;
  }
  return best;
}

Eigen::Vector3d RandomUnit(std::mt19937_64& rng) {
  Eigen::Vector3d v;
  do {
    v = Eigen::Vector3d(Uniform(rng, -1, 1), Uniform(rng, -1, 1), Uniform(rng, -1, 1));
  } while (v.squaredNorm() > 1.0 || v.squaredNorm() < 1e-6);
  return v.normalized();
}

TEST(FoliageTest, TheGridAnswersExactlyAsTestingEveryClump) {
  const Foliage foliage = FoliageAt(Crown(1.5), 0.7);
  const LeafClumps& leaves = *foliage.clumps;
  std::mt19937_64 rng(3);
  int hits = 0;
  for (int i = 0; i < 20'000; ++i) {
    // Origins outside the crown aimed at it, inside it, and axis-parallel
    // rays (the grid walk's special case); range limits that cut the crown.
    Ray ray;
    const Eigen::Vector3d c = leaves.bounds().center;
    if (i % 4 == 3) {
      ray.origin = c + Eigen::Vector3d(Uniform(rng, -2, 2), Uniform(rng, -2, 2), Uniform(rng, -2, 2));
    } else {
      ray.origin = c + 8.0 * RandomUnit(rng);
    }
    const Eigen::Vector3d aim = c + Eigen::Vector3d(Uniform(rng, -3, 3), Uniform(rng, -3, 3), Uniform(rng, -3, 3));
    ray.direction = (aim - ray.origin).normalized();
    if (i % 10 == 5) ray.direction = Eigen::Vector3d::Unit(i % 3) * (i % 20 < 10 ? 1.0 : -1.0);
    const double t_min = i % 7 == 0 ? Uniform(rng, 0.0, 9.0) : 0.1;
    const double t_max = i % 5 == 0 ? Uniform(rng, t_min, 12.0) : 70.0;
    const std::optional<double> expected = BruteForce(leaves, ray, t_min, t_max);
    ASSERT_EQ(leaves.Intersect(ray, t_min, t_max), expected) << "ray " << i;
    ASSERT_EQ(Intersect(ray, Shape{foliage}, t_min, t_max), expected) << "ray " << i;
    hits += expected.has_value();
  }
  EXPECT_GT(hits, 5'000);
  EXPECT_LT(hits, 18'000);
}

TEST(FoliageTest, ClumpsFillTheCrownAndSwayAFewCentimetres) {
  const CrownOptions options = Crown(1.0);
  absl::StatusOr<SwayingCrown> crown = SwayingCrown::Create(options);
  ASSERT_TRUE(crown.ok());
  // depth (2/3) R^2 / E[r^2], E[r^2] = (0.15^3 - 0.05^3) / (3 * 0.1).
  EXPECT_EQ(crown->num_clumps(), std::lround(1.0 * 2.0 / 3.0 * 6.25 / (0.003375 - 0.000125) * 0.3));
  const Foliage rest = *crown->At(0.0);
  double largest_move = 0.0;
  for (double t : {0.4, 1.1, 2.9, 17.0}) {
    const Foliage moved = *crown->At(t);
    ASSERT_EQ(moved.clumps->clumps().size(), rest.clumps->clumps().size());
    for (size_t i = 0; i < rest.clumps->clumps().size(); ++i) {
      const Sphere& a = rest.clumps->clumps()[i];
      const Sphere& b = moved.clumps->clumps()[i];
      EXPECT_EQ(a.radius, b.radius);
      EXPECT_GE(a.radius, 0.05);
      EXPECT_LE(a.radius, 0.15);
      const double move = (a.center - b.center).norm();
      // Two points on the sway's ellipse: at most twice its half-diagonal.
      EXPECT_LE(move, 2.0 * options.sway_amplitude_m * std::sqrt(2.09) + 1e-12);
      largest_move = std::max(largest_move, move);
      EXPECT_LE((b.center - options.center).norm() + b.radius,
                options.radius_m + options.sway_amplitude_m * std::sqrt(2.09) + 1e-9);
      EXPECT_LE((b.center - moved.clumps->bounds().center).norm() + b.radius,
                moved.clumps->bounds().radius + 1e-12);
    }
  }
  EXPECT_GT(largest_move, options.sway_amplitude_m);
}

TEST(FoliageTest, RejectsBadOptions) {
  CrownOptions bad = Crown();
  bad.radius_m = 0.0;
  EXPECT_THAT(SwayingCrown::Create(bad), StatusIs(absl::StatusCode::kInvalidArgument, "radius_m"));
  bad = Crown();
  bad.max_clump_radius_m = 0.01;
  EXPECT_THAT(SwayingCrown::Create(bad), StatusIs(absl::StatusCode::kInvalidArgument, "clump radii"));
  bad = Crown();
  bad.optical_depth = 1e4;
  EXPECT_THAT(SwayingCrown::Create(bad), StatusIs(absl::StatusCode::kInvalidArgument, "clumps"));
  bad = Crown();
  bad.center.x() = NAN;
  EXPECT_THAT(SwayingCrown::Create(bad), StatusIs(absl::StatusCode::kInvalidArgument, "center"));
  EXPECT_THAT(SwayingCrown::Create(Crown())->At(INFINITY), StatusIs(absl::StatusCode::kInvalidArgument, "crown at t"));
  EXPECT_THAT(LeafClumps::Create({}), StatusIs(absl::StatusCode::kInvalidArgument, "none"));
  EXPECT_THAT(LeafClumps::Create({Sphere{{0, 0, 0}, -1.0, 0.1}}),
              StatusIs(absl::StatusCode::kInvalidArgument, "leaf clump 0"));
  EXPECT_THAT(Scene::Create({Foliage{}}, {}), StatusIs(absl::StatusCode::kInvalidArgument, "no clumps"));
  // Moving clumps: within their slack only.
  absl::StatusOr<std::shared_ptr<const LeafClumps>> two =
      LeafClumps::Create({Sphere{{0, 0, 0}, 0.1, 0.1}, Sphere{{1, 0, 0}, 0.1, 0.1}}, 0.05);
  ASSERT_TRUE(two.ok());
  EXPECT_TRUE((*two)->Moved({{0.04, 0, 0}, {1, 0.03, 0.03}}).ok());
  EXPECT_THAT((*two)->Moved({{0.06, 0, 0}, {1, 0, 0}}), StatusIs(absl::StatusCode::kInvalidArgument, "leaf clump 0"));
  EXPECT_THAT((*two)->Moved({{0, 0, 0}}), StatusIs(absl::StatusCode::kInvalidArgument, "1 centres for 2"));
  EXPECT_THAT((*two)->Moved({{0, 0, 0}, {NAN, 0, 0}}), StatusIs(absl::StatusCode::kInvalidArgument, "leaf clump 1"));
  EXPECT_THAT(LeafClumps::Create({Sphere{}}, -1.0), StatusIs(absl::StatusCode::kInvalidArgument, "slack_m"));
}

// Parallel rays spread evenly over the crown's disc: the share that passes
// is 2 (1 - e^-d (1 + d)) / d^2 for Poisson clumps of optical depth d
// through the centre (the average of e^(-d * chord / 2R) over the disc).
TEST(FoliageTest, PartOfTheRaysPassThroughAsTheDepthSays) {
  for (const double depth : {0.8, 1.5}) {
    const Foliage foliage = FoliageAt(Crown(depth), 0.0);
    const Eigen::Vector3d c = Crown().center;
    const double r = Crown().radius_m;
    int aimed = 0;
    int through = 0;
    constexpr int kSide = 160;
    for (int i = 0; i < kSide; ++i) {
      for (int j = 0; j < kSide; ++j) {
        const double y = r * (2.0 * (i + 0.5) / kSide - 1.0);
        const double z = r * (2.0 * (j + 0.5) / kSide - 1.0);
        if (y * y + z * z > r * r) continue;
        ++aimed;
        const Ray ray{c + Eigen::Vector3d(-10.0, y, z), Eigen::Vector3d::UnitX()};
        through += !Intersect(ray, Shape{foliage}, 0.0, 100.0).has_value();
      }
    }
    const double expected = 2.0 * (1.0 - std::exp(-depth) * (1.0 + depth)) / (depth * depth);
    EXPECT_NEAR(static_cast<double>(through) / aimed, expected, 0.06) << "depth " << depth;
  }
}

// The same beams, the same crown a second and a half later: the wind has
// moved the clumps, so some beams that hit a clump now pass and others that
// passed now hit; of the beams aimed at the crown, many pass to the wall
// behind it.
TEST(FoliageTest, TheCrownFlickersFromScanToScan) {
  const CrownOptions options = Crown(1.2);
  const Box wall{Eigen::Vector3d(16.0, 0.0, 4.0), Eigen::Vector3d(0.2, 10.0, 10.0), Eigen::Quaterniond::Identity(),
                 0.45};
  Pose sensor;
  sensor.position = Eigen::Vector3d(0.0, 0.0, 4.0);
  // The beams of the pattern's first frame that point into the crown.
  const double cone = std::asin(options.radius_m / (options.center - sensor.position).norm());
  const Eigen::Vector3d to_crown = (options.center - sensor.position).normalized();
  int aimed = 0;
  for (const PatternDirection& shot : Mid360Pattern().NextFrame()) {
    aimed += std::acos(std::min(1.0, shot.direction.dot(to_crown))) < cone;
  }
  std::vector<std::vector<bool>> on_crown;
  for (const double t : {0.0, 1.5}) {
    absl::StatusOr<Scene> scene = Scene::Create({wall, FoliageAt(options, t)}, {});
    ASSERT_TRUE(scene.ok());
    LidarOptions lidar_options;
    lidar_options.range_noise_stddev_m = 0.0;
    absl::StatusOr<LidarModel> lidar = LidarModel::Create(lidar_options);  // the first frame each time
    ASSERT_TRUE(lidar.ok());
    absl::StatusOr<RenderedScan> rendered = lidar->Render(*scene, sensor, 0);
    ASSERT_TRUE(rendered.ok());
    // The beams the crown stopped, by firing time (one beam per 5 us).
    std::vector<bool> hit(kMid360PointsPerFrame, false);
    int crown_hits = 0;
    for (size_t i = 0; i < rendered->scan.points.size(); ++i) {
      if (rendered->scan.points[i].x >= 14.0) continue;
      hit[rendered->scan.time_offset_ns[i] / 5'000] = true;
      ++crown_hits;
    }
    const double passing = 1.0 - static_cast<double>(crown_hits) / aimed;
    EXPECT_GT(passing, 0.25) << "t " << t;
    EXPECT_LT(passing, 0.75) << "t " << t;
    on_crown.push_back(hit);
  }
  int stopped = 0;
  int changed = 0;
  for (int beam = 0; beam < kMid360PointsPerFrame; ++beam) {
    stopped += on_crown[0][beam];
    changed += on_crown[0][beam] != on_crown[1][beam];
  }
  EXPECT_GT(aimed, 300);
  // About a fifth: a clump moves by a few centimetres, a third of its size.
  EXPECT_GT(changed, stopped / 10);
}

// Scene::RayFan answers as Scene::RayCast with crowns among the shapes.
TEST(FoliageTest, AFanAnswersExactlyAsRayCastAmongCrowns) {
  std::vector<Shape> shapes = {Ground(), Building({20, 5}, {3, 4}, 10)};
  for (const Eigen::Vector2d& base : {Eigen::Vector2d(8, 3), Eigen::Vector2d(-6, 9), Eigen::Vector2d(2, -12)}) {
    CrownOptions options = Crown();
    options.center = CrownCenter(base, 3.0, 2.5);
    shapes.push_back(Trunk(base, 3.0));
    shapes.push_back(FoliageAt(options, 0.3));
  }
  absl::StatusOr<Scene> scene = Scene::Create(shapes, {});
  ASSERT_TRUE(scene.ok());
  std::mt19937_64 rng(5);
  for (const Eigen::Vector3d& origin : {Eigen::Vector3d(0, 0, 6), Eigen::Vector3d(8, 3, 5)}) {
    const Scene::RayFan fan = scene->FanFrom(origin);
    for (int i = 0; i < 20'000; ++i) {
      const Eigen::Vector3d direction = RandomUnit(rng);
      const std::optional<RayHit> a = scene->RayCast(Ray{origin, direction}, 0.1, 70.0);
      const std::optional<RayHit> b = fan.RayCast(direction, 0.1, 70.0);
      ASSERT_EQ(a.has_value(), b.has_value());
      if (!a) continue;
      ASSERT_EQ(a->range, b->range);
      ASSERT_EQ(a->index, b->index);
      ASSERT_EQ(a->reflectivity, b->reflectivity);
    }
  }
}

}  // namespace
}  // namespace uavtrack::sim
