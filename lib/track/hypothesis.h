// The gated track-detection pairs of one step: what the hypothesiser
// produces and every data associator consumes. It carries each pair's
// statistics, not the tracks themselves, so that an associator knows nothing
// about filters or the track life cycle (the Stone Soup split between
// hypothesiser and data associator).
#ifndef UAVTRACK_TRACK_HYPOTHESIS_H_
#define UAVTRACK_TRACK_HYPOTHESIS_H_

#include <vector>

namespace uavtrack::track {

struct Hypothesis {
  int track = 0;      // index into the step's tracks
  int detection = 0;  // index into the step's detections
  // d^2 against the gating innovation covariance (eq. 10, with the floor).
  double mahalanobis_squared = 0.0;
  // ln of the track's predicted likelihood of the detection (the IMM mixture,
  // lib/filter/imm_filter.h ImmLogLikelihood).
  double log_likelihood = 0.0;
  // |z - anchor|: distance to the track's last confident detection (m); for
  // a dormant track, to the centre of the dormant gate that took z.
  double anchor_distance = 0.0;
  // |(z - anchor) / (t - t_anchor) - v|: how far the velocity this pair
  // implies is from the track's (m/s); 0 when the anchor is from this step.
  double velocity_mismatch = 0.0;
};

struct HypothesisTable {
  int tracks = 0;
  int detections = 0;
  // Per track: the gate's probability P_G (a correct detection falls inside).
  std::vector<double> gate_probability;
  // For associators with track existence (JIPDA), filled by the tracker from
  // what it has learned, empty otherwise: per track, the predicted existence
  // probability and P_D at its range; per detection, the clutter density
  // (per m^3 per step) at its place.
  std::vector<double> existence;
  std::vector<double> detection_probability;
  std::vector<double> clutter_density;
  // Only the gated pairs, ordered by track, then detection.
  std::vector<Hypothesis> gated;
};

}  // namespace uavtrack::track

#endif  // UAVTRACK_TRACK_HYPOTHESIS_H_
