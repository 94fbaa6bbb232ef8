// One track as the tracker keeps it between steps: its identity, life-cycle
// state, IMM filter state and the anchor the Hungarian cost refers to.
#ifndef UAVTRACK_TRACK_TRACK_H_
#define UAVTRACK_TRACK_TRACK_H_

#include <cstdint>

#include <Eigen/Core>

#include "lib/core/track_estimate.h"
#include "lib/filter/imm_filter.h"
#include "lib/track/track_existence.h"

namespace uavtrack::track {

struct Track {
  int64_t id = 0;
  TrackStatus status = TrackStatus::kTentative;
  // For live tracks the state at the last step; a dormant track's state is
  // frozen at its last hit (its last known position).
  filter::ImmState state;
  // The state right after the last hit: what a track going dormant freezes.
  filter::ImmState last_hit_state;
  int64_t created_ns = 0;
  int64_t last_hit_ns = 0;
  int steps = 0;   // steps since creation, the creating one included
  int hits = 0;    // steps with a hit, the creating one included
  int misses = 0;  // consecutive steps without a hit
  // The M-of-N window of a tentative track: steps and hits since it was
  // started or resurrected.
  int window_steps = 0;
  int window_hits = 0;
  // A resurrected dormant track is tentative until it is confirmed again; if
  // it is not (one clutter detection in its gate, say), it returns to
  // dormancy as it was, so that clutter can neither keep a lost track alive
  // nor report it as confirmed.
  bool on_probation = false;
  filter::ImmState dormant_state;
  int64_t dormant_last_hit_ns = 0;
  // JIPDA: the probability that the track is a target, visible or hidden
  // (track_existence.h), and the range from the sensor of its last
  // detection, where P_D is taken.
  Existence existence;
  double last_range = 0.0;
  // The last confident detection (hypothesis.h, anchor_distance).
  Eigen::Vector3d anchor_position = Eigen::Vector3d::Zero();
  int64_t anchor_t_ns = 0;
};

}  // namespace uavtrack::track

#endif  // UAVTRACK_TRACK_TRACK_H_
