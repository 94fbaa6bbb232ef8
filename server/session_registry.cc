#include "server/session_registry.h"

#include <sys/random.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "lib/core/status_macros.h"
#include "lib/config/detector_config.h"
#include "lib/wire/frame_codec.h"
#include "lib/wire/service_metadata.h"
#include "server/session_id.h"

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

// Constant-time comparison: a token must not leak through timing.
bool SameToken(const std::string& a, const std::string& b) {
  if (a.size() != b.size()) return false;
  unsigned char diff = 0;
  for (size_t i = 0; i < a.size(); ++i) diff |= static_cast<unsigned char>(a[i] ^ b[i]);
  return diff == 0;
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
  Touch();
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
  absl::MutexLock lock(&mutex_);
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
  absl::StatusOr<std::vector<PerceptionFrame>> frames = session_->Submit(std::move(decoded->scan), decoded->pose);
  const auto elapsed = std::chrono::steady_clock::now() - start;
  CountLocked(before);  // a late scan is counted too
  if (!frames.ok()) return frames.status();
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
  absl::MutexLock lock(&mutex_);
  if (!ended_.ok()) return {};
  return FlushLocked();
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
  if (!SameToken(it->second->token(), token)) {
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
    hosted->broadcaster().CloseAll(absl::UnavailableError("the server is shutting down"));
  }
}

}  // namespace uavtrack::server
