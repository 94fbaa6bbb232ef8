#include "lib/track/hungarian_associator.h"

#include <cmath>
#include <limits>

#include <Eigen/Core>

#include "lib/assign/jpda_marginals.h"
#include "lib/assign/linear_assignment.h"
#include "lib/core/status_macros.h"
#include "lib/track/hypothesis_check.h"

namespace uavtrack::track {

double HungarianAssociator::PairCost(const Hypothesis& h, const v1::HungarianConfig& config) {
  return config.mahalanobis_weight() * std::sqrt(h.mahalanobis_squared) +
         config.anchor_weight() * h.anchor_distance +
         config.velocity_weight() * h.velocity_mismatch;
}

absl::StatusOr<Association> HungarianAssociator::Associate(const HypothesisTable& table) const {
  UAVTRACK_RETURN_IF_ERROR(CheckHypothesisTable(table));
  constexpr double kForbidden = std::numeric_limits<double>::infinity();
  Eigen::MatrixXd cost = Eigen::MatrixXd::Constant(table.tracks, table.detections, kForbidden);
  Eigen::MatrixXd gated = Eigen::MatrixXd::Zero(table.tracks, table.detections);
  for (const Hypothesis& h : table.gated) {
    cost(h.track, h.detection) = PairCost(h, config_);
    gated(h.track, h.detection) = 1.0;
  }
  Association out;
  out.track_weights.resize(table.tracks);
  out.claimed.assign(table.detections, 0.0);
  // The optimum (most pairs, then least cost) of independent clusters is the
  // union of their optima, and solving them one by one turns one
  // O(n^2 m) problem over a whole swarm into many small ones.
  for (const assign::AssociationCluster& cluster : assign::SplitIntoClusters(gated)) {
    if (cluster.measurements.empty()) continue;
    Eigen::MatrixXd sub(cluster.tracks.size(), cluster.measurements.size());
    for (size_t a = 0; a < cluster.tracks.size(); ++a) {
      for (size_t b = 0; b < cluster.measurements.size(); ++b) {
        sub(a, b) = cost(cluster.tracks[a], cluster.measurements[b]);
      }
    }
    const assign::Assignment assignment = assign::SolveAssignment(sub);
    for (size_t a = 0; a < cluster.tracks.size(); ++a) {
      const int b = assignment.col_of_row[a];
      if (b == assign::kUnassigned) continue;
      const int j = cluster.measurements[b];
      out.track_weights[cluster.tracks[a]].push_back({j, 1.0});
      out.claimed[j] = 1.0;
    }
  }
  return out;
}

}  // namespace uavtrack::track
