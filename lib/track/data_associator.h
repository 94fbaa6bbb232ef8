// The data associator's contract: from the gated pairs of a step, how much
// each detection belongs to each track. Implementations: Hungarian (one
// detection per track, weight 1), JPDA (marginal probabilities) and JIPDA
// (marginals with track existence, jipda_associator.h). The filter consumes
// only the weights; the life cycle, the existence when there is one.
#ifndef UAVTRACK_TRACK_DATA_ASSOCIATOR_H_
#define UAVTRACK_TRACK_DATA_ASSOCIATOR_H_

#include <memory>
#include <vector>

#include <Eigen/Core>

#include "absl/status/statusor.h"
#include "lib/track/hypothesis.h"
#include "uavtrack/v1/tracker_config.pb.h"

namespace uavtrack::track {

struct DetectionWeight {
  int detection = 0;
  double probability = 0.0;  // beta_ij
  // The track is updated at the detection's position plus this: zero but
  // for a detection taken as an unresolved pair's (UnresolvedPair).
  Eigen::Vector3d shift = Eigen::Vector3d::Zero();
  // The detection taken as an unresolved pair's: it moves the track but is
  // not the track's own, so it never becomes its anchor.
  bool unresolved = false;
};

struct Association {
  // Per track: the detections that update it with their weights (summing to
  // at most 1; the rest, beta_0, is the probability the track was missed).
  // With existence these are conditional on the track existing.
  std::vector<std::vector<DetectionWeight>> track_weights;
  // Per detection: the probability that it belongs to some track (the sum
  // of its unconditional weights). Detections left unclaimed may start tracks.
  std::vector<double> claimed;
  // Associators with existence (JIPDA): per track, the posterior existence
  // probability; empty for the others.
  std::vector<double> existence;
  // JIPDA*: clusters too large to enumerate, solved as JIPDA.
  int unpruned_clusters = 0;
  // JPDA: clusters solved with unresolved pairs, and clusters with pairs
  // too large to enumerate, solved as plain JPDA.
  int unresolved_clusters = 0;
  int unresolved_too_large = 0;
  // JPDA and JIPDA: the error bound of approximated clusters (0 when exact) and
  // their number.
  double error_bound = 0.0;
  int approximated_clusters = 0;
};

class DataAssociator {
 public:
  virtual ~DataAssociator() = default;
  // Errors are InvalidArgument for a malformed table (indices out of range,
  // non-finite statistics).
  virtual absl::StatusOr<Association> Associate(const HypothesisTable& table) const = 0;
};

// The associator the config names; the config must be valid.
std::unique_ptr<DataAssociator> MakeDataAssociator(const v1::TrackerConfig& config);

}  // namespace uavtrack::track

#endif  // UAVTRACK_TRACK_DATA_ASSOCIATOR_H_
