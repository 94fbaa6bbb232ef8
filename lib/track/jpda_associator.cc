#include "lib/track/jpda_associator.h"

#include <algorithm>
#include <cmath>

#include "lib/core/status_macros.h"
#include "lib/track/hypothesis_check.h"

namespace uavtrack::track {

assign::JpdaProblem JpdaAssociator::MakeProblem(const HypothesisTable& table,
                                                const HypothesisCluster& cluster,
                                                const v1::JpdaConfig& config) {
  const double pd = config.detection_probability();
  const int n = static_cast<int>(cluster.tracks.size());
  const int m = static_cast<int>(cluster.detections.size());
  assign::JpdaProblem problem;
  problem.weight = Eigen::MatrixXd::Zero(n, m);
  problem.miss.resize(n);
  for (int a = 0; a < n; ++a) problem.miss(a) = 1.0 - pd * table.gate_probability[cluster.tracks[a]];
  for (const ClusterCell& cell : ClusterCells(table, cluster)) {
    // ln(P_D N / lambda), kept below the double range: a likelihood ratio of
    // e^600 is already certainty against anything else in the cluster.
    const double log_ratio = std::log(pd) + cell.pair->log_likelihood - std::log(config.clutter_density());
    problem.weight(cell.row, cell.col) = std::exp(std::min(log_ratio, 600.0));
  }
  return problem;
}

absl::StatusOr<Association> JpdaAssociator::Associate(const HypothesisTable& table) const {
  UAVTRACK_RETURN_IF_ERROR(CheckHypothesisTable(table));
  assign::JpdaOptions options;
  options.max_exact_side = config_.max_exact_side();
  Association out;
  out.track_weights.resize(table.tracks);
  out.claimed.assign(table.detections, 0.0);
  for (const HypothesisCluster& cluster : ClusterHypotheses(table)) {
    UAVTRACK_ASSIGN_OR_RETURN(
        const assign::JpdaMarginals marginals,
        assign::ComputeJpdaMarginals(MakeProblem(table, cluster, config_), options));
    for (size_t a = 0; a < cluster.tracks.size(); ++a) {
      for (size_t b = 0; b < cluster.detections.size(); ++b) {
        const double beta = marginals.beta(a, b);
        if (beta <= 0.0) continue;
        const int j = cluster.detections[b];
        out.track_weights[cluster.tracks[a]].push_back({j, beta});
        out.claimed[j] += beta;
      }
    }
    out.error_bound = std::max(out.error_bound, marginals.error_bound);
    out.approximated_clusters += marginals.approximated_clusters;
  }
  return out;
}

}  // namespace uavtrack::track
