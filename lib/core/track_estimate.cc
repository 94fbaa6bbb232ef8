#include "lib/core/track_estimate.h"

namespace uavtrack {

absl::string_view TrackStatusName(TrackStatus status) {
  switch (status) {
    case TrackStatus::kTentative:
      return "tentative";
    case TrackStatus::kConfirmed:
      return "confirmed";
    case TrackStatus::kDormant:
      return "dormant";
  }
  return "unknown";
}

bool ParseTrackStatus(absl::string_view name, TrackStatus* status) {
  for (TrackStatus s : {TrackStatus::kTentative, TrackStatus::kConfirmed, TrackStatus::kDormant}) {
    if (name == TrackStatusName(s)) {
      *status = s;
      return true;
    }
  }
  return false;
}

}  // namespace uavtrack
