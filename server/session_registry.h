// The sessions a server hosts, by id, each with the access token that every
// call naming it must carry. Thread-safe: RPC handlers run concurrently.
#ifndef UAVTRACK_SERVER_SESSION_REGISTRY_H_
#define UAVTRACK_SERVER_SESSION_REGISTRY_H_

#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "lib/session/perception_session.h"
#include "server/frame_broadcaster.h"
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
  std::string id;
  std::string token;
  v1::SessionConfig config;
  // Everything below belongs to whoever holds the mutex: one session's scans
  // are handled in order.
  std::mutex mutex;
  std::unique_ptr<session::PerceptionSession> session;
  LatencyWindow processing_us;
  int live_tracks = 0;  // tracks in the latest frame
  // Thread-safe on its own; frames are published in order under `mutex`.
  FrameBroadcaster broadcaster{kSubscriberQueueFrames};

  // A subscriber may fall this many frames (6.4 s at 10 Hz) behind before
  // it loses the oldest.
  static constexpr size_t kSubscriberQueueFrames = 64;
};

class SessionRegistry {
 public:
  explicit SessionRegistry(int max_sessions) : max_sessions_(max_sessions) {}

  // The config's errors (InvalidArgument naming the field);
  // ResourceExhausted past max_sessions.
  absl::StatusOr<std::shared_ptr<HostedSession>> Create(const v1::SessionConfig& config);

  // NotFound for an unknown id; PermissionDenied for a wrong or missing
  // token (the same for every session, so that ids cannot be probed with
  // tokens of other sessions).
  absl::StatusOr<std::shared_ptr<HostedSession>> Find(const std::string& id, const std::string& token) const;

  absl::Status Close(const std::string& id, const std::string& token);

  // Every hosted session, by id.
  std::vector<std::shared_ptr<HostedSession>> List() const;

 private:
  int max_sessions_;
  mutable std::mutex mutex_;
  std::map<std::string, std::shared_ptr<HostedSession>> sessions_;
  int64_t created_ = 0;
};

}  // namespace uavtrack::server

#endif  // UAVTRACK_SERVER_SESSION_REGISTRY_H_
