// JPDA marginals (lib/assign/jpda_marginals.h): the exact recursion against
// enumeration on one fully ambiguous cluster, and ComputeJpdaMarginals on
// clusters too large to solve exactly. Figures: bench/README.md.
//
// Inputs are fixed (seeded), so runs are comparable: every pair gated, weights
// P_D N / lambda drawn log-uniformly in [1e1, 1e4] (a target inside its gate
// against sparse clutter), miss weight 0.3.
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <utility>

#include "lib/assign/jpda_marginals.h"

namespace uavtrack::assign {
namespace {

JpdaProblem DenseProblem(int n, int m) {
  std::mt19937 rng(1000 + 37 * n + m);
  std::uniform_real_distribution<double> log10_ratio(1.0, 4.0);
  JpdaProblem p;
  p.weight.resize(n, m);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < m; ++j) p.weight(i, j) = std::pow(10.0, log10_ratio(rng));
  }
  p.miss = Eigen::VectorXd::Constant(n, 0.3);
  return p;
}

// A frame of many targets in small groups: 20 tracks and 25 measurements,
// each track gating the measurements of its group of 2-4.
JpdaProblem GroupedProblem() {
  std::mt19937 rng(77);
  std::uniform_real_distribution<double> log10_ratio(1.0, 4.0), coin(0.0, 1.0);
  const int n = 20, m = 25;
  JpdaProblem p;
  p.weight = Eigen::MatrixXd::Zero(n, m);
  p.miss = Eigen::VectorXd::Constant(n, 0.3);
  for (int i = 0; i < n; ++i) {
    const int group = i / 4;  // tracks 4g..4g+3 against measurements 5g..5g+4
    for (int j = 5 * group; j < 5 * group + 5; ++j) {
      if (coin(rng) < 0.7) p.weight(i, j) = std::pow(10.0, log10_ratio(rng));
    }
  }
  return p;
}

void BM_ExactFullyAmbiguous(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const JpdaProblem p = DenseProblem(n, n);
  for (auto _ : state) benchmark::DoNotOptimize(ExactJpdaMarginals(p));
}
BENCHMARK(BM_ExactFullyAmbiguous)->DenseRange(2, 12)->Arg(14)->Unit(benchmark::kMicrosecond);

void BM_EnumerateFullyAmbiguous(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const JpdaProblem p = DenseProblem(n, n);
  for (auto _ : state) benchmark::DoNotOptimize(EnumerateJpdaMarginals(p));
}
BENCHMARK(BM_EnumerateFullyAmbiguous)->DenseRange(2, 8)->Unit(benchmark::kMicrosecond);

// Times ComputeJpdaMarginals on `p`; returns the last result for the
// counters (empty after an error, which is reported as a skip).
JpdaMarginals TimeCompute(benchmark::State& state, const JpdaProblem& p) {
  JpdaMarginals last;
  for (auto _ : state) {
    absl::StatusOr<JpdaMarginals> r = ComputeJpdaMarginals(p);
    benchmark::DoNotOptimize(r);
    if (!r.ok()) {
      state.SkipWithError("ComputeJpdaMarginals failed");
      return JpdaMarginals();
    }
    last = *std::move(r);
  }
  return last;
}

// Above max_exact_side = 14 (the default): the weakest pairs are dropped
// until the pieces fit; the counters report the resulting error bound.
void BM_ComputeApproximated(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const JpdaProblem p = DenseProblem(n, n);
  const JpdaMarginals last = TimeCompute(state, p);
  state.counters["approximated"] = last.approximated_clusters;
  state.counters["error_bound"] = last.error_bound;
}
BENCHMARK(BM_ComputeApproximated)->Arg(16)->Arg(20)->Unit(benchmark::kMicrosecond);

void BM_ComputeGroupedFrame(benchmark::State& state) {
  const JpdaProblem p = GroupedProblem();
  const JpdaMarginals last = TimeCompute(state, p);
  state.counters["clusters"] = last.clusters;
  state.counters["largest_tracks"] = last.largest_cluster_tracks;
}
BENCHMARK(BM_ComputeGroupedFrame)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace uavtrack::assign

BENCHMARK_MAIN();
