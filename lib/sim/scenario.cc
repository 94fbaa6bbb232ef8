#include "lib/sim/scenario.h"

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "lib/core/status_macros.h"
#include "lib/sim/mid360_pattern.h"
#include "lib/sim/scene.h"

namespace uavtrack::sim {

absl::StatusOr<Scenario> Scenario::Create(ScenarioSpec spec, uint64_t seed) {
  if (spec.num_scans < 1) {
    return absl::InvalidArgumentError(
        absl::StrCat(spec.name, ": num_scans = ", spec.num_scans, ": must be >= 1"));
  }
  if (!spec.observer) return absl::InvalidArgumentError(absl::StrCat(spec.name, ": no observer motion"));
  std::vector<QuadrotorModel> models;
  for (const ScenarioTarget& target : spec.targets) {
    if (!target.path) {
      return absl::InvalidArgumentError(absl::StrCat(spec.name, ": target ", target.id, " has no path"));
    }
    UAVTRACK_ASSIGN_OR_RETURN(QuadrotorModel model, MakeQuadrotor(target.scale));
    models.push_back(std::move(model));
  }
  LidarOptions lidar_options;
  lidar_options.seed = seed;
  lidar_options.airframe = spec.airframe;
  lidar_options.dropout_probability = spec.ray_dropout_probability;
  UAVTRACK_ASSIGN_OR_RETURN(LidarModel lidar, LidarModel::Create(std::move(lidar_options)));
  std::optional<PoseNoise> pose_noise;
  if (spec.pose_noise.enabled()) {
    UAVTRACK_ASSIGN_OR_RETURN(pose_noise, PoseNoise::Create(spec.pose_noise, seed));
  }
  return Scenario(std::move(spec), std::move(models), std::move(lidar), std::move(pose_noise));
}

absl::StatusOr<Scene> Scenario::SceneAt(double t_s) const {
  std::vector<Shape> shapes = spec_.scenery;
  for (const Walk& walk : spec_.pedestrians) shapes.push_back(Pedestrian(walk.PositionAt(t_s)));
  for (const SwayingCrown& crown : spec_.crowns) {
    UAVTRACK_ASSIGN_OR_RETURN(Foliage foliage, crown.At(t_s));
    shapes.push_back(std::move(foliage));
  }
  for (const ParkingVehicle& vehicle : spec_.vehicles) {
    if (const std::optional<Box> car = vehicle.At(t_s)) shapes.push_back(*car);
  }
  std::vector<Target> targets;
  targets.reserve(spec_.targets.size());
  for (size_t i = 0; i < spec_.targets.size(); ++i) {
    const ScenarioTarget& spec_target = spec_.targets[i];
    Target target;
    target.id = spec_target.id;
    target.model = models_[i];
    target.position = spec_target.path(t_s);
    target.yaw_rad = spec_target.yaw_rad;
    targets.push_back(std::move(target));
  }
  return Scene::Create(std::move(shapes), std::move(targets));
}

absl::StatusOr<SimFrame> Scenario::Next() {
  if (next_scan_ >= spec_.num_scans) {
    return absl::OutOfRangeError(
        absl::StrCat(spec_.name, " has only ", spec_.num_scans, " scans"));
  }
  const int64_t t_ns = kScenarioEpochNs + next_scan_ * kMid360FramePeriodNs;
  const double t_s = next_scan_ * (kMid360FramePeriodNs * 1e-9);
  ++next_scan_;

  UAVTRACK_ASSIGN_OR_RETURN(const Scene scene, SceneAt(t_s));
  UAVTRACK_ASSIGN_OR_RETURN(SimFrame frame,
                            RenderFrame(scene, SensorPose(spec_.observer(t_s), spec_.mount), t_ns, lidar_));
  if (pose_noise_) frame.sensor_pose = pose_noise_->Apply(frame.true_sensor_pose, t_s);
  return frame;
}

}  // namespace uavtrack::sim
