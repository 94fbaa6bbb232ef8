// The gated track-detection pairs of one step: what the hypothesiser
// produces and every data associator consumes. It carries each pair's
// statistics, not the tracks themselves, so that an associator knows nothing
// about filters or the track life cycle (the Stone Soup split between
// hypothesiser and data associator).
#ifndef UAVTRACK_TRACK_HYPOTHESIS_H_
#define UAVTRACK_TRACK_HYPOTHESIS_H_

#include <vector>

#include <Eigen/Core>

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

// Two live tracks that may give one detection between them (an unresolved
// pair, JpdaConfig::unresolved_distance and unresolved_anchor_age), and the
// detections gated as theirs.
struct UnresolvedPair {
  int track_a = 0, track_b = 0;  // track_a < track_b
  // P(the pair gives one detection, when detected): 1 - d / unresolved_distance.
  double probability = 0.0;
  // (z_hat_a - z_hat_b) / 2: a detection taken as the pair's updates track_a
  // at z + half_separation and track_b at z - half_separation.
  Eigen::Vector3d half_separation = Eigen::Vector3d::Zero();
  // Detections gated as the pair's midpoint, each gated to both tracks too,
  // and ln N(z; (z_hat_a + z_hat_b) / 2, (S_a + S_b) / 4 + R / 2).
  std::vector<int> detections;
  std::vector<double> log_likelihoods;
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
  // Disjoint: a track is in at most one. Empty unless JPDA asks for them.
  std::vector<UnresolvedPair> unresolved;
};

}  // namespace uavtrack::track

#endif  // UAVTRACK_TRACK_HYPOTHESIS_H_
