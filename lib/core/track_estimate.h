// What the tracker reports about one track at one step: the output of
// uavtrack::track::Tracker, the rows of a tracks CSV, and later the tracks a
// session streams to ground stations.
#ifndef UAVTRACK_CORE_TRACK_ESTIMATE_H_
#define UAVTRACK_CORE_TRACK_ESTIMATE_H_

#include <array>
#include <cstdint>

#include <Eigen/Core>

#include "absl/strings/string_view.h"

namespace uavtrack {

// Track life cycle (paper Sec. III-C4).
enum class TrackStatus {
  kTentative,  // started, not yet confirmed by M of N hits
  kConfirmed,  // tracking a target
  kDormant,    // confirmed, then unobserved for a while; may be resurrected
};

// "tentative", "confirmed", "dormant": the names used in files and on the wire.
absl::string_view TrackStatusName(TrackStatus status);
// The inverse of TrackStatusName; false for any other text.
bool ParseTrackStatus(absl::string_view name, TrackStatus* status);

struct TrackEstimate {
  int64_t track_id = 0;  // unique within a tracker's life, never reused
  TrackStatus status = TrackStatus::kTentative;
  int64_t t_ns = 0;      // the step this estimate belongs to
  // Fused IMM state in the global frame G (eq. 9) at t_ns; for a dormant
  // track, its state at its last hit (its last known position).
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  // Covariance of [position; velocity].
  Eigen::Matrix<double, 6, 6> covariance = Eigen::Matrix<double, 6, 6>::Zero();
  // IMM model probabilities mu: hover (q_low), cruise (q_med), evasive (q_high).
  std::array<double, 3> model_probabilities = {0.0, 0.0, 0.0};
  int hits = 0;              // steps in which a detection updated the track (a hit)
  int misses = 0;            // consecutive steps without one, up to t_ns
  double time_since_update_s = 0.0;  // t_ns minus the last update's time
};

}  // namespace uavtrack

#endif  // UAVTRACK_CORE_TRACK_ESTIMATE_H_
