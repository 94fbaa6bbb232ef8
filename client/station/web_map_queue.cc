#include "client/station/web_map_queue.h"

#include <utility>

#include "absl/strings/str_cat.h"

namespace uavtrack::client {

std::string ServerSentEvent(absl::string_view kind, absl::string_view data) {
  return absl::StrCat("event: ", kind, "\ndata: ", data, "\n\n");
}

BrowserQueue::BrowserQueue(size_t capacity) : capacity_(capacity) {}

void BrowserQueue::Push(std::shared_ptr<const std::string> event) {
  if (resync_) {
    ++dropped_;  // a fresh snapshot will hold it
    return;
  }
  if (events_.size() >= capacity_) {
    dropped_ += static_cast<int64_t>(events_.size()) + 1;
    events_.clear();
    resync_ = true;
    return;
  }
  events_.push_back(std::move(event));
}

std::string BrowserQueue::Take(const std::function<std::string()>& snapshot) {
  std::string out;
  if (resync_) {
    resync_ = false;
    absl::StrAppend(&out, ServerSentEvent("dropped", absl::StrCat("{\"events\":", dropped_, "}")), snapshot());
    return out;
  }
  for (const std::shared_ptr<const std::string>& event : events_) out += *event;
  events_.clear();
  return out;
}

}  // namespace uavtrack::client
