#include "lib/track/unresolved_jpda.h"

#include <cmath>

#include "absl/status/status.h"

namespace uavtrack::track {
namespace {

constexpr int kMiss = -1;

// Depth-first over the rows. `choice_[row]` is the detection a row took
// alone, or kMiss; a pair that acted as one source marks its second row
// `consumed_` and keeps its detection (or kMiss) in `paired_choice_`.
class Enumerator {
 public:
  Enumerator(const assign::JpdaProblem& problem, const std::vector<ClusterPair>& pairs)
      : problem_(problem), pairs_(pairs), n_(static_cast<int>(problem.miss.size())),
        m_(static_cast<int>(problem.weight.cols())), pair_of_first_(n_, -1), consumed_(n_, 0),
        choice_(n_, kMiss), paired_choice_(pairs.size(), kMiss), used_(m_, 0) {
    for (size_t p = 0; p < pairs.size(); ++p) pair_of_first_[pairs[p].row_a] = static_cast<int>(p);
    result_.beta = Eigen::MatrixXd::Zero(n_, m_);
    result_.paired.assign(pairs.size(), Eigen::VectorXd::Zero(m_));
  }

  absl::StatusOr<UnresolvedMarginals> Run() {
    Visit(0, 1.0);
    if (!(total_ > 0.0) || !std::isfinite(total_)) {
      return absl::InvalidArgumentError("unresolved JPDA: no joint event has a positive finite weight");
    }
    result_.beta /= total_;
    for (Eigen::VectorXd& v : result_.paired) v /= total_;
    return std::move(result_);
  }

 private:
  void Visit(int row, double w) {
    if (w <= 0.0) return;
    if (row == n_) return Leaf(w);
    if (consumed_[row]) return Visit(row + 1, w);
    const int p = pair_of_first_[row];
    if (p >= 0) {
      const ClusterPair& pair = pairs_[p];
      consumed_[pair.row_b] = 1;
      choice_[row] = kMiss;
      paired_choice_[p] = kMiss;
      Visit(row + 1, w * pair.probability * pair.miss);
      for (int j = 0; j < m_; ++j) {
        if (used_[j] || !(pair.weight(j) > 0.0)) continue;
        used_[j] = 1;
        paired_choice_[p] = j;
        Visit(row + 1, w * pair.probability * pair.weight(j));
        used_[j] = 0;
      }
      paired_choice_[p] = kMiss;
      consumed_[pair.row_b] = 0;
      w *= 1.0 - pair.probability;
    }
    choice_[row] = kMiss;
    Visit(row + 1, w * problem_.miss(row));
    for (int j = 0; j < m_; ++j) {
      if (used_[j] || !(problem_.weight(row, j) > 0.0)) continue;
      used_[j] = 1;
      choice_[row] = j;
      Visit(row + 1, w * problem_.weight(row, j));
      used_[j] = 0;
    }
    choice_[row] = kMiss;
  }

  void Leaf(double w) {
    total_ += w;
    for (int row = 0; row < n_; ++row) {
      if (consumed_[row]) continue;
      const int p = pair_of_first_[row];
      if (p >= 0 && consumed_[pairs_[p].row_b]) {
        if (paired_choice_[p] != kMiss) result_.paired[p](paired_choice_[p]) += w;
        continue;
      }
      if (choice_[row] != kMiss) result_.beta(row, choice_[row]) += w;
    }
  }

  const assign::JpdaProblem& problem_;
  const std::vector<ClusterPair>& pairs_;
  const int n_, m_;
  std::vector<int> pair_of_first_;
  std::vector<char> consumed_;
  std::vector<int> choice_, paired_choice_;
  std::vector<char> used_;
  double total_ = 0.0;
  UnresolvedMarginals result_;
};

}  // namespace

bool EnumerationFits(const assign::JpdaProblem& problem, const std::vector<ClusterPair>& pairs,
                     double max_events) {
  const int n = static_cast<int>(problem.weight.rows());
  auto options = [&](int row) { return 1.0 + static_cast<double>((problem.weight.row(row).array() > 0.0).count()); };
  std::vector<char> in_pair(n, 0);
  double events = 1.0;
  for (const ClusterPair& pair : pairs) {
    if (pair.row_a < 0 || pair.row_b < 0 || pair.row_a >= n || pair.row_b >= n) return false;
    in_pair[pair.row_a] = in_pair[pair.row_b] = 1;
    events *= options(pair.row_a) * options(pair.row_b) + 1.0 + static_cast<double>((pair.weight.array() > 0.0).count());
  }
  for (int row = 0; row < n && events <= max_events; ++row) {
    if (!in_pair[row]) events *= options(row);
  }
  return events <= max_events;
}

absl::StatusOr<UnresolvedMarginals> EnumerateUnresolvedJpda(const assign::JpdaProblem& problem,
                                                            const std::vector<ClusterPair>& pairs) {
  const int n = static_cast<int>(problem.miss.size());
  const int m = static_cast<int>(problem.weight.cols());
  if (problem.weight.rows() != n) return absl::InvalidArgumentError("unresolved JPDA: weight rows != misses");
  if ((problem.weight.array() < 0.0).any() || (problem.miss.array() < 0.0).any()) {
    return absl::InvalidArgumentError("unresolved JPDA: negative weight");
  }
  std::vector<char> in_pair(n, 0);
  for (const ClusterPair& pair : pairs) {
    if (pair.row_a < 0 || pair.row_b <= pair.row_a || pair.row_b >= n || pair.weight.size() != m ||
        in_pair[pair.row_a] || in_pair[pair.row_b] || !(pair.probability >= 0.0 && pair.probability <= 1.0) ||
        (pair.weight.array() < 0.0).any() || !(pair.miss >= 0.0)) {
      return absl::InvalidArgumentError("unresolved JPDA: malformed pair");
    }
    in_pair[pair.row_a] = in_pair[pair.row_b] = 1;
  }
  return Enumerator(problem, pairs).Run();
}

}  // namespace uavtrack::track
