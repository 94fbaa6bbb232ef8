// Marginal association probabilities of joint probabilistic data association
// (JPDA; Fortmann, Bar-Shalom & Scheffe 1983; Bar-Shalom & Fortmann 1988):
// for n tracks and m measurements, the probability beta_ij that measurement j
// came from track i and beta_i0 that track i was not detected, over every
// feasible joint event (each measurement from at most one track, each track
// producing at most one measurement). Paper Sec. III-C3.
//
// Pure arithmetic on a weight matrix: nothing here knows about filters,
// tracks or their life cycle. The caller (the JPDA associator) turns gated
// likelihoods into weights; a joint event's probability is proportional to
// the product, over tracks, of weight(i, j) for the measurement it takes or
// miss(i) when it takes none. For the parametric JPDA,
//   weight(i, j) = P_D * N(z_j; z_hat_i, S_i) / lambda,  miss(i) = 1 - P_D P_G.
//
// Three ways to compute the same marginals:
//  - EnumerateJpdaMarginals: every joint event, the reference (exponential);
//  - ExactJpdaMarginals: a forward-backward recursion over one side with the
//    set of used items of the other side as memo key, O(k 2^s e) for the
//    smaller side s, the larger side k and e gated pairs per item; exact;
//  - ComputeJpdaMarginals: splits the gating graph into independent clusters,
//    solves each exactly when its smaller side is at most max_exact_side, and
//    otherwise drops the weakest gated pairs until the pieces fit, reporting
//    a bound on the error that this causes (see JpdaMarginals::error_bound).
#ifndef UAVTRACK_ASSIGN_JPDA_MARGINALS_H_
#define UAVTRACK_ASSIGN_JPDA_MARGINALS_H_

#include <vector>

#include <Eigen/Core>

#include "absl/status/statusor.h"

namespace uavtrack::assign {

struct JpdaProblem {
  // n x m, >= 0; 0 means the pair is outside the gate (infeasible).
  Eigen::MatrixXd weight;
  // n, > 0: weight of the track taking no measurement.
  Eigen::VectorXd miss;
};

struct JpdaMarginals {
  Eigen::MatrixXd beta;       // n x m: P(measurement j is track i's)
  Eigen::VectorXd beta_miss;  // n: P(track i took no measurement)
  // Upper bound on |computed - exact| for every entry of beta and beta_miss:
  // 0 when every cluster was solved exactly.
  double error_bound = 0.0;
  int clusters = 0;               // independent clusters of the gating graph
  int approximated_clusters = 0;  // of those, solved with pairs dropped
  int largest_cluster_tracks = 0;
  int largest_cluster_measurements = 0;
};

// Connected components of the bipartite gating graph (pairs with weight > 0).
// Tracks with no gated measurement form clusters of their own; measurements
// with no gated track belong to no cluster. Deterministic: clusters ordered
// by their smallest track index, indices ascending inside each.
struct AssociationCluster {
  std::vector<int> tracks;
  std::vector<int> measurements;
};
std::vector<AssociationCluster> SplitIntoClusters(const Eigen::MatrixXd& weight);

// Preconditions for the two below: a valid problem (see
// ComputeJpdaMarginals). Enumeration is meant for tests and tiny problems.
JpdaMarginals EnumerateJpdaMarginals(const JpdaProblem& problem);
// Requires min(n, m) <= kMaxExactSide.
inline constexpr int kMaxExactSide = 20;
JpdaMarginals ExactJpdaMarginals(const JpdaProblem& problem);

struct JpdaOptions {
  // Clusters whose smaller side (tracks or measurements) exceeds this are
  // approximated. 14 keeps the memo at 2^14 entries per layer.
  int max_exact_side = 14;
};

// InvalidArgument for mismatched sizes, negative or non-finite weights,
// non-positive or non-finite miss weights, or max_exact_side outside
// [1, kMaxExactSide].
absl::StatusOr<JpdaMarginals> ComputeJpdaMarginals(const JpdaProblem& problem,
                                                   const JpdaOptions& options = {});

}  // namespace uavtrack::assign

#endif  // UAVTRACK_ASSIGN_JPDA_MARGINALS_H_
