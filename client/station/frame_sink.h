// One output of the ground station (a table, files, a recording, a map, a
// MAVLink stream). The station follows its sessions on their own threads
// and calls every output under one lock, so an output needs no lock of its
// own for what only these calls touch; each call returns quickly (no
// network waits: an output that sends does so without blocking, or on its
// own thread).
#ifndef UAVTRACK_CLIENT_STATION_FRAME_SINK_H_
#define UAVTRACK_CLIENT_STATION_FRAME_SINK_H_

#include <string>

#include "absl/status/status.h"
#include "absl/time/time.h"
#include "client/track_board.h"
#include "uavtrack/v1/perception_service.pb.h"

namespace uavtrack::client {

// Why the station no longer follows a session.
enum class FollowEnd {
  kEnded,    // the session ended (closed or expired)
  kFailed,   // following it failed; the station says why
  kStopped,  // the station was stopped (a signal): the session may go on
};

class FrameSink {
 public:
  virtual ~FrameSink() = default;

  // Every frame as it arrives, before the board: several sensors' frames of
  // one instant each come here (a recording keeps them all).
  virtual absl::Status Received(const std::string& /*session*/, const v1::TrackFrame& /*frame*/) {
    return absl::OkStatus();
  }
  // A frame the board took (later than its session's latest): `board`
  // already holds it.
  virtual absl::Status Took(const std::string& /*session*/, const v1::TrackFrame& /*frame*/,
                            const TrackBoard& /*board*/) {
    return absl::OkStatus();
  }
  // The session's counters (GetStats), polled about once a second while it
  // is followed.
  virtual absl::Status Stats(const std::string& /*session*/, const v1::SessionStatsMessage& /*stats*/) {
    return absl::OkStatus();
  }
  // About twice a second, frames or not: for what shows staleness or is
  // written periodically. `now` is the wall clock.
  virtual absl::Status Tick(const TrackBoard& /*board*/, absl::Time /*now*/) { return absl::OkStatus(); }
  // The station no longer follows the session, for the reason `why`.
  virtual absl::Status Ended(const std::string& /*session*/, FollowEnd /*why*/, const TrackBoard& /*board*/) {
    return absl::OkStatus();
  }
  // A line the station says to the user: on stdout when `announce` (for
  // scripts that wait for it), else on stderr. An output that draws on the
  // terminal shows it in its own area, and returns true when the station
  // writing it to the stream as well would break that drawing; the station
  // then does not.
  virtual bool Shows(const std::string& /*line*/, bool /*announce*/, const TrackBoard& /*board*/) { return false; }
  // Write now what is kept for later (SIGUSR1 asks for it).
  virtual absl::Status Flush(const TrackBoard& /*board*/) { return absl::OkStatus(); }
  // Once, at exit, after the last frame: finish and close files.
  virtual absl::Status Close(const TrackBoard& /*board*/) { return absl::OkStatus(); }
};

}  // namespace uavtrack::client

#endif  // UAVTRACK_CLIENT_STATION_FRAME_SINK_H_
