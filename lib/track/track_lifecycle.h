// The track life cycle (paper Sec. III-C4): tentative -> confirmed by M of
// N hits -> dormant after a time without hits, or sooner once its predicted
// position is too uncertain -> deleted after a longer time; a dormant track
// found again is resurrected (keeping its id) on probation: tentative until
// resurrection_confirm_hits hits confirm it again (by default 2: the one that
// found it and one more), back to dormancy as it was otherwise. These
// functions only count and decide; gating and association are the
// tracker's.
#ifndef UAVTRACK_TRACK_TRACK_LIFECYCLE_H_
#define UAVTRACK_TRACK_TRACK_LIFECYCLE_H_

#include <cstdint>

#include "lib/track/track.h"
#include "uavtrack/v1/tracker_config.pb.h"

namespace uavtrack::track {

// Counts one step of `track` at t_ns: a hit (a detection updated it with
// association probability >= hit_probability) or a miss. On a hit the
// current state becomes last_hit_state.
void RecordStep(Track& track, bool hit, int64_t t_ns);

enum class LifecycleDecision { kKeep, kDelete };

// The time-based transitions at t_ns, from the time since the last hit:
//  - tentative, unseen for dormant_after: deleted, or back to dormancy when
//    on probation;
//  - confirmed, unseen for dormant_after, or not hit at t_ns and its
//    position's standard deviation sqrt(trace P_pos) above max_coast_sigma:
//    dormant, its state frozen at the last hit. The tracker calls this
//    before predicting (the state is then the last step's: its prediction
//    after a miss, or its posterior after a weak hit) and again after
//    updating (the state is this step's prediction after a miss);
//  - dormant, unseen for delete_after: deleted; so is a track on probation
//    whose last hit before it went dormant is that old.
// The tracker applies them before predicting, so that a gap between scans
// cannot carry a stale track into association.
LifecycleDecision ApplyTimeouts(Track& track, int64_t t_ns, const v1::ManagementConfig& config);

// A dormant track unseen for delete_after is deleted; others are kept.
LifecycleDecision ApplyDormantTimeout(const Track& track, int64_t t_ns, const v1::ManagementConfig& config);

// After RecordStep at t_ns: a tentative track is confirmed once it has
// confirm_hits hits (on probation: resurrection_confirm_hits, if not 0)
// within its first confirm_window steps, and deleted (or, on probation,
// returned to dormancy) as soon as that can no longer happen; then
// ApplyTimeouts.
LifecycleDecision AdvanceLifecycle(Track& track, int64_t t_ns,
                                   const v1::ManagementConfig& config);

// The life cycle by existence (JIPDA), after RecordStep at t_ns with the
// track's posterior existence stored:
//  - tentative: confirmed once existence >= confirm_existence, deleted (or,
//    on probation, returned to dormancy) once it is below delete_existence;
//  - confirmed: dormant once existence is below dormant_existence, its
//    state frozen at the last hit;
//  - dormant: deleted after delete_after without a hit (ApplyTimeouts).
// Existence replaces the M-of-N window and the dormant_after clock: how fast
// a track unseen loses existence follows P_D at its range and the clutter
// where it is, which no fixed count or clock can.
LifecycleDecision AdvanceLifecycleByExistence(Track& track, int64_t t_ns, const v1::ManagementConfig& management,
                                              const v1::JipdaConfig& jipda);

// Puts a dormant `track` on probation with `restarted` as its state (the
// filter restarted at the detection that found it again).
void Resurrect(Track& track, const filter::ImmState& restarted);

}  // namespace uavtrack::track

#endif  // UAVTRACK_TRACK_TRACK_LIFECYCLE_H_
