#include "lib/sim/scene.h"

#include <cmath>
#include <limits>
#include <optional>
#include <random>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/sim/test_targets.h"

namespace uavtrack::sim {
namespace {

using ::testing::HasSubstr;

constexpr double kFar = 100.0;

Ray Along(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction) {
  return Ray{origin, direction.normalized()};
}

TEST(SceneTest, ReturnsTheNearestStaticShapeWhateverTheOrder) {
  const Sphere near{{5, 0, 0}, 1.0, 0.3};
  const Sphere far{{10, 0, 0}, 1.0, 0.6};
  const auto scene = Scene::Create({far, near}, {});
  ASSERT_TRUE(scene.ok());
  const auto hit = scene->RayCast(Along({0, 0, 0}, {1, 0, 0}), 0.0, kFar);
  ASSERT_TRUE(hit.has_value());
  EXPECT_NEAR(hit->range, 4.0, 1e-12);
  EXPECT_EQ(hit->reflectivity, 0.3);
  EXPECT_EQ(hit->kind, HitKind::kStatic);
  EXPECT_EQ(hit->index, 1);
}

TEST(SceneTest, RangeLimits) {
  const auto scene = Scene::Create({Sphere{{5, 0, 0}, 1.0, 0.3}}, {});
  ASSERT_TRUE(scene.ok());
  const Ray ray = Along({0, 0, 0}, {1, 0, 0});
  EXPECT_FALSE(scene->RayCast(ray, 0.0, 3.9).has_value());
  // Past the front surface only the back surface remains.
  EXPECT_NEAR(scene->RayCast(ray, 4.5, kFar)->range, 6.0, 1e-12);
  EXPECT_FALSE(scene->RayCast(ray, 6.5, kFar).has_value());
}

TEST(SceneTest, TargetHitsAreLabelledWithTheTarget) {
  const auto scene =
      Scene::Create({Box{{20, 0, 0}, {1, 5, 5}, Eigen::Quaterniond::Identity(), 0.5}},
                    {QuadrotorAt(7, {50, 50, 50}), QuadrotorAt(3, {10, 0, 0})});
  ASSERT_TRUE(scene.ok());
  const auto hit = scene->RayCast(Along({0, 0, 0}, {1, 0, 0}), 0.0, kFar);
  ASSERT_TRUE(hit.has_value());
  EXPECT_EQ(hit->kind, HitKind::kTarget);
  EXPECT_EQ(hit->index, 1);
  EXPECT_EQ(scene->targets()[hit->index].id, 3);
  EXPECT_NEAR(hit->range, 10 - 0.075, 1e-12);  // the body's face
  // Passing through the ignored target, the ray reaches the wall behind.
  const auto behind = scene->RayCast(Along({0, 0, 0}, {1, 0, 0}), 0.0, kFar, 3);
  ASSERT_TRUE(behind.has_value());
  EXPECT_EQ(behind->kind, HitKind::kStatic);
  EXPECT_NEAR(behind->range, 19.0, 1e-12);
}

TEST(SceneTest, YawTurnsTheTarget) {
  // At yaw 0 the arms lie along the diagonals, a rotor over (0.159, 0.159);
  // at 45 degrees they lie along x and y, a rotor over (0.225, 0).
  const double d = 0.225 / std::sqrt(2.0);
  const Ray onto_diagonal = Along({10 + d, d, 5}, {0, 0, -1});
  const Ray onto_x_axis = Along({10.225, 0, 5}, {0, 0, -1});
  const auto straight = Scene::Create({}, {QuadrotorAt(1, {10, 0, 0}, 0.0)});
  const auto turned = Scene::Create({}, {QuadrotorAt(1, {10, 0, 0}, M_PI / 4)});
  ASSERT_TRUE(straight.ok() && turned.ok());
  EXPECT_NEAR(straight->RayCast(onto_diagonal, 0, kFar)->range, 5 - 0.035, 1e-9);
  EXPECT_FALSE(straight->RayCast(onto_x_axis, 0, kFar).has_value());
  EXPECT_FALSE(turned->RayCast(onto_diagonal, 0, kFar).has_value());
  EXPECT_NEAR(turned->RayCast(onto_x_axis, 0, kFar)->range, 5 - 0.035, 1e-9);
}

// The nearest hit over every shape and part with no pruning: what RayCast
// must return.
std::optional<double> BruteForce(const Scene& scene, const Ray& ray, double min_range,
                                 double max_range) {
  std::optional<double> nearest;
  auto consider = [&](std::optional<double> t) {
    if (t && (!nearest || *t < *nearest)) nearest = t;
  };
  for (const Shape& shape : scene.static_shapes()) {
    consider(Intersect(ray, shape, min_range, max_range));
  }
  for (const Target& target : scene.targets()) {
    const Eigen::Quaterniond to_body(Eigen::AngleAxisd(-target.yaw_rad, Eigen::Vector3d::UnitZ()));
    const Ray in_body{to_body * (ray.origin - target.position), to_body * ray.direction};
    for (const Shape& part : target.model.parts) {
      consider(Intersect(in_body, part, min_range, max_range));
    }
  }
  return nearest;
}

TEST(SceneTest, PruningNeverChangesTheAnswer) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  auto random_vector = [&](double scale) {
    return Eigen::Vector3d(scale * u(rng), scale * u(rng), scale * u(rng));
  };
  const Eigen::Vector3d middle(0, 0, 3);
  std::vector<Shape> shapes = {HorizontalPlane{0.0, 0.2}};
  for (int i = 0; i < 10; ++i) {
    shapes.push_back(Box{middle + random_vector(8),
                         Eigen::Vector3d(1.5, 1.5, 1.5) + random_vector(1),
                         Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized(), 0.4});
    shapes.push_back(Cylinder{middle + random_vector(8), random_vector(1).normalized(),
                              0.3 + 0.2 * u(rng), 1 + 0.5 * u(rng), 0.4});
    shapes.push_back(Sphere{middle + random_vector(8), 1 + 0.5 * u(rng), 0.4});
  }
  std::vector<Target> targets;
  for (int i = 0; i < 6; ++i)
    targets.push_back(QuadrotorAt(i, middle + random_vector(6), 3 * u(rng)));
  const auto scene = Scene::Create(shapes, targets);
  ASSERT_TRUE(scene.ok());

  int hits = 0;
  int target_hits = 0;
  for (int i = 0; i < 20000; ++i) {
    // Rays from around the middle of the scene; every tenth aimed near a
    // target so that the small targets are hit often enough to matter.
    const Eigen::Vector3d origin = middle + random_vector(2);
    const Eigen::Vector3d toward =
        i % 10 == 0 ? targets[(i / 10) % 6].position + random_vector(0.2) - origin
                    : random_vector(1);
    const Ray ray{origin, toward.normalized()};
    const auto expected = BruteForce(*scene, ray, 0.1, 40.0);
    const auto hit = scene->RayCast(ray, 0.1, 40.0);
    ASSERT_EQ(hit.has_value(), expected.has_value()) << i;
    if (!hit) continue;
    ++hits;
    target_hits += hit->kind == HitKind::kTarget;
    EXPECT_DOUBLE_EQ(hit->range, *expected) << i;
  }
  EXPECT_GT(hits, 10000);
  EXPECT_GT(target_hits, 100);
}

// A fan's answer equals RayCast's bit for bit: its sectors may only leave
// out objects a ray certainly misses. Rays from several origins, one of them
// inside bounding spheres (among the targets) and one inside a building,
// in random directions and the ones where sector arithmetic breaks: along
// -x (azimuth +-pi, where the sectors wrap), along +x, straight up and down,
// and within a hair of vertical.
TEST(SceneTest, AFanAnswersExactlyAsRayCast) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  auto random_vector = [&](double scale) {
    return Eigen::Vector3d(scale * u(rng), scale * u(rng), scale * u(rng));
  };
  std::vector<Shape> shapes = {HorizontalPlane{0.0, 0.2}, Box{Eigen::Vector3d(-6, 0, 5),
                                                              Eigen::Vector3d(1, 8, 5),
                                                              Eigen::Quaterniond::Identity(), 0.4}};
  for (int i = 0; i < 12; ++i) {
    shapes.push_back(Box{Eigen::Vector3d(0, 0, 4) + random_vector(15), Eigen::Vector3d(1, 2, 3) + random_vector(0.5),
                         Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized(), 0.4});
    shapes.push_back(Cylinder{Eigen::Vector3d(0, 0, 4) + random_vector(15), random_vector(1).normalized(),
                              0.2 + 0.1 * u(rng), 2 + u(rng), 0.4});
    shapes.push_back(Sphere{Eigen::Vector3d(0, 0, 4) + random_vector(15), 1.5 + u(rng), 0.15});
  }
  std::vector<Target> targets;
  for (int i = 0; i < 8; ++i) targets.push_back(QuadrotorAt(i, Eigen::Vector3d(3, 0, 8) + random_vector(1.5), u(rng)));
  const auto scene = Scene::Create(shapes, targets);
  ASSERT_TRUE(scene.ok()) << scene.status();

  const std::vector<Eigen::Vector3d> origins = {Eigen::Vector3d(0, 0, 10), Eigen::Vector3d(3, 0, 8),
                                                Eigen::Vector3d(-6, 0, 5), Eigen::Vector3d(12, -7, 2)};
  std::vector<Eigen::Vector3d> directions = {-Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitX(),
                                             Eigen::Vector3d::UnitZ(), -Eigen::Vector3d::UnitZ(),
                                             Eigen::Vector3d(1e-9, 0, 1).normalized(),
                                             Eigen::Vector3d(-1, 1e-12, 0).normalized(),
                                             Eigen::Vector3d(-1, -1e-12, 0).normalized()};
  for (int i = 0; i < 20000; ++i) directions.push_back(random_vector(1).normalized());
  int hits = 0, target_hits = 0;
  for (const Eigen::Vector3d& origin : origins) {
    const Scene::RayFan fan = scene->FanFrom(origin);
    for (size_t k = 0; k < directions.size(); ++k) {
      // Every 7th ray aimed at a target, so that the small ones are hit.
      Eigen::Vector3d d = directions[k];
      if (k % 7 == 6) d = (targets[k % targets.size()].position + random_vector(0.3) - origin).normalized();
      const std::optional<RayHit> expected = scene->RayCast(Ray{origin, d}, 0.1, 60.0);
      const std::optional<RayHit> got = fan.RayCast(d, 0.1, 60.0);
      ASSERT_EQ(got.has_value(), expected.has_value()) << "origin " << origin.transpose() << " ray " << k;
      if (!got) continue;
      ++hits;
      target_hits += got->kind == HitKind::kTarget;
      ASSERT_EQ(got->range, expected->range) << k;  // bit for bit
      ASSERT_EQ(got->kind, expected->kind) << k;
      ASSERT_EQ(got->index, expected->index) << k;
      ASSERT_EQ(got->reflectivity, expected->reflectivity) << k;
    }
  }
  EXPECT_GT(hits, 40000);
  EXPECT_GT(target_hits, 500);
}

TEST(SceneTest, RejectsBadContentNamingIt) {
  EXPECT_THAT(Scene::Create({Sphere{}, Sphere{{0, 0, 0}, 0.0, 0.5}}, {}).status().message(),
              HasSubstr("static shape 1: sphere radius"));
  EXPECT_THAT(
      Scene::Create({}, {QuadrotorAt(4, {0, 0, 0}), QuadrotorAt(4, {1, 0, 0})}).status().message(),
      HasSubstr("target 1 (id 4): repeated id"));
  Target flat = QuadrotorAt(5, {0, 0, 0});
  flat.model.parts.push_back(HorizontalPlane{});
  EXPECT_THAT(Scene::Create({}, {flat}).status().message(),
              HasSubstr("target 0 (id 5) part 7: a target part must be bounded"));
  EXPECT_THAT(Scene::Create({}, {QuadrotorAt(6, {std::numeric_limits<double>::infinity(), 0, 0})})
                  .status()
                  .message(),
              HasSubstr("must be finite"));
}

}  // namespace
}  // namespace uavtrack::sim
