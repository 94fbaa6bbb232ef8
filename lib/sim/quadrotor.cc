#include "lib/sim/quadrotor.h"

#include <cmath>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"

namespace uavtrack::sim {
namespace {

// F450 dimensions, metres.
constexpr double kDiagonal = 0.45;
constexpr double kBodyHalfWidth = 0.075;
constexpr double kBodyHalfHeight = 0.035;
constexpr double kArmHalfWidth = 0.015;
constexpr double kArmHalfHeight = 0.01;
constexpr double kRotorRadius = 0.12;
constexpr double kRotorHalfThickness = 0.005;
// Propellers turn a few centimetres above the arm, on top of the motors.
constexpr double kRotorHeight = 0.03;

// Matte plastic body and arms; dark propellers.
constexpr double kBodyReflectivity = 0.35;
constexpr double kArmReflectivity = 0.4;
constexpr double kRotorReflectivity = 0.15;

}  // namespace

absl::StatusOr<QuadrotorModel> MakeQuadrotor(double scale) {
  if (!(scale > 0.0 && std::isfinite(scale))) {
    return absl::InvalidArgumentError(absl::StrCat(
        "quadrotor scale = ", scale, ": must be positive and finite"));
  }
  QuadrotorModel model;
  model.parts.push_back(Box{
      Eigen::Vector3d::Zero(),
      scale * Eigen::Vector3d(kBodyHalfWidth, kBodyHalfWidth, kBodyHalfHeight),
      Eigen::Quaterniond::Identity(), kBodyReflectivity});
  for (const double arm_yaw : {M_PI / 4, -M_PI / 4}) {
    const Eigen::Quaterniond rotation(
        Eigen::AngleAxisd(arm_yaw, Eigen::Vector3d::UnitZ()));
    model.parts.push_back(Box{
        Eigen::Vector3d::Zero(),
        scale * Eigen::Vector3d(kDiagonal / 2, kArmHalfWidth, kArmHalfHeight),
        rotation, kArmReflectivity});
    for (const double side : {1.0, -1.0}) {
      const Eigen::Vector3d tip =
          rotation * Eigen::Vector3d(side * kDiagonal / 2, 0, kRotorHeight);
      model.parts.push_back(
          Cylinder{scale * tip, Eigen::Vector3d::UnitZ(), scale * kRotorRadius,
                   scale * kRotorHalfThickness, kRotorReflectivity});
    }
  }
  return model;
}

}  // namespace uavtrack::sim
