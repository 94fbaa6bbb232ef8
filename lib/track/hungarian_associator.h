// Hungarian data association (paper Sec. III-C3): each track takes at most
// one detection and each detection goes to at most one track, chosen by an
// exact optimal assignment over the gated pairs, with non-assignment
// allowed. Pairs outside the gate are never assigned. The assignment
// minimises the total cost, where a pair costs
//   mahalanobis_weight * d + anchor_weight * anchor_distance
//     + velocity_weight * velocity_mismatch
// and a track left without a detection costs miss_cost. (Maximising the
// number of pairs first would let a track take a clutter detection at its
// gate edge only to hand its own detection to a neighbour that missed.)
#ifndef UAVTRACK_TRACK_HUNGARIAN_ASSOCIATOR_H_
#define UAVTRACK_TRACK_HUNGARIAN_ASSOCIATOR_H_

#include "lib/track/data_associator.h"
#include "uavtrack/v1/tracker_config.pb.h"

namespace uavtrack::track {

class HungarianAssociator : public DataAssociator {
 public:
  explicit HungarianAssociator(const v1::HungarianConfig& config) : config_(config) {}
  absl::StatusOr<Association> Associate(const HypothesisTable& table) const override;

  // The cost of one gated pair under `config`.
  static double PairCost(const Hypothesis& h, const v1::HungarianConfig& config);

 private:
  v1::HungarianConfig config_;
};

}  // namespace uavtrack::track

#endif  // UAVTRACK_TRACK_HUNGARIAN_ASSOCIATOR_H_
