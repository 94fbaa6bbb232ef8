// The server's Prometheus metrics (docs/service.md#metrics), process-wide:
// what the sessions count into and what a scrape of /metrics shows. No
// series per session: session ids are unbounded over a server's life, and
// every label value ever seen is a series Prometheus keeps; a session's own
// counters are GetStats'. The only label is a refusal's status code, one of
// gRPC's 17.
#ifndef UAVTRACK_SERVER_SERVICE_METRICS_H_
#define UAVTRACK_SERVER_SERVICE_METRICS_H_

#include <memory>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "lib/metrics/metric_registry.h"

namespace uavtrack::server {

class SessionRegistry;

// What a hosted session counts into, all process-wide.
struct SessionCounters {
  metrics::Counter* points = nullptr;      // in accepted scans
  metrics::Counter* detections = nullptr;  // in the frames published
  metrics::Counter* late_scans = nullptr;  // refused as late for the re-order window
  metrics::Counter* frames_dropped_for_subscribers = nullptr;
  metrics::Histogram* processing_seconds = nullptr;  // per accepted scan, as GetStats' percentiles
};

class ServiceMetrics {
 public:
  // The processing-time buckets, seconds: 0.5 ms to 100 ms in a 1-2-5
  // series. A Mid-360 scan is processed in about 1.3 ms at the median and
  // 5 ms at p99 (docs/performance.md); past 100 ms, the scan period at 10 Hz,
  // a session falls behind its sensor, and only +Inf is left.
  static constexpr double kProcessingBuckets[] = {0.0005, 0.001, 0.002, 0.005, 0.01, 0.02, 0.05, 0.1};

  // Every metric registered, at 0.
  static absl::StatusOr<std::unique_ptr<ServiceMetrics>> Create();

  // Registers the gauges read from `sessions` at each scrape (sessions and
  // subscribers open); it must outlive every scrape.
  absl::Status WatchSessions(const SessionRegistry& sessions);
  // Registers uavtrack_checkpoint_age_seconds, read from `sessions` at each
  // scrape: for a server with a state directory.
  absl::Status WatchCheckpoints(const SessionRegistry& sessions);

  // One scan a producer stream sent: accepted when `outcome` is OK, else
  // refused with its code.
  void CountScan(const absl::Status& outcome);

  const SessionCounters& session_counters() const { return session_counters_; }
  // Where other parts of the server may register theirs: Render shows them
  // all.
  metrics::MetricRegistry& registry() { return registry_; }
  std::string Render() const { return registry_.Render(); }

 private:
  ServiceMetrics() = default;
  absl::Status Register();

  metrics::MetricRegistry registry_;
  SessionCounters session_counters_;
  metrics::Counter* scans_accepted_ = nullptr;
  metrics::CounterFamily* scans_refused_ = nullptr;
};

}  // namespace uavtrack::server

#endif  // UAVTRACK_SERVER_SERVICE_METRICS_H_
