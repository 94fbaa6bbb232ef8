#include "server/session_registry.h"

#include <sys/random.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "lib/core/status_macros.h"
#include "lib/session/session_checkpoint.h"
#include "lib/config/detector_config.h"
#include "lib/wire/frame_codec.h"
#include "lib/wire/service_metadata.h"
#include "server/session_id.h"
#include "server/token_hash.h"

namespace uavtrack::server {
namespace {

// 128 random bits from the kernel's generator (getrandom(2)), as hex.
std::string RandomHex() {
  uint32_t words[4] = {0, 0, 0, 0};
  size_t filled = 0;
  while (filled < sizeof words) {
    const ssize_t n = getrandom(reinterpret_cast<char*>(words) + filled, sizeof words - filled, 0);
    if (n > 0) filled += static_cast<size_t>(n);
    // EINTR: try again. Nothing else can fail for 16 bytes on Linux >= 3.17.
  }
  std::string out;
  for (const uint32_t w : words) absl::StrAppendFormat(&out, "%08x", w);
  return out;
}

}  // namespace

void LatencyWindow::Add(double microseconds) {
  if (samples_.size() < kSize) {
    samples_.push_back(microseconds);
    return;
  }
  samples_[next_] = microseconds;
  next_ = (next_ + 1) % kSize;
}

double LatencyWindow::Quantile(double q) const {
  if (samples_.empty()) return 0.0;
  std::vector<double> sorted = samples_;
  std::sort(sorted.begin(), sorted.end());
  const size_t rank = static_cast<size_t>(std::ceil(std::clamp(q, 0.0, 1.0) * sorted.size()));
  return sorted[rank == 0 ? 0 : rank - 1];
}

HostedSession::HostedSession(std::string id, std::string token, v1::SessionConfig config,
                             std::unique_ptr<session::PerceptionSession> session, size_t max_subscribers,
                             const SessionCounters* counters)
    : id_(std::move(id)),
      token_(std::move(token)),
      config_(std::move(config)),
      session_(std::move(session)),
      broadcaster_(kSubscriberQueueFrames, max_subscribers),
      counters_(counters) {
  if (!token_.empty()) token_sha256_ = TokenSha256(token_);
  Touch();
}

bool HostedSession::TokenMatches(const std::string& token) const {
  return SameDigest(TokenSha256(token), token_sha256_);
}

absl::StatusOr<std::shared_ptr<HostedSession>> HostedSession::Restore(const v1::PersistedSession& stored,
                                                                      size_t max_subscribers,
                                                                      const SessionCounters* counters) {
  absl::StatusOr<std::unique_ptr<session::PerceptionSession>> restored =
      session::PerceptionSession::Restore(stored.state());
  if (!restored.ok()) {
    return absl::Status(restored.status().code(),
                        absl::StrCat("session ", stored.session_id(), ": ", restored.status().message()));
  }
  if (stored.access_token_sha256().size() != 32) {
    return absl::InvalidArgumentError(absl::StrCat("session ", stored.session_id(), ": the token's SHA-256 has ",
                                                   stored.access_token_sha256().size(), " bytes, not 32"));
  }
  auto hosted = std::make_shared<HostedSession>(stored.session_id(), "", stored.config(), *std::move(restored),
                                                max_subscribers, counters);
  hosted->token_sha256_ = stored.access_token_sha256();
  absl::MutexLock lock(&hosted->mutex_);
  hosted->scans_refused_by_server_ = stored.scans_refused_by_server();
  hosted->restores_ = stored.restores() + 1;
  hosted->scans_lost_in_restart_ = stored.scans_lost_in_restart();
  hosted->before_restart_ = hosted->session_->sensor_scans();
  return hosted;
}

void HostedSession::CountGapLocked(const std::string& sensor, int64_t t_ns, AfterScan& after) {
  const auto it = before_restart_.find(sensor);
  if (it == before_restart_.end()) return;
  const int64_t lost = session::ScansInGap(it->second, t_ns);
  if (lost > 0) {
    scans_lost_in_restart_ += lost;
    after.gap = absl::StrCat("session ", id_, ": sensor \"", sensor, "\" lost ", lost,
                             " scans in the restart (its scans after t_ns ", it->second.last_t_ns, ", before ", t_ns,
                             ")");
  }
  before_restart_.erase(it);
}

void HostedSession::KeepIn(std::shared_ptr<const SessionStore> store, const CheckpointPolicy& policy,
                           EventLog log) {
  absl::MutexLock lock(&mutex_);
  store_ = std::move(store);
  policy_ = policy;
  checkpoint_log_ = std::move(log);
  last_checkpoint_ = absl::Now();
}

absl::Status HostedSession::Checkpoint() {
  std::optional<PendingCheckpoint> due;
  {
    absl::MutexLock lock(&mutex_);
    due = TakeCheckpointLocked();
  }
  return due ? Write(*due) : absl::OkStatus();
}

std::optional<HostedSession::PendingCheckpoint> HostedSession::TakeCheckpointLocked() {
  if (store_ == nullptr || !ended_.ok()) return std::nullopt;
  PendingCheckpoint due;
  due.sequence = ++checkpoints_taken_;
  v1::PersistedSession& stored = due.stored;
  stored.set_format_version(kPersistedSessionFormatVersion);
  stored.set_session_id(id_);
  stored.set_access_token_sha256(token_sha256_);
  *stored.mutable_config() = config_;
  *stored.mutable_state() = session_->Checkpoint();
  stored.set_scans_refused_by_server(scans_refused_by_server_);
  stored.set_restores(restores_);
  // A sensor not heard since the restart: its gap is still to be counted
  // after the next restart, from the same times.
  stored.set_scans_lost_in_restart(scans_lost_in_restart_);
  const absl::Time now = absl::Now();
  stored.set_checkpoint_unix_ns(absl::ToUnixNanos(now));
  scans_since_checkpoint_ = 0;
  last_checkpoint_ = now;
  due.unsaved_since = std::exchange(oldest_unsaved_, absl::InfiniteFuture());
  return due;
}

absl::Status HostedSession::Write(const PendingCheckpoint& due) {
  std::shared_ptr<const SessionStore> store;
  EventLog log;
  {
    absl::MutexLock lock(&mutex_);
    store = store_;
    log = checkpoint_log_;
  }
  absl::MutexLock lock(&write_mutex_);
  if (due.sequence <= checkpoints_written_) return absl::OkStatus();  // a later one is on disk
  absl::Status saved = store->Save(due.stored);
  if (saved.ok()) {
    checkpoints_written_ = due.sequence;
    unwritten_since_ = absl::InfiniteFuture();  // this checkpoint holds every scan before it
    return saved;
  }
  unwritten_since_ = std::min(unwritten_since_, due.unsaved_since);
  if (log) log(absl::StrCat("session ", id_, ": checkpoint not written (the previous one is kept): ", saved.message()));
  return saved;
}

std::optional<absl::Duration> HostedSession::CheckpointAge(absl::Time now) const {
  absl::Time since;
  {
    absl::MutexLock lock(&mutex_);
    if (store_ == nullptr) return std::nullopt;
    since = oldest_unsaved_;
  }
  {
    absl::MutexLock lock(&write_mutex_);
    since = std::min(since, unwritten_since_);
  }
  return since == absl::InfiniteFuture() ? absl::ZeroDuration() : std::max(absl::ZeroDuration(), now - since);
}

void HostedSession::Touch() {
  last_used_ns_.store(std::chrono::duration_cast<std::chrono::nanoseconds>(
                          std::chrono::steady_clock::now().time_since_epoch())
                          .count());
}

void HostedSession::StreamClosed() {
  Touch();
  --open_streams_;
}

absl::StatusOr<std::vector<v1::TrackFrame>> HostedSession::Submit(absl::StatusOr<wire::DecodedScan> decoded,
                                                                  const std::atomic<bool>& shutting_down) {
  AfterScan after;
  absl::StatusOr<std::vector<v1::TrackFrame>> out;
  EventLog log;
  {
    absl::MutexLock lock(&mutex_);
    out = SubmitLocked(std::move(decoded), shutting_down, after);
    log = checkpoint_log_;
  }
  broadcaster_.TellSubscribers();  // outside mutex_: their streams start writes
  if (!after.gap.empty() && log) log(after.gap);
  if (after.checkpoint) Write(*after.checkpoint).IgnoreError();  // logged; the session goes on
  return out;
}

absl::StatusOr<std::vector<v1::TrackFrame>> HostedSession::SubmitLocked(absl::StatusOr<wire::DecodedScan> decoded,
                                                                        const std::atomic<bool>& shutting_down,
                                                                        AfterScan& after) {
  Touch();
  if (!ended_.ok()) return ended_;
  if (shutting_down) {
    ++scans_refused_by_server_;
    return absl::UnavailableError("the server is shutting down; every scan before this message was processed");
  }
  if (!decoded.ok()) {
    ++scans_refused_by_server_;
    return decoded.status();
  }
  const session::SessionStats before = session_->stats();
  const auto start = std::chrono::steady_clock::now();
  const std::string sensor = decoded->scan.sensor_id;
  const int64_t t_ns = decoded->scan.t_ns;
  absl::StatusOr<std::vector<PerceptionFrame>> frames = session_->Submit(std::move(decoded->scan), decoded->pose);
  const auto elapsed = std::chrono::steady_clock::now() - start;
  CountLocked(before);  // a late scan is counted too
  if (!frames.ok()) return frames.status();
  if (store_ != nullptr) {
    const absl::Time now = absl::Now();
    if (oldest_unsaved_ == absl::InfiniteFuture()) oldest_unsaved_ = now;
    if (++scans_since_checkpoint_ >= policy_.every_scans || now - last_checkpoint_ >= policy_.interval) {
      after.checkpoint = TakeCheckpointLocked();
    }
  }
  CountGapLocked(sensor, t_ns, after);
  processing_us_.Add(std::chrono::duration<double, std::micro>(elapsed).count());
  if (counters_ != nullptr) counters_->processing_seconds->Observe(std::chrono::duration<double>(elapsed).count());
  std::vector<v1::TrackFrame> out = PublishLocked(*frames);
  // A shutdown that began while this scan was processed has flushed the
  // session already, or will; this scan may have been held after it.
  if (shutting_down) {
    std::vector<v1::TrackFrame> held = FlushLocked();
    out.insert(out.end(), held.begin(), held.end());
  }
  return out;
}

std::vector<v1::TrackFrame> HostedSession::PublishLocked(const std::vector<PerceptionFrame>& frames) {
  std::vector<v1::TrackFrame> out;
  for (const PerceptionFrame& frame : frames) {
    out.push_back(wire::EncodeFrame(frame));
    const int64_t dropped = broadcaster_.Publish(out.back());
    if (counters_ != nullptr) counters_->frames_dropped_for_subscribers->Increment(static_cast<uint64_t>(dropped));
    live_tracks_ = static_cast<int>(frame.tracks.size());
  }
  return out;
}

std::vector<v1::TrackFrame> HostedSession::FlushLocked() {
  const session::SessionStats before = session_->stats();
  // Only a failed session refuses to flush, and it has nothing to give.
  absl::StatusOr<std::vector<PerceptionFrame>> held = session_->Flush();
  CountLocked(before);  // the detections of the held scans
  return held.ok() ? PublishLocked(*held) : std::vector<v1::TrackFrame>();
}

void HostedSession::CountLocked(const session::SessionStats& before) {
  if (counters_ == nullptr) return;
  const session::SessionStats& now = session_->stats();
  counters_->points->Increment(static_cast<uint64_t>(now.points - before.points));
  counters_->detections->Increment(static_cast<uint64_t>(now.detections - before.detections));
  counters_->late_scans->Increment(static_cast<uint64_t>(now.late_scans - before.late_scans));
}

std::vector<v1::TrackFrame> HostedSession::Flush() {
  std::vector<v1::TrackFrame> out;
  {
    absl::MutexLock lock(&mutex_);
    if (!ended_.ok()) return {};
    out = FlushLocked();
  }
  broadcaster_.TellSubscribers();
  return out;
}

void HostedSession::End(const absl::Status& why) {
  {
    absl::MutexLock lock(&mutex_);
    if (!ended_.ok()) return;
    FlushLocked();
    ended_ = why;
  }
  broadcaster_.CloseAll(why);  // subscribers' streams end
}

absl::Status HostedSession::ended() const {
  absl::MutexLock lock(&mutex_);
  return ended_;
}

v1::SessionStatsMessage HostedSession::Stats() const {
  absl::MutexLock lock(&mutex_);
  const session::SessionStats& s = session_->stats();
  v1::SessionStatsMessage out;
  out.set_scans(s.scans);
  out.set_points(s.points);
  out.set_detections(s.detections);
  out.set_frames(s.frames);
  out.set_rejected_scans(s.rejected_scans + scans_refused_by_server_);
  out.set_detections_not_tracked(s.detections_not_tracked);
  out.set_scans_lost_in_restart(scans_lost_in_restart_);
  out.set_restores(restores_);
  out.set_late_scans(s.late_scans);
  out.set_sensors(s.sensors);
  out.set_live_tracks(live_tracks_);
  out.set_subscribers(static_cast<int>(broadcaster_.subscribers()));
  out.set_frames_dropped_for_subscribers(broadcaster_.frames_dropped());
  out.set_processing_us_p50(processing_us_.Quantile(0.5));
  out.set_processing_us_p99(processing_us_.Quantile(0.99));
  return out;
}

absl::Status SessionEndedError(absl::string_view reason, absl::string_view message) {
  absl::Status status = absl::CancelledError(message);
  status.SetPayload(wire::kSessionEndedKey, absl::Cord(reason));
  return status;
}

std::string SessionEndedReason(const absl::Status& status) {
  const auto reason = status.GetPayload(wire::kSessionEndedKey);
  return reason.has_value() ? std::string(*reason) : std::string();
}

SessionRegistry::SessionRegistry(const RegistryLimits& limits, EventLog log, const SessionCounters* counters)
    : limits_(limits), log_(log ? std::move(log) : [](absl::string_view) {}), counters_(counters) {}

void SessionRegistry::Log(const HostedSession& hosted, absl::string_view what) {
  Log(absl::StrCat("session ", hosted.id(), ": ", what));
}

void SessionRegistry::Log(absl::string_view what) {
  absl::MutexLock lock(&log_mutex_);
  log_(what);
}

absl::StatusOr<std::shared_ptr<HostedSession>> SessionRegistry::Create(const v1::SessionConfig& config) {
  session::SessionOptions options;
  if (config.has_reorder_window_ns()) options.reorder_window_ns = config.reorder_window_ns();
  options.expected_sensors.assign(config.expected_sensors().begin(), config.expected_sensors().end());
  options.max_points_per_scan = limits_.max_points_per_scan;
  options.max_sensors_per_session = limits_.max_sensors_per_session;
  // A session created without a detector config gets the default preset,
  // as the clients' --preset does; a config given (an empty one too) is
  // resolved as it is.
  v1::DetectorConfig detector = config.detector();
  if (!config.has_detector()) detector.set_preset(config::kDefaultPreset);
  UAVTRACK_ASSIGN_OR_RETURN(std::unique_ptr<session::PerceptionSession> made,
                            session::PerceptionSession::Create(detector, config.tracker(), options));
  v1::SessionConfig resolved = config;
  *resolved.mutable_detector() = made->detector_config();
  resolved.set_reorder_window_ns(options.reorder_window_ns);
  std::shared_ptr<HostedSession> hosted;
  {
    absl::MutexLock lock(&mutex_);
    if (shutting_down_) return absl::UnavailableError("the server is shutting down");
    if (static_cast<int>(sessions_.size()) >= limits_.max_sessions) {
      return absl::ResourceExhaustedError(
          absl::StrCat("the server already hosts ", limits_.max_sessions, " sessions (max_sessions)"));
    }
    const std::string id = MakeSessionId(absl::StrCat("s", ++created_, "-", RandomHex().substr(0, 8)), owner_);
    hosted = std::make_shared<HostedSession>(id, RandomHex(), std::move(resolved), std::move(made),
                                             static_cast<size_t>(limits_.max_subscribers_per_session), counters_);
    if (store_ != nullptr) hosted->KeepIn(store_, policy_, [this](absl::string_view line) { Log(line); });
    sessions_[id] = hosted;
  }
  Log(*hosted, absl::StrCat("created (", config.expected_sensors_size(), " expected sensors, reorder window ",
                            options.reorder_window_ns / 1e6, " ms)"));
  return hosted;
}

absl::StatusOr<SessionRegistry::SessionMap::iterator> SessionRegistry::FindLocked(const std::string& id,
                                                                                   const std::string& token) {
  const auto it = sessions_.find(id);
  if (it == sessions_.end()) {
    // Only the owner knows whether its session exists: another replica's
    // id is a wrong address, not a missing session.
    if (const std::string owner = OwnerOfSessionId(id); !owner.empty() && owner != owner_) {
      return absl::FailedPreconditionError(
          absl::StrCat("session \"", id, "\" is owned by replica ", owner,
                       owner_.empty() ? "" : absl::StrCat(", not this one (", owner_, ")"), "; connect there"));
    }
    return absl::NotFoundError(absl::StrCat("session \"", id, "\": no such session"));
  }
  if (!it->second->TokenMatches(token)) {
    return absl::PermissionDeniedError(absl::StrCat("session \"", id, "\": wrong or missing access token"));
  }
  return it;
}

absl::StatusOr<std::shared_ptr<HostedSession>> SessionRegistry::Find(const std::string& id,
                                                                     const std::string& token) {
  absl::MutexLock lock(&mutex_);
  UAVTRACK_ASSIGN_OR_RETURN(const SessionMap::iterator it, FindLocked(id, token));
  it->second->Touch();
  return it->second;
}

void SessionRegistry::SetOwner(const std::string& address) {
  absl::MutexLock lock(&mutex_);
  owner_ = address;
}

std::string SessionRegistry::owner() const {
  absl::MutexLock lock(&mutex_);
  return owner_;
}

std::vector<std::shared_ptr<HostedSession>> SessionRegistry::List() const {
  absl::MutexLock lock(&mutex_);
  std::vector<std::shared_ptr<HostedSession>> out;
  for (const auto& [id, hosted] : sessions_) out.push_back(hosted);
  return out;
}

absl::Status SessionRegistry::Close(const std::string& id, const std::string& token) {
  std::shared_ptr<HostedSession> hosted;
  {
    // Only the map is touched under the registry's lock: ending the session
    // may process held scans, and other sessions must not wait for that.
    absl::MutexLock lock(&mutex_);
    UAVTRACK_ASSIGN_OR_RETURN(const SessionMap::iterator it, FindLocked(id, token));
    hosted = it->second;
    sessions_.erase(it);
  }
  hosted->End(SessionEndedError(wire::kSessionClosed, "session closed"));
  Log(*hosted, "closed by a client");
  ForgetStored(*hosted);
  return absl::OkStatus();
}

std::vector<std::string> SessionRegistry::ExpireIdle(std::chrono::steady_clock::time_point now,
                                                     std::chrono::nanoseconds idle) {
  const int64_t now_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(now.time_since_epoch()).count();
  std::vector<std::shared_ptr<HostedSession>> expired;
  {
    absl::MutexLock lock(&mutex_);
    for (auto it = sessions_.begin(); it != sessions_.end();) {
      const HostedSession& hosted = *it->second;
      // Streams first: a stream touches the session before it stops
      // counting, so a session whose last stream just ended looks used.
      const bool streaming = hosted.open_streams() > 0;
      const bool unused = now_ns - hosted.last_used_ns() >= idle.count();
      if (!streaming && unused) {
        expired.push_back(it->second);
        it = sessions_.erase(it);
      } else {
        ++it;
      }
    }
  }
  std::vector<std::string> ids;
  for (const std::shared_ptr<HostedSession>& hosted : expired) {
    hosted->End(SessionEndedError(wire::kSessionExpired, "session expired: idle too long"));
    Log(*hosted, absl::StrCat("expired after ", std::chrono::duration<double>(idle).count(), " s without use"));
    ForgetStored(*hosted);
    ids.push_back(hosted->id());
  }
  return ids;
}

void SessionRegistry::BeginShutdown() {
  std::vector<std::shared_ptr<HostedSession>> open;
  {
    absl::MutexLock lock(&mutex_);
    shutting_down_ = true;
    for (const auto& [id, hosted] : sessions_) open.push_back(hosted);
  }
  for (const std::shared_ptr<HostedSession>& hosted : open) {
    hosted->Flush();
    // A graceful restart loses nothing: the state after the held scans.
    if (absl::Status saved = hosted->Checkpoint(); !saved.ok()) Log(*hosted, saved.message());
    hosted->broadcaster().CloseAll(absl::UnavailableError("the server is shutting down"));
  }
}

void SessionRegistry::ForgetStored(const HostedSession& hosted) {
  std::shared_ptr<const SessionStore> store;
  {
    absl::MutexLock lock(&mutex_);
    store = store_;
  }
  if (store == nullptr) return;
  if (absl::Status removed = store->Remove(hosted.id()); !removed.ok()) Log(hosted, removed.message());
}

absl::StatusOr<int> SessionRegistry::KeepSessionsIn(std::shared_ptr<const SessionStore> store,
                                                    const CheckpointPolicy& policy) {
  UAVTRACK_ASSIGN_OR_RETURN(std::vector<v1::PersistedSession> stored, store->LoadAll());
  std::vector<std::shared_ptr<HostedSession>> restored;
  std::vector<std::string> lines;
  for (const v1::PersistedSession& s : stored) {
    absl::StatusOr<std::shared_ptr<HostedSession>> hosted =
        HostedSession::Restore(s, static_cast<size_t>(limits_.max_subscribers_per_session), counters_);
    if (!hosted.ok()) {
      return absl::Status(hosted.status().code(), absl::StrCat("--state_dir file ", store->PathOf(s.session_id()),
                                                               ": ", hosted.status().message()));
    }
    (*hosted)->KeepIn(store, policy, [this](absl::string_view line) { Log(line); });
    restored.push_back(*std::move(hosted));
    lines.push_back(absl::StrCat("restored from ", store->PathOf(s.session_id()), " (", s.state().stats().scans(),
                                 " scans, ", s.state().tracker().tracks_size(), " tracks)"));
  }
  {
    absl::MutexLock lock(&mutex_);
    store_ = store;
    policy_ = policy;
    for (const std::shared_ptr<HostedSession>& hosted : restored) {
      sessions_[hosted->id()] = hosted;
      // New local ids continue past the restored ones ("s<n>-..."), so that
      // they read in creation order.
      int64_t n = 0;
      const std::string& id = hosted->id();
      if (id.size() > 1 && id[0] == 's' && absl::SimpleAtoi(id.substr(1, id.find('-') - 1), &n)) {
        created_ = std::max(created_, n);
      }
    }
  }
  for (size_t i = 0; i < restored.size(); ++i) Log(*restored[i], lines[i]);
  return static_cast<int>(restored.size());
}

}  // namespace uavtrack::server
