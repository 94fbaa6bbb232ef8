// A perception session's checkpoint as bytes: the SessionState message of
// proto/uavtrack/v1/session_state.proto, which PerceptionSession::Checkpoint
// makes and PerceptionSession::Restore reads, and the version of its layout.
#ifndef UAVTRACK_SESSION_SESSION_CHECKPOINT_H_
#define UAVTRACK_SESSION_SESSION_CHECKPOINT_H_

#include <cstdint>
#include <string>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "lib/session/perception_session.h"
#include "uavtrack/v1/session_state.pb.h"

namespace uavtrack::session {

// SessionState.format_version of the checkpoints this build writes; it
// reads only these. Raised whenever a field's meaning changes.
inline constexpr uint32_t kSessionStateFormatVersion = 1;

// How many scans of a sensor came between its scans `before` (as a
// checkpoint holds them) and its next scan at next_t_ns: the time between
// in units of the sensor's mean period so far, less the one that came. 0
// when that is unknown (fewer than two scans before) or no time passed.
// What a session restored after a crash lost of each sensor's scans.
int64_t ScansInGap(const SensorScans& before, int64_t next_t_ns);

// The state as protobuf bytes (deterministic serialization, so that one
// state gives one byte string).
std::string SerializeSessionState(const v1::SessionState& state);
// InvalidArgument for bytes that are not a SessionState or of another
// format_version (both versions named).
absl::StatusOr<v1::SessionState> ParseSessionState(absl::string_view bytes);

}  // namespace uavtrack::session

#endif  // UAVTRACK_SESSION_SESSION_CHECKPOINT_H_
