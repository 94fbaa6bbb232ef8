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
// Only the ratios w'(i, j) = weight(i, j) / miss(i) matter: scaling a track's
// row and its miss weight by the same factor changes nothing.
//
// Three ways to compute the same marginals:
//  - EnumerateJpdaMarginals: every joint event, the reference (exponential);
//  - ExactJpdaMarginals: a forward-backward recursion over one side with the
//    set of used items of the other side as memo key, O(k 2^s e) time and
//    O(k 2^s) doubles of memory for the smaller side s, the larger side k
//    and e gated pairs per item; exact;
//  - ComputeJpdaMarginals: splits the gating graph into independent clusters,
//    solves each exactly when its smaller side is at most max_exact_side, and
//    otherwise drops the weakest gated pairs until the pieces fit, reporting
//    a bound on the error that this causes (see JpdaMarginals::error_bound).
//
// Any finite positive weights work, 1e-300 next to 1e300 included: neither
// the recursion nor the enumeration ever forms a product that can overflow
// or lose a term that matters to underflow (see jpda_marginals.cc).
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
  // 0 when every cluster was solved exactly. For an approximated cluster it
  // is min(1, sum over its dropped pairs of w'/(1 + w')): a dropped pair
  // (i, j) is used with probability at most w'(i, j) / (1 + w'(i, j)), and
  // solving without the dropped pairs gives the exact marginals conditioned
  // on none of them being used, which differ from the unconditioned ones by
  // at most the probability that one is. The maximum over the clusters, as
  // every entry belongs to one cluster.
  double error_bound = 0.0;
  // The statistics below are filled by ComputeJpdaMarginals only (the other
  // two functions leave them at 0).
  int clusters = 0;               // independent clusters of the gating graph
  int approximated_clusters = 0;  // of those, solved with pairs dropped
  // Size of the cluster with the most tracks + measurements (the first in
  // SplitIntoClusters order on ties); 0 x 0 when there are no tracks.
  int largest_cluster_tracks = 0;
  int largest_cluster_measurements = 0;
};

// Connected components of the bipartite gating graph (pairs with weight > 0;
// NaN counts as not gated). Tracks with no gated measurement form clusters of
// their own; measurements with no gated track belong to no cluster.
// Deterministic: clusters ordered by their smallest track index, indices
// ascending inside each.
struct AssociationCluster {
  std::vector<int> tracks;
  std::vector<int> measurements;
};
std::vector<AssociationCluster> SplitIntoClusters(const Eigen::MatrixXd& weight);

// Preconditions for the two below: a valid problem (see
// ComputeJpdaMarginals); they do not check it. Enumeration is meant for tests
// and tiny problems.
JpdaMarginals EnumerateJpdaMarginals(const JpdaProblem& problem);
// Requires min(n, m) <= kMaxExactSide (aborts otherwise: the memo would not
// fit). Rows of [beta | beta_miss] sum to 1 and columns of beta to at most 1,
// up to rounding (about 1e-15).
inline constexpr int kMaxExactSide = 20;
JpdaMarginals ExactJpdaMarginals(const JpdaProblem& problem);

struct JpdaOptions {
  // Clusters whose smaller side (tracks or measurements) exceeds this are
  // approximated. 14 keeps the memo at 2^14 entries per layer: about 3 ms
  // for a fully ambiguous 14 x 14 cluster (bench/README.md). Each step up
  // doubles time and memory. 20 x 20 takes about 1.3 s and 168 MB.
  int max_exact_side = 14;
};

// InvalidArgument for mismatched sizes, negative or non-finite weights,
// non-positive or non-finite miss weights, or max_exact_side outside
// [1, kMaxExactSide]; the message names the offending entry.
absl::StatusOr<JpdaMarginals> ComputeJpdaMarginals(const JpdaProblem& problem,
                                                   const JpdaOptions& options = {});

}  // namespace uavtrack::assign

#endif  // UAVTRACK_ASSIGN_JPDA_MARGINALS_H_
