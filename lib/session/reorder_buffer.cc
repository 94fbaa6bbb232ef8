#include "lib/session/reorder_buffer.h"

#include <algorithm>
#include <limits>
#include <utility>

#include "absl/strings/str_cat.h"

namespace uavtrack::session {

ReorderBuffer::ReorderBuffer(int64_t window_ns, const std::vector<std::string>& expected_sensors,
                             int64_t max_held_points)
    : window_ns_(std::max<int64_t>(window_ns, 0)), max_held_points_(std::max<int64_t>(max_held_points, 0)) {
  for (const std::string& sensor : expected_sensors) latest_by_sensor_[sensor] = std::nullopt;
}

absl::Status ReorderBuffer::Add(TimedScan scan) {
  const std::string& sensor = scan.scan.sensor_id;
  const int64_t t = scan.scan.t_ns;
  if (const auto it = latest_by_sensor_.find(sensor);
      it != latest_by_sensor_.end() && it->second && t <= *it->second) {
    return absl::InvalidArgumentError(absl::StrCat("t_ns = ", t, ": not later than the previous scan of sensor \"",
                                                   sensor, "\" (", *it->second, ")"));
  }
  if (last_released_ && t <= *last_released_) {
    return absl::OutOfRangeError(absl::StrCat("t_ns = ", t, " of sensor \"", sensor,
                                              "\": late, scans up to ", *last_released_,
                                              " were already processed (re-order window ", window_ns_, " ns)"));
  }
  latest_by_sensor_[sensor] = t;
  newest_ = newest_ ? std::max(*newest_, t) : t;
  held_points_ += static_cast<int64_t>(scan.scan.points.size());
  held_.emplace(std::make_tuple(t, sensor), std::move(scan));
  return absl::OkStatus();
}

std::vector<TimedScan> ReorderBuffer::TakeReady() {
  if (held_.empty()) return {};
  int64_t earliest_latest = std::numeric_limits<int64_t>::max();
  for (const auto& [sensor, latest] : latest_by_sensor_) {
    earliest_latest = std::min(earliest_latest, latest.value_or(std::numeric_limits<int64_t>::min()));
  }
  // newest - window, without overflow near the int64 limits.
  const int64_t aged = *newest_ < std::numeric_limits<int64_t>::min() + window_ns_
                           ? std::numeric_limits<int64_t>::min()
                           : *newest_ - window_ns_;
  std::vector<TimedScan> ready = TakeUpTo(std::max(earliest_latest, aged));
  while (held_points_ > max_held_points_) {
    std::vector<TimedScan> oldest = TakeUpTo(std::get<0>(held_.begin()->first));
    for (TimedScan& scan : oldest) ready.push_back(std::move(scan));
  }
  return ready;
}

std::vector<TimedScan> ReorderBuffer::TakeAll() { return TakeUpTo(std::numeric_limits<int64_t>::max()); }

std::vector<TimedScan> ReorderBuffer::TakeUpTo(int64_t t_ns) {
  std::vector<TimedScan> ready;
  while (!held_.empty() && std::get<0>(held_.begin()->first) <= t_ns) {
    last_released_ = std::get<0>(held_.begin()->first);
    held_points_ -= static_cast<int64_t>(held_.begin()->second.scan.points.size());
    ready.push_back(std::move(held_.begin()->second));
    held_.erase(held_.begin());
  }
  return ready;
}

}  // namespace uavtrack::session
