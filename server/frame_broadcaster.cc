#include "server/frame_broadcaster.h"

#include <utility>

#include "absl/strings/str_cat.h"
#include "absl/time/clock.h"
#include "absl/time/time.h"

namespace uavtrack::server {

std::optional<v1::TrackFrame> Subscription::Next(std::chrono::steady_clock::time_point deadline) {
  // absl::Mutex waits for an absl::Time: the same deadline, as what is left
  // of it from now.
  const absl::Time until = absl::Now() + absl::FromChrono(deadline - std::chrono::steady_clock::now());
  absl::MutexLock lock(&mutex_);
  // Push and Close change what ReadyLocked reads under mutex_: the Mutex
  // re-evaluates it when they release it, no notification needed.
  mutex_.AwaitWithDeadline(absl::Condition(this, &Subscription::ReadyLocked), until);
  if (queue_.empty()) return std::nullopt;
  v1::TrackFrame frame = std::move(queue_.front());
  queue_.pop_front();
  frame.set_dropped_before(dropped_);
  dropped_ = 0;
  return frame;
}

bool Subscription::closed() const {
  absl::MutexLock lock(&mutex_);
  return closed_;
}

absl::Status Subscription::status() const {
  absl::MutexLock lock(&mutex_);
  return why_closed_;
}

bool Subscription::Push(const v1::TrackFrame& frame) {
  absl::MutexLock lock(&mutex_);
  if (closed_) return false;
  bool dropped = false;
  if (queue_.size() >= capacity_) {
    queue_.pop_front();
    ++dropped_;
    dropped = true;
  }
  queue_.push_back(frame);
  return dropped;
}

void Subscription::Close(absl::Status why) {
  absl::MutexLock lock(&mutex_);
  closed_ = true;
  why_closed_ = std::move(why);
}

int64_t FrameBroadcaster::Publish(const v1::TrackFrame& frame) {
  absl::MutexLock lock(&mutex_);
  latest_ = frame;
  int64_t dropped = 0;
  for (const std::shared_ptr<Subscription>& s : subscribers_) dropped += s->Push(frame);
  dropped_total_ += dropped;
  to_tell_.insert(subscribers_.begin(), subscribers_.end());
  return dropped;
}

void FrameBroadcaster::TellSubscribers() {
  std::set<std::shared_ptr<Subscription>> told;
  {
    absl::MutexLock lock(&mutex_);
    told.swap(to_tell_);
  }
  // Without the lock: a subscriber's callback takes its frame (Next) and
  // may start a write, which must not wait for other subscribers.
  for (const std::shared_ptr<Subscription>& s : told) s->NotifyReady();
}

absl::StatusOr<std::shared_ptr<Subscription>> FrameBroadcaster::Subscribe(FrameReady ready) {
  std::shared_ptr<Subscription> s(new Subscription(capacity_, std::move(ready)));
  absl::MutexLock lock(&mutex_);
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
  absl::MutexLock lock(&mutex_);
  subscribers_.erase(subscription);
  to_tell_.erase(subscription);
  subscription->Close(absl::OkStatus());
}

void FrameBroadcaster::CloseAll(absl::Status why) {
  std::set<std::shared_ptr<Subscription>> told;
  {
    absl::MutexLock lock(&mutex_);
    closed_ = why.ok() ? absl::CancelledError("closed") : why;
    for (const std::shared_ptr<Subscription>& s : subscribers_) s->Close(closed_);
    told.swap(subscribers_);
    to_tell_.clear();  // told below, with the close
  }
  for (const std::shared_ptr<Subscription>& s : told) s->NotifyReady();
}

size_t FrameBroadcaster::subscribers() const {
  absl::MutexLock lock(&mutex_);
  return subscribers_.size();
}

int64_t FrameBroadcaster::frames_dropped() const {
  absl::MutexLock lock(&mutex_);
  return dropped_total_;
}

}  // namespace uavtrack::server
