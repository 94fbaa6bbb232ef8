// The sessions a server hosts, by id, each with the access token that every
// call naming it must carry, and the registry's limits, idle expiry and
// event log. Thread-safe: RPC handlers run concurrently.
#ifndef UAVTRACK_SERVER_SESSION_REGISTRY_H_
#define UAVTRACK_SERVER_SESSION_REGISTRY_H_

#include <atomic>
#include <chrono>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "lib/session/perception_session.h"
#include "server/frame_broadcaster.h"
#include "server/server_options.h"
#include "uavtrack/v1/perception_service.pb.h"

namespace uavtrack::server {

// Processing times of a session's latest scans, for GetStats' percentiles.
class LatencyWindow {
 public:
  void Add(double microseconds);
  // The q-quantile (0 <= q <= 1, nearest rank) of the window; 0 when empty.
  double Quantile(double q) const;

 private:
  static constexpr size_t kSize = 1024;
  std::vector<double> samples_;  // a ring of the latest kSize
  size_t next_ = 0;
};

struct HostedSession {
  // A subscriber may fall this many frames (6.4 s at 10 Hz) behind before
  // it loses the oldest.
  static constexpr size_t kSubscriberQueueFrames = 64;

  explicit HostedSession(size_t max_subscribers) : broadcaster(kSubscriberQueueFrames, max_subscribers) {}

  // Marks the session as used now: idle expiry counts from the latest use.
  void Touch();

  std::string id;
  std::string token;
  v1::SessionConfig config;
  // Everything below belongs to whoever holds the mutex: one session's scans
  // are handled in order.
  std::mutex mutex;
  std::unique_ptr<session::PerceptionSession> session;
  LatencyWindow processing_us;
  int live_tracks = 0;  // tracks in the latest frame
  // Scans refused before they reached the session (malformed bytes or
  // pose); the session counts the others.
  int64_t undecodable_scans = 0;
  // Not OK once the session was closed or expired: producers still attached
  // get it at their next scan.
  absl::Status ended;
  // Thread-safe on their own. Frames are published in order under `mutex`.
  FrameBroadcaster broadcaster;
  std::atomic<int64_t> last_used_ns{0};  // steady clock
  std::atomic<int> open_streams{0};      // Process, PublishScans, SubscribeTracks
};

struct RegistryLimits {
  int max_sessions = 64;
  int max_subscribers_per_session = 16;
  int max_points_per_scan = 200'000;
};

class SessionRegistry {
 public:
  SessionRegistry(const RegistryLimits& limits, EventLog log);

  // The config's errors (InvalidArgument naming the field);
  // ResourceExhausted past max_sessions; Unavailable once shutting down.
  absl::StatusOr<std::shared_ptr<HostedSession>> Create(const v1::SessionConfig& config);

  // NotFound for an unknown id; PermissionDenied for a wrong or missing
  // token (the same for every session, so that ids cannot be probed with
  // tokens of other sessions). Touches the session.
  absl::StatusOr<std::shared_ptr<HostedSession>> Find(const std::string& id, const std::string& token);

  absl::Status Close(const std::string& id, const std::string& token);

  // Closes every session unused for `idle` before `now` that has no open
  // stream; their ids.
  std::vector<std::string> ExpireIdle(std::chrono::steady_clock::time_point now, std::chrono::nanoseconds idle);

  // Refuses new sessions and ends every subscriber stream with Unavailable.
  void BeginShutdown();

  // Every hosted session, by id.
  std::vector<std::shared_ptr<HostedSession>> List() const;

  // A line about one session in the event log.
  void Log(const HostedSession& hosted, absl::string_view what);

 private:
  // Removes a session and ends its streams with `why`; needs `mutex_`.
  void EndLocked(std::map<std::string, std::shared_ptr<HostedSession>>::iterator it, const absl::Status& why);

  const RegistryLimits limits_;
  const EventLog log_;
  std::mutex log_mutex_;
  mutable std::mutex mutex_;
  std::map<std::string, std::shared_ptr<HostedSession>> sessions_;
  int64_t created_ = 0;
  bool shutting_down_ = false;
};

}  // namespace uavtrack::server

#endif  // UAVTRACK_SERVER_SESSION_REGISTRY_H_
