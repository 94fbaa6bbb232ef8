// One browser's events on their way to it: the station adds to the queue
// without waiting, the browser's connection thread takes from it and writes
// to the socket. A browser that falls `capacity` events behind loses what
// waits for it, is told how many events it lost, and starts again from a
// fresh snapshot, so a slow or stalled browser costs the station nothing but
// a bounded queue. Not thread-safe: the web map output guards it.
#ifndef UAVTRACK_CLIENT_STATION_WEB_MAP_QUEUE_H_
#define UAVTRACK_CLIENT_STATION_WEB_MAP_QUEUE_H_

#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <string>

#include "absl/strings/string_view.h"

namespace uavtrack::client {

// One Server-Sent Event (HTML Living Standard Sec. 9.2, "Server-sent
// events"): "event: KIND\ndata: JSON\n\n"; `data` holds no line break.
std::string ServerSentEvent(absl::string_view kind, absl::string_view data);

class BrowserQueue {
 public:
  explicit BrowserQueue(size_t capacity);

  // Adds an event (shared by every browser's queue); drops it, and
  // everything waiting, when the queue is full.
  void Push(std::shared_ptr<const std::string> event);
  bool HasWork() const { return resync_ || !events_.empty(); }
  // Everything waiting, as one text for the socket. After an overflow: a
  // "dropped" event with the count lost so far, then `snapshot()`.
  std::string Take(const std::function<std::string()>& snapshot);

  int64_t dropped() const { return dropped_; }

 private:
  const size_t capacity_;
  std::deque<std::shared_ptr<const std::string>> events_;
  bool resync_ = false;
  int64_t dropped_ = 0;
};

}  // namespace uavtrack::client

#endif  // UAVTRACK_CLIENT_STATION_WEB_MAP_QUEUE_H_
