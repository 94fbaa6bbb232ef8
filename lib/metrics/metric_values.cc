#include "lib/metrics/metric_values.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace uavtrack::metrics {

void Gauge::Add(double delta) {
  // std::atomic<double>::fetch_add is C++20; this is its C++17 form.
  double current = value_.load(std::memory_order_relaxed);
  while (!value_.compare_exchange_weak(current, current + delta, std::memory_order_relaxed)) {
  }
}

Histogram::Histogram(std::vector<double> upper_bounds)
    : upper_bounds_(std::move(upper_bounds)), per_bucket_(upper_bounds_.size() + 1, 0) {}

void Histogram::Observe(double value) {
  // The first bound >= value; a NaN is below no bound and counts in +Inf.
  const size_t bucket = std::isnan(value)
                            ? upper_bounds_.size()
                            : static_cast<size_t>(std::lower_bound(upper_bounds_.begin(), upper_bounds_.end(), value) -
                                                  upper_bounds_.begin());
  absl::MutexLock lock(&mutex_);
  ++per_bucket_[bucket];
  sum_ += value;
}

Histogram::Reading Histogram::Read() const {
  Reading reading;
  absl::MutexLock lock(&mutex_);
  reading.cumulative.reserve(per_bucket_.size());
  for (const uint64_t n : per_bucket_) {
    reading.count += n;
    reading.cumulative.push_back(reading.count);
  }
  reading.sum = sum_;
  return reading;
}

}  // namespace uavtrack::metrics
