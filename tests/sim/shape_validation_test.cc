#include "lib/sim/shape_validation.h"

#include <cmath>
#include <limits>
#include <variant>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "lib/sim/scene.h"
#include "tests/testing/status_matchers.h"
#include "tests/testing/test_constants.h"

namespace uavtrack::sim {
namespace {

using testing_util::IsOk;
using testing_util::StatusIs;

using testing_util::kInf;

// Within core/pose.h's 1e-3 of unit length, but not unit.
constexpr double kSlightlyLong = 1.0009;

TEST(ShapeValidationTest, NamesTheFieldAndTheRule) {
  EXPECT_THAT(ValidateShape(Box{}), IsOk());
  EXPECT_THAT(ValidateShape(Sphere{{0, 0, 0}, -1.0, 0.5}),
              StatusIs(absl::StatusCode::kInvalidArgument, "sphere radius = -1: must be > 0"));
  EXPECT_THAT(ValidateShape(Cylinder{{0, 0, 0}, {0, 0, 2}, 1, 1, 0.5}),
              StatusIs(absl::StatusCode::kInvalidArgument, "cylinder axis norm = 2: must be in"));
  EXPECT_THAT(ValidateShape(Cylinder{{0, 0, 0}, {0, 0, 1}, 1, 0, 0.5}),
              StatusIs(absl::StatusCode::kInvalidArgument, "cylinder half_length = 0"));
  EXPECT_THAT(ValidateShape(Box{{0, 0, 0}, {1, 0, 1}, Eigen::Quaterniond::Identity(), 0.5}),
              StatusIs(absl::StatusCode::kInvalidArgument, "box half_extents[1] = 0: must be > 0"));
  EXPECT_THAT(ValidateShape(Box{{0, 0, 0}, {1, 1, 1}, Eigen::Quaterniond(1.01, 0, 0, 0), 0.5}),
              StatusIs(absl::StatusCode::kInvalidArgument, "box rotation norm = 1.01"));
  EXPECT_THAT(ValidateShape(HorizontalPlane{0.0, 1.5}),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       "plane reflectivity = 1.5: must be in [0, 1]"));
  EXPECT_THAT(ValidateShape(HorizontalPlane{kInf, 0.5}),
              StatusIs(absl::StatusCode::kInvalidArgument, "plane height = inf: must be finite"));
  EXPECT_THAT(ValidateShape(Sphere{{0, NAN, 0}, 1.0, 0.5}),
              StatusIs(absl::StatusCode::kInvalidArgument, "sphere center[1] = nan: must be finite"));
  EXPECT_THAT(ValidateShape(Cylinder{{0, 0, 0}, {NAN, 0, 1}, 1, 1, 0.5}),
              StatusIs(absl::StatusCode::kInvalidArgument, "cylinder axis norm = nan"));
}

TEST(ShapeValidationTest, NormalisesRotationsAndAxesWithinTheTolerance) {
  const Eigen::Quaterniond turn(Eigen::AngleAxisd(M_PI / 6, Eigen::Vector3d::UnitZ()));
  Box box{{10, 0, 0}, {1, 2, 0.5}, turn, 0.5};
  box.rotation.coeffs() *= kSlightlyLong;
  const auto valid_box = ValidateShape(box);
  ASSERT_THAT(valid_box, IsOk());
  const Box& normalised = std::get<Box>(*valid_box);
  EXPECT_NEAR(normalised.rotation.coeffs().norm(), 1.0, 1e-15);
  EXPECT_TRUE(normalised.rotation.isApprox(turn, 1e-15));
  EXPECT_EQ(normalised.center, box.center);
  EXPECT_EQ(normalised.half_extents, box.half_extents);

  const Cylinder cylinder{{0, 0, 0}, {0, kSlightlyLong, 0}, 0.5, 2.0, 0.5};
  const auto valid_cylinder = ValidateShape(cylinder);
  ASSERT_THAT(valid_cylinder, IsOk());
  EXPECT_EQ(std::get<Cylinder>(*valid_cylinder).axis, Eigen::Vector3d::UnitY());
}

TEST(ShapeValidationTest, TheSceneCastsAgainstTheNormalisedShapes) {
  // Taken raw, the 0.09 % longer quaternion and axis move the surfaces by
  // millimetres; the scene must see exactly the unit ones.
  const Eigen::Quaterniond turn(Eigen::AngleAxisd(M_PI / 6, Eigen::Vector3d::UnitZ()));
  const Box unit_box{{10, 0, 0}, {1, 2, 0.5}, turn, 0.5};
  Box long_box = unit_box;
  long_box.rotation.coeffs() *= kSlightlyLong;
  const Cylinder unit_pole{{0, 10, 0}, Eigen::Vector3d(1, 0, 1).normalized(), 0.5, 2.0, 0.5};
  Cylinder long_pole = unit_pole;
  long_pole.axis *= kSlightlyLong;

  const Ray to_box{{0, 0.3, 0}, Eigen::Vector3d::UnitX()};
  // Along the axis onto the near cap, 8 m away.
  const Ray to_pole{unit_pole.center - 10 * unit_pole.axis, unit_pole.axis};
  // The raw shapes really are different: the test can tell.
  EXPECT_GT(std::abs(*Intersect(to_box, long_box, 0, kInf) - *Intersect(to_box, unit_box, 0, kInf)),
            1e-4);
  EXPECT_GT(
      std::abs(*Intersect(to_pole, long_pole, 0, kInf) - *Intersect(to_pole, unit_pole, 0, kInf)),
      1e-4);

  Target target{1, *MakeQuadrotor(1.0), {0, -10, 0}, 0.0};
  target.model.parts.push_back(long_box);
  const auto scene = Scene::Create({long_box, long_pole}, {target});
  ASSERT_THAT(scene, IsOk());
  EXPECT_NEAR(scene->RayCast(to_box, 0, 100)->range, *Intersect(to_box, unit_box, 0, kInf), 1e-12);
  EXPECT_NEAR(scene->RayCast(to_pole, 0, 100)->range, *Intersect(to_pole, unit_pole, 0, kInf),
              1e-12);
  const Box& part = std::get<Box>(scene->targets()[0].model.parts.back());
  EXPECT_NEAR(part.rotation.coeffs().norm(), 1.0, 1e-15);
}

}  // namespace
}  // namespace uavtrack::sim
