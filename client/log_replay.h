// Streams recorded scans to a session through one Process stream, at their
// recorded pace (scaled) or as fast as the server answers, and collects the
// frames that come back.
#ifndef UAVTRACK_CLIENT_LOG_REPLAY_H_
#define UAVTRACK_CLIENT_LOG_REPLAY_H_

#include <functional>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/synchronization/notification.h"
#include "absl/time/time.h"
#include "client/scan_source.h"
#include "lib/client/service_client.h"
#include "lib/core/track_estimate.h"
#include "uavtrack/v1/perception_service.grpc.pb.h"

namespace uavtrack::client {

struct ReplayProgress {
  size_t sent = 0;
  size_t total = 0;
  size_t frames = 0;
};

struct ReplayOptions {
  // 1: the recorded pace; 2: twice as fast; 0: as fast as the server
  // answers (each scan sent when the previous one's frame came back).
  double speed = 1.0;
  // Replaces the scans' sensor id when set (a log holds one sensor).
  std::string sensor_id;
  // Called after each scan is sent, from the sending thread.
  std::function<void(const ReplayProgress&)> progress;
  // When notified (SIGINT, say), no scan is sent after the one in flight,
  // not even to keep the pace; the frames of the scans already sent are
  // still collected, for at most `drain_timeout`, and the replay returns
  // what it has, `interrupted`.
  const absl::Notification* stop = nullptr;
  absl::Duration drain_timeout = absl::Seconds(5);
};

struct ReplayResult {
  size_t scans_sent = 0;
  // Stopped by ReplayOptions::stop before every scan was sent.
  bool interrupted = false;
  std::vector<v1::TrackFrame> frames;  // as received, in order
  // Every track of every frame, in time order: what the tracker tool
  // writes for the same scans.
  std::vector<TrackEstimate> tracks;
};

// Errors: a scan that cannot be read (its file named), or the stream's
// status (the server's reason for refusing a scan, say). An interrupted
// replay is no error: its result holds the frames received, whatever the
// stream's end.
absl::StatusOr<ReplayResult> ReplayScans(v1::PerceptionService::Stub& stub, const SessionTicket& ticket,
                                         const ScanSource& source, const ReplayOptions& options);

}  // namespace uavtrack::client

#endif  // UAVTRACK_CLIENT_LOG_REPLAY_H_
