#include "lib/sim/lidar_model.h"

#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <utility>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"

namespace uavtrack::sim {
namespace {

// The data sheet's two points.
constexpr double kDimReflectivity = 0.1;
constexpr double kDimRange = 40.0;
constexpr double kBrightReflectivity = 0.8;
constexpr double kBrightRange = 70.0;

// MaxRangeForReflectivity of the last few reflectivities met: its pow was a
// tenth of a frame, and a scene has only a handful of surfaces' values. The
// four emitters take turns, so successive beams hit different surfaces.
class ReachCache {
 public:
  double Of(double reflectivity) {
    for (const Entry& entry : entries_) {
      if (entry.reflectivity == reflectivity) return entry.reach;
    }
    entries_[next_] = {reflectivity, MaxRangeForReflectivity(reflectivity)};
    const double reach = entries_[next_].reach;
    next_ = (next_ + 1) % entries_.size();
    return reach;
  }

 private:
  // NaN equals no reflectivity: an empty entry is never found.
  struct Entry {
    double reflectivity = std::numeric_limits<double>::quiet_NaN();
    double reach = 0.0;
  };
  std::array<Entry, 8> entries_;
  size_t next_ = 0;  // the entry to replace next
};

}  // namespace

double MaxRangeForReflectivity(double reflectivity) {
  static const double exponent =
      std::log(kBrightRange / kDimRange) /
      std::log(kBrightReflectivity / kDimReflectivity);
  return kDimRange * std::pow(reflectivity / kDimReflectivity, exponent);
}

absl::StatusOr<LidarModel> LidarModel::Create(LidarOptions options) {
  if (!(options.range_noise_stddev_m >= 0.0 &&
        std::isfinite(options.range_noise_stddev_m))) {
    return absl::InvalidArgumentError(
        absl::StrCat("range_noise_stddev_m = ", options.range_noise_stddev_m,
                     ": must be finite and >= 0"));
  }
  if (!(options.min_range_m >= 0.0 && std::isfinite(options.min_range_m))) {
    return absl::InvalidArgumentError(absl::StrCat(
        "min_range_m = ", options.min_range_m, ": must be finite and >= 0"));
  }
  if (!(options.dropout_probability >= 0.0 && options.dropout_probability <= 1.0)) {
    return absl::InvalidArgumentError(absl::StrCat(
        "dropout_probability = ", options.dropout_probability, ": must be in [0, 1]"));
  }
  absl::StatusOr<Scene> airframe = Scene::Create(options.airframe, {});
  if (!airframe.ok()) {
    return absl::InvalidArgumentError(
        absl::StrCat("airframe: ", airframe.status().message()));
  }
  return LidarModel(std::move(options), *std::move(airframe));
}

absl::StatusOr<RenderedScan> LidarModel::Render(const Scene& scene,
                                                const Pose& sensor_pose,
                                                int64_t t_ns) {
  // Nothing, however bright, returns from beyond this.
  static const double kFarthestReturn = MaxRangeForReflectivity(1.0);

  const absl::StatusOr<Pose> pose = ValidatePose(sensor_pose);
  if (!pose.ok()) {
    return absl::InvalidArgumentError(
        absl::StrCat("sensor ", pose.status().message()));
  }
  RenderedScan out;
  out.scan.t_ns = t_ns;
  out.scan.sensor_id = options_.sensor_id;
  out.returns_per_target.assign(scene.targets().size(), 0);
  const std::vector<PatternDirection> shots = pattern_.NextFrame();
  out.scan.points.reserve(shots.size());
  out.scan.time_offset_ns.reserve(shots.size());
  // Every beam leaves the sensor: fans from its origin in L and in G test
  // each beam only against what lies in its direction, with the same results
  // as Scene::RayCast.
  const Scene::RayFan airframe_fan = airframe_.FanFrom(Eigen::Vector3d::Zero());
  const Scene::RayFan world_fan = scene.FanFrom(pose->position);
  ReachCache reach;
  const double dropout = options_.dropout_probability;
  for (const PatternDirection& shot : shots) {
    if (dropout > 0.0 && UnitUniform(dropout_rng_) < dropout) continue;
    // The airframe is cast in L, the world in G; the nearer hit stops the
    // beam.
    const std::optional<RayHit> airframe_hit = airframe_fan.RayCast(
        shot.direction, options_.min_range_m, kFarthestReturn);
    const std::optional<RayHit> world_hit = world_fan.RayCast(
        pose->orientation * shot.direction, options_.min_range_m,
        airframe_hit ? airframe_hit->range : kFarthestReturn);
    const std::optional<RayHit>& hit = world_hit ? world_hit : airframe_hit;
    if (!hit || hit->range > reach.Of(hit->reflectivity)) continue;
    // Noise can carry a return just past the blind zone into it, or with no
    // blind zone behind the sensor; the sensor reports neither, so the point
    // is dropped (after its draw, which keeps the stream as documented).
    const double range =
        hit->range + options_.range_noise_stddev_m * unit_normal_(rng_);
    if (range <= options_.min_range_m) continue;
    if (world_hit && world_hit->kind == HitKind::kTarget) {
      ++out.returns_per_target[world_hit->index];
    }
    const Eigen::Vector3d p = range * shot.direction;
    out.scan.points.push_back({static_cast<float>(p.x()),
                               static_cast<float>(p.y()),
                               static_cast<float>(p.z()),
                               static_cast<float>(255.0 * hit->reflectivity)});
    out.scan.time_offset_ns.push_back(shot.time_offset_ns);
  }
  return out;
}

}  // namespace uavtrack::sim
