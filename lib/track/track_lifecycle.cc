#include "lib/track/track_lifecycle.h"

#include "lib/core/time.h"

namespace uavtrack::track {
namespace {

// A resurrected track that was not confirmed again: dormant as before.
void ReturnToDormancy(Track& track) {
  track.status = TrackStatus::kDormant;
  track.state = track.dormant_state;
  track.last_hit_state = track.dormant_state;
  track.last_hit_ns = track.dormant_last_hit_ns;
  track.on_probation = false;
}

// A confirmed track coasting without a hit whose predicted position is too
// uncertain to be reported (ManagementConfig::max_coast_sigma).
bool CoastTooUncertain(const Track& track, double since_hit_s, const v1::ManagementConfig& config) {
  if (config.max_coast_sigma() <= 0.0 || since_hit_s <= 0.0) return false;
  const double position_variance = filter::FuseImm(track.state).covariance.topLeftCorner<3, 3>().trace();
  return position_variance > config.max_coast_sigma() * config.max_coast_sigma();
}

// The hits within confirm_window that confirm `track`.
int HitsToConfirm(const Track& track, const v1::ManagementConfig& config) {
  if (track.on_probation && config.resurrection_confirm_hits() > 0) return config.resurrection_confirm_hits();
  return config.confirm_hits();
}

}  // namespace

void RecordStep(Track& track, bool hit, int64_t t_ns) {
  ++track.steps;
  ++track.window_steps;
  if (hit) {
    ++track.hits;
    ++track.window_hits;
    track.misses = 0;
    track.last_hit_ns = t_ns;
    track.last_hit_state = track.state;
  } else {
    ++track.misses;
  }
}

LifecycleDecision ApplyTimeouts(Track& track, int64_t t_ns, const v1::ManagementConfig& config) {
  // Probation does not extend a lost track's life: unconfirmed hits count
  // for nothing once it has been unseen for delete_after.
  if (track.on_probation && SecondsSince(track.dormant_last_hit_ns, t_ns) >= config.delete_after()) {
    return LifecycleDecision::kDelete;
  }
  const double since_hit_s = SecondsSince(track.last_hit_ns, t_ns);
  if (track.status == TrackStatus::kTentative && since_hit_s >= config.dormant_after()) {
    if (!track.on_probation) return LifecycleDecision::kDelete;
    ReturnToDormancy(track);
  }
  if (track.status == TrackStatus::kConfirmed &&
      (since_hit_s >= config.dormant_after() || CoastTooUncertain(track, since_hit_s, config))) {
    track.status = TrackStatus::kDormant;
    track.state = track.last_hit_state;
  }
  return ApplyDormantTimeout(track, t_ns, config);
}

LifecycleDecision ApplyDormantTimeout(const Track& track, int64_t t_ns, const v1::ManagementConfig& config) {
  if (track.status != TrackStatus::kDormant) return LifecycleDecision::kKeep;
  const double since_s = SecondsSince(track.last_hit_ns, t_ns);
  return since_s >= config.delete_after() ? LifecycleDecision::kDelete : LifecycleDecision::kKeep;
}

LifecycleDecision AdvanceLifecycle(Track& track, int64_t t_ns,
                                   const v1::ManagementConfig& config) {
  if (track.status == TrackStatus::kTentative) {
    const int steps_left = config.confirm_window() - track.window_steps;
    const int hits_to_confirm = HitsToConfirm(track, config);
    if (track.window_hits >= hits_to_confirm) {
      track.status = TrackStatus::kConfirmed;
      track.on_probation = false;
    } else if (steps_left <= 0 || track.window_hits + steps_left < hits_to_confirm) {
      if (!track.on_probation) return LifecycleDecision::kDelete;
      ReturnToDormancy(track);
    }
  }
  return ApplyTimeouts(track, t_ns, config);
}

LifecycleDecision AdvanceLifecycleByExistence(Track& track, int64_t t_ns, const v1::ManagementConfig& management,
                                              const v1::JipdaConfig& jipda) {
  if (track.status == TrackStatus::kTentative) {
    if (track.existence.total() >= jipda.confirm_existence()) {
      track.status = TrackStatus::kConfirmed;
      track.on_probation = false;
    } else if (track.existence.total() < jipda.delete_existence()) {
      if (!track.on_probation) return LifecycleDecision::kDelete;
      ReturnToDormancy(track);
    }
  } else if (track.status == TrackStatus::kConfirmed && track.existence.total() < jipda.dormant_existence()) {
    track.status = TrackStatus::kDormant;
    track.state = track.last_hit_state;
  }
  return ApplyDormantTimeout(track, t_ns, management);
}

void Resurrect(Track& track, const filter::ImmState& restarted) {
  track.dormant_state = track.state;
  track.dormant_last_hit_ns = track.last_hit_ns;
  track.on_probation = true;
  track.status = TrackStatus::kTentative;
  track.state = restarted;
  track.window_steps = 0;
  track.window_hits = 0;
}

}  // namespace uavtrack::track
