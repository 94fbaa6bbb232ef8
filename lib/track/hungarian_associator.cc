#include "lib/track/hungarian_associator.h"

#include <cmath>
#include <limits>

#include <Eigen/Core>

#include "lib/assign/linear_assignment.h"
#include "lib/core/status_macros.h"
#include "lib/track/hypothesis_check.h"
#include "lib/track/hypothesis_clusters.h"

namespace uavtrack::track {

double HungarianAssociator::PairCost(const Hypothesis& h, const v1::HungarianConfig& config) {
  return config.mahalanobis_weight() * std::sqrt(h.mahalanobis_squared) +
         config.anchor_weight() * h.anchor_distance +
         config.velocity_weight() * h.velocity_mismatch;
}

absl::StatusOr<Association> HungarianAssociator::Associate(const HypothesisTable& table) const {
  UAVTRACK_RETURN_IF_ERROR(CheckHypothesisTable(table));
  constexpr double kForbidden = std::numeric_limits<double>::infinity();
  Association out;
  out.track_weights.resize(table.tracks);
  out.claimed.assign(table.detections, 0.0);
  // Cluster by cluster: the optimum of independent clusters is the union of
  // their optima, and many small problems replace one O(n^2 m) problem over
  // a whole swarm.
  for (const HypothesisCluster& cluster : ClusterHypotheses(table)) {
    const int n = static_cast<int>(cluster.tracks.size());
    const int m = static_cast<int>(cluster.detections.size());
    std::vector<int> row(table.tracks, -1), col(table.detections, -1);
    for (int a = 0; a < n; ++a) row[cluster.tracks[a]] = a;
    for (int b = 0; b < m; ++b) col[cluster.detections[b]] = b;
    // Columns m..m+n-1: track a's "missed" column, allowed for track a
    // only. Every track can then be assigned, so maximising the number of
    // pairs costs nothing and the solver minimises the total cost alone: a
    // track takes a detection only when that is cheaper than missing it.
    Eigen::MatrixXd cost = Eigen::MatrixXd::Constant(n, m + n, kForbidden);
    for (int a = 0; a < n; ++a) cost(a, m + a) = config_.miss_cost();
    for (int k : cluster.pairs) {
      const Hypothesis& h = table.gated[k];
      cost(row[h.track], col[h.detection]) = PairCost(h, config_);
    }
    const assign::Assignment assignment = assign::SolveAssignment(cost);
    for (int a = 0; a < n; ++a) {
      const int b = assignment.col_of_row[a];
      if (b == assign::kUnassigned || b >= m) continue;
      const int j = cluster.detections[b];
      out.track_weights[cluster.tracks[a]].push_back({j, 1.0});
      out.claimed[j] = 1.0;
    }
  }
  return out;
}

}  // namespace uavtrack::track
