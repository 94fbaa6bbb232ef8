#include "lib/sim/quadrotor.h"

#include <cmath>
#include <limits>
#include <optional>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "lib/sim/shape_validation.h"

namespace uavtrack::sim {
namespace {

using ::testing::HasSubstr;

// The nearest hit on any part, body frame.
std::optional<double> Nearest(const QuadrotorModel& model, const Ray& ray) {
  std::optional<double> nearest;
  for (const Shape& part : model.parts) {
    const auto t = Intersect(ray, part, 0.0, nearest.value_or(1e9));
    if (t) nearest = t;
  }
  return nearest;
}

// Straight down onto the point (x, y) of the body frame, from 10 m up.
Ray Down(double x, double y) { return Ray{{x, y, 10}, {0, 0, -1}}; }

// A point at `distance` from the centre along the diagonal between +x and +y,
// where one arm and its rotor lie.
Ray DownOnDiagonal(double distance) {
  return Down(distance / std::sqrt(2.0), distance / std::sqrt(2.0));
}

TEST(QuadrotorTest, F450HasABodyTwoArmsAndFourRotors) {
  const auto model = MakeQuadrotor();
  ASSERT_TRUE(model.ok());
  EXPECT_EQ(model->parts.size(), 7u);
  for (const Shape& part : model->parts) EXPECT_TRUE(ValidateShape(part).ok());
}

TEST(QuadrotorTest, SeenFromAbove) {
  const auto model = MakeQuadrotor();
  ASSERT_TRUE(model.ok());
  // Body top at 3.5 cm.
  EXPECT_NEAR(*Nearest(*model, Down(0, 0)), 10 - 0.035, 1e-9);
  // Rotor disk over the motor at 0.225 m: its top at 3 + 0.5 cm.
  EXPECT_NEAR(*Nearest(*model, DownOnDiagonal(0.225)), 10 - 0.035, 1e-9);
  // The rotor's rim, 0.12 m beyond the motor.
  EXPECT_TRUE(Nearest(*model, DownOnDiagonal(0.225 + 0.119)).has_value());
  EXPECT_FALSE(Nearest(*model, DownOnDiagonal(0.225 + 0.121)).has_value());
  // Between two arms, outside the body and the rotors: nothing.
  EXPECT_FALSE(Nearest(*model, Down(0.2, 0)).has_value());
}

TEST(QuadrotorTest, SeenFromTheSide) {
  const auto model = MakeQuadrotor();
  ASSERT_TRUE(model.ok());
  // Along -x through the centre: the body's face at x = 0.075.
  EXPECT_NEAR(*Nearest(*model, Ray{{10, 0, 0}, {-1, 0, 0}}), 10 - 0.075, 1e-9);
  // Beside the body, the arm along the diagonal y = x, 3 cm wide.
  EXPECT_NEAR(*Nearest(*model, Ray{{10, 0.12, 0}, {-1, 0, 0}}),
              10 - (0.12 + 0.015 * std::sqrt(2.0)), 1e-9);
  // Above the body, at the rotors' height: the rotors at +-0.159 m in y are
  // 1 cm thick edge-on.
  EXPECT_TRUE(Nearest(*model, Ray{{10, 0.159, 0.03}, {-1, 0, 0}}).has_value());
  EXPECT_FALSE(Nearest(*model, Ray{{10, 0.159, 0.05}, {-1, 0, 0}}).has_value());
}

TEST(QuadrotorTest, ScaleShrinksEveryLength) {
  const auto tello = MakeQuadrotor(0.5);
  ASSERT_TRUE(tello.ok());
  EXPECT_NEAR(*Nearest(*tello, Down(0, 0)), 10 - 0.0175, 1e-9);
  EXPECT_TRUE(Nearest(*tello, DownOnDiagonal(0.5 * 0.344)).has_value());
  EXPECT_FALSE(Nearest(*tello, DownOnDiagonal(0.5 * 0.346)).has_value());
}

TEST(QuadrotorTest, RejectsABadScale) {
  EXPECT_THAT(MakeQuadrotor(0.0).status().message(), HasSubstr("scale = 0"));
  EXPECT_EQ(MakeQuadrotor(-1.0).status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(MakeQuadrotor(std::numeric_limits<double>::quiet_NaN()).status().code(),
            absl::StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace uavtrack::sim
