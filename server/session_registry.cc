#include "server/session_registry.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <utility>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "lib/core/status_macros.h"

namespace uavtrack::server {
namespace {

// 128 random bits from the operating system, as hex.
std::string RandomHex() {
  std::random_device device;
  std::string out;
  for (int i = 0; i < 4; ++i) absl::StrAppendFormat(&out, "%08x", device());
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
                         .count(),
                     std::memory_order_relaxed);
}

SessionRegistry::SessionRegistry(const RegistryLimits& limits, EventLog log)
    : limits_(limits), log_(log ? std::move(log) : [](absl::string_view) {}) {}

void SessionRegistry::Log(const HostedSession& hosted, absl::string_view what) {
  std::lock_guard<std::mutex> lock(log_mutex_);
  log_(absl::StrCat("session ", hosted.id, ": ", what));
}

absl::StatusOr<std::shared_ptr<HostedSession>> SessionRegistry::Create(const v1::SessionConfig& config) {
  session::SessionOptions options;
  if (config.has_reorder_window_ns()) options.reorder_window_ns = config.reorder_window_ns();
  options.expected_sensors.assign(config.expected_sensors().begin(), config.expected_sensors().end());
  options.max_points_per_scan = limits_.max_points_per_scan;
  UAVTRACK_ASSIGN_OR_RETURN(std::unique_ptr<session::PerceptionSession> made,
                            session::PerceptionSession::Create(config.detector(), config.tracker(), options));
  auto hosted = std::make_shared<HostedSession>(static_cast<size_t>(limits_.max_subscribers_per_session));
  hosted->token = RandomHex();
  hosted->config = config;
  *hosted->config.mutable_detector() = made->detector_config();
  hosted->session = std::move(made);
  hosted->Touch();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (shutting_down_) return absl::UnavailableError("the server is shutting down");
    if (static_cast<int>(sessions_.size()) >= limits_.max_sessions) {
      return absl::ResourceExhaustedError(
          absl::StrCat("the server already hosts ", limits_.max_sessions, " sessions (max_sessions)"));
    }
    hosted->id = absl::StrCat("s", ++created_, "-", RandomHex().substr(0, 8));
    sessions_[hosted->id] = hosted;
  }
  Log(*hosted, absl::StrCat("created (", config.expected_sensors_size(), " expected sensors, reorder window ",
                            hosted->session->options().reorder_window_ns / 1e6, " ms)"));
  return hosted;
}

absl::StatusOr<std::shared_ptr<HostedSession>> SessionRegistry::Find(const std::string& id,
                                                                     const std::string& token) {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto it = sessions_.find(id);
  if (it == sessions_.end()) return absl::NotFoundError(absl::StrCat("session \"", id, "\": no such session"));
  if (!SameToken(it->second->token, token)) {
    return absl::PermissionDeniedError(absl::StrCat("session \"", id, "\": wrong or missing access token"));
  }
  it->second->Touch();
  return it->second;
}

std::vector<std::shared_ptr<HostedSession>> SessionRegistry::List() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<std::shared_ptr<HostedSession>> out;
  for (const auto& [id, hosted] : sessions_) out.push_back(hosted);
  return out;
}

void SessionRegistry::EndLocked(std::map<std::string, std::shared_ptr<HostedSession>>::iterator it,
                                const absl::Status& why) {
  const std::shared_ptr<HostedSession> hosted = it->second;
  sessions_.erase(it);
  {
    std::lock_guard<std::mutex> lock(hosted->mutex);
    hosted->ended = why;
  }
  hosted->broadcaster.CloseAll(why);  // subscribers' streams end
}

absl::Status SessionRegistry::Close(const std::string& id, const std::string& token) {
  UAVTRACK_ASSIGN_OR_RETURN(std::shared_ptr<HostedSession> hosted, Find(id, token));
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto it = sessions_.find(id);
    if (it == sessions_.end()) return absl::NotFoundError(absl::StrCat("session \"", id, "\": no such session"));
    EndLocked(it, absl::CancelledError("session closed"));
  }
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
      const bool unused = now_ns - hosted.last_used_ns.load(std::memory_order_relaxed) >= idle.count();
      if (unused && hosted.open_streams.load() == 0) {
        expired.push_back(it->second);
        EndLocked(it++, absl::CancelledError("session expired: idle too long"));
      } else {
        ++it;
      }
    }
  }
  std::vector<std::string> ids;
  for (const std::shared_ptr<HostedSession>& hosted : expired) {
    Log(*hosted, absl::StrCat("expired after ", std::chrono::duration<double>(idle).count(), " s without use"));
    ids.push_back(hosted->id);
  }
  return ids;
}

void SessionRegistry::BeginShutdown() {
  std::lock_guard<std::mutex> lock(mutex_);
  shutting_down_ = true;
  for (const auto& [id, hosted] : sessions_) {
    hosted->broadcaster.CloseAll(absl::UnavailableError("the server is shutting down"));
  }
}

}  // namespace uavtrack::server
