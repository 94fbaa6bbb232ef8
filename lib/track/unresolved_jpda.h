// JPDA over a cluster that holds unresolved pairs (Chang & Bar-Shalom,
// "Joint probabilistic data association for multitarget tracking with
// possibly unresolved measurements and maneuvers", IEEE Trans. Automatic
// Control 29(7), 1984): two tracks close enough to give one detection
// between them. Beside the usual joint events (each track takes at most one
// detection, each detection at most one track), such a pair has, with
// probability u, one event of its own per detection (the pair took it,
// weight u P_D N_mid / lambda) and one where the pair gave none (weight
// u (1 - P_D P_G)); its tracks' usual events keep the weight 1 - u. The
// marginals come from enumerating every joint event of the cluster, so
// clusters are kept small (EnumerationFits).
#ifndef UAVTRACK_TRACK_UNRESOLVED_JPDA_H_
#define UAVTRACK_TRACK_UNRESOLVED_JPDA_H_

#include <vector>

#include <Eigen/Core>

#include "absl/status/statusor.h"
#include "lib/assign/jpda_marginals.h"

namespace uavtrack::track {

// An unresolved pair inside a cluster's problem.
struct ClusterPair {
  int row_a = 0, row_b = 0;  // rows of the two tracks, row_a < row_b
  double probability = 0.0;  // u, in [0, 1]
  // Per column: P_D N_mid / lambda, the weight of the pair taking that
  // detection, before the factor u (0: not gated to the pair).
  Eigen::VectorXd weight;
  double miss = 1.0;         // 1 - P_D P_G: the pair gave no detection
};

struct UnresolvedMarginals {
  Eigen::MatrixXd beta;                 // n x m: track i alone took detection j
  std::vector<Eigen::VectorXd> paired;  // per pair, per column: the pair took detection j
};

// Whether enumerating `problem` with `pairs` stays within `max_events` joint
// events, by a bound: the product over the rows outside pairs of 1 + their
// gated detections, and over the pairs of (1 + g_a)(1 + g_b) + 1 + g_pair.
bool EnumerationFits(const assign::JpdaProblem& problem, const std::vector<ClusterPair>& pairs,
                     double max_events);

// The exact marginals by enumeration. Each row in at most one pair.
// InvalidArgument for a malformed problem (pairs out of range or sharing a
// row, negative weights, no event of positive weight).
absl::StatusOr<UnresolvedMarginals> EnumerateUnresolvedJpda(const assign::JpdaProblem& problem,
                                                            const std::vector<ClusterPair>& pairs);

}  // namespace uavtrack::track

#endif  // UAVTRACK_TRACK_UNRESOLVED_JPDA_H_
