// Joint integrated probabilistic data association (JIPDA; Musicki & Evans,
// "Joint integrated probabilistic data association: JIPDA", IEEE Trans.
// Aerospace and Electronic Systems 40(3), 2004), and its JPDA* variant.
//
// JPDA's joint events, with each track's probability of existence e_i: an
// event's weight is the product over tracks of
//   e_i P_D,i N_ij / lambda_j   for the detection j the track takes, or
//   1 - e_i P_D,i P_G,i         when it takes none,
// with P_D at the track's range and lambda at the detection's place, both
// from the table (the tracker learns them). From the marginals beta_ij and
// beta_i0 of those events the posterior existence is
//   e_i' = sum_j beta_ij + beta_i0 e_i (1 - P_D P_G) / (1 - e_i P_D P_G),
// (the second term: missed, yet existing), and the filter's weights are
// conditional on existence, beta_ij / e_i'. With one track and one
// detection this is IPDA's e' = (1 - d) e / (1 - d e),
// d = P_D P_G - P_D N / lambda (Musicki, Evans & Stankovic 1994).
//
// JIPDA* keeps of the joint events giving the same tracks the same
// detections only the most likely permutation (lib/assign/jpda_star.h);
// clusters with more than max_star_events events are solved as JIPDA and
// counted. Nothing here knows the filter or the life cycle: the tracker
// decides what existence means for a track.
#ifndef UAVTRACK_TRACK_JIPDA_ASSOCIATOR_H_
#define UAVTRACK_TRACK_JIPDA_ASSOCIATOR_H_

#include "lib/assign/jpda_marginals.h"
#include "lib/track/data_associator.h"
#include "lib/track/hypothesis_clusters.h"
#include "uavtrack/v1/tracker_config.pb.h"

namespace uavtrack::track {

class JipdaAssociator : public DataAssociator {
 public:
  JipdaAssociator(const v1::JipdaConfig& config, bool best_permutation)
      : config_(config), best_permutation_(best_permutation) {}
  // InvalidArgument also for a table without existence, P_D and clutter
  // densities.
  absl::StatusOr<Association> Associate(const HypothesisTable& table) const override;

  // The weight problem of one cluster (rows its tracks, columns its
  // detections, in their order; exposed for tests).
  static assign::JpdaProblem MakeProblem(const HypothesisTable& table, const HypothesisCluster& cluster);

 private:
  v1::JipdaConfig config_;
  bool best_permutation_;
};

}  // namespace uavtrack::track

#endif  // UAVTRACK_TRACK_JIPDA_ASSOCIATOR_H_
