// Fan-out of one session's frames to any number of subscribers that join
// and leave at any time. The producer never waits for a subscriber: each
// has a bounded queue, and a subscriber that reads too slowly loses its
// oldest frames and is told how many. A late joiner first gets the latest
// frame. A subscriber either waits in Next or is called back when a frame
// is ready (a gRPC callback stream, which must not block).
#ifndef UAVTRACK_SERVER_FRAME_BROADCASTER_H_
#define UAVTRACK_SERVER_FRAME_BROADCASTER_H_

#include <chrono>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <optional>
#include <set>

#include "absl/base/thread_annotations.h"
#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/synchronization/mutex.h"
#include "uavtrack/v1/perception_service.pb.h"

namespace uavtrack::server {

class FrameBroadcaster;

// Called after a frame was queued (by TellSubscribers) or the subscription
// was closed (by CloseAll), on that caller's thread with none of the
// broadcaster's locks held: the subscriber's cue to call Next.
using FrameReady = std::function<void()>;

class Subscription {
 public:
  // The next frame, its dropped_before set to the frames lost before it;
  // nothing if none came by `deadline` (a past one: nothing waits) or the
  // subscription was closed.
  std::optional<v1::TrackFrame> Next(std::chrono::steady_clock::time_point deadline) ABSL_LOCKS_EXCLUDED(mutex_);
  bool closed() const ABSL_LOCKS_EXCLUDED(mutex_);
  // Why the subscription was closed (OK while open, or when the subscriber
  // left on its own).
  absl::Status status() const ABSL_LOCKS_EXCLUDED(mutex_);

 private:
  friend class FrameBroadcaster;
  Subscription(size_t capacity, FrameReady ready) : capacity_(capacity), ready_(std::move(ready)) {}
  void NotifyReady() const {
    if (ready_) ready_();
  }
  // True when the queue was full and its oldest frame was dropped.
  bool Push(const v1::TrackFrame& frame) ABSL_LOCKS_EXCLUDED(mutex_);
  void Close(absl::Status why) ABSL_LOCKS_EXCLUDED(mutex_);
  // What Next waits for: a frame to hand out, or the end.
  bool ReadyLocked() const ABSL_SHARED_LOCKS_REQUIRED(mutex_) { return !queue_.empty() || closed_; }

  const size_t capacity_;
  const FrameReady ready_;
  mutable absl::Mutex mutex_;
  std::deque<v1::TrackFrame> queue_ ABSL_GUARDED_BY(mutex_);
  int64_t dropped_ ABSL_GUARDED_BY(mutex_) = 0;  // since the last frame handed out
  bool closed_ ABSL_GUARDED_BY(mutex_) = false;
  absl::Status why_closed_ ABSL_GUARDED_BY(mutex_);
};

class FrameBroadcaster {
 public:
  // Each subscriber holds at most `capacity` frames (>= 1); at most
  // `max_subscribers` subscribe at once.
  FrameBroadcaster(size_t capacity, size_t max_subscribers)
      : capacity_(capacity < 1 ? 1 : capacity), max_subscribers_(max_subscribers) {}

  // To every subscriber; kept as the latest frame for those joining later.
  // The frames this lost: one per subscriber whose queue was full. The
  // subscribers are told later, by TellSubscribers: a session publishes
  // under its own mutex, and a subscriber's callback starts a write.
  int64_t Publish(const v1::TrackFrame& frame) ABSL_LOCKS_EXCLUDED(mutex_);
  // Calls FrameReady of every subscriber that got a frame since the last
  // call. Call it with no lock held, after Publish.
  void TellSubscribers() ABSL_LOCKS_EXCLUDED(mutex_);

  // A new subscriber, its queue starting with the latest frame if any;
  // `ready` (may be empty) is called after every later frame and at the
  // close (not for the latest frame: the subscriber asks Next once it holds
  // the subscription). ResourceExhausted past max_subscribers; after
  // CloseAll, its status.
  absl::StatusOr<std::shared_ptr<Subscription>> Subscribe(FrameReady ready = nullptr) ABSL_LOCKS_EXCLUDED(mutex_);
  void Unsubscribe(const std::shared_ptr<Subscription>& subscription) ABSL_LOCKS_EXCLUDED(mutex_);
  // Ends every subscription with `why` (the session closes, expires or the
  // server shuts down), tells each (FrameReady), and refuses new ones with
  // it.
  void CloseAll(absl::Status why) ABSL_LOCKS_EXCLUDED(mutex_);

  size_t subscribers() const ABSL_LOCKS_EXCLUDED(mutex_);
  int64_t frames_dropped() const ABSL_LOCKS_EXCLUDED(mutex_);  // over all subscribers, ever

 private:
  const size_t capacity_;
  const size_t max_subscribers_;
  // Taken before a subscription's own mutex (Publish, Subscribe,
  // Unsubscribe and CloseAll push to or close subscriptions under it),
  // never after.
  mutable absl::Mutex mutex_;
  absl::Status closed_ ABSL_GUARDED_BY(mutex_);  // OK until CloseAll
  std::set<std::shared_ptr<Subscription>> subscribers_ ABSL_GUARDED_BY(mutex_);
  std::set<std::shared_ptr<Subscription>> to_tell_ ABSL_GUARDED_BY(mutex_);  // got frames since TellSubscribers
  std::optional<v1::TrackFrame> latest_ ABSL_GUARDED_BY(mutex_);
  int64_t dropped_total_ ABSL_GUARDED_BY(mutex_) = 0;
};

}  // namespace uavtrack::server

#endif  // UAVTRACK_SERVER_FRAME_BROADCASTER_H_
