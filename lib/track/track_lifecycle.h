// The track life cycle (paper Sec. III-C4): tentative -> confirmed by M of
// N hits -> dormant after a time without hits -> deleted after a longer
// time. Resurrection of a dormant track is the tracker's (it needs a
// detection); these functions only count and decide.
#ifndef UAVTRACK_TRACK_TRACK_LIFECYCLE_H_
#define UAVTRACK_TRACK_TRACK_LIFECYCLE_H_

#include <cstdint>

#include "lib/track/track.h"
#include "uavtrack/v1/tracker_config.pb.h"

namespace uavtrack::track {

// Counts one step of `track` at t_ns: a hit (a detection updated it with
// association probability >= hit_probability) or a miss.
void RecordStep(Track& track, bool hit, int64_t t_ns);

enum class LifecycleDecision { kKeep, kDelete };

// Moves `track` along its life cycle after RecordStep at t_ns:
//  - tentative: confirmed once hits >= confirm_hits within its first
//    confirm_window steps; deleted as soon as that can no longer happen;
//  - confirmed: dormant when t_ns - last hit >= dormant_after;
//  - dormant: deleted when t_ns - last hit >= delete_after.
LifecycleDecision AdvanceLifecycle(Track& track, int64_t t_ns,
                                   const v1::ManagementConfig& config);

}  // namespace uavtrack::track

#endif  // UAVTRACK_TRACK_TRACK_LIFECYCLE_H_
