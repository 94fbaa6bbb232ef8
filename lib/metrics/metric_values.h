// The values a metric registry holds: counters, gauges and histograms, each
// safe to update from any thread while a scrape reads it. The types follow
// Prometheus' data model (prometheus.io/docs/concepts/metric_types): a
// counter only goes up (a restart sets it back to 0, which rate() expects), a
// gauge goes anywhere, a histogram counts observations into fixed buckets.
#ifndef UAVTRACK_METRICS_METRIC_VALUES_H_
#define UAVTRACK_METRICS_METRIC_VALUES_H_

#include <atomic>
#include <cstdint>
#include <vector>

#include "absl/base/thread_annotations.h"
#include "absl/synchronization/mutex.h"

namespace uavtrack::metrics {

// A count of events; lock-free.
class Counter {
 public:
  void Increment(uint64_t by = 1) { value_.fetch_add(by, std::memory_order_relaxed); }
  uint64_t value() const { return value_.load(std::memory_order_relaxed); }

 private:
  std::atomic<uint64_t> value_{0};
};

// A value that goes up and down; lock-free.
class Gauge {
 public:
  void Set(double value) { value_.store(value, std::memory_order_relaxed); }
  void Add(double delta);
  double value() const { return value_.load(std::memory_order_relaxed); }

 private:
  std::atomic<double> value_{0.0};
};

// Observations counted into buckets by upper bound (an observation v falls
// into the first bucket with v <= bound, or past the last one: +Inf).
// Observe and Read take one mutex, so a reading's buckets, sum and count
// always belong to the same observations: its +Inf bucket equals its count,
// as the exposition format requires.
class Histogram {
 public:
  // `upper_bounds` finite and strictly increasing (MetricRegistry checks).
  explicit Histogram(std::vector<double> upper_bounds);

  void Observe(double value) ABSL_LOCKS_EXCLUDED(mutex_);

  struct Reading {
    std::vector<uint64_t> cumulative;  // per upper bound, then +Inf: observations <= it
    double sum = 0.0;
    uint64_t count = 0;
  };
  Reading Read() const ABSL_LOCKS_EXCLUDED(mutex_);

  const std::vector<double>& upper_bounds() const { return upper_bounds_; }

 private:
  const std::vector<double> upper_bounds_;
  mutable absl::Mutex mutex_;
  std::vector<uint64_t> per_bucket_ ABSL_GUARDED_BY(mutex_);  // not cumulative; the last one is +Inf's
  double sum_ ABSL_GUARDED_BY(mutex_) = 0.0;
};

}  // namespace uavtrack::metrics

#endif  // UAVTRACK_METRICS_METRIC_VALUES_H_
