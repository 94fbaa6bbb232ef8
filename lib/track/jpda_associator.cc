#include "lib/track/jpda_associator.h"

#include <algorithm>
#include <cmath>

#include "lib/core/status_macros.h"
#include "lib/track/hypothesis_check.h"

namespace uavtrack::track {

assign::JpdaProblem JpdaAssociator::MakeProblem(const HypothesisTable& table,
                                                const v1::JpdaConfig& config) {
  const double pd = config.detection_probability();
  assign::JpdaProblem problem;
  problem.weight = Eigen::MatrixXd::Zero(table.tracks, table.detections);
  problem.miss.resize(table.tracks);
  for (int i = 0; i < table.tracks; ++i) problem.miss(i) = 1.0 - pd * table.gate_probability[i];
  for (const Hypothesis& h : table.gated) {
    // ln(P_D N / lambda), kept below the double range: a likelihood ratio of
    // e^600 is already certainty against anything else in the cluster.
    const double log_ratio = std::log(pd) + h.log_likelihood - std::log(config.clutter_density());
    problem.weight(h.track, h.detection) = std::exp(std::min(log_ratio, 600.0));
  }
  return problem;
}

absl::StatusOr<Association> JpdaAssociator::Associate(const HypothesisTable& table) const {
  UAVTRACK_RETURN_IF_ERROR(CheckHypothesisTable(table));
  assign::JpdaOptions options;
  options.max_exact_side = config_.max_exact_side();
  UAVTRACK_ASSIGN_OR_RETURN(const assign::JpdaMarginals marginals,
                            assign::ComputeJpdaMarginals(MakeProblem(table, config_), options));
  Association out;
  out.track_weights.resize(table.tracks);
  out.claimed.assign(table.detections, 0.0);
  for (const Hypothesis& h : table.gated) {
    const double beta = marginals.beta(h.track, h.detection);
    if (beta <= 0.0) continue;
    out.track_weights[h.track].push_back({h.detection, beta});
    out.claimed[h.detection] += beta;
  }
  out.error_bound = marginals.error_bound;
  out.approximated_clusters = marginals.approximated_clusters;
  return out;
}

}  // namespace uavtrack::track
