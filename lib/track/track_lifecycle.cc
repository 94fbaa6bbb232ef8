#include "lib/track/track_lifecycle.h"

namespace uavtrack::track {
namespace {

constexpr double kNsPerS = 1e9;

}  // namespace

void RecordStep(Track& track, bool hit, int64_t t_ns) {
  ++track.steps;
  if (hit) {
    ++track.hits;
    track.misses = 0;
    track.last_hit_ns = t_ns;
  } else {
    ++track.misses;
  }
}

LifecycleDecision AdvanceLifecycle(Track& track, int64_t t_ns,
                                   const v1::ManagementConfig& config) {
  const double since_hit_s = static_cast<double>(t_ns - track.last_hit_ns) / kNsPerS;
  switch (track.status) {
    case TrackStatus::kTentative: {
      if (track.hits >= config.confirm_hits()) {
        track.status = TrackStatus::kConfirmed;
        return LifecycleDecision::kKeep;
      }
      const int steps_left = config.confirm_window() - track.steps;
      if (steps_left <= 0 || track.hits + steps_left < config.confirm_hits()) {
        return LifecycleDecision::kDelete;
      }
      return LifecycleDecision::kKeep;
    }
    case TrackStatus::kConfirmed:
      if (since_hit_s >= config.dormant_after()) track.status = TrackStatus::kDormant;
      // A dormant_after as long as delete_after must still delete.
      if (since_hit_s >= config.delete_after()) return LifecycleDecision::kDelete;
      return LifecycleDecision::kKeep;
    case TrackStatus::kDormant:
      return since_hit_s >= config.delete_after() ? LifecycleDecision::kDelete
                                                  : LifecycleDecision::kKeep;
  }
  return LifecycleDecision::kKeep;
}

}  // namespace uavtrack::track
