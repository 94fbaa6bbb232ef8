#include "lib/assign/jpda_star.h"

#include <cmath>
#include <limits>
#include <vector>

#include "absl/container/flat_hash_map.h"

namespace uavtrack::assign {
namespace {

constexpr int kMaxSide = 30;

// Depth-first over tracks: each takes no measurement or a free gated one;
// `leaf(choice, log_weight)` for every complete joint event. Stops early
// (returns false) once `leaf` returns false.
template <typename Leaf>
bool ForEachJointEvent(const JpdaProblem& problem, Leaf&& leaf) {
  const int n = static_cast<int>(problem.weight.rows()), m = static_cast<int>(problem.weight.cols());
  std::vector<int> choice(n, -1);
  std::vector<char> used(m, 0);
  auto visit = [&](auto&& self, int i, double log_weight) -> bool {
    if (i == n) return leaf(choice, log_weight);
    choice[i] = -1;
    if (!self(self, i + 1, log_weight + std::log(problem.miss(i)))) return false;
    for (int j = 0; j < m; ++j) {
      if (used[j] || !(problem.weight(i, j) > 0.0)) continue;
      used[j] = 1;
      choice[i] = j;
      const bool go_on = self(self, i + 1, log_weight + std::log(problem.weight(i, j)));
      used[j] = 0;
      if (!go_on) return false;
    }
    choice[i] = -1;
    return true;
  };
  return visit(visit, 0, 0.0);
}

}  // namespace

int64_t CountJointEvents(const JpdaProblem& problem, int64_t limit) {
  int64_t events = 0;
  ForEachJointEvent(problem, [&](const std::vector<int>&, double) { return ++events <= limit; });
  return events;
}

std::optional<JpdaMarginals> BestPermutationJpdaMarginals(const JpdaProblem& problem, int64_t max_events) {
  const int n = static_cast<int>(problem.weight.rows()), m = static_cast<int>(problem.weight.cols());
  if (n > kMaxSide || m > kMaxSide) return std::nullopt;

  // The best event of each (detected tracks, used measurements) pair.
  struct Best {
    double log_weight = -std::numeric_limits<double>::infinity();
    std::vector<int> choice;
  };
  absl::flat_hash_map<uint64_t, int> index_of;
  std::vector<Best> best;
  int64_t events = 0;
  const bool complete = ForEachJointEvent(problem, [&](const std::vector<int>& choice, double log_weight) {
    if (++events > max_events) return false;
    uint64_t tracks = 0, measurements = 0;
    for (int i = 0; i < n; ++i) {
      if (choice[i] < 0) continue;
      tracks |= uint64_t{1} << i;
      measurements |= uint64_t{1} << choice[i];
    }
    const auto [it, inserted] = index_of.try_emplace(tracks << 32 | measurements, static_cast<int>(best.size()));
    if (inserted) best.emplace_back();
    Best& b = best[it->second];
    if (log_weight > b.log_weight) {
      b.log_weight = log_weight;
      b.choice = choice;
    }
    return true;
  });
  if (!complete) return std::nullopt;

  // Normalise in the log domain: weights may span e^±600 and more.
  double top = -std::numeric_limits<double>::infinity();
  for (const Best& b : best) top = std::max(top, b.log_weight);
  JpdaMarginals result;
  result.beta = Eigen::MatrixXd::Zero(n, m);
  result.beta_miss = Eigen::VectorXd::Zero(n);
  double total = 0.0;
  for (const Best& b : best) {
    const double p = std::exp(b.log_weight - top);
    total += p;
    for (int i = 0; i < n; ++i) {
      if (b.choice[i] < 0) {
        result.beta_miss(i) += p;
      } else {
        result.beta(i, b.choice[i]) += p;
      }
    }
  }
  result.beta /= total;
  result.beta_miss /= total;
  return result;
}

}  // namespace uavtrack::assign
