#include "lib/sim/scenario_family.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "lib/core/status_macros.h"
#include "lib/sim/family_layout.h"
#include "lib/sim/mid360_pattern.h"
#include "lib/sim/mocap_track.h"
#include "lib/sim/portable_random.h"
#include "lib/sim/scene.h"
#include "lib/sim/scenery.h"
#include "lib/sim/sensor_mount.h"

namespace uavtrack::sim {
namespace {

constexpr double kScanS = kMid360FramePeriodNs * 1e-9;
constexpr double kDurationS = kFamilyScans * kScanS;
// Paths are checked every half second: at 4 m/s a target moves 2 m between
// checks, the clearance kept around it.
constexpr double kCheckStepS = 0.5;
constexpr int kChecks = static_cast<int>(kDurationS / kCheckStepS);
constexpr double kSizeClasses[3] = {0.56, 1.0, 1.22};
constexpr double kTargetClearanceM = 2.0;
// Beyond every surface's reach (MaxRangeForReflectivity(1) is 70.4 m): a
// car appears and disappears out of sight.
constexpr double kRoadHalfLengthM = 80.0;
constexpr double kMaxSightShare = 0.03;  // mast: per building or tree
// No target may be hidden by scenery at more than this share of its checks:
// a wall or building may hide a target for a while, never for the scenario.
constexpr double kMaxHiddenShare = 0.5;
constexpr int kMaxPathDraws = 400;
// The highest point a target beside a wall must come down to: walls are 4-12
// m high, and the wall's target passes below its top.
constexpr double kWallReachM = 10.0;

struct Range {
  double lo;
  double hi;
};
struct IntRange {
  int lo;
  int hi;
};

enum class Family { kUrban, kPark, kPatrol, kMast };

// What makes one family differ from another (scenario_family.h).
struct FamilyConfig {
  Family family;
  Range observer_height_m;
  bool inverted;
  bool moving;
  // The path centres' elevation in G from the sensor, degrees.
  Range centre_elevation_deg;
  // Every checked height of a target: absolute (mast) or, when
  // `ceiling_above_observer` is set, from lo up to the observer's height
  // plus that.
  Range target_z_m;
  double ceiling_above_observer;
  IntRange buildings;
  Range building_height_m;
  Range building_half_m;
  IntRange walls;
  IntRange trees;
  IntRange vehicles;
  double noise_scale;
  bool sky_behind_targets;
};

const FamilyConfig& ConfigOf(Family family) {
  static const FamilyConfig kConfigs[] = {
      {Family::kUrban, {8, 16}, true, false, {-45, 3}, {1.5, 0}, 3.0, {3, 6}, {6, 20}, {3, 9}, {1, 2}, {2, 5},
       {0, 2}, 1.0, false},
      {Family::kPark, {6, 14}, true, false, {-45, 3}, {1.5, 0}, 3.0, {0, 1}, {3, 6}, {2, 4}, {0, 0}, {4, 10},
       {1, 2}, 1.0, false},
      {Family::kPatrol, {8, 15}, true, true, {-45, 3}, {1.5, 0}, 3.0, {2, 5}, {6, 20}, {3, 9}, {0, 1}, {3, 7},
       {0, 2}, 2.0, false},
      {Family::kMast, {1.5, 4}, false, false, {3, 45}, {3, 25}, 0.0, {2, 5}, {6, 20}, {3, 9}, {0, 0}, {2, 6},
       {0, 2}, 1.0, true},
  };
  return kConfigs[static_cast<int>(family)];
}

// A recorded flight and what placing it needs.
struct Flight {
  MocapTrack track;
  Eigen::Vector3d middle;  // of its bounding box
  double duration_s;
  double mean_speed_mps;
};

absl::StatusOr<Flight> LoadFlight(const std::string& path) {
  UAVTRACK_ASSIGN_OR_RETURN(MocapTrack track, MocapTrack::Load(path));
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo;
  double length = 0.0;
  Eigen::Vector3d previous = track.PositionAtMirrored(track.start_ns());
  for (int64_t t = track.start_ns(); t <= track.end_ns(); t += 100'000'000) {
    const Eigen::Vector3d p = track.PositionAtMirrored(t);
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
    length += (p - previous).norm();
    previous = p;
  }
  const double duration = (track.end_ns() - track.start_ns()) * 1e-9;
  return Flight{std::move(track), (lo + hi) / 2, duration, length / duration};
}

// The perimeter of FigureEightPath's curve (x = a sin u, y = b sin u cos u).
double FigureEightPerimeter(double half_length, double width) {
  constexpr int kSteps = 720;
  double length = 0.0;
  Eigen::Vector2d previous(0.0, 0.0);
  for (int k = 1; k <= kSteps; ++k) {
    const double u = 2.0 * M_PI * k / kSteps;
    const Eigen::Vector2d p(half_length * std::sin(u), width * std::sin(u) * std::cos(u));
    length += (p - previous).norm();
    previous = p;
  }
  return length;
}

// Distance from a point to a (possibly turned) box.
double DistanceToBox(const Eigen::Vector3d& p, const Box& box) {
  const Eigen::Vector3d local = box.rotation.conjugate() * (p - box.center);
  return (local.cwiseAbs() - box.half_extents).cwiseMax(0.0).norm();
}

Footprint FootprintOf(const Box& box) {
  const Eigen::Vector3d x = box.rotation * Eigen::Vector3d::UnitX();
  return Footprint{box.center.head<2>(), box.half_extents.head<2>(), std::atan2(x.y(), x.x()), 0.0,
                   box.center.z() - box.half_extents.z(), box.center.z() + box.half_extents.z()};
}

const char* const kPathKinds[] = {"holybro", "autel", "tello", "patrol", "circle", "figure-eight"};

// One family draw in progress: everything is drawn from rng_, in the order
// of Run's steps.
class Drawer {
 public:
  Drawer(Family family, std::string name, uint64_t seed, const FamilyOptions& options)
      : config_(ConfigOf(family)),
        name_(std::move(name)),
        seed_(seed),
        options_(options),
        rng_(DeriveSeed(seed, kFamilyDrawStream + static_cast<uint64_t>(family))) {}

  absl::StatusOr<FamilyScenario> Run();

 private:
  double U(Range r) { return Uniform(rng_, r.lo, r.hi); }
  double U(double lo, double hi) { return Uniform(rng_, lo, hi); }
  int I(IntRange r) { return UniformInt(rng_, r.lo, r.hi); }
  double Angle() { return Uniform(rng_, 0.0, 2.0 * M_PI); }
  // Where the observer's body is at t = 0: distances "from the observer".
  Eigen::Vector2d ObserverXy() const { return out_.spec.observer(0.0).position.head<2>(); }
  // The highest a target may fly.
  double TargetCeiling() const {
    return config_.ceiling_above_observer > 0.0 ? out_.draw.observer_height_m + config_.ceiling_above_observer
                                                : config_.target_z_m.hi;
  }
  Eigen::Vector2d AtDistance(double distance) {
    const double azimuth = Angle();
    return ObserverXy() + distance * Eigen::Vector2d(std::cos(azimuth), std::sin(azimuth));
  }

  void DrawObserver();
  HoverSway DrawSway();
  absl::Status DrawTargets(int walls);
  absl::StatusOr<TargetPath> DrawPath(FamilyTarget& target);
  double PathScore(const TargetPath& path, double scale, bool beside_wall) const;
  absl::StatusOr<const Flight*> FlightOf(int kind);
  void PlaceWalls(int count);
  std::optional<FamilyWall> WallBeside(size_t target, const std::vector<Eigen::Vector3d>& positions);
  void AddTargetsToLayout();
  void PlaceRoad();
  void PlaceBuildings();
  absl::Status PlaceTrees();
  void PlacePoles();
  void PlaceWalks();
  void DrawFaults();
  double SightShare(const Shape& shape) const;
  std::optional<std::vector<std::vector<bool>>> HiddenWith(const std::vector<Shape>& shapes) const;
  double MeasureBackground() const;
  std::string Describe() const;

  const FamilyConfig& config_;
  std::string name_;
  uint64_t seed_;
  FamilyOptions options_;
  std::mt19937_64 rng_;
  FamilyScenario out_;
  SiteLayout layout_;
  std::vector<Pose> sensor_;  // at k * kCheckStepS, k < kChecks
  // Per target, where it is at each check, and whether the scenery placed
  // so far stands on the line of sight to it there.
  std::vector<std::vector<Eigen::Vector3d>> target_at_;
  std::vector<std::vector<bool>> hidden_;
  std::array<std::unique_ptr<Flight>, 3> flights_;  // loaded when first drawn
};

absl::StatusOr<FamilyScenario> Drawer::Run() {
  out_.spec.name = absl::StrCat(name_, "-s", seed_);
  out_.spec.num_scans = options_.num_scans > 0 ? options_.num_scans : kFamilyScans;
  out_.spec.scenery = {Ground()};
  DrawObserver();
  const int walls = I(config_.walls);
  UAVTRACK_RETURN_IF_ERROR(DrawTargets(walls));
  for (const ScenarioTarget& target : out_.spec.targets) {
    std::vector<Eigen::Vector3d> at;
    for (int k = 0; k < kChecks; ++k) at.push_back(target.path(k * kCheckStepS));
    target_at_.push_back(std::move(at));
    hidden_.emplace_back(kChecks, false);
  }
  PlaceWalls(walls);
  AddTargetsToLayout();
  PlaceRoad();
  PlaceBuildings();
  UAVTRACK_RETURN_IF_ERROR(PlaceTrees());
  PlacePoles();
  PlaceWalks();
  DrawFaults();
  if (config_.sky_behind_targets) out_.draw.background_fraction = MeasureBackground();
  out_.spec.description = Describe();
  return std::move(out_);
}

HoverSway Drawer::DrawSway() {
  HoverSway sway;
  if (!config_.inverted) {
    // A mast does not drift or turn; it only trembles in the wind.
    sway.drift_amplitude_m = Eigen::Vector3d::Zero();
    sway.tilt_amplitude_rad = U(0.0, 0.1) * kDegToRad;
    sway.yaw_rate_rad_per_s = 0.0;
    sway.initial_yaw_rad = Angle();
    return sway;
  }
  sway.drift_amplitude_m = Eigen::Vector3d(U(0.1, 0.35), U(0.1, 0.35), U(0.05, 0.2));
  sway.drift_period_s = Eigen::Vector3d(U(15, 35), U(15, 35), U(15, 35));
  sway.drift_phase_rad = Eigen::Vector3d(Angle(), Angle(), Angle());
  sway.tilt_amplitude_rad = U(0.5, 2.0) * kDegToRad;
  sway.roll_period_s = U(5, 9);
  sway.pitch_period_s = U(9, 13);
  sway.pitch_phase_rad = Angle();
  sway.yaw_rate_rad_per_s = U(-3, 3) * kDegToRad;
  sway.initial_yaw_rad = Angle();
  return sway;
}

void Drawer::DrawObserver() {
  const double height = U(config_.observer_height_m);
  out_.draw.observer_height_m = height;
  out_.draw.observer_moves = config_.moving;
  HoverSway sway = DrawSway();
  const Eigen::Vector3d centre(0.0, 0.0, height);
  TargetPath route = FixedPath(centre);
  if (config_.moving) {
    const double speed = U(0.5, 2.0);
    if (Bernoulli(rng_, 0.5)) {
      const double length = U(10, 40);
      const double heading = Angle();
      const Eigen::Vector3d half = length / 2 * Eigen::Vector3d(std::cos(heading), std::sin(heading), 0.0);
      route = PatrolPath(centre - half, centre + half, speed, U(0, 1));
    } else {
      const double radius = U(6, 15);
      const double sense = Bernoulli(rng_, 0.5) ? 1.0 : -1.0;
      route = CirclePath(centre, radius, sense * 2.0 * M_PI * radius / speed, Angle());
    }
    sway.yaw_rate_rad_per_s = U(-2, 2) * kDegToRad;
    sway.yaw_swing_amplitude_rad = U(20, 60) * kDegToRad;
    sway.yaw_swing_period_s = U(40, 90);
    sway.yaw_swing_phase_rad = Angle();
  }
  ScenarioSpec& spec = out_.spec;
  spec.observer = SwayingFlight(route, sway);
  if (config_.inverted) {
    spec.mount = InvertedUnderBody();
    spec.airframe = LandingGearAroundInvertedSensor();
  } else {
    spec.mount = SensorMount{Eigen::Vector3d::Zero(), /*inverted=*/false};
  }
  for (int k = 0; k < kChecks; ++k) {
    sensor_.push_back(SensorPose(spec.observer(k * kCheckStepS), spec.mount));
    // Nothing stands under the observer or in its way (a mast: around it).
    if (k == 0 || config_.moving) {
      layout_.Add(Footprint{sensor_.back().position.head<2>(), Eigen::Vector2d::Zero(), 0.0,
                            config_.inverted ? 4.0 : 2.0});
    }
  }
}

absl::StatusOr<const Flight*> Drawer::FlightOf(int kind) {
  if (!flights_[kind]) {
    UAVTRACK_ASSIGN_OR_RETURN(
        Flight flight, LoadFlight(absl::StrCat(options_.mocap_dir, "/", kPathKinds[kind], "_track_1.csv")));
    flights_[kind] = std::make_unique<Flight>(std::move(flight));
  }
  return flights_[kind].get();
}

// The first `walls` targets (or all, if fewer) will fly beside a wall.
absl::Status Drawer::DrawTargets(int walls) {
  const int n = UniformInt(rng_, 1, 5);
  // Which targets hover: one or two, in most scenarios.
  std::vector<int> order(n);
  for (int i = 0; i < n; ++i) order[i] = i;
  std::vector<bool> hovers(n, false);
  if (Bernoulli(rng_, 0.8)) {
    const int count = std::min(n, UniformInt(rng_, 1, 2));
    for (int j = 0; j < count; ++j) {
      std::swap(order[j], order[UniformInt(rng_, j, n - 1)]);
      hovers[order[j]] = true;
    }
  }
  for (int i = 0; i < n; ++i) {
    FamilyTarget target;
    target.id = i + 1;
    target.scale = kSizeClasses[UniformInt(rng_, 0, 2)];
    const double yaw = Angle();
    std::optional<FamilyHover> hover;
    HoverJitter jitter;
    if (hovers[i]) {
      const double duration = U(10, 60);
      hover = FamilyHover{U(kHoverRampS + 3.0, kDurationS - duration - kHoverRampS - 3.0), duration};
      jitter.amplitude_m = Eigen::Vector3d(U(0.02, 0.05), U(0.02, 0.05), U(0.01, 0.03));
      jitter.period_s = Eigen::Vector3d(U(1.5, 4), U(1.5, 4), U(1.5, 4));
      jitter.phase_rad = Eigen::Vector3d(Angle(), Angle(), Angle());
      target.hovers.push_back(*hover);
    }
    // Paths are drawn until one keeps every promise, or the best of them if
    // none does (the tests check that 50 seeds of each family keep them).
    TargetPath best_path;
    FamilyTarget best = target;
    double best_score = -1.0;
    for (int attempt = 0; attempt < kMaxPathDraws && best_score < 3.0; ++attempt) {
      FamilyTarget candidate = target;
      UAVTRACK_ASSIGN_OR_RETURN(TargetPath path, DrawPath(candidate));
      if (hover) path = WithHover(std::move(path), hover->start_s, hover->duration_s, jitter);
      const double score = PathScore(path, target.scale, i < walls);
      if (score <= best_score) continue;
      best_score = score;
      best_path = std::move(path);
      best = std::move(candidate);
    }
    out_.spec.targets.push_back(ScenarioTarget{best.id, best.scale, yaw, std::move(best_path)});
    out_.draw.targets.push_back(std::move(best));
  }
  return absl::OkStatus();
}

absl::StatusOr<TargetPath> Drawer::DrawPath(FamilyTarget& target) {
  const int kind = UniformInt(rng_, 0, 5);
  target.path_kind = kPathKinds[kind];
  const double range = U(5, MaxTargetRangeM(target.scale));
  const double sensor_z = sensor_[0].position.z();
  // Centres 1.5 m inside the heights allowed: a path climbs and sinks.
  const double z_lo = config_.target_z_m.lo + 1.5;
  const double z_hi = TargetCeiling() - 1.5;
  auto elevation_of = [&](double z) { return std::asin(std::clamp((z - sensor_z) / range, -1.0, 1.0)); };
  const double el_lo = std::max(config_.centre_elevation_deg.lo * kDegToRad, elevation_of(z_lo));
  const double el_hi = std::min(config_.centre_elevation_deg.hi * kDegToRad, elevation_of(z_hi));
  const double elevation = U(el_lo, std::max(el_lo, el_hi));
  const double azimuth = Angle();
  const Eigen::Vector3d centre =
      sensor_[0].position + range * Eigen::Vector3d(std::cos(elevation) * std::cos(azimuth),
                                                    std::cos(elevation) * std::sin(azimuth), std::sin(elevation));
  target.centre_range_m = range;
  const double heading = Angle();
  TargetPath path;
  if (kind < 3) {
    UAVTRACK_ASSIGN_OR_RETURN(const Flight* flight, FlightOf(kind));
    target.mean_speed_mps = flight->mean_speed_mps;
    path = RecordedPath(flight->track, -flight->middle, U(0.0, flight->duration_s));
  } else {
    const double speed = U(0.5, 4.0);
    target.mean_speed_mps = speed;
    if (kind == 3) {
      const double length = U(6, 30);
      const double climb = U(-1.5, 1.5);
      path = PatrolPath({-length / 2, 0.0, -climb / 2}, {length / 2, 0.0, climb / 2}, speed, U(0, 1));
    } else if (kind == 4) {
      const double radius = U(3, 12);
      const double sense = Bernoulli(rng_, 0.5) ? 1.0 : -1.0;
      path = CirclePath(Eigen::Vector3d::Zero(), radius, sense * 2.0 * M_PI * radius / speed, Angle());
    } else {
      const double half_length = U(4, 14);
      const double width = U(3, 10);
      const double period = FigureEightPerimeter(half_length, width) / speed;
      path = FigureEightPath(Eigen::Vector3d::Zero(), half_length, width, period, Angle());
    }
  }
  return Turned(std::move(path), heading, centre);
}

// How well a path keeps the promises of scenario_family.h, each scoring 1
// when kept: the range at t = 0 (MaxTargetRangeM of the target's `scale`);
// range and height at every check (the
// fraction kept); in view at 3 checks in 4 (the fraction of that); and, for
// a path to run beside a wall, dipping under kWallReachM somewhere (all or
// nothing, with the height's point). 3 when all are kept.
double Drawer::PathScore(const TargetPath& path, double scale, bool beside_wall) const {
  const double farthest = MaxTargetRangeM(scale);
  const double start_range = (path(0.0) - sensor_[0].position).norm();
  const double z_lo = config_.target_z_m.lo;
  const double z_hi = TargetCeiling();
  int in_bounds = 0;
  int in_view = 0;
  double lowest = 1e300;
  for (int k = 0; k < kChecks; ++k) {
    const Eigen::Vector3d p = path(k * kCheckStepS);
    const Eigen::Vector3d offset = p - sensor_[k].position;
    const double range = offset.norm();
    in_bounds += range >= 3.0 && range <= farthest + 5.0 && p.z() >= z_lo && p.z() <= z_hi;
    in_view += InMid360FieldOfView(sensor_[k].orientation.conjugate() * offset);
    lowest = std::min(lowest, p.z());
  }
  if (beside_wall && lowest > kWallReachM) in_bounds = std::min(in_bounds, kChecks - 1);
  return (start_range >= 5.0 && start_range <= farthest) + static_cast<double>(in_bounds) / kChecks +
         std::min(1.0, in_view / (0.75 * kChecks));
}

// The target's positions at every scan time of the family's length.
std::vector<Eigen::Vector3d> AtScanTimes(const TargetPath& path) {
  std::vector<Eigen::Vector3d> positions;
  positions.reserve(kFamilyScans);
  for (int k = 0; k < kFamilyScans; ++k) positions.push_back(path(k * kScanS));
  return positions;
}

std::optional<FamilyWall> Drawer::WallBeside(size_t target, const std::vector<Eigen::Vector3d>& positions) {
  // Along the path's main horizontal direction, on one side of it.
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const Eigen::Vector3d& p : positions) mean += p.head<2>();
  mean /= static_cast<double>(positions.size());
  Eigen::Matrix2d scatter = Eigen::Matrix2d::Zero();
  for (const Eigen::Vector3d& p : positions) scatter += (p.head<2>() - mean) * (p.head<2>() - mean).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eigen(scatter);
  const Eigen::Vector2d along = eigen.eigenvectors().col(1);
  const Eigen::Vector2d side = (Bernoulli(rng_, 0.5) ? 1.0 : -1.0) * Eigen::Vector2d(-along.y(), along.x());
  double lowest = 1e300;
  for (const Eigen::Vector3d& p : positions) lowest = std::min(lowest, p.z());
  const double height = U(std::clamp(lowest + 1.0, 4.0, 12.0), 12.0);
  const double length = U(8, 20);
  const double gap = U(1, 3);
  // The wall stands `gap` beyond the path's farthest excursion towards it
  // below its top, and reaches along the path past that point.
  int farthest = -1;
  for (size_t k = 0; k < positions.size(); ++k) {
    if (positions[k].z() > height - 0.5) continue;
    if (farthest < 0 || (positions[k].head<2>() - mean).dot(side) > (positions[farthest].head<2>() - mean).dot(side)) {
      farthest = static_cast<int>(k);
    }
  }
  if (farthest < 0) return std::nullopt;
  const Eigen::Vector2d at = positions[farthest].head<2>() - mean;
  const Eigen::Vector2d centre = mean + (at.dot(along) + U(-length / 2 + 1, length / 2 - 1)) * along +
                                 (at.dot(side) + gap + 0.15) * side;
  Box wall = Building(centre, {length / 2, 0.15}, height);
  wall.rotation = Eigen::AngleAxisd(std::atan2(along.y(), along.x()), Eigen::Vector3d::UnitZ());
  double nearest = 1e300;
  for (const Eigen::Vector3d& p : positions) nearest = std::min(nearest, DistanceToBox(p, wall));
  if (nearest < 1.0 || nearest > 3.0) return std::nullopt;
  if (!layout_.IsFree(FootprintOf(wall), 1.0)) return std::nullopt;
  for (size_t other = 0; other < target_at_.size(); ++other) {
    if (other == target) continue;
    for (const Eigen::Vector3d& p : target_at_[other]) {
      if (DistanceToBox(p, wall) < 1.0) return std::nullopt;
    }
  }
  return FamilyWall{wall, out_.spec.targets[target].id, gap, nearest};
}

void Drawer::PlaceWalls(int count) {
  const size_t n = out_.spec.targets.size();
  std::vector<std::vector<Eigen::Vector3d>> positions(n);
  for (int w = 0; w < count; ++w) {
    // Beside a different target each, while there are enough.
    for (size_t attempt = 0; attempt < 100; ++attempt) {
      const size_t target = (w + attempt) % n;
      if (positions[target].empty()) positions[target] = AtScanTimes(out_.spec.targets[target].path);
      const std::optional<FamilyWall> wall = WallBeside(target, positions[target]);
      if (!wall) continue;
      std::optional<std::vector<std::vector<bool>>> hidden = HiddenWith({wall->box});
      if (!hidden) continue;
      hidden_ = *std::move(hidden);
      out_.spec.scenery.push_back(wall->box);
      layout_.Add(FootprintOf(wall->box));
      out_.draw.walls.push_back(*wall);
      break;
    }
  }
}

void Drawer::AddTargetsToLayout() {
  for (const std::vector<Eigen::Vector3d>& at : target_at_) {
    for (const Eigen::Vector3d& p : at) {
      layout_.Add(Footprint{p.head<2>(), Eigen::Vector2d::Zero(), 0.0, 0.0, p.z() - 1.0, p.z() + 1.0});
    }
  }
}

void Drawer::PlaceRoad() {
  const int count = I(config_.vehicles);
  if (count == 0) return;
  for (int attempt = 0; attempt < 100; ++attempt) {
    const double heading = Angle();
    const double offset = U(8, 25);
    const Eigen::Vector2d along(std::cos(heading), std::sin(heading));
    const Eigen::Vector2d foot = ObserverXy() + offset * Eigen::Vector2d(-along.y(), along.x());
    const Footprint corridor{foot, {kRoadHalfLengthM, 3.5}, heading, 0.0, 0.0, 2.0};
    if (!layout_.IsFree(corridor, 0.5)) continue;
    layout_.Add(corridor);
    std::vector<double> spots;
    for (int v = 0; v < count; ++v) {
      // Parked 10-30 m from the observer, 8 m or more from another car.
      for (int tries = 0; tries < 50; ++tries) {
        const double distance = U(std::max(offset + 0.5, 10.0), 30.0);
        const double spot = (Bernoulli(rng_, 0.5) ? 1.0 : -1.0) * std::sqrt(distance * distance - offset * offset);
        if (std::any_of(spots.begin(), spots.end(), [&](double s) { return std::abs(s - spot) < 8.0; })) continue;
        spots.push_back(spot);
        ParkingVehicle car;
        car.road_from = foot - kRoadHalfLengthM * along;
        car.road_to = foot + kRoadHalfLengthM * along;
        car.park_at_m = kRoadHalfLengthM + spot;
        car.speed_mps = U(4, 10);
        car.arrive_s = U(-15, 50);
        car.park_s = U(20, 40);
        out_.spec.vehicles.push_back(car);
        break;
      }
    }
    return;
  }
}

void Drawer::PlaceBuildings() {
  const int count = I(config_.buildings);
  for (int attempt = 0; attempt < 100 * count && static_cast<int>(out_.draw.buildings.size()) < count; ++attempt) {
    const Eigen::Vector2d centre = AtDistance(U(10, 36));
    const Eigen::Vector2d half(U(config_.building_half_m), U(config_.building_half_m));
    Box building = Building(centre, half, U(config_.building_height_m));
    building.rotation = Eigen::AngleAxisd(U(0, M_PI / 2), Eigen::Vector3d::UnitZ());
    if (!layout_.IsFree(FootprintOf(building), kTargetClearanceM)) continue;
    if (config_.sky_behind_targets && SightShare(building) > kMaxSightShare) continue;
    std::optional<std::vector<std::vector<bool>>> hidden = HiddenWith({building});
    if (!hidden) continue;
    hidden_ = *std::move(hidden);
    out_.spec.scenery.push_back(building);
    layout_.Add(FootprintOf(building));
    out_.draw.buildings.push_back(building);
  }
}

absl::Status Drawer::PlaceTrees() {
  const int count = I(config_.trees);
  for (int attempt = 0; attempt < 100 * count && out_.draw.trees < count; ++attempt) {
    const Eigen::Vector2d base = AtDistance(U(5, 35));
    const double trunk = U(2, 4);
    const double radius = U(1.5, 3.5);
    const Eigen::Vector3d centre = CrownCenter(base, trunk, radius);
    const Footprint footprint{base, Eigen::Vector2d::Zero(), 0.0, radius, 0.0, centre.z() + radius};
    if (!layout_.IsFree(footprint, 1.5)) continue;
    if (config_.sky_behind_targets && SightShare(Sphere{centre, radius}) > kMaxSightShare) continue;
    // The crown as a solid ball: most of its clumps' shadows, and then some.
    std::optional<std::vector<std::vector<bool>>> hidden = HiddenWith({Sphere{centre, radius}, Trunk(base, trunk)});
    if (!hidden) continue;
    CrownOptions crown;
    crown.center = centre;
    crown.radius_m = radius;
    crown.optical_depth = U(0.8, 2.0);
    crown.sway_amplitude_m = U(0.02, 0.06);
    crown.sway_period_s = U(1.5, 4);
    crown.seed = rng_();
    UAVTRACK_ASSIGN_OR_RETURN(SwayingCrown swaying, SwayingCrown::Create(crown));
    hidden_ = *std::move(hidden);
    out_.spec.scenery.push_back(Trunk(base, trunk));
    out_.spec.crowns.push_back(std::move(swaying));
    layout_.Add(footprint);
    ++out_.draw.trees;
  }
  return absl::OkStatus();
}

void Drawer::PlacePoles() {
  const int count = UniformInt(rng_, 2, 8);
  for (int attempt = 0; attempt < 100 * count && out_.draw.poles < count; ++attempt) {
    const Eigen::Vector2d base = AtDistance(U(4, 35));
    const double height = U(4, 10);
    const Footprint footprint{base, Eigen::Vector2d::Zero(), 0.0, 0.1, 0.0, height};
    if (!layout_.IsFree(footprint, 1.0)) continue;
    std::optional<std::vector<std::vector<bool>>> hidden = HiddenWith({Pole(base, height)});
    if (!hidden) continue;
    hidden_ = *std::move(hidden);
    out_.spec.scenery.push_back(Pole(base, height));
    layout_.Add(footprint);
    ++out_.draw.poles;
  }
}

void Drawer::PlaceWalks() {
  const int count = UniformInt(rng_, 2, 8);
  for (int attempt = 0; attempt < 100 * count && static_cast<int>(out_.spec.pedestrians.size()) < count; ++attempt) {
    const Eigen::Vector2d from = AtDistance(U(4, 30));
    const double heading = Angle();
    const Eigen::Vector2d to = from + U(4, 25) * Eigen::Vector2d(std::cos(heading), std::sin(heading));
    const double speed = U(0.8, 1.6);
    bool free = true;
    const int steps = static_cast<int>(std::ceil((to - from).norm()));
    for (int k = 0; k <= steps && free; ++k) {
      const Eigen::Vector2d at = from + (to - from) * (static_cast<double>(k) / steps);
      free = layout_.IsFree(Footprint{at, Eigen::Vector2d::Zero(), 0.0, 0.25, 0.0, 1.75}, 0.3);
    }
    if (free) out_.spec.pedestrians.push_back(Walk{from, to, speed});
  }
}

void Drawer::DrawFaults() {
  const double scale = config_.noise_scale;
  out_.spec.ray_dropout_probability = U(0, 0.15);
  PoseNoiseOptions& noise = out_.spec.pose_noise;
  noise.position_sigma_m = U(0, 0.03 * scale);
  noise.angle_sigma_rad = U(0, 0.2 * scale) * kDegToRad;
  noise.position_bias_m = U(0, 0.05 * scale);
  noise.angle_bias_rad = U(0, 0.2 * scale) * kDegToRad;
}

// The share of the targets' checked positions whose line of sight from the
// sensor, continued beyond the target to 70 m, meets `shape`, in front of
// the target (hiding it) or behind it (a background to it).
double Drawer::SightShare(const Shape& shape) const {
  int behind = 0;
  int total = 0;
  for (const std::vector<Eigen::Vector3d>& at : target_at_) {
    for (int k = 0; k < kChecks; ++k) {
      const Eigen::Vector3d offset = at[k] - sensor_[k].position;
      const double range = offset.norm();
      const Ray sight{sensor_[k].position, offset / range};
      behind += Intersect(sight, shape, 0.0, range - 0.5).has_value() ||
                Intersect(sight, shape, range + 0.5, 70.0).has_value();
      ++total;
    }
  }
  return total == 0 ? 0.0 : static_cast<double>(behind) / total;
}

// hidden_ with `shapes` on the lines of sight too, or nothing when a target
// would then be hidden at more than kMaxHiddenShare of its checks.
std::optional<std::vector<std::vector<bool>>> Drawer::HiddenWith(const std::vector<Shape>& shapes) const {
  std::vector<std::vector<bool>> hidden = hidden_;
  for (size_t i = 0; i < target_at_.size(); ++i) {
    int count = 0;
    for (int k = 0; k < kChecks; ++k) {
      const Eigen::Vector3d offset = target_at_[i][k] - sensor_[k].position;
      const double range = offset.norm();
      const Ray sight{sensor_[k].position, offset / range};
      for (const Shape& shape : shapes) {
        if (!hidden[i][k]) hidden[i][k] = Intersect(sight, shape, 0.0, range - 0.5).has_value();
      }
      count += hidden[i][k];
    }
    if (count > kMaxHiddenShare * kChecks) return std::nullopt;
  }
  return hidden;
}

// The background alone, of all the scenery at once, crowns taken as solid balls.
double Drawer::MeasureBackground() const {
  std::vector<Shape> shapes = out_.spec.scenery;
  for (const SwayingCrown& crown : out_.spec.crowns) {
    Sphere ball;
    ball.center = crown.options().center;
    ball.radius = crown.options().radius_m;
    // Built in place: GCC 12 takes a pushed temporary's variant for
    // uninitialised (-Wmaybe-uninitialized) here.
    shapes.emplace_back(std::in_place_type<Sphere>, ball);
  }
  const absl::StatusOr<Scene> scene = Scene::Create(std::move(shapes), {});
  if (!scene.ok()) return 1.0;
  int behind = 0;
  int total = 0;
  for (const std::vector<Eigen::Vector3d>& at : target_at_) {
    for (int k = 0; k < kChecks; ++k) {
      const Eigen::Vector3d offset = at[k] - sensor_[k].position;
      const double range = offset.norm();
      behind += scene->RayCast(Ray{sensor_[k].position, offset / range}, range + 0.5, 70.0).has_value();
      ++total;
    }
  }
  return total == 0 ? 0.0 : static_cast<double>(behind) / total;
}

std::string SizeName(double scale) {
  return scale < 0.8 ? "250 mm" : scale < 1.1 ? "450 mm" : "550 mm";
}

// "1 car", "2 cars".
std::string Count(size_t n, absl::string_view noun) { return absl::StrCat(n, " ", noun, n == 1 ? "" : "s"); }

std::string Drawer::Describe() const {
  const FamilyDraw& d = out_.draw;
  const char* observer = !config_.inverted ? "upright Mid-360 on a mast"
                         : config_.moving  ? "inverted Mid-360 cruising"
                                           : "inverted Mid-360 hovering";
  std::string out = absl::StrFormat("%s %.1f m up; %s:", observer, d.observer_height_m, Count(d.targets.size(), "target"));
  std::vector<std::string> targets;
  for (const FamilyTarget& t : d.targets) {
    std::string one = absl::StrFormat(" %s %s %.1f m/s at %.0f m", SizeName(t.scale), t.path_kind, t.mean_speed_mps,
                                      t.centre_range_m);
    for (const FamilyHover& h : t.hovers) absl::StrAppendFormat(&one, " (hover %.0f s)", h.duration_s);
    targets.push_back(one);
  }
  absl::StrAppend(&out, absl::StrJoin(targets, ","));
  const ScenarioSpec& s = out_.spec;
  absl::StrAppend(&out, "; ",
                  absl::StrJoin({Count(d.buildings.size(), "building"), Count(d.walls.size(), "wall"),
                                 Count(d.trees, "tree"), Count(d.poles, "pole"),
                                 Count(s.pedestrians.size(), "pedestrian"), Count(s.vehicles.size(), "car")},
                                ", "));
  const PoseNoiseOptions& n = s.pose_noise;
  absl::StrAppendFormat(&out, "; dropout %.1f%%; pose noise %.1f cm %.2f deg, bias %.1f cm %.2f deg",
                        100 * s.ray_dropout_probability, 100 * n.position_sigma_m, n.angle_sigma_rad / kDegToRad,
                        100 * n.position_bias_m, n.angle_bias_rad / kDegToRad);
  if (config_.sky_behind_targets) {
    absl::StrAppendFormat(&out, "; scenery behind %.1f%% of target positions", 100 * d.background_fraction);
  }
  return out;
}

}  // namespace

const std::vector<std::string>& ScenarioFamilyNames() {
  static const auto* names = new std::vector<std::string>{"urban", "park", "patrol", "mast"};
  return *names;
}

std::string DescribeScenarioFamily(absl::string_view family) {
  if (family == "urban") {
    return "inverted Mid-360 hovering 8-16 m up among 3-6 buildings, 1-2 walls beside a target, trees; "
           "1-5 targets at 5-40 m";
  }
  if (family == "park") {
    return "inverted Mid-360 hovering 6-14 m up over 4-10 swaying trees, a road with parking cars; "
           "1-5 targets at 5-40 m";
  }
  if (family == "patrol") {
    return "inverted Mid-360 cruising 8-15 m up over buildings and trees, twice the pose noise; "
           "1-5 targets at 5-40 m";
  }
  if (family == "mast") {
    return "upright Mid-360 on a 1.5-4 m mast, 1-5 targets 3-25 m up at 5-40 m, mostly against the sky";
  }
  return "";
}

absl::StatusOr<FamilyScenario> DrawFamilyScenario(absl::string_view family, uint64_t seed,
                                                  const FamilyOptions& options) {
  const std::vector<std::string>& names = ScenarioFamilyNames();
  const auto it = std::find(names.begin(), names.end(), family);
  if (it == names.end()) {
    return absl::NotFoundError(
        absl::StrCat("scenario family \"", family, "\": unknown; known families: ", absl::StrJoin(names, ", ")));
  }
  if (options.num_scans < 0) {
    return absl::InvalidArgumentError(absl::StrCat("num_scans = ", options.num_scans, ": must be >= 0"));
  }
  Drawer drawer(static_cast<Family>(it - names.begin()), *it, seed, options);
  return drawer.Run();
}

absl::StatusOr<ScenarioSpec> MakeFamilyScenario(absl::string_view family, uint64_t seed,
                                                const FamilyOptions& options) {
  UAVTRACK_ASSIGN_OR_RETURN(FamilyScenario drawn, DrawFamilyScenario(family, seed, options));
  return std::move(drawn.spec);
}

}  // namespace uavtrack::sim
