// A process's metrics by name, and their text for a Prometheus scrape
// (format 0.0.4, prometheus.io/docs/instrumenting/exposition_formats): every
// metric with its HELP and TYPE lines, in the order registered, labelled
// series sorted by their label values. Metrics are registered once and live
// as long as the registry; updates and scrapes may come from any thread.
//
// A value a program already keeps elsewhere (a count of open sessions, the
// age of a file) is a gauge callback, read at each scrape, rather than a
// second copy to keep in step.
#ifndef UAVTRACK_METRICS_METRIC_REGISTRY_H_
#define UAVTRACK_METRICS_METRIC_REGISTRY_H_

#include <functional>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "absl/base/thread_annotations.h"
#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "absl/synchronization/mutex.h"
#include "lib/metrics/metric_values.h"

namespace uavtrack::metrics {

// One metric family: a name, its help, its type and its samples' text.
class MetricFamily {
 public:
  MetricFamily(std::string name, std::string help, std::string type)
      : name_(std::move(name)), help_(std::move(help)), type_(std::move(type)) {}
  virtual ~MetricFamily() = default;
  MetricFamily(const MetricFamily&) = delete;
  MetricFamily& operator=(const MetricFamily&) = delete;

  // Appends the HELP and TYPE lines, then every sample line.
  void Render(std::string* out) const;

 protected:
  const std::string& name() const { return name_; }

 private:
  virtual void RenderSamples(std::string* out) const = 0;

  const std::string name_;
  const std::string help_;
  const std::string type_;
};

// Counters that differ by the values of a fixed list of labels, each series
// made at 0 when first asked for. Only for labels of a bounded set of values
// (a status code, not a session id): every value ever seen is a series that
// Prometheus keeps.
class CounterFamily final : public MetricFamily {
 public:
  CounterFamily(std::string name, std::string help, std::vector<std::string> label_names)
      : MetricFamily(std::move(name), std::move(help), "counter"), label_names_(std::move(label_names)) {}

  // The counter of these label values, one per label name, in their order;
  // InvalidArgument for another number of values.
  absl::StatusOr<Counter*> WithLabels(const std::vector<std::string>& values) ABSL_LOCKS_EXCLUDED(mutex_);

 private:
  void RenderSamples(std::string* out) const override ABSL_LOCKS_EXCLUDED(mutex_);

  const std::vector<std::string> label_names_;
  mutable absl::Mutex mutex_;
  std::map<std::vector<std::string>, std::unique_ptr<Counter>> series_ ABSL_GUARDED_BY(mutex_);
};

class MetricRegistry {
 public:
  MetricRegistry() = default;
  MetricRegistry(const MetricRegistry&) = delete;
  MetricRegistry& operator=(const MetricRegistry&) = delete;

  // Each Add fails, adding nothing, with InvalidArgument for a name or label
  // name that is not one (text_format.h), a counter whose name does not end
  // in "_total" (Prometheus' naming convention,
  // prometheus.io/docs/practices/naming), a label named twice, histogram
  // bounds that are not finite and strictly increasing; AlreadyExists for a
  // name taken, a histogram's _bucket, _sum and _count included.
  absl::StatusOr<Counter*> AddCounter(absl::string_view name, absl::string_view help) ABSL_LOCKS_EXCLUDED(mutex_);
  absl::StatusOr<CounterFamily*> AddCounterFamily(absl::string_view name, absl::string_view help,
                                                  std::vector<std::string> label_names) ABSL_LOCKS_EXCLUDED(mutex_);
  absl::StatusOr<Gauge*> AddGauge(absl::string_view name, absl::string_view help) ABSL_LOCKS_EXCLUDED(mutex_);
  // A gauge whose value is `read()` at each scrape. `read` runs on the
  // scraping thread, without the registry's lock (it may take its own), and
  // must not block for long.
  absl::Status AddGaugeCallback(absl::string_view name, absl::string_view help, std::function<double()> read)
      ABSL_LOCKS_EXCLUDED(mutex_);
  // Buckets by these upper bounds, in the metric's unit; +Inf is implied.
  absl::StatusOr<Histogram*> AddHistogram(absl::string_view name, absl::string_view help,
                                          std::vector<double> upper_bounds) ABSL_LOCKS_EXCLUDED(mutex_);

  // Every metric in the text exposition format (kTextFormatContentType).
  std::string Render() const ABSL_LOCKS_EXCLUDED(mutex_);

 private:
  // Takes `names` (a family's and its samples' names) if all are valid and
  // free.
  absl::Status ReserveLocked(const std::vector<std::string>& names) ABSL_EXCLUSIVE_LOCKS_REQUIRED(mutex_);
  // Registers `family` under `names`; the family, or why not.
  template <typename Family>
  absl::StatusOr<Family*> Add(const std::vector<std::string>& names, std::unique_ptr<Family> family)
      ABSL_LOCKS_EXCLUDED(mutex_);

  mutable absl::Mutex mutex_;
  // Never removed: pointers to them stay valid, and Render reads them
  // without mutex_.
  std::vector<std::unique_ptr<MetricFamily>> families_ ABSL_GUARDED_BY(mutex_);
  std::set<std::string> names_ ABSL_GUARDED_BY(mutex_);
};

}  // namespace uavtrack::metrics

#endif  // UAVTRACK_METRICS_METRIC_REGISTRY_H_
