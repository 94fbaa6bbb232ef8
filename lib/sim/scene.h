// The simulated world at one instant: static scenery and target UAVs, and the
// ray caster that tells the LiDAR model what each beam hits first.
#ifndef UAVTRACK_SIM_SCENE_H_
#define UAVTRACK_SIM_SCENE_H_

#include <cstdint>
#include <optional>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "absl/status/statusor.h"
#include "lib/sim/quadrotor.h"
#include "lib/sim/shapes.h"

namespace uavtrack::sim {

struct Target {
  int64_t id = 0;  // stable identity, as in TargetTruth
  QuadrotorModel model;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // body centre
  double yaw_rad = 0.0;  // heading: rotation of the body about the z axis
};

enum class HitKind { kStatic, kTarget };

struct RayHit {
  double range = 0.0;  // distance along the ray, metres
  double reflectivity = 0.0;
  HitKind kind = HitKind::kStatic;
  // Index into static_shapes() or targets(), according to kind.
  int index = 0;
};

// Immutable: a moving world is a new Scene per instant, which is cheap for a
// few dozen objects and keeps every query free of time.
class Scene {
 public:
  // The scene keeps the shapes and target parts as ValidateShape returns them
  // (rotations and axes normalised). InvalidArgument naming the static shape
  // or target (by index) whose shape fails ValidateShape, a target part that
  // is an unbounded plane, a non-finite target position or yaw, or a repeated
  // target id.
  static absl::StatusOr<Scene> Create(std::vector<Shape> static_shapes,
                                      std::vector<Target> targets);

  // The nearest surface the ray (unit direction) crosses at a distance in
  // (min_range, max_range), or nothing. `ignored_target`, if set, is a target
  // id the ray passes through.
  std::optional<RayHit> RayCast(
      const Ray& ray, double min_range, double max_range,
      std::optional<int64_t> ignored_target = std::nullopt) const;

  const std::vector<Shape>& static_shapes() const { return static_shapes_; }
  const std::vector<Target>& targets() const { return targets_; }

  // Many rays from one origin, as every beam of a LiDAR frame leaves the
  // sensor: RayFan::RayCast gives exactly RayCast's answer, only faster.
  class RayFan;
  RayFan FanFrom(const Eigen::Vector3d& origin) const;

 private:
  // RayCast's test of one static shape and of one target: a hit nearer than
  // `nearest` replaces `hit` and shrinks `nearest`.
  void CastAtStatic(size_t i, const Ray& ray, double min_range,
                    double& nearest, std::optional<RayHit>& hit) const;
  void CastAtTarget(size_t i, const Ray& ray, double min_range,
                    double& nearest, std::optional<RayHit>& hit) const;

  // What RayCast needs per target, computed once.
  struct PlacedTarget {
    BoundingSphere bounds;
    Eigen::Quaterniond world_to_body;
  };

  Scene(std::vector<Shape> static_shapes,
        std::vector<std::optional<BoundingSphere>> static_bounds,
        std::vector<Target> targets, std::vector<PlacedTarget> placed)
      : static_shapes_(std::move(static_shapes)),
        static_bounds_(std::move(static_bounds)),
        targets_(std::move(targets)),
        placed_(std::move(placed)) {}

  std::vector<Shape> static_shapes_;
  std::vector<std::optional<BoundingSphere>> static_bounds_;  // per shape
  std::vector<Target> targets_;
  std::vector<PlacedTarget> placed_;  // per target
};

// The objects a ray from the fan's origin can reach, sorted by azimuth: the
// full circle of azimuth around the origin is cut into kBins sectors, and
// each sector lists the objects whose bounding sphere, seen from the origin,
// reaches into it (into all: the unbounded plane, a sphere around the
// origin, one whose cone of directions takes in the vertical; a vertical ray
// tests every object). A ray then tests only its own sector's objects, in
// the order RayCast tests them (static shapes, then targets, by index), with
// RayCast's own tests: what it leaves out is only objects the ray certainly
// misses, so the answer is the same bit for bit. Building the fan costs a
// few trigonometric functions per object.
//
// Keeps a pointer to the scene: it must not outlive it.
class Scene::RayFan {
 public:
  // Scene::RayCast(Ray{origin, direction}, min_range, max_range); the
  // direction has unit length, as a Ray's.
  std::optional<RayHit> RayCast(const Eigen::Vector3d& direction,
                                double min_range, double max_range) const;

 private:
  friend class Scene;
  // Sectors equal in PseudoAzimuth (scene.cc), not in angle: 1.8-3.6
  // degrees each.
  static constexpr int kBins = 128;

  explicit RayFan(const Scene& scene, const Eigen::Vector3d& origin)
      : scene_(&scene), origin_(origin) {}

  const Scene* scene_;
  Eigen::Vector3d origin_;
  // Sector b lists objects_[bin_start_[b], bin_start_[b + 1]): static shape
  // i as i, target i as static_shapes().size() + i, ascending.
  std::vector<int> bin_start_;
  std::vector<int> objects_;
};

}  // namespace uavtrack::sim

#endif  // UAVTRACK_SIM_SCENE_H_
