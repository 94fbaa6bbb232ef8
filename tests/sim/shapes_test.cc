#include "lib/sim/shapes.h"

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/testing/test_constants.h"

namespace uavtrack::sim {
namespace {

using ::testing::DoubleNear;
using ::testing::Optional;

using testing_util::kInf;
constexpr double kTol = 1e-9;

Ray MakeRay(const Eigen::Vector3d& origin, const Eigen::Vector3d& toward) {
  return Ray{origin, toward.normalized()};
}

TEST(ShapesTest, PlaneIsHitWhereTheRayReachesItsHeight) {
  const HorizontalPlane ground{0.0, 0.2};
  EXPECT_THAT(Intersect(MakeRay({0, 0, 10}, {0, 0, -1}), ground, 0, kInf),
              Optional(DoubleNear(10.0, kTol)));
  EXPECT_THAT(Intersect(MakeRay({0, 0, 10}, {1, 0, -1}), ground, 0, kInf),
              Optional(DoubleNear(10.0 * std::sqrt(2.0), kTol)));
  EXPECT_THAT(Intersect(MakeRay({0, 0, -3}, {0, 0, 1}), ground, 0, kInf),
              Optional(DoubleNear(3.0, kTol)));
}

TEST(ShapesTest, PlaneIsMissedParallelAwayOrOutOfRange) {
  const HorizontalPlane ground{0.0, 0.2};
  EXPECT_EQ(Intersect(MakeRay({0, 0, 10}, {1, 0, 0}), ground, 0, kInf), std::nullopt);
  EXPECT_EQ(Intersect(MakeRay({0, 0, 10}, {0, 0, 1}), ground, 0, kInf), std::nullopt);
  EXPECT_EQ(Intersect(MakeRay({0, 0, 10}, {0, 0, -1}), ground, 0, 9.9), std::nullopt);
  EXPECT_EQ(Intersect(MakeRay({0, 0, 10}, {0, 0, -1}), ground, 10.1, kInf), std::nullopt);
}

TEST(ShapesTest, SphereFrontAndBackAndInside) {
  const Sphere sphere{{10, 0, 0}, 2.0, 0.5};
  const Ray along_x = MakeRay({0, 0, 0}, {1, 0, 0});
  EXPECT_THAT(Intersect(along_x, sphere, 0, kInf), Optional(DoubleNear(8.0, kTol)));
  // Past the front surface the back surface is the nearest crossing.
  EXPECT_THAT(Intersect(along_x, sphere, 9.0, kInf), Optional(DoubleNear(12.0, kTol)));
  // From the centre the ray leaves through the surface at one radius.
  EXPECT_THAT(Intersect(MakeRay({10, 0, 0}, {0, 1, 1}), sphere, 0, kInf),
              Optional(DoubleNear(2.0, kTol)));
  EXPECT_EQ(Intersect(MakeRay({0, 0, 0}, {-1, 0, 0}), sphere, 0, kInf), std::nullopt);
}

TEST(ShapesTest, SphereGrazing) {
  const Sphere sphere{{10, 0, 0}, 2.0, 0.5};
  // A ray passing at distance d from the centre meets the surface at
  // 10 - sqrt(r^2 - d^2).
  const double inside = 2.0 * (1 - 1e-6);
  EXPECT_THAT(Intersect(MakeRay({0, inside, 0}, {1, 0, 0}), sphere, 0, kInf),
              Optional(DoubleNear(10.0 - std::sqrt(4.0 - inside * inside), 1e-6)));
  EXPECT_EQ(Intersect(MakeRay({0, 2.0 * (1 + 1e-6), 0}, {1, 0, 0}), sphere, 0, kInf), std::nullopt);
}

TEST(ShapesTest, AxisAlignedBoxFacesAndInside) {
  const Box box{{10, 0, 0}, {1, 2, 3}, Eigen::Quaterniond::Identity(), 0.5};
  EXPECT_THAT(Intersect(MakeRay({0, 0, 0}, {1, 0, 0}), box, 0, kInf),
              Optional(DoubleNear(9.0, kTol)));
  EXPECT_THAT(Intersect(MakeRay({10, 0, 10}, {0, 0, -1}), box, 0, kInf),
              Optional(DoubleNear(7.0, kTol)));
  // From inside, the exit face.
  EXPECT_THAT(Intersect(MakeRay({10, 0, 0}, {0, 1, 0}), box, 0, kInf),
              Optional(DoubleNear(2.0, kTol)));
  // Parallel to a face: just inside the slab hits, just outside misses.
  EXPECT_THAT(Intersect(MakeRay({0, 1.999, 0}, {1, 0, 0}), box, 0, kInf),
              Optional(DoubleNear(9.0, kTol)));
  EXPECT_EQ(Intersect(MakeRay({0, 2.001, 0}, {1, 0, 0}), box, 0, kInf), std::nullopt);
  EXPECT_EQ(Intersect(MakeRay({0, 0, 0}, {-1, 0, 0}), box, 0, kInf), std::nullopt);
  EXPECT_EQ(Intersect(MakeRay({0, 0, 0}, {1, 0, 0}), box, 0, 8.9), std::nullopt);
}

TEST(ShapesTest, RotatedBoxIsADiamondFromAbove) {
  // A unit cube turned 45 degrees about z: its cross-section is the diamond
  // |x| + |y| <= sqrt(2).
  const Box box{{0, 0, 0},
                {1, 1, 1},
                Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 4, Eigen::Vector3d::UnitZ())),
                0.5};
  const double corner = std::sqrt(2.0);
  EXPECT_THAT(Intersect(MakeRay({-10, 0, 0}, {1, 0, 0}), box, 0, kInf),
              Optional(DoubleNear(10.0 - corner, kTol)));
  // y = 1.2 lies outside the unturned cube but inside the diamond.
  EXPECT_THAT(Intersect(MakeRay({-10, 1.2, 0}, {1, 0, 0}), box, 0, kInf),
              Optional(DoubleNear(10.0 - (corner - 1.2), kTol)));
  EXPECT_EQ(Intersect(MakeRay({-10, 1.45, 0}, {1, 0, 0}), box, 0, kInf), std::nullopt);
  // Tipped about y instead: the top is the ridge z = sqrt(2) at x = 0.
  const Box tipped{{0, 0, 0},
                   {1, 1, 1},
                   Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 4, Eigen::Vector3d::UnitY())),
                   0.5};
  EXPECT_THAT(Intersect(MakeRay({0, 0, 10}, {0, 0, -1}), tipped, 0, kInf),
              Optional(DoubleNear(10.0 - corner, kTol)));
  EXPECT_THAT(Intersect(MakeRay({0.5, 0, 10}, {0, 0, -1}), tipped, 0, kInf),
              Optional(DoubleNear(10.0 - (corner - 0.5), kTol)));
}

TEST(ShapesTest, RotationTurnsTheBoxsAxesIntoTheFrame) {
  // A 10 m by 0.2 m plank turned 30 degrees about z: its long axis runs
  // along (cos 30, sin 30, 0) (center + rotation * p_box), not along the
  // (cos 30, -sin 30, 0) that the inverse rotation would give.
  const double angle = M_PI / 6;
  const Box plank{{0, 0, 0},
                  {5, 0.1, 0.1},
                  Eigen::Quaterniond(Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitZ())),
                  0.5};
  const Eigen::Vector3d along(std::cos(angle), std::sin(angle), 0);
  const Eigen::Vector3d mirrored(std::cos(angle), -std::sin(angle), 0);
  for (const double s : {4.0, -4.0, 2.0}) {
    const Eigen::Vector3d above = s * along + Eigen::Vector3d(0, 0, 10);
    EXPECT_THAT(Intersect(MakeRay(above, {0, 0, -1}), plank, 0, kInf),
                Optional(DoubleNear(9.9, kTol)))
        << s;
    EXPECT_EQ(Intersect(MakeRay(s * mirrored + Eigen::Vector3d(0, 0, 10), {0, 0, -1}), plank, 0,
                        kInf),
              std::nullopt)
        << s;
  }
  // Along its length from beyond the end: the end face, 5 m from the centre.
  EXPECT_THAT(Intersect(Ray{-20 * along, along}, plank, 0, kInf), Optional(DoubleNear(15.0, kTol)));
}

TEST(ShapesTest, CylinderSideAndCaps) {
  const Cylinder pole{{0, 0, 0}, Eigen::Vector3d::UnitZ(), 1.0, 2.0, 0.5};
  EXPECT_THAT(Intersect(MakeRay({-10, 0, 0}, {1, 0, 0}), pole, 0, kInf),
              Optional(DoubleNear(9.0, kTol)));
  // Down the axis and parallel to it: the top cap.
  EXPECT_THAT(Intersect(MakeRay({0, 0, 10}, {0, 0, -1}), pole, 0, kInf),
              Optional(DoubleNear(8.0, kTol)));
  EXPECT_THAT(Intersect(MakeRay({0.9, 0, 10}, {0, 0, -1}), pole, 0, kInf),
              Optional(DoubleNear(8.0, kTol)));
  EXPECT_EQ(Intersect(MakeRay({1.1, 0, 10}, {0, 0, -1}), pole, 0, kInf), std::nullopt);
  // Up through the bottom cap.
  EXPECT_THAT(Intersect(MakeRay({0, 0.5, -5}, {0, 0, 1}), pole, 0, kInf),
              Optional(DoubleNear(3.0, kTol)));
  // Beside the side but above the top: the side's infinite extension would
  // be hit, the finite cylinder is not.
  EXPECT_EQ(Intersect(MakeRay({-10, 0, 2.1}, {1, 0, 0}), pole, 0, kInf), std::nullopt);
}

TEST(ShapesTest, CylinderEnteredThroughACapLeavesThroughTheSide) {
  const Cylinder pole{{0, 0, 0}, Eigen::Vector3d::UnitZ(), 1.0, 2.0, 0.5};
  // From (0, 0, 2.5) at 45 degrees down: the top cap at x = 0.5, then the
  // side at x = 1, z = 1.5.
  const Ray ray = MakeRay({0, 0, 2.5}, {1, 0, -1});
  EXPECT_THAT(Intersect(ray, pole, 0, kInf), Optional(DoubleNear(0.5 * std::sqrt(2.0), kTol)));
  EXPECT_THAT(Intersect(ray, pole, 0.8, kInf), Optional(DoubleNear(std::sqrt(2.0), kTol)));
}

TEST(ShapesTest, CylinderFromInside) {
  const Cylinder pole{{0, 0, 0}, Eigen::Vector3d::UnitZ(), 1.0, 2.0, 0.5};
  EXPECT_THAT(Intersect(MakeRay({0, 0, 0}, {1, 0, 0}), pole, 0, kInf),
              Optional(DoubleNear(1.0, kTol)));
  EXPECT_THAT(Intersect(MakeRay({0, 0, 0}, {0, 0, 1}), pole, 0, kInf),
              Optional(DoubleNear(2.0, kTol)));
}

TEST(ShapesTest, CylinderWithAnArbitraryAxis) {
  // A horizontal pole along (1, 1, 0): seen from above, its top line is
  // z = radius.
  const Eigen::Vector3d axis = Eigen::Vector3d(1, 1, 0).normalized();
  const Cylinder pole{{0, 0, 0}, axis, 0.5, 3.0, 0.5};
  EXPECT_THAT(Intersect(MakeRay({0, 0, 10}, {0, 0, -1}), pole, 0, kInf),
              Optional(DoubleNear(9.5, kTol)));
  const Eigen::Vector3d along_axis_2_5 = 2.5 * axis;
  EXPECT_THAT(
      Intersect(MakeRay(along_axis_2_5 + Eigen::Vector3d(0, 0, 10), {0, 0, -1}), pole, 0, kInf),
      Optional(DoubleNear(9.5, kTol)));
  EXPECT_EQ(Intersect(MakeRay(3.5 * axis + Eigen::Vector3d(0, 0, 10), {0, 0, -1}), pole, 0, kInf),
            std::nullopt);
  // Along the axis: the cap, 3 m from the centre.
  EXPECT_THAT(Intersect(Ray{-10 * axis, axis}, pole, 0, kInf), Optional(DoubleNear(7.0, kTol)));
}

TEST(ShapesTest, FlatCylinderIsARotorDisk) {
  const Cylinder disk{{0, 0, 0}, Eigen::Vector3d::UnitZ(), 0.12, 0.005, 0.2};
  EXPECT_THAT(Intersect(MakeRay({0.1, 0, 1}, {0, 0, -1}), disk, 0, kInf),
              Optional(DoubleNear(0.995, kTol)));
  // Edge-on, the disk is 1 cm thick.
  EXPECT_THAT(Intersect(MakeRay({-1, 0, 0.004}, {1, 0, 0}), disk, 0, kInf),
              Optional(DoubleNear(0.88, kTol)));
  EXPECT_EQ(Intersect(MakeRay({-1, 0, 0.006}, {1, 0, 0}), disk, 0, kInf), std::nullopt);
}

TEST(ShapesTest, CylinderGrazing) {
  const Cylinder pole{{0, 0, 0}, Eigen::Vector3d::UnitZ(), 1.0, 2.0, 0.5};
  const double inside = 1 - 1e-6;
  EXPECT_THAT(Intersect(MakeRay({-10, inside, 0}, {1, 0, 0}), pole, 0, kInf),
              Optional(DoubleNear(10.0 - std::sqrt(1 - inside * inside), 1e-6)));
  EXPECT_EQ(Intersect(MakeRay({-10, 1 + 1e-6, 0}, {1, 0, 0}), pole, 0, kInf), std::nullopt);
}

TEST(ShapesTest, ShapeVariantDispatchesAndCarriesReflectivity) {
  const Shape sphere = Sphere{{5, 0, 0}, 1.0, 0.7};
  EXPECT_THAT(Intersect(MakeRay({0, 0, 0}, {1, 0, 0}), sphere, 0, kInf),
              Optional(DoubleNear(4.0, kTol)));
  EXPECT_EQ(Reflectivity(sphere), 0.7);
  EXPECT_EQ(Reflectivity(Shape{HorizontalPlane{0.0, 0.25}}), 0.25);
}

TEST(ShapesTest, BoundsEncloseTheShape) {
  EXPECT_EQ(BoundsOf(HorizontalPlane{}), std::nullopt);
  const auto box = BoundsOf(Box{{1, 2, 3}, {1, 2, 2}, Eigen::Quaterniond::Identity(), 0.5});
  ASSERT_TRUE(box.has_value());
  EXPECT_EQ(box->center, Eigen::Vector3d(1, 2, 3));
  EXPECT_DOUBLE_EQ(box->radius, 3.0);
  const auto cylinder = BoundsOf(Cylinder{{0, 0, 0}, Eigen::Vector3d::UnitZ(), 3, 4, 0.5});
  ASSERT_TRUE(cylinder.has_value());
  EXPECT_DOUBLE_EQ(cylinder->radius, 5.0);
}

TEST(ShapesTest, MayIntersectRejectsOnlyCertainMisses) {
  const BoundingSphere bounds{{10, 0, 0}, 1.0};
  EXPECT_TRUE(MayIntersect(MakeRay({0, 0, 0}, {1, 0, 0}), bounds, 0, kInf));
  EXPECT_FALSE(MayIntersect(MakeRay({0, 0, 0}, {-1, 0, 0}), bounds, 0, kInf));
  EXPECT_FALSE(MayIntersect(MakeRay({0, 1.5, 0}, {1, 0, 0}), bounds, 0, kInf));
  EXPECT_FALSE(MayIntersect(MakeRay({0, 0, 0}, {1, 0, 0}), bounds, 0, 8.9));
  EXPECT_FALSE(MayIntersect(MakeRay({0, 0, 0}, {1, 0, 0}), bounds, 11.1, kInf));
  EXPECT_TRUE(MayIntersect(MakeRay({10, 0, 0}, {0, 1, 0}), bounds, 0, kInf));

  // Whenever a shape is hit, its bounding sphere must admit the ray.
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  const std::vector<Shape> shapes = {
      Box{{0, 0, 0}, {1, 0.2, 0.5}, Eigen::Quaterniond(0.9, 0.1, 0.3, 0.2).normalized(), 0.5},
      Cylinder{{0, 0, 0}, Eigen::Vector3d(1, 2, 3).normalized(), 0.3, 1.0, 0.5},
      Sphere{{0, 0, 0}, 0.8, 0.5}};
  int hits = 0;
  for (int i = 0; i < 10000; ++i) {
    const Ray ray{3 * Eigen::Vector3d(u(rng), u(rng), u(rng)),
                  Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized()};
    for (const Shape& shape : shapes) {
      const auto t = Intersect(ray, shape, 0.1, 4.0);
      if (!t) continue;
      ++hits;
      EXPECT_TRUE(MayIntersect(ray, *BoundsOf(shape), 0.1, 4.0));
    }
  }
  EXPECT_GT(hits, 500);
}

}  // namespace
}  // namespace uavtrack::sim
