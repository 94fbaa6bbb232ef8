// A perception session's checkpoint as bytes: the SessionState message of
// proto/uavtrack/v1/session_state.proto, which PerceptionSession::Checkpoint
// makes and PerceptionSession::Restore reads, and the version of its layout.
#ifndef UAVTRACK_SESSION_SESSION_CHECKPOINT_H_
#define UAVTRACK_SESSION_SESSION_CHECKPOINT_H_

#include <cstdint>
#include <string>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "uavtrack/v1/session_state.pb.h"

namespace uavtrack::session {

// SessionState.format_version of the checkpoints this build writes; it
// reads only these. Raised whenever a field's meaning changes.
inline constexpr uint32_t kSessionStateFormatVersion = 1;

// The state as protobuf bytes (deterministic serialization, so that one
// state gives one byte string).
std::string SerializeSessionState(const v1::SessionState& state);
// InvalidArgument for bytes that are not a SessionState or of another
// format_version (both versions named).
absl::StatusOr<v1::SessionState> ParseSessionState(absl::string_view bytes);

}  // namespace uavtrack::session

#endif  // UAVTRACK_SESSION_SESSION_CHECKPOINT_H_
