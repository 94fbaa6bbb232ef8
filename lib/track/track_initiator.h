// Starting new tracks (paper Sec. III-C4): from detections that no track
// claimed, with enough points, and at least min_initiation_separation from
// every existing track and from every track started in the same step, so
// that one target does not get two tracks.
#ifndef UAVTRACK_TRACK_TRACK_INITIATOR_H_
#define UAVTRACK_TRACK_TRACK_INITIATOR_H_

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "absl/types/span.h"
#include "lib/core/detection.h"
#include "lib/filter/gaussian_state.h"
#include "lib/track/track.h"
#include "lib/config/tracker_config.h"

namespace uavtrack::track {

struct InitiationResult {
  std::vector<Track> tracks;
  int dropped_by_limit = 0;  // eligible detections beyond `capacity`
};

class TrackInitiator {
 public:
  // `config` must be valid.
  explicit TrackInitiator(const v1::TrackerConfig& config);

  // Considers `candidates` (indices into `detections`) in order. New tracks
  // get ids *next_id, *next_id + 1, ... and at most `capacity` are started.
  InitiationResult Initiate(int64_t t_ns, absl::Span<const Detection> detections,
                            absl::Span<const int> candidates,
                            absl::Span<const Eigen::Vector3d> existing_positions, int capacity,
                            int64_t* next_id) const;

  // The filter state of a track (new or resurrected) seen only at `position`:
  // velocity 0 with initial_velocity_sigma, position with measurement_sigma.
  filter::ImmState StartState(const Eigen::Vector3d& position) const;

 private:
  v1::TrackerConfig config_;
};

}  // namespace uavtrack::track

#endif  // UAVTRACK_TRACK_TRACK_INITIATOR_H_
