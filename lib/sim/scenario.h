// A simulated recording: an observer with an inverted (or upright) Mid-360
// flying among static scenery, walking pedestrians, swaying trees, parking
// cars and target UAVs, rendered scan by scan with exact ground truth, and
// optionally with the faults of a real system (beams that return nothing, a
// noisy ego pose). Every scenario preset (scenario_presets.h) and every
// scenario family's draw (scenario_family.h) is one ScenarioSpec; this class
// plays any of them.
#ifndef UAVTRACK_SIM_SCENARIO_H_
#define UAVTRACK_SIM_SCENARIO_H_

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "absl/status/statusor.h"
#include "lib/sim/foliage.h"
#include "lib/sim/lidar_model.h"
#include "lib/sim/observer_motion.h"
#include "lib/sim/pose_noise.h"
#include "lib/sim/quadrotor.h"
#include "lib/sim/scenery.h"
#include "lib/sim/sensor_mount.h"
#include "lib/sim/shapes.h"
#include "lib/sim/sim_frame.h"
#include "lib/sim/target_path.h"
#include "lib/sim/vehicle.h"

namespace uavtrack::sim {

// Scan k of every scenario is stamped kScenarioEpochNs + k * 100 ms: a
// plausible wall-clock time (November 2023), far from zero so that code
// which mistakes nanoseconds for seconds fails visibly.
inline constexpr int64_t kScenarioEpochNs = 1'700'000'000'000'000'000;

struct ScenarioTarget {
  int64_t id = 1;            // stable identity, as in the ground truth
  double scale = 1.0;        // of the F450 airframe (MakeQuadrotor)
  double yaw_rad = 0.0;      // constant heading: a quadrotor need not face its motion
  TargetPath path;           // its centre in G
};

struct ScenarioSpec {
  std::string name;
  std::string description;   // one line, for listings and reports
  int num_scans = 0;
  ObserverMotion observer;   // body pose in G
  SensorMount mount;
  // The observer's own airframe in the sensor frame L (LidarOptions::airframe).
  std::vector<Shape> airframe;
  std::vector<Shape> scenery;  // static, in G
  std::vector<Walk> pedestrians;
  // Scenery that moves, placed at each scan after the pedestrians: tree
  // crowns in the wind and cars that park and leave.
  std::vector<SwayingCrown> crowns;
  std::vector<ParkingVehicle> vehicles;
  std::vector<ScenarioTarget> targets;
  // The sensor's faults, none by default (and then no random number is
  // drawn for them): the probability that a beam returns nothing
  // (LidarOptions::dropout_probability), and the error of the ego pose
  // written to the log (pose_noise.h; the scan is rendered from the true
  // pose).
  double ray_dropout_probability = 0.0;
  PoseNoiseOptions pose_noise;
};

class Scenario {
 public:
  // `seed` drives the range noise, and through streams of their own the ray
  // dropout and the pose noise; the motion is part of the spec.
  // InvalidArgument for num_scans < 1, a missing observer motion or target
  // path, and the errors of MakeQuadrotor, LidarModel::Create and
  // PoseNoise::Create. Shapes and target positions are checked by
  // Scene::Create at each scan.
  static absl::StatusOr<Scenario> Create(ScenarioSpec spec, uint64_t seed);

  const ScenarioSpec& spec() const { return spec_; }
  int num_scans() const { return spec_.num_scans; }

  // The next scan with its truth; OutOfRange once num_scans have been made.
  // Its sensor_pose is the logged pose (with the spec's pose noise), its
  // true_sensor_pose the one it was rendered from.
  absl::StatusOr<SimFrame> Next();

  // The world at t_s seconds after the first scan: the scenery, the
  // pedestrians, the crowns and cars as they are then, and the targets, in
  // that order. Scene::Create's errors.
  absl::StatusOr<Scene> SceneAt(double t_s) const;

 private:
  Scenario(ScenarioSpec spec, std::vector<QuadrotorModel> models, LidarModel lidar,
           std::optional<PoseNoise> pose_noise)
      : spec_(std::move(spec)),
        models_(std::move(models)),
        lidar_(std::move(lidar)),
        pose_noise_(std::move(pose_noise)) {}

  ScenarioSpec spec_;
  std::vector<QuadrotorModel> models_;  // per target
  LidarModel lidar_;
  std::optional<PoseNoise> pose_noise_;  // only when the spec asks for it
  int next_scan_ = 0;
};

}  // namespace uavtrack::sim

#endif  // UAVTRACK_SIM_SCENARIO_H_
