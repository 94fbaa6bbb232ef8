// A track's existence as a Markov chain of three states: the target does not
// exist; it exists and is visible (detected with P_D); it exists and is
// hidden (occluded, or too sparse to give returns for a while: detected with
// probability 0). This is IPDA's "Markov chain two" (Musicki, Evans &
// Stankovic, "Integrated probabilistic data association", IEEE Trans.
// Automatic Control 39(6), 1994). With one visible state only, a run of
// misses drives existence down at the rate P_D sets; a sparse-LiDAR target
// misses in runs (a viewing angle, a range, an occluder for seconds), and the
// hidden state lets it keep its existence through them while a place that
// gave one false detection still loses it after a few misses: clutter does
// not come back after a gap.
//
// Only the visible part can be detected: it is what JIPDA's joint events see
// as the track's existence (jipda_associator.h). The hidden part is updated
// here from the association's outcome.
#ifndef UAVTRACK_TRACK_TRACK_EXISTENCE_H_
#define UAVTRACK_TRACK_TRACK_EXISTENCE_H_

#include "uavtrack/v1/tracker_config.pb.h"

namespace uavtrack::track {

struct Existence {
  double visible = 0.0;
  double hidden = 0.0;
  double total() const { return visible + hidden; }
};

// One step of dt_s seconds: both existing states survive with
// survival_per_second^dt, and exchange mass at the configured rates.
Existence PredictExistence(const Existence& e, double dt_s, const v1::JipdaConfig& config);

// The posterior after association: `visible_posterior` is JIPDA's (the
// probability that the track exists, visible, given the detections),
// `detected` the probability, given that, that it took a detection (sum of
// its conditional weights); P_D and P_G as in the association. The hidden
// part keeps its prior mass over the probability of a miss:
//   hidden' = P(no detection) hidden / (1 - visible P_D P_G),
// P(no detection) = 1 - visible_posterior * detected.
Existence UpdateExistence(const Existence& predicted, double visible_posterior, double detected, double pd,
                          double pg);

}  // namespace uavtrack::track

#endif  // UAVTRACK_TRACK_TRACK_EXISTENCE_H_
