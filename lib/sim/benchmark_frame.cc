#include "lib/sim/benchmark_frame.h"

#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "lib/config/field_checks.h"
#include "lib/core/status_macros.h"
#include "lib/sim/lidar_model.h"
#include "lib/sim/quadrotor.h"
#include "lib/sim/scene.h"
#include "lib/sim/scenery.h"
#include "lib/sim/sensor_mount.h"

namespace uavtrack::sim {
namespace {

// Inner half-width of the courtyard and height of its buildings: every beam
// of the inverted sensor, up to 7 degrees above the horizon, meets a wall
// within 32 m, well inside the walls' 60 m reach (MaxRangeForReflectivity at
// the buildings' 0.45).
constexpr double kCourtyardHalfWidth = 22.0;
constexpr double kBuildingHeight = 20.0;
constexpr double kWallThickness = 2.0;
constexpr int64_t kFrameTimeNs = 1'700'000'000'000'000'000;

std::vector<Shape> Courtyard() {
  const double reach = kCourtyardHalfWidth + kWallThickness;
  const double middle = kCourtyardHalfWidth + kWallThickness / 2;
  std::vector<Shape> shapes = {
      Ground(),
      Building({0.0, middle}, {reach, kWallThickness / 2}, kBuildingHeight),
      Building({0.0, -middle}, {reach, kWallThickness / 2}, kBuildingHeight),
      Building({middle, 0.0}, {kWallThickness / 2, reach}, kBuildingHeight),
      Building({-middle, 0.0}, {kWallThickness / 2, reach}, kBuildingHeight),
      Pole({6.0, -6.0}, 8.0),
      Pedestrian({-4.0, 7.0}),
  };
  for (const std::vector<Shape>& tree :
       {Tree({12.0, 14.0}, 3.0, 2.5), Tree({-14.0, -4.0}, 2.5, 2.0)}) {
    shapes.insert(shapes.end(), tree.begin(), tree.end());
  }
  return shapes;
}

}  // namespace

absl::StatusOr<SimFrame> MakeBenchmarkFrame(uint64_t seed,
                                            double observer_height_m) {
  UAVTRACK_RETURN_IF_ERROR(config::CheckAbove(
      "observer_height_m", observer_height_m, 0.0, /*inclusive=*/false));
  UAVTRACK_ASSIGN_OR_RETURN(const QuadrotorModel f450, MakeQuadrotor(1.0));
  std::vector<Target> targets;
  for (const Eigen::Vector3d& position :
       {Eigen::Vector3d(8.0, 3.0, 5.0), Eigen::Vector3d(-12.0, 10.0, 7.0),
        Eigen::Vector3d(5.0, -18.0, 4.0), Eigen::Vector3d(-18.0, -12.0, 8.0),
        Eigen::Vector3d(20.0, 10.0, 3.0)}) {
    targets.push_back(
        Target{static_cast<int64_t>(targets.size()) + 1, f450, position, 0.0});
  }
  UAVTRACK_ASSIGN_OR_RETURN(const Scene scene,
                            Scene::Create(Courtyard(), std::move(targets)));

  LidarOptions options;
  options.seed = seed;
  UAVTRACK_ASSIGN_OR_RETURN(LidarModel lidar, LidarModel::Create(options));
  Pose body;
  body.position = Eigen::Vector3d(0.0, 0.0, observer_height_m);
  body.orientation = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ());
  const SensorMount inverted{Eigen::Vector3d::Zero(), /*inverted=*/true};
  return RenderFrame(scene, SensorPose(body, inverted), kFrameTimeNs, lidar);
}

}  // namespace uavtrack::sim
