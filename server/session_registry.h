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

  // The next three need `mutex`.
  // Encodes frames, publishes them to the subscribers in order and returns
  // them.
  std::vector<v1::TrackFrame> PublishLocked(const std::vector<session::Frame>& frames);
  // Processes and publishes every scan the re-order buffer still holds:
  // nothing accepted is dropped when a session ends.
  void FlushLocked();
  // Flushes, then refuses every later scan with `why`.
  void EndLocked(const absl::Status& why);

  std::string id;
  std::string token;
  v1::SessionConfig config;
  // Everything below belongs to whoever holds the mutex: one session's scans
  // are handled in order.
  std::mutex mutex;
  std::unique_ptr<session::PerceptionSession> session;
  LatencyWindow processing_us;
  int live_tracks = 0;  // tracks in the latest frame
  // Scans refused before they reached the session (malformed bytes, a
  // shutting-down server); the session counts the others.
  int64_t scans_refused_by_server = 0;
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

  // NotFound for an unknown id; FailedPrecondition, naming the owner, for
  // the id of a session another replica owns (OwnerOfSessionId): the
  // session may well exist, the call came to the wrong server; its token
  // is the owner's to check. PermissionDenied for a wrong or missing token
  // (the same for every session, so that ids cannot be probed with tokens
  // of other sessions). Touches the session.
  absl::StatusOr<std::shared_ptr<HostedSession>> Find(const std::string& id, const std::string& token);

  // As Find, then the session is ended.
  absl::Status Close(const std::string& id, const std::string& token);

  // The advertised address of this replica, which the ids of sessions
  // created from now on carry (server/session_id.h). Empty (the default):
  // ids name no owner, and every id naming one is another replica's.
  void SetOwner(const std::string& address);
  std::string owner() const;

  // Closes every session unused for `idle` before `now` that has no open
  // stream (its held scans are processed and published first); their ids.
  std::vector<std::string> ExpireIdle(std::chrono::steady_clock::time_point now, std::chrono::nanoseconds idle);

  // Refuses new sessions; processes and publishes every held scan, then
  // ends every subscriber stream with Unavailable.
  void BeginShutdown();

  // Every hosted session, by id.
  std::vector<std::shared_ptr<HostedSession>> List() const;

  // A line about one session in the event log; a line about the server.
  // Never call them holding a session's mutex: a slow log must not stall
  // a session.
  void Log(const HostedSession& hosted, absl::string_view what);
  void Log(absl::string_view what);

 private:
  // Ends a session already removed from the map: flushes it, refuses its
  // later scans and ends its subscribers' streams with `why`.
  static void End(HostedSession& hosted, const absl::Status& why);

  using SessionMap = std::map<std::string, std::shared_ptr<HostedSession>>;
  // The session, or NotFound / PermissionDenied; needs `mutex_`.
  absl::StatusOr<SessionMap::iterator> FindLocked(const std::string& id, const std::string& token);

  const RegistryLimits limits_;
  const EventLog log_;
  std::mutex log_mutex_;
  mutable std::mutex mutex_;
  SessionMap sessions_;
  std::string owner_;
  int64_t created_ = 0;
  bool shutting_down_ = false;
};

}  // namespace uavtrack::server

#endif  // UAVTRACK_SERVER_SESSION_REGISTRY_H_
