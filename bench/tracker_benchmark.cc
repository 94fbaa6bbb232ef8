// Speed of one tracker step against the number of targets (1, 5, 20, 100
// well-separated targets, 10 m apart, P_D 0.7, clutter 20 % of the target
// count per frame), for Hungarian and JPDA association. Each measured step
// follows a 3 s warm-up, so the tracks are confirmed and the step is the
// steady state: predict, gate, associate, update, life cycle, initiation.
// Figures: bench/README.md.
#include <algorithm>
#include <chrono>
#include <memory>
#include <vector>

#include <benchmark/benchmark.h>

#include "lib/sim/point_targets.h"
#include "lib/track/tracker.h"

namespace uavtrack {
namespace {

constexpr int kWarmupFrames = 30;
constexpr int kFrames = 600;

const std::vector<sim::PointFrame>& Frames(int targets) {
  static auto* cache = new std::vector<std::pair<int, std::vector<sim::PointFrame>>>;
  for (const auto& [n, frames] : *cache) {
    if (n == targets) return frames;
  }
  sim::PointSensorModel sensor;
  sensor.detection_probability = 0.7;
  sensor.noise_sigma_m = 0.15;
  sensor.clutter_per_frame = 0.2 * targets;
  // The clutter box covers the grid of targets (10 m spacing).
  const double half = 5.0 * (std::ceil(std::sqrt(static_cast<double>(targets))) + 1) + 30.0;
  sensor.clutter_volume = Eigen::AlignedBox3d(Eigen::Vector3d(-half, -half, 5),
                                              Eigen::Vector3d(half, half, 20));
  auto frames = sim::SimulatePointTargets(sim::SeparatedTargets(targets, 10.0, 2.0, 7), sensor,
                                          kFrames, 0.1, 11);
  cache->emplace_back(targets, *std::move(frames));
  return cache->back().second;
}

std::unique_ptr<track::Tracker> WarmTracker(const std::vector<sim::PointFrame>& frames,
                                            v1::AssociationMethod method) {
  track::TrackerConfig config;
  config.set_association(method);
  config.mutable_jpda()->set_detection_probability(0.7);
  auto tracker = *track::Tracker::Create(config);
  for (int k = 0; k < kWarmupFrames; ++k) (void)tracker->Step(frames[k].t_ns, frames[k].detections);
  return tracker;
}

void BM_TrackerStep(benchmark::State& state, v1::AssociationMethod method) {
  const int targets = static_cast<int>(state.range(0));
  const std::vector<sim::PointFrame>& frames = Frames(targets);
  std::unique_ptr<track::Tracker> tracker = WarmTracker(frames, method);
  int k = kWarmupFrames;
  size_t tracks = 0;
  double slowest_us = 0.0;  // the worst single step, not only the mean
  for (auto _ : state) {
    if (k == kFrames) {
      state.PauseTiming();
      tracker = WarmTracker(frames, method);
      k = kWarmupFrames;
      state.ResumeTiming();
    }
    const auto start = std::chrono::steady_clock::now();
    auto out = tracker->Step(frames[k].t_ns, frames[k].detections);
    benchmark::DoNotOptimize(out);
    const std::chrono::duration<double, std::micro> took = std::chrono::steady_clock::now() - start;
    slowest_us = std::max(slowest_us, took.count());
    tracks = out.ok() ? out->size() : 0;
    ++k;
  }
  state.counters["tracks"] = static_cast<double>(tracks);
  state.counters["slowest_step_us"] = slowest_us;
}

BENCHMARK_CAPTURE(BM_TrackerStep, hungarian, v1::ASSOCIATION_HUNGARIAN)
    ->Arg(1)->Arg(5)->Arg(20)->Arg(100)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_TrackerStep, jpda, v1::ASSOCIATION_JPDA)
    ->Arg(1)->Arg(5)->Arg(20)->Arg(100)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace uavtrack

BENCHMARK_MAIN();
