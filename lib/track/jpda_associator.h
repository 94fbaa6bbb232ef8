// Joint probabilistic data association (paper Sec. III-C3; Bar-Shalom &
// Fortmann 1988): each track is updated by every gated detection with its
// marginal probability beta_ij over all feasible joint events. With
// detection probability P_D, gate probability P_G and clutter density
// lambda, a joint event's weight is the product over tracks of
//   P_D N_ij / lambda   for the detection the track takes, or
//   1 - P_D P_G         when it takes none,
// where N_ij is the track's predicted (IMM mixture) likelihood of the
// detection, so that every IMM model's likelihood enters the association.
// The marginals come from lib/assign/jpda_marginals (exact per independent
// cluster; larger clusters approximated with a reported bound). A cluster
// holding unresolved pairs (HypothesisTable::unresolved) is solved by
// enumeration with the pairs' events (unresolved_jpda.h) when it is small
// enough, as plain JPDA otherwise.
#ifndef UAVTRACK_TRACK_JPDA_ASSOCIATOR_H_
#define UAVTRACK_TRACK_JPDA_ASSOCIATOR_H_

#include "lib/assign/jpda_marginals.h"
#include "lib/track/data_associator.h"
#include "lib/track/hypothesis_clusters.h"
#include "lib/track/unresolved_jpda.h"
#include "uavtrack/v1/tracker_config.pb.h"

namespace uavtrack::track {

class JpdaAssociator : public DataAssociator {
 public:
  explicit JpdaAssociator(const v1::JpdaConfig& config) : config_(config) {}
  absl::StatusOr<Association> Associate(const HypothesisTable& table) const override;

  // The weight problem of one cluster of `table`: rows are the cluster's
  // tracks, columns its detections, in their order (exposed for tests).
  static assign::JpdaProblem MakeProblem(const HypothesisTable& table,
                                         const HypothesisCluster& cluster,
                                         const v1::JpdaConfig& config);

  // The unresolved pairs of `table` inside `cluster` that have a detection
  // gated to both tracks, as rows of the cluster's problem; `sources` gets
  // the table's pair of each, in order. A pair without such a detection is
  // left out: it could only explain a miss, and is solved as two tracks.
  static std::vector<ClusterPair> UnresolvedPairsIn(const HypothesisTable& table, const HypothesisCluster& cluster,
                                                    const v1::JpdaConfig& config,
                                                    std::vector<const UnresolvedPair*>* sources);

 private:
  // Adds a cluster's marginals to `out`.
  static void AddMarginals(const HypothesisCluster& cluster, const Eigen::MatrixXd& beta, Association& out);
  static void AddPairMarginals(const HypothesisCluster& cluster, const std::vector<const UnresolvedPair*>& sources,
                               const UnresolvedMarginals& marginals, Association& out);

  v1::JpdaConfig config_;
};

}  // namespace uavtrack::track

#endif  // UAVTRACK_TRACK_JPDA_ASSOCIATOR_H_
