// Hypotheses built by hand for the associators' tests.
#ifndef UAVTRACK_TESTS_TRACK_HYPOTHESIS_BUILDERS_H_
#define UAVTRACK_TESTS_TRACK_HYPOTHESIS_BUILDERS_H_

#include "lib/track/hypothesis.h"

namespace uavtrack::track::track_testing {

// A gated track-detection pair with the given log likelihood and d^2 = 1.
inline Hypothesis Pair(int track, int detection, double log_likelihood) {
  Hypothesis h;
  h.track = track;
  h.detection = detection;
  h.log_likelihood = log_likelihood;
  h.mahalanobis_squared = 1.0;
  return h;
}

}  // namespace uavtrack::track::track_testing

#endif  // UAVTRACK_TESTS_TRACK_HYPOTHESIS_BUILDERS_H_
