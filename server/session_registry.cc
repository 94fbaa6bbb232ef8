#include "server/session_registry.h"

#include <sys/random.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "lib/core/status_macros.h"
#include "lib/detect/detector_config.h"
#include "lib/wire/frame_codec.h"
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

void HostedSession::Touch() {
  last_used_ns.store(std::chrono::duration_cast<std::chrono::nanoseconds>(
                         std::chrono::steady_clock::now().time_since_epoch())
                         .count());
}

std::vector<v1::TrackFrame> HostedSession::PublishLocked(const std::vector<session::Frame>& frames) {
  std::vector<v1::TrackFrame> out;
  for (const session::Frame& frame : frames) {
    out.push_back(wire::EncodeFrame(frame));
    broadcaster.Publish(out.back());
    live_tracks = static_cast<int>(frame.tracks.size());
  }
  return out;
}

void HostedSession::FlushLocked() {
  // Only a failed session refuses to flush, and it has nothing to give.
  if (absl::StatusOr<std::vector<session::Frame>> held = session->Flush(); held.ok()) PublishLocked(*held);
}

void HostedSession::EndLocked(const absl::Status& why) {
  if (!ended.ok()) return;
  FlushLocked();
  ended = why;
}

SessionRegistry::SessionRegistry(const RegistryLimits& limits, EventLog log)
    : limits_(limits), log_(log ? std::move(log) : [](absl::string_view) {}) {}

void SessionRegistry::Log(const HostedSession& hosted, absl::string_view what) {
  Log(absl::StrCat("session ", hosted.id, ": ", what));
}

void SessionRegistry::Log(absl::string_view what) {
  std::lock_guard<std::mutex> lock(log_mutex_);
  log_(what);
}

absl::StatusOr<std::shared_ptr<HostedSession>> SessionRegistry::Create(const v1::SessionConfig& config) {
  session::SessionOptions options;
  if (config.has_reorder_window_ns()) options.reorder_window_ns = config.reorder_window_ns();
  options.expected_sensors.assign(config.expected_sensors().begin(), config.expected_sensors().end());
  options.max_points_per_scan = limits_.max_points_per_scan;
  // A session created without a detector config gets the default preset,
  // as the clients' --preset does; a config given (an empty one too) is
  // resolved as it is.
  v1::DetectorConfig detector = config.detector();
  if (!config.has_detector()) detector.set_preset(detect::kDefaultPreset);
  UAVTRACK_ASSIGN_OR_RETURN(std::unique_ptr<session::PerceptionSession> made,
                            session::PerceptionSession::Create(detector, config.tracker(), options));
  auto hosted = std::make_shared<HostedSession>(static_cast<size_t>(limits_.max_subscribers_per_session));
  hosted->token = RandomHex();
  hosted->config = config;
  *hosted->config.mutable_detector() = made->detector_config();
  hosted->config.set_reorder_window_ns(options.reorder_window_ns);  // as resolved
  hosted->session = std::move(made);
  hosted->Touch();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (shutting_down_) return absl::UnavailableError("the server is shutting down");
    if (static_cast<int>(sessions_.size()) >= limits_.max_sessions) {
      return absl::ResourceExhaustedError(
          absl::StrCat("the server already hosts ", limits_.max_sessions, " sessions (max_sessions)"));
    }
    hosted->id = MakeSessionId(absl::StrCat("s", ++created_, "-", RandomHex().substr(0, 8)), owner_);
    sessions_[hosted->id] = hosted;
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
  if (!SameToken(it->second->token, token)) {
    return absl::PermissionDeniedError(absl::StrCat("session \"", id, "\": wrong or missing access token"));
  }
  return it;
}

absl::StatusOr<std::shared_ptr<HostedSession>> SessionRegistry::Find(const std::string& id,
                                                                     const std::string& token) {
  std::lock_guard<std::mutex> lock(mutex_);
  UAVTRACK_ASSIGN_OR_RETURN(const SessionMap::iterator it, FindLocked(id, token));
  it->second->Touch();
  return it->second;
}

void SessionRegistry::SetOwner(const std::string& address) {
  std::lock_guard<std::mutex> lock(mutex_);
  owner_ = address;
}

std::string SessionRegistry::owner() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return owner_;
}

std::vector<std::shared_ptr<HostedSession>> SessionRegistry::List() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<std::shared_ptr<HostedSession>> out;
  for (const auto& [id, hosted] : sessions_) out.push_back(hosted);
  return out;
}

void SessionRegistry::End(HostedSession& hosted, const absl::Status& why) {
  {
    std::lock_guard<std::mutex> lock(hosted.mutex);
    hosted.EndLocked(why);
  }
  hosted.broadcaster.CloseAll(why);  // subscribers' streams end
}

absl::Status SessionRegistry::Close(const std::string& id, const std::string& token) {
  std::shared_ptr<HostedSession> hosted;
  {
    // Only the map is touched under the registry's lock: ending the session
    // may process held scans, and other sessions must not wait for that.
    std::lock_guard<std::mutex> lock(mutex_);
    UAVTRACK_ASSIGN_OR_RETURN(const SessionMap::iterator it, FindLocked(id, token));
    hosted = it->second;
    sessions_.erase(it);
  }
  End(*hosted, absl::CancelledError("session closed"));
  Log(*hosted, "closed by a client");
  return absl::OkStatus();
}

std::vector<std::string> SessionRegistry::ExpireIdle(std::chrono::steady_clock::time_point now,
                                                     std::chrono::nanoseconds idle) {
  const int64_t now_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(now.time_since_epoch()).count();
  std::vector<std::shared_ptr<HostedSession>> expired;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (auto it = sessions_.begin(); it != sessions_.end();) {
      const HostedSession& hosted = *it->second;
      // Streams first: a stream touches the session before it stops
      // counting, so a session whose last stream just ended looks used.
      const bool streaming = hosted.open_streams.load() > 0;
      const bool unused = now_ns - hosted.last_used_ns.load() >= idle.count();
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
    End(*hosted, absl::CancelledError("session expired: idle too long"));
    Log(*hosted, absl::StrCat("expired after ", std::chrono::duration<double>(idle).count(), " s without use"));
    ids.push_back(hosted->id);
  }
  return ids;
}

void SessionRegistry::BeginShutdown() {
  std::vector<std::shared_ptr<HostedSession>> open;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    shutting_down_ = true;
    for (const auto& [id, hosted] : sessions_) open.push_back(hosted);
  }
  for (const std::shared_ptr<HostedSession>& hosted : open) {
    {
      std::lock_guard<std::mutex> lock(hosted->mutex);
      hosted->FlushLocked();
    }
    hosted->broadcaster.CloseAll(absl::UnavailableError("the server is shutting down"));
  }
}

}  // namespace uavtrack::server
