#include "server/frame_broadcaster.h"

#include <utility>

#include "absl/strings/str_cat.h"

namespace uavtrack::server {

std::optional<v1::TrackFrame> Subscription::Next(std::chrono::steady_clock::time_point deadline) {
  std::unique_lock<std::mutex> lock(mutex_);
  ready_.wait_until(lock, deadline, [this] { return !queue_.empty() || closed_; });
  if (queue_.empty()) return std::nullopt;
  v1::TrackFrame frame = std::move(queue_.front());
  queue_.pop_front();
  frame.set_dropped_before(dropped_);
  dropped_ = 0;
  return frame;
}

bool Subscription::closed() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return closed_;
}

absl::Status Subscription::status() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return why_closed_;
}

bool Subscription::Push(const v1::TrackFrame& frame) {
  bool dropped = false;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (closed_) return false;
    if (queue_.size() >= capacity_) {
      queue_.pop_front();
      ++dropped_;
      dropped = true;
    }
    queue_.push_back(frame);
  }
  ready_.notify_one();
  return dropped;
}

void Subscription::Close(absl::Status why) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    closed_ = true;
    why_closed_ = std::move(why);
  }
  ready_.notify_all();
}

void FrameBroadcaster::Publish(const v1::TrackFrame& frame) {
  std::lock_guard<std::mutex> lock(mutex_);
  latest_ = frame;
  for (const std::shared_ptr<Subscription>& s : subscribers_) dropped_total_ += s->Push(frame);
}

absl::StatusOr<std::shared_ptr<Subscription>> FrameBroadcaster::Subscribe() {
  std::shared_ptr<Subscription> s(new Subscription(capacity_));
  std::lock_guard<std::mutex> lock(mutex_);
  if (!closed_.ok()) return closed_;
  if (subscribers_.size() >= max_subscribers_) {
    return absl::ResourceExhaustedError(absl::StrCat("the session already has ", subscribers_.size(),
                                                     " subscribers (max_subscribers_per_session)"));
  }
  if (latest_) s->Push(*latest_);
  subscribers_.insert(s);
  return s;
}

void FrameBroadcaster::Unsubscribe(const std::shared_ptr<Subscription>& subscription) {
  std::lock_guard<std::mutex> lock(mutex_);
  subscribers_.erase(subscription);
  subscription->Close(absl::OkStatus());
}

void FrameBroadcaster::CloseAll(absl::Status why) {
  std::lock_guard<std::mutex> lock(mutex_);
  closed_ = why.ok() ? absl::CancelledError("closed") : why;
  for (const std::shared_ptr<Subscription>& s : subscribers_) s->Close(closed_);
  subscribers_.clear();
}

size_t FrameBroadcaster::subscribers() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return subscribers_.size();
}

int64_t FrameBroadcaster::frames_dropped() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return dropped_total_;
}

}  // namespace uavtrack::server
