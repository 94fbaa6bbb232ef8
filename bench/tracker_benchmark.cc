// Speed of one tracker step against the number of targets (1, 5, 20, 100
// well-separated targets, 10 m apart, P_D 0.7, clutter 20 % of the target
// count per frame), for each association method. Each measured step
// follows a 3 s warm-up, so the tracks are confirmed and the step is the
// steady state: predict, gate, associate, update, life cycle, initiation.
// Then one fully ambiguous cluster (every track gates every detection)
// through the JIPDA associator: exact JIPDA up to 10 x 10, JIPDA* (events
// enumerated) up to 6 x 6.
// Figures: bench/README.md.
#include <algorithm>
#include <cmath>
#include <random>
#include <chrono>
#include <memory>
#include <vector>

#include <benchmark/benchmark.h>

#include "lib/sim/point_targets.h"
#include "lib/track/jipda_associator.h"
#include "lib/track/tracker.h"
#include "lib/track/unresolved_jpda.h"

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
  v1::TrackerConfig config;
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
BENCHMARK_CAPTURE(BM_TrackerStep, jipda, v1::ASSOCIATION_JIPDA)
    ->Arg(1)->Arg(5)->Arg(20)->Arg(100)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_TrackerStep, jipda_star, v1::ASSOCIATION_JIPDA_STAR)
    ->Arg(1)->Arg(5)->Arg(20)->Arg(100)->Unit(benchmark::kMicrosecond);

// n tracks x n detections, every pair gated with log-likelihoods drawn in
// [-4, 2], existence 0.9, P_D 0.6, clutter density 1e-3.
track::HypothesisTable AmbiguousCluster(int n) {
  std::mt19937 rng(500 + n);
  std::uniform_real_distribution<double> log_likelihood(-4.0, 2.0);
  track::HypothesisTable table;
  table.tracks = n;
  table.detections = n;
  table.gate_probability.assign(n, 0.99);
  table.existence.assign(n, 0.9);
  table.detection_probability.assign(n, 0.6);
  table.clutter_density.assign(n, 1e-3);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      track::Hypothesis h;
      h.track = i;
      h.detection = j;
      h.mahalanobis_squared = 1.0;
      h.log_likelihood = log_likelihood(rng);
      table.gated.push_back(h);
    }
  }
  return table;
}

void BM_JipdaCluster(benchmark::State& state, bool best_permutation) {
  const track::HypothesisTable table = AmbiguousCluster(static_cast<int>(state.range(0)));
  v1::JipdaConfig config;
  config.set_max_star_events(100000000);
  const track::JipdaAssociator associator(config, best_permutation);
  for (auto _ : state) benchmark::DoNotOptimize(associator.Associate(table));
}
BENCHMARK_CAPTURE(BM_JipdaCluster, exact, false)->Arg(4)->Arg(8)->Arg(10)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_JipdaCluster, star, true)->DenseRange(2, 6)->Unit(benchmark::kMicrosecond);

// One cluster of n tracks in n / 2 unresolved pairs and n + 2 detections,
// every pair and every track gating every detection, through the
// enumeration of track::EnumerateUnresolvedJpda: the worst case of a dense
// group, against the JPDA associator's cap on enumerated events.
void BM_UnresolvedCluster(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0)), m = n + 2;
  std::mt19937 rng(5 + n);
  std::uniform_real_distribution<double> log10_ratio(1.0, 4.0);
  assign::JpdaProblem problem;
  problem.weight.resize(n, m);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < m; ++j) problem.weight(i, j) = std::pow(10.0, log10_ratio(rng));
  }
  problem.miss = Eigen::VectorXd::Constant(n, 0.3);
  std::vector<track::ClusterPair> pairs;
  for (int a = 0; a + 1 < n; a += 2) {
    track::ClusterPair pair;
    pair.row_a = a;
    pair.row_b = a + 1;
    pair.probability = 0.5;
    pair.miss = 0.3;
    pair.weight.resize(m);
    for (int j = 0; j < m; ++j) pair.weight(j) = std::pow(10.0, log10_ratio(rng));
    pairs.push_back(pair);
  }
  for (auto _ : state) benchmark::DoNotOptimize(track::EnumerateUnresolvedJpda(problem, pairs));
  state.counters["events_bound"] = std::pow(m + 1.0, n);
}
BENCHMARK(BM_UnresolvedCluster)->DenseRange(2, 6, 2)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace uavtrack

BENCHMARK_MAIN();
