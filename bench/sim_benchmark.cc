// Speed of the LiDAR simulator: one 20,000-beam Mid-360 frame rendered by
// LidarModel::Render, and single rays (Scene::RayCast, Scene::RayFan), on two
// scenes:
//  - "town": a few dozen objects (ground, 8 buildings, 8 trees, 6 poles,
//    4 pedestrians, 5 F450 targets 10-22 m away), for the simulator's bar:
//    "a 20k-ray frame with a few dozen objects in a few milliseconds";
//  - "courtyard": the scene of sim::MakeBenchmarkFrame (walls all round, so
//    nearly every beam returns), rebuilt here so that only Render is timed;
//    it is checked point for point against MakeBenchmarkFrame before any
//    figure is reported;
//  - the scenario families (scenario_family.h), seed 1 of each, at t = 0:
//    crowns of hundreds of leaf clumps, walls, cars, targets 5-40 m away;
//    Render alone, and Scenario::Next whole (the scene rebuilt with every
//    crown's clumps moved and gridded, the frame, the truth).
// Figures: bench/README.md.
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <benchmark/benchmark.h>

#include "lib/core/pose.h"
#include "lib/sim/benchmark_frame.h"
#include "lib/sim/lidar_model.h"
#include "lib/sim/mid360_pattern.h"
#include "lib/sim/quadrotor.h"
#include "lib/sim/scenario.h"
#include "lib/sim/scenario_family.h"
#include "lib/sim/scene.h"
#include "lib/sim/scenery.h"
#include "lib/sim/sensor_mount.h"
#include "lib/sim/shapes.h"

namespace uavtrack {
namespace {

constexpr int64_t kFrameTimeNs = 1'700'000'000'000'000'000;

// A scene to render and the pose of the sensor that looks at it.
struct Setup {
  std::optional<sim::Scene> scene;
  Pose sensor_pose;
  std::vector<sim::Shape> airframe;  // the observer's own parts, frame L
  int objects = 0;  // scenery objects and targets, a tree counting once
};

// The observer hovers 14 m up (as in the flight scenario) with the sensor
// inverted, turned 0.3 rad about z.
Pose InvertedSensorAt(double height_m) {
  Pose body;
  body.position = Eigen::Vector3d(0.0, 0.0, height_m);
  body.orientation = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ());
  return sim::SensorPose(body, sim::SensorMount{Eigen::Vector3d::Zero(), /*inverted=*/true});
}

// "A few dozen objects": ground, 8 buildings 22-45 m out, 8 trees (trunk and
// crown), 6 poles and 4 pedestrians within 20 m, and 5 F450 targets (7 parts
// each: body, two arms, four rotors) 10-22 m from the observer: 32 objects,
// 35 static shapes and 35 target parts. The observer carries two
// landing-gear legs beside the sensor, as in the flight scenario, so each
// beam is also cast against its airframe.
const Setup& Town() {
  static const Setup* setup = [] {
    auto* s = new Setup;
    std::vector<sim::Shape> shapes = {sim::Ground()};
    s->objects = 1;
    for (const auto& [center, half, height] :
         std::vector<std::tuple<Eigen::Vector2d, Eigen::Vector2d, double>>{
             {{30.0, 0.0}, {5.0, 10.0}, 15.0},   {{-28.0, 8.0}, {6.0, 6.0}, 20.0},
             {{5.0, 32.0}, {10.0, 4.0}, 12.0},   {{-6.0, -30.0}, {8.0, 5.0}, 18.0},
             {{24.0, 24.0}, {5.0, 5.0}, 25.0},   {{-25.0, -22.0}, {6.0, 4.0}, 10.0},
             {{22.0, -26.0}, {4.0, 6.0}, 14.0},  {{-22.0, 26.0}, {5.0, 5.0}, 16.0}}) {
      shapes.push_back(sim::Building(center, half, height));
      ++s->objects;
    }
    for (const auto& [base, trunk, crown] : std::vector<std::tuple<Eigen::Vector2d, double, double>>{
             {{10.0, 8.0}, 3.0, 2.5},   {{-9.0, 12.0}, 2.5, 2.0}, {{14.0, -6.0}, 3.5, 3.0},
             {{-12.0, -10.0}, 3.0, 2.0}, {{3.0, -15.0}, 2.5, 1.5}, {{-3.0, 17.0}, 3.0, 2.5},
             {{17.0, 12.0}, 3.0, 2.0},  {{-17.0, 3.0}, 3.5, 3.0}}) {
      const std::vector<sim::Shape> tree = sim::Tree(base, trunk, crown);
      shapes.insert(shapes.end(), tree.begin(), tree.end());
      ++s->objects;
    }
    for (const auto& [base, height] : std::vector<std::pair<Eigen::Vector2d, double>>{
             {{6.0, -4.0}, 8.0}, {{-5.0, 5.0}, 6.0}, {{12.0, 2.0}, 8.0},
             {{-8.0, -4.0}, 8.0}, {{2.0, 11.0}, 6.0}, {{0.0, -9.0}, 8.0}}) {
      shapes.push_back(sim::Pole(base, height));
      ++s->objects;
    }
    for (const Eigen::Vector2d& at : {Eigen::Vector2d(7.0, 3.0), Eigen::Vector2d(8.0, 3.8),
                                      Eigen::Vector2d(-6.0, -7.0), Eigen::Vector2d(4.0, -6.0)}) {
      shapes.push_back(sim::Pedestrian(at));
      ++s->objects;
    }
    const sim::QuadrotorModel f450 = sim::MakeQuadrotor(1.0).value();
    std::vector<sim::Target> targets;
    for (const auto& [position, yaw] : std::vector<std::pair<Eigen::Vector3d, double>>{
             {{8.0, 3.0, 8.0}, 0.0},     {{-12.0, 10.0, 6.0}, 0.4}, {{5.0, -18.0, 5.0}, 1.1},
             {{-18.0, -12.0, 9.0}, 2.0}, {{14.0, -2.0, 10.0}, -0.7}}) {
      targets.push_back(sim::Target{static_cast<int64_t>(targets.size()) + 1, f450, position, yaw});
      ++s->objects;
    }
    s->scene = sim::Scene::Create(std::move(shapes), std::move(targets)).value();
    s->sensor_pose = InvertedSensorAt(14.0);
    for (const double side : {1.0, -1.0}) {
      s->airframe.push_back(sim::Box{Eigen::Vector3d(0.0, side * 0.25, 0.08), Eigen::Vector3d(0.005, 0.005, 0.04),
                                     Eigen::Quaterniond::Identity(), 0.3});
    }
    return s;
  }();
  return *setup;
}

// The scene of sim::MakeBenchmarkFrame (benchmark_frame.cc), copied: 22 m
// courtyard closed by four 20 m buildings, a pole, a pedestrian, two trees
// and five untilted F450s; the sensor inverted 14 m up; no airframe. 14
// objects, 11 static shapes and 35 target parts, but nearly all 20,000
// beams return, from walls at 22-32 m and the ground.
const Setup& Courtyard() {
  static const Setup* setup = [] {
    auto* s = new Setup;
    constexpr double kHalfWidth = 22.0, kHeight = 20.0, kThickness = 2.0;
    const double reach = kHalfWidth + kThickness, middle = kHalfWidth + kThickness / 2;
    std::vector<sim::Shape> shapes = {
        sim::Ground(),
        sim::Building({0.0, middle}, {reach, kThickness / 2}, kHeight),
        sim::Building({0.0, -middle}, {reach, kThickness / 2}, kHeight),
        sim::Building({middle, 0.0}, {kThickness / 2, reach}, kHeight),
        sim::Building({-middle, 0.0}, {kThickness / 2, reach}, kHeight),
        sim::Pole({6.0, -6.0}, 8.0),
        sim::Pedestrian({-4.0, 7.0}),
    };
    for (const std::vector<sim::Shape>& tree : {sim::Tree({12.0, 14.0}, 3.0, 2.5), sim::Tree({-14.0, -4.0}, 2.5, 2.0)}) {
      shapes.insert(shapes.end(), tree.begin(), tree.end());
    }
    const sim::QuadrotorModel f450 = sim::MakeQuadrotor(1.0).value();
    std::vector<sim::Target> targets;
    for (const Eigen::Vector3d& position :
         {Eigen::Vector3d(8.0, 3.0, 5.0), Eigen::Vector3d(-12.0, 10.0, 7.0), Eigen::Vector3d(5.0, -18.0, 4.0),
          Eigen::Vector3d(-18.0, -12.0, 8.0), Eigen::Vector3d(20.0, 10.0, 3.0)}) {
      targets.push_back(sim::Target{static_cast<int64_t>(targets.size()) + 1, f450, position, 0.0});
    }
    s->objects = 14;  // ground, 4 buildings, pole, pedestrian, 2 trees, 5 targets
    s->scene = sim::Scene::Create(std::move(shapes), std::move(targets)).value();
    s->sensor_pose = InvertedSensorAt(sim::kBenchmarkObserverHeightM);
    return s;
  }();
  return *setup;
}

sim::LidarModel NewLidar(const Setup& setup) {
  sim::LidarOptions options;
  options.seed = 1;
  options.airframe = setup.airframe;
  return sim::LidarModel::Create(options).value();
}

int TargetParts(const sim::Scene& scene) {
  int parts = 0;
  for (const sim::Target& target : scene.targets()) parts += static_cast<int>(target.model.parts.size());
  return parts;
}

void SceneCounters(benchmark::State& state, const Setup& setup) {
  state.counters["objects"] = setup.objects;
  state.counters["static_shapes"] = static_cast<double>(setup.scene->static_shapes().size());
  state.counters["target_parts"] = TargetParts(*setup.scene);
}

// Whether the copied courtyard renders exactly MakeBenchmarkFrame's frame:
// same points, same intensities, same firing times.
bool CourtyardMatchesBenchmarkFrame() {
  const Setup& setup = Courtyard();
  sim::LidarModel lidar = NewLidar(setup);
  const absl::StatusOr<sim::RenderedScan> mine = lidar.Render(*setup.scene, setup.sensor_pose, kFrameTimeNs);
  const absl::StatusOr<sim::SimFrame> reference = sim::MakeBenchmarkFrame(1);
  if (!mine.ok() || !reference.ok()) return false;
  const Scan& a = mine->scan;
  const Scan& b = reference->scan;
  if (a.points.size() != b.points.size() || a.time_offset_ns != b.time_offset_ns) return false;
  for (size_t i = 0; i < a.points.size(); ++i) {
    if (a.points[i].x != b.points[i].x || a.points[i].y != b.points[i].y || a.points[i].z != b.points[i].z ||
        a.points[i].intensity != b.points[i].intensity) {
      return false;
    }
  }
  return mine->returns_per_target == reference->returns_per_target;
}

// The recorded flights the families replay: data/mocap of the source tree,
// found from this file's own path.
std::string MocapDir() {
  const std::string file = __FILE__;
  return file.substr(0, file.rfind('/')) + "/../data/mocap";
}

// A family's scene at t = 0 (seed 1), with its sensor and airframe.
const Setup& Family(const std::string& name) {
  static auto* setups = new std::map<std::string, Setup>;
  auto it = setups->find(name);
  if (it != setups->end()) return it->second;
  Setup& s = (*setups)[name];
  sim::FamilyOptions options;
  options.mocap_dir = MocapDir();
  absl::StatusOr<sim::ScenarioSpec> spec = sim::MakeFamilyScenario(name, 1, options);
  if (!spec.ok()) return s;  // no scene: the benchmark reports the error
  absl::StatusOr<sim::Scenario> scenario = sim::Scenario::Create(*spec, 1);
  if (!scenario.ok()) return s;
  absl::StatusOr<sim::Scene> scene = scenario->SceneAt(0.0);
  if (!scene.ok()) return s;
  s.scene = *std::move(scene);
  s.sensor_pose = sim::SensorPose(spec->observer(0.0), spec->mount);
  s.airframe = spec->airframe;
  s.objects = static_cast<int>(spec->scenery.size() + spec->pedestrians.size() + spec->crowns.size() +
                               spec->vehicles.size() + spec->targets.size());
  return s;
}

// One whole frame: the pattern's next 20,000 directions (Mid360Pattern, part
// of Render), each cast against the airframe and the scene, range noise,
// points out. Every iteration renders the next frame of the pattern, so the
// beams fall elsewhere each time, as in a recording; the scene stays put.
void RenderFrames(benchmark::State& state, const Setup& setup) {
  sim::LidarModel lidar = NewLidar(setup);
  int64_t t_ns = kFrameTimeNs;
  int64_t returns = 0;
  int64_t target_returns = 0;
  for (auto _ : state) {
    absl::StatusOr<sim::RenderedScan> rendered = lidar.Render(*setup.scene, setup.sensor_pose, t_ns);
    benchmark::DoNotOptimize(rendered);
    if (!rendered.ok()) {
      state.SkipWithError(std::string(rendered.status().message()).c_str());
      return;
    }
    returns += static_cast<int64_t>(rendered->scan.points.size());
    for (const int n : rendered->returns_per_target) target_returns += n;
    t_ns += sim::kMid360FramePeriodNs;
  }
  SceneCounters(state, setup);
  state.counters["returns"] =
      benchmark::Counter(static_cast<double>(returns), benchmark::Counter::kAvgIterations);
  state.counters["target_returns"] =
      benchmark::Counter(static_cast<double>(target_returns), benchmark::Counter::kAvgIterations);
}

// The bar's scene: a few dozen objects, about half the beams returning.
void BM_RenderFrame(benchmark::State& state) { RenderFrames(state, Town()); }
BENCHMARK(BM_RenderFrame)->Unit(benchmark::kMillisecond);

// The detector benchmark's courtyard: few objects but nearly every beam
// returns, and walls close all round, so no beam runs out to full range.
void BM_RenderBenchmarkFrame(benchmark::State& state) {
  if (!CourtyardMatchesBenchmarkFrame()) {
    state.SkipWithError("the copied courtyard does not render MakeBenchmarkFrame's frame");
    return;
  }
  RenderFrames(state, Courtyard());
}
BENCHMARK(BM_RenderBenchmarkFrame)->Unit(benchmark::kMillisecond);

// A family's frame: crowns of leaf clumps (a few thousand spheres in all),
// tested by a beam only inside their bounding spheres and then cell by cell.
void BM_RenderFamilyFrame(benchmark::State& state, const char* family) {
  const Setup& setup = Family(family);
  if (!setup.scene) {
    state.SkipWithError("the family's scene could not be made (data/mocap?)");
    return;
  }
  RenderFrames(state, setup);
}
BENCHMARK_CAPTURE(BM_RenderFamilyFrame, urban, "urban")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_RenderFamilyFrame, park, "park")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_RenderFamilyFrame, patrol, "patrol")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_RenderFamilyFrame, mast, "mast")->Unit(benchmark::kMillisecond);

// A whole scan of a family, as uavtrack_simulate makes it: the scene at the
// scan's time (crowns swayed and gridded anew, cars and walkers moved),
// the frame, the truth's visibility, the pose noise. The scenario restarts
// (untimed) when its 1200 scans run out.
void BM_FamilyScenarioNext(benchmark::State& state, const char* family) {
  sim::FamilyOptions options;
  options.mocap_dir = MocapDir();
  absl::StatusOr<sim::ScenarioSpec> spec = sim::MakeFamilyScenario(family, 1, options);
  if (!spec.ok()) {
    state.SkipWithError(std::string(spec.status().message()).c_str());
    return;
  }
  std::optional<sim::Scenario> scenario;
  int left = 0;
  int64_t returns = 0;
  for (auto _ : state) {
    if (left == 0) {
      state.PauseTiming();
      scenario = sim::Scenario::Create(*spec, 1).value();
      left = scenario->num_scans();
      state.ResumeTiming();
    }
    absl::StatusOr<sim::SimFrame> frame = scenario->Next();
    --left;
    if (!frame.ok()) {
      state.SkipWithError(std::string(frame.status().message()).c_str());
      return;
    }
    returns += static_cast<int64_t>(frame->scan.points.size());
  }
  state.counters["returns"] = benchmark::Counter(static_cast<double>(returns), benchmark::Counter::kAvgIterations);
  state.counters["crowns"] = static_cast<double>(spec->crowns.size());
  int clumps = 0;
  for (const sim::SwayingCrown& crown : spec->crowns) clumps += crown.num_clumps();
  state.counters["clumps"] = clumps;
}
BENCHMARK_CAPTURE(BM_FamilyScenarioNext, urban, "urban")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_FamilyScenarioNext, park, "park")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_FamilyScenarioNext, patrol, "patrol")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_FamilyScenarioNext, mast, "mast")->Unit(benchmark::kMillisecond);

// For reference, the whole of sim::MakeBenchmarkFrame: builds the scene and
// the lidar, renders the first frame and computes every target's
// visibility (IsTargetVisible).
void BM_MakeBenchmarkFrame(benchmark::State& state) {
  for (auto _ : state) {
    absl::StatusOr<sim::SimFrame> frame = sim::MakeBenchmarkFrame(1);
    benchmark::DoNotOptimize(frame);
  }
}
BENCHMARK(BM_MakeBenchmarkFrame)->Unit(benchmark::kMillisecond);

// The directions alone (the part of Render that is not ray casting).
void BM_PatternNextFrame(benchmark::State& state) {
  sim::Mid360Pattern pattern;
  for (auto _ : state) {
    std::vector<sim::PatternDirection> shots = pattern.NextFrame();
    benchmark::DoNotOptimize(shots);
  }
}
BENCHMARK(BM_PatternNextFrame)->Unit(benchmark::kMicrosecond);

// The first frame's 20,000 beams in firing order, turned into G.
std::vector<Eigen::Vector3d> FirstFrameDirections(const Setup& setup) {
  std::vector<Eigen::Vector3d> directions;
  sim::Mid360Pattern pattern;
  for (const sim::PatternDirection& shot : pattern.NextFrame()) {
    directions.push_back(setup.sensor_pose.orientation * shot.direction);
  }
  return directions;
}

// One Scene::RayCast per iteration (the general query: any origin, every
// object tested against its bounding sphere), cycling through the first
// frame's beams with Render's range limits: nanoseconds per ray, averaged
// over a frame's mix of hits and misses.
void BM_RayCast(benchmark::State& state, const Setup& (*scene)()) {
  const Setup& setup = scene();
  const double max_range = sim::MaxRangeForReflectivity(1.0);
  const double min_range = sim::LidarOptions{}.min_range_m;
  std::vector<sim::Ray> rays;
  for (const Eigen::Vector3d& direction : FirstFrameDirections(setup)) {
    rays.push_back(sim::Ray{setup.sensor_pose.position, direction});
  }
  size_t hits = 0;
  for (const sim::Ray& ray : rays) hits += setup.scene->RayCast(ray, min_range, max_range).has_value();
  size_t i = 0;
  for (auto _ : state) {
    std::optional<sim::RayHit> hit = setup.scene->RayCast(rays[i], min_range, max_range);
    benchmark::DoNotOptimize(hit);
    if (++i == rays.size()) i = 0;
  }
  SceneCounters(state, setup);
  state.counters["hit_fraction"] = static_cast<double>(hits) / static_cast<double>(rays.size());
}
BENCHMARK_CAPTURE(BM_RayCast, town, &Town);
BENCHMARK_CAPTURE(BM_RayCast, courtyard, &Courtyard);

// The same beams through Scene::RayFan, as Render casts them: only the
// objects in each beam's sector of azimuth are tested. The fan is built
// once, outside the timing (BM_FanFrom times that).
void BM_FanRayCast(benchmark::State& state, const Setup& (*scene)()) {
  const Setup& setup = scene();
  const double max_range = sim::MaxRangeForReflectivity(1.0);
  const double min_range = sim::LidarOptions{}.min_range_m;
  const std::vector<Eigen::Vector3d> directions = FirstFrameDirections(setup);
  const sim::Scene::RayFan fan = setup.scene->FanFrom(setup.sensor_pose.position);
  size_t i = 0;
  for (auto _ : state) {
    std::optional<sim::RayHit> hit = fan.RayCast(directions[i], min_range, max_range);
    benchmark::DoNotOptimize(hit);
    if (++i == directions.size()) i = 0;
  }
  SceneCounters(state, setup);
}
BENCHMARK_CAPTURE(BM_FanRayCast, town, &Town);
BENCHMARK_CAPTURE(BM_FanRayCast, courtyard, &Courtyard);
BENCHMARK_CAPTURE(BM_FanRayCast, park, +[]() -> const Setup& { return Family("park"); });

// Sorting the objects into sectors, once per frame in Render.
void BM_FanFrom(benchmark::State& state, const Setup& (*scene)()) {
  const Setup& setup = scene();
  for (auto _ : state) {
    sim::Scene::RayFan fan = setup.scene->FanFrom(setup.sensor_pose.position);
    benchmark::DoNotOptimize(fan);
  }
  SceneCounters(state, setup);
}
BENCHMARK_CAPTURE(BM_FanFrom, town, &Town)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace uavtrack

BENCHMARK_MAIN();
