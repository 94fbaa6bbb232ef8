// The data associator's contract: from the gated pairs of a step, how much
// each detection belongs to each track. Implementations: Hungarian (one
// detection per track, weight 1) and JPDA (marginal probabilities). A third
// one (e.g. JIPDA) is a new class and a new AssociationMethod value; the
// filter and the track life cycle consume only Association and do not change.
#ifndef UAVTRACK_TRACK_DATA_ASSOCIATOR_H_
#define UAVTRACK_TRACK_DATA_ASSOCIATOR_H_

#include <memory>
#include <vector>

#include "absl/status/statusor.h"
#include "lib/track/hypothesis.h"
#include "uavtrack/v1/tracker_config.pb.h"

namespace uavtrack::track {

struct DetectionWeight {
  int detection = 0;
  double probability = 0.0;  // beta_ij
};

struct Association {
  // Per track: the detections that update it with their weights (summing to
  // at most 1; the rest, beta_0, is the probability the track was missed).
  std::vector<std::vector<DetectionWeight>> track_weights;
  // Per detection: sum over tracks of its weights, the probability that it
  // belongs to some track. Detections left unclaimed may start tracks.
  std::vector<double> claimed;
  // JPDA only: the error bound of approximated clusters (0 when exact) and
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
