// The sessions a server hosts, by id, each with the access token that every
// call naming it must carry, and the registry's limits, idle expiry and
// event log. Thread-safe: RPC handlers run concurrently.
#ifndef UAVTRACK_SERVER_SESSION_REGISTRY_H_
#define UAVTRACK_SERVER_SESSION_REGISTRY_H_

#include <atomic>
#include <chrono>
#include <map>
#include <optional>
#include <memory>
#include <string>
#include <vector>

#include "absl/base/thread_annotations.h"
#include "absl/status/statusor.h"
#include "absl/synchronization/mutex.h"
#include "absl/time/clock.h"
#include "absl/time/time.h"
#include "lib/session/perception_session.h"
#include "lib/wire/scan_codec.h"
#include "server/frame_broadcaster.h"
#include "server/server_options.h"
#include "server/session_store.h"
#include "server/worker_pool.h"
#include "server/service_metrics.h"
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

// When a session with a state directory writes its checkpoint: after
// `every_scans` scans, or the first scan `interval` after the previous
// checkpoint, whichever comes first.
struct CheckpointPolicy {
  int every_scans = 50;
  absl::Duration interval = absl::Seconds(10);
};

// One hosted session: the library session, what the service keeps beside
// it (latency window, refusals, how it ended), its subscribers and its use.
// Thread-safe: scans of one session are handled one at a time, in order,
// under its mutex, whichever streams carry them.
class HostedSession {
 public:
  // A subscriber may fall this many frames (6.4 s at 10 Hz) behind before
  // it loses the oldest.
  static constexpr size_t kSubscriberQueueFrames = 64;

  // `counters` (null: none) are the process-wide metrics the session adds
  // its scans, points, detections and drops to; they outlive the session.
  HostedSession(std::string id, std::string token, v1::SessionConfig config,
                std::unique_ptr<session::PerceptionSession> session, size_t max_subscribers,
                const SessionCounters* counters = nullptr);

  const std::string& id() const { return id_; }
  // Empty for a session restored from a checkpoint: only its hash is kept.
  const std::string& token() const { return token_; }
  // Whether `token` is the session's (compared by SHA-256, in constant time).
  bool TokenMatches(const std::string& token) const;

  // A session from its stored file: its id, token hash, config and state,
  // counting scans refused by the server on from the stored count. The
  // state's errors (PerceptionSession::Restore), naming the session.
  static absl::StatusOr<std::shared_ptr<HostedSession>> Restore(const v1::PersistedSession& stored,
                                                                size_t max_subscribers,
                                                                const SessionCounters* counters = nullptr);
  // From now on the session is checkpointed into `store` as `policy` says
  // (and at Checkpoint); a checkpoint that cannot be written is a line in
  // `log` (the session goes on, its previous checkpoint kept). Call before
  // the session is shared.
  void KeepIn(std::shared_ptr<const SessionStore> store, const CheckpointPolicy& policy, EventLog log);
  // Writes the session's checkpoint now (nothing without a store or after
  // End). Its error names the file.
  absl::Status Checkpoint();
  // How long the oldest accepted scan not yet in a written checkpoint has
  // waited (zero when the state on disk is the session's); nullopt for a
  // session kept nowhere. A scan taken into a checkpoint whose write failed
  // still counts as waiting, until a later write succeeds.
  std::optional<absl::Duration> CheckpointAge(absl::Time now) const;
  // As resolved at creation.
  const v1::SessionConfig& config() const { return config_; }

  // Processes one decoded scan (or counts a scan the server refused before
  // decoding it: `decoded`'s error) and publishes the frames it completes,
  // in order; returns them. After End, its status; while the server shuts
  // down (`shutting_down`), Unavailable.
  absl::StatusOr<std::vector<v1::TrackFrame>> Submit(absl::StatusOr<wire::DecodedScan> decoded,
                                                     const std::atomic<bool>& shutting_down);
  // Processes and publishes every scan the re-order buffer still holds
  // (nothing accepted is dropped when a stream, the session or the server
  // ends); returns their frames. None after End.
  std::vector<v1::TrackFrame> Flush();
  // Flushes, then refuses every later scan with `why` and ends every
  // subscriber stream with it.
  void End(const absl::Status& why);
  // Not OK once the session was closed or expired.
  absl::Status ended() const;

  // Counters since creation, for GetSession and GetStats.
  v1::SessionStatsMessage Stats() const;

  FrameBroadcaster& broadcaster() { return broadcaster_; }
  // Where the service runs the session's passes (Submit, Flush), one at a
  // time on its workers (server/worker_pool.h).
  SerialQueue& passes() { return *passes_; }

  // Marks the session as used now: idle expiry counts from the latest use.
  void Touch();
  int64_t last_used_ns() const { return last_used_ns_.load(); }
  // Process, PublishScans and SubscribeTracks streams open on the session:
  // a session with one never expires. StreamClosed touches the session
  // before it stops counting the stream.
  int StreamOpened() { return ++open_streams_; }
  void StreamClosed();
  int open_streams() const { return open_streams_.load(); }

 private:
  std::vector<v1::TrackFrame> PublishLocked(const std::vector<PerceptionFrame>& frames)
      ABSL_EXCLUSIVE_LOCKS_REQUIRED(mutex_);
  std::vector<v1::TrackFrame> FlushLocked() ABSL_EXCLUSIVE_LOCKS_REQUIRED(mutex_);
  // A checkpoint taken under mutex_, written after it is released: a scan
  // of the session waits for the state's copy, not for the disk.
  struct PendingCheckpoint {
    int64_t sequence = 0;
    v1::PersistedSession stored;
    absl::Time unsaved_since = absl::InfiniteFuture();  // its oldest scan not in an earlier checkpoint
  };
  // What a scan leaves to do once mutex_ is released.
  struct AfterScan {
    std::optional<PendingCheckpoint> checkpoint;
    std::string gap;  // a log line about scans lost in a restart
  };
  absl::StatusOr<std::vector<v1::TrackFrame>> SubmitLocked(absl::StatusOr<wire::DecodedScan> decoded,
                                                           const std::atomic<bool>& shutting_down, AfterScan& after)
      ABSL_EXCLUSIVE_LOCKS_REQUIRED(mutex_);
  // After a restore, the first scan of each sensor tells how many of its
  // scans the restart lost (session::ScansInGap).
  void CountGapLocked(const std::string& sensor, int64_t t_ns, AfterScan& after) ABSL_EXCLUSIVE_LOCKS_REQUIRED(mutex_);
  // A checkpoint of the session as it is now; nullopt without a store or
  // after End.
  std::optional<PendingCheckpoint> TakeCheckpointLocked() ABSL_EXCLUSIVE_LOCKS_REQUIRED(mutex_);
  // Writes `due` unless a later checkpoint was written already.
  absl::Status Write(const PendingCheckpoint& due) ABSL_LOCKS_EXCLUDED(mutex_);
  // Adds what the session counted since `before` to counters_.
  void CountLocked(const session::SessionStats& before) ABSL_EXCLUSIVE_LOCKS_REQUIRED(mutex_);

  const std::string id_;
  const std::string token_;
  std::string token_sha256_;  // set at construction or Restore, then read only
  const v1::SessionConfig config_;
  mutable absl::Mutex mutex_;
  const std::unique_ptr<session::PerceptionSession> session_ ABSL_PT_GUARDED_BY(mutex_);
  LatencyWindow processing_us_ ABSL_GUARDED_BY(mutex_);
  int live_tracks_ ABSL_GUARDED_BY(mutex_) = 0;  // tracks in the latest frame
  // Scans refused before they reached the session (malformed bytes, a
  // shutting-down server); the session counts the others.
  int64_t scans_refused_by_server_ ABSL_GUARDED_BY(mutex_) = 0;
  absl::Status ended_ ABSL_GUARDED_BY(mutex_);
  // The state directory (null: none) and when to write to it.
  std::shared_ptr<const SessionStore> store_ ABSL_GUARDED_BY(mutex_);
  CheckpointPolicy policy_ ABSL_GUARDED_BY(mutex_);
  EventLog checkpoint_log_ ABSL_GUARDED_BY(mutex_);
  int64_t scans_since_checkpoint_ ABSL_GUARDED_BY(mutex_) = 0;
  absl::Time last_checkpoint_ ABSL_GUARDED_BY(mutex_) = absl::Now();
  int64_t checkpoints_taken_ ABSL_GUARDED_BY(mutex_) = 0;
  // When the oldest accepted scan not in a checkpoint taken was processed.
  absl::Time oldest_unsaved_ ABSL_GUARDED_BY(mutex_) = absl::InfiniteFuture();
  // Restores from a checkpoint, the scans they lost, and each sensor's
  // scans as the last restore found them (until its first scan after it).
  int restores_ ABSL_GUARDED_BY(mutex_) = 0;
  int64_t scans_lost_in_restart_ ABSL_GUARDED_BY(mutex_) = 0;
  std::map<std::string, session::SensorScans> before_restart_ ABSL_GUARDED_BY(mutex_);
  mutable absl::Mutex write_mutex_ ABSL_ACQUIRED_AFTER(mutex_);  // one file write at a time, in order
  int64_t checkpoints_written_ ABSL_GUARDED_BY(write_mutex_) = 0;
  // The oldest scan of a checkpoint that could not be written, until one is.
  absl::Time unwritten_since_ ABSL_GUARDED_BY(write_mutex_) = absl::InfiniteFuture();
  // Thread-safe on its own; frames are published in order under mutex_.
  FrameBroadcaster broadcaster_;
  const std::shared_ptr<SerialQueue> passes_ = std::make_shared<SerialQueue>();
  std::atomic<int64_t> last_used_ns_{0};  // steady clock
  std::atomic<int> open_streams_{0};
  const SessionCounters* const counters_;
};

// The status that ends a session's streams: CANCELLED, with `reason`
// (wire::kSessionClosed or kSessionExpired) as a payload that the service
// sends as trailing metadata (wire::kSessionEndedKey).
absl::Status SessionEndedError(absl::string_view reason, absl::string_view message);
// The reason SessionEndedError put in `status`; empty for any other status.
std::string SessionEndedReason(const absl::Status& status);

struct RegistryLimits {
  int max_sessions = 64;
  int max_subscribers_per_session = 16;
  int max_points_per_scan = 200'000;
  int max_sensors_per_session = 16;
};

class SessionRegistry {
 public:
  // Sessions count into `counters` (null: none), which outlive them.
  SessionRegistry(const RegistryLimits& limits, EventLog log, const SessionCounters* counters = nullptr);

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

  // Keeps every session in `store` from now on (server/session_store.h):
  // restores the sessions stored there first, with their ids and tokens,
  // then checkpoints each session as `policy` says and removes the file of
  // a session closed or expired. Call once, before serving. A stored
  // session that cannot be restored is an error naming its file; the
  // number restored otherwise.
  absl::StatusOr<int> KeepSessionsIn(std::shared_ptr<const SessionStore> store, const CheckpointPolicy& policy);

  // A line about one session in the event log; a line about the server.
  // Never call them holding a session's mutex: a slow log must not stall
  // a session.
  void Log(const HostedSession& hosted, absl::string_view what);
  void Log(absl::string_view what);

 private:
  using SessionMap = std::map<std::string, std::shared_ptr<HostedSession>>;
  // Removes a closed or expired session's file, if there is a store.
  void ForgetStored(const HostedSession& hosted) ABSL_LOCKS_EXCLUDED(mutex_);
  // The session, or NotFound / PermissionDenied.
  absl::StatusOr<SessionMap::iterator> FindLocked(const std::string& id, const std::string& token)
      ABSL_EXCLUSIVE_LOCKS_REQUIRED(mutex_);

  const RegistryLimits limits_;
  const EventLog log_;
  const SessionCounters* const counters_;
  absl::Mutex log_mutex_;  // one log line at a time
  mutable absl::Mutex mutex_;
  SessionMap sessions_ ABSL_GUARDED_BY(mutex_);
  std::string owner_ ABSL_GUARDED_BY(mutex_);
  std::shared_ptr<const SessionStore> store_ ABSL_GUARDED_BY(mutex_);
  CheckpointPolicy policy_ ABSL_GUARDED_BY(mutex_);
  int64_t created_ ABSL_GUARDED_BY(mutex_) = 0;
  bool shutting_down_ ABSL_GUARDED_BY(mutex_) = false;
};

}  // namespace uavtrack::server

#endif  // UAVTRACK_SERVER_SESSION_REGISTRY_H_
