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

absl::StatusOr<std::shared_ptr<HostedSession>> SessionRegistry::Create(const v1::SessionConfig& config) {
  session::SessionOptions options;
  if (config.has_reorder_window_ns()) options.reorder_window_ns = config.reorder_window_ns();
  options.expected_sensors.assign(config.expected_sensors().begin(), config.expected_sensors().end());
  UAVTRACK_ASSIGN_OR_RETURN(std::unique_ptr<session::PerceptionSession> made,
                            session::PerceptionSession::Create(config.detector(), config.tracker(), options));
  auto hosted = std::make_shared<HostedSession>();
  hosted->token = RandomHex();
  hosted->config = config;
  *hosted->config.mutable_detector() = made->detector_config();
  hosted->session = std::move(made);
  std::lock_guard<std::mutex> lock(mutex_);
  if (static_cast<int>(sessions_.size()) >= max_sessions_) {
    return absl::ResourceExhaustedError(absl::StrCat("the server already hosts ", max_sessions_, " sessions (max_sessions)"));
  }
  hosted->id = absl::StrCat("s", ++created_, "-", RandomHex().substr(0, 8));
  sessions_[hosted->id] = hosted;
  return hosted;
}

absl::StatusOr<std::shared_ptr<HostedSession>> SessionRegistry::Find(const std::string& id,
                                                                     const std::string& token) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto it = sessions_.find(id);
  if (it == sessions_.end()) return absl::NotFoundError(absl::StrCat("session \"", id, "\": no such session"));
  if (!SameToken(it->second->token, token)) {
    return absl::PermissionDeniedError(absl::StrCat("session \"", id, "\": wrong or missing access token"));
  }
  return it->second;
}

std::vector<std::shared_ptr<HostedSession>> SessionRegistry::List() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<std::shared_ptr<HostedSession>> out;
  for (const auto& [id, hosted] : sessions_) out.push_back(hosted);
  return out;
}

absl::Status SessionRegistry::Close(const std::string& id, const std::string& token) {
  UAVTRACK_ASSIGN_OR_RETURN(std::shared_ptr<HostedSession> hosted, Find(id, token));
  {
    std::lock_guard<std::mutex> lock(mutex_);
    sessions_.erase(id);
  }
  hosted->broadcaster.CloseAll();  // subscribers' streams end
  return absl::OkStatus();
}

}  // namespace uavtrack::server
