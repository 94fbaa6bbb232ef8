#include "lib/track/jipda_associator.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include "lib/assign/jpda_star.h"
#include "lib/core/status_macros.h"
#include "lib/track/hypothesis_check.h"

namespace uavtrack::track {
namespace {

// P(exists | missed): the existence left to a track that took no detection.
double MissedExistence(const HypothesisTable& table, int track) {
  const double e = table.existence[track];
  const double d = table.detection_probability[track] * table.gate_probability[track];
  return e * (1.0 - d) / (1.0 - e * d);
}

}  // namespace

assign::JpdaProblem JipdaAssociator::MakeProblem(const HypothesisTable& table, const HypothesisCluster& cluster) {
  const int n = static_cast<int>(cluster.tracks.size());
  const int m = static_cast<int>(cluster.detections.size());
  assign::JpdaProblem problem;
  problem.weight = Eigen::MatrixXd::Zero(n, m);
  problem.miss.resize(n);
  for (int a = 0; a < n; ++a) {
    const int i = cluster.tracks[a];
    problem.miss(a) = 1.0 - table.existence[i] * table.detection_probability[i] * table.gate_probability[i];
  }
  for (const ClusterCell& cell : ClusterCells(table, cluster)) {
    const Hypothesis& h = *cell.pair;
    // Zero existence leaves the pair infeasible, as outside the gate.
    const double e = table.existence[h.track];
    if (!(e > 0.0)) continue;
    const double log_ratio = std::log(e * table.detection_probability[h.track]) + h.log_likelihood -
                             std::log(table.clutter_density[h.detection]);
    // Capped as in JPDA: e^600 is certainty against anything else.
    problem.weight(cell.row, cell.col) = std::exp(std::min(log_ratio, 600.0));
  }
  return problem;
}

absl::StatusOr<Association> JipdaAssociator::Associate(const HypothesisTable& table) const {
  UAVTRACK_RETURN_IF_ERROR(CheckHypothesisTable(table));
  // CheckHypothesisTable has checked the sizes of what is there.
  if (table.tracks > 0 && table.existence.empty()) {
    return absl::InvalidArgumentError("JIPDA needs the table's existence, P_D and clutter densities");
  }
  Association out;
  out.track_weights.resize(table.tracks);
  out.claimed.assign(table.detections, 0.0);
  out.existence.resize(table.tracks);
  for (int i = 0; i < table.tracks; ++i) out.existence[i] = MissedExistence(table, i);
  assign::JpdaOptions options;
  options.max_exact_side = config_.max_exact_side();
  for (const HypothesisCluster& cluster : ClusterHypotheses(table)) {
    const assign::JpdaProblem problem = MakeProblem(table, cluster);
    std::optional<assign::JpdaMarginals> marginals;
    if (best_permutation_) {
      marginals = assign::BestPermutationJpdaMarginals(problem, config_.max_star_events());
      if (!marginals.has_value()) ++out.unpruned_clusters;
    }
    if (!marginals.has_value()) {
      UAVTRACK_ASSIGN_OR_RETURN(marginals, assign::ComputeJpdaMarginals(problem, options));
      out.error_bound = std::max(out.error_bound, marginals->error_bound);
      out.approximated_clusters += marginals->approximated_clusters;
    }
    for (size_t a = 0; a < cluster.tracks.size(); ++a) {
      const int i = cluster.tracks[a];
      double existence = marginals->beta_miss(a) * MissedExistence(table, i);
      for (size_t b = 0; b < cluster.detections.size(); ++b) existence += marginals->beta(a, b);
      out.existence[i] = existence;
      for (size_t b = 0; b < cluster.detections.size(); ++b) {
        const double beta = marginals->beta(a, b);
        if (beta <= 0.0) continue;
        const int j = cluster.detections[b];
        out.track_weights[i].push_back({j, std::min(1.0, beta / existence)});
        out.claimed[j] += beta;
      }
    }
  }
  return out;
}

}  // namespace uavtrack::track
