#include "lib/track/hungarian_associator.h"

#include <cmath>
#include <limits>

#include <Eigen/Core>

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
  Eigen::MatrixXd cost = Eigen::MatrixXd::Constant(table.tracks, table.detections,
                                                   std::numeric_limits<double>::infinity());
  for (const Hypothesis& h : table.gated) cost(h.track, h.detection) = PairCost(h, config_);
  const assign::Assignment assignment = assign::SolveAssignment(cost);

  Association out;
  out.track_weights.resize(table.tracks);
  out.claimed.assign(table.detections, 0.0);
  for (int i = 0; i < table.tracks; ++i) {
    const int j = assignment.col_of_row[i];
    if (j == assign::kUnassigned) continue;
    out.track_weights[i].push_back({j, 1.0});
    out.claimed[j] = 1.0;
  }
  return out;
}

}  // namespace uavtrack::track
