#include "server/service_metrics.h"

#include <algorithm>
#include <iterator>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/time/clock.h"
#include "absl/time/time.h"
#include "lib/core/status_macros.h"
#include "server/session_registry.h"

namespace uavtrack::server {
namespace {

// The codes a scan is refused with (docs/service.md#status-codes), whose
// series exist from the start at 0, so that rate() and alerts on them see
// the first refusal; any other code gets its series when it first comes.
constexpr absl::StatusCode kScanRefusalCodes[] = {
    absl::StatusCode::kInvalidArgument, absl::StatusCode::kOutOfRange, absl::StatusCode::kResourceExhausted,
    absl::StatusCode::kUnavailable,     absl::StatusCode::kCancelled,  absl::StatusCode::kInternal,
};

// gRPC's name of a code (grpc/doc/statuscodes.md): abseil's codes are the
// same canonical codes, named the same.
std::string GrpcCodeName(absl::StatusCode code) { return absl::StatusCodeToString(code); }

}  // namespace

absl::StatusOr<std::unique_ptr<ServiceMetrics>> ServiceMetrics::Create() {
  std::unique_ptr<ServiceMetrics> metrics(new ServiceMetrics());
  UAVTRACK_RETURN_IF_ERROR(metrics->Register());
  return metrics;
}

absl::Status ServiceMetrics::Register() {
  metrics::MetricRegistry& r = registry_;
  UAVTRACK_ASSIGN_OR_RETURN(scans_accepted_,
                            r.AddCounter("uavtrack_scans_accepted_total",
                                         "Scans accepted by a session, over all sessions since the server started. "
                                         "Scans per second: rate() of this."));
  UAVTRACK_ASSIGN_OR_RETURN(
      scans_refused_, r.AddCounterFamily("uavtrack_scans_refused_total",
                                         "Scans refused (the stream that carried them ended with this gRPC status "
                                         "code), over all sessions. Messages over --max_message_bytes are refused by "
                                         "gRPC before they are read and are not counted.",
                                         {"code"}));
  for (const absl::StatusCode code : kScanRefusalCodes) {
    UAVTRACK_RETURN_IF_ERROR(scans_refused_->WithLabels({GrpcCodeName(code)}).status());
  }
  UAVTRACK_ASSIGN_OR_RETURN(session_counters_.late_scans,
                            r.AddCounter("uavtrack_late_scans_total",
                                         "Scans refused as later than the re-order window allows (OUT_OF_RANGE)."));
  UAVTRACK_ASSIGN_OR_RETURN(session_counters_.points,
                            r.AddCounter("uavtrack_points_total", "Points in the scans accepted."));
  UAVTRACK_ASSIGN_OR_RETURN(session_counters_.detections,
                            r.AddCounter("uavtrack_detections_total", "Detections in the frames published."));
  UAVTRACK_ASSIGN_OR_RETURN(
      session_counters_.processing_seconds,
      r.AddHistogram("uavtrack_scan_processing_seconds",
                     "Server time per accepted scan: re-ordering, detection, tracking; not decoding, encoding or "
                     "network (GetStats' processing_us percentiles measure the same).",
                     std::vector<double>(std::begin(kProcessingBuckets), std::end(kProcessingBuckets))));
  UAVTRACK_ASSIGN_OR_RETURN(
      session_counters_.frames_dropped_for_subscribers,
      r.AddCounter("uavtrack_subscriber_frames_dropped_total",
                   "Frames a subscriber lost because it read too slowly (its queue of 64 was full), over all "
                   "subscribers."));
  return absl::OkStatus();
}

absl::Status ServiceMetrics::WatchSessions(const SessionRegistry& sessions) {
  UAVTRACK_RETURN_IF_ERROR(registry_.AddGaugeCallback("uavtrack_sessions_open", "Sessions the server hosts.",
                                                      [&] { return static_cast<double>(sessions.List().size()); }));
  return registry_.AddGaugeCallback("uavtrack_subscribers_open", "SubscribeTracks streams open, over all sessions.",
                                    [&] {
                                      size_t open = 0;
                                      for (const auto& hosted : sessions.List()) {
                                        open += hosted->broadcaster().subscribers();
                                      }
                                      return static_cast<double>(open);
                                    });
}

absl::Status ServiceMetrics::WatchCheckpoints(const SessionRegistry& sessions) {
  return registry_.AddGaugeCallback(
      "uavtrack_checkpoint_age_seconds",
      "Over the sessions kept in the state directory, how long the oldest processed scan not yet in a written "
      "checkpoint has waited (0: every session's state is on disk); what a crash now would lose.",
      [&] {
        const absl::Time now = absl::Now();
        absl::Duration oldest = absl::ZeroDuration();
        for (const auto& hosted : sessions.List()) {
          oldest = std::max(oldest, hosted->CheckpointAge(now).value_or(absl::ZeroDuration()));
        }
        return absl::ToDoubleSeconds(oldest);
      });
}

void ServiceMetrics::CountScan(const absl::Status& outcome) {
  if (outcome.ok()) {
    scans_accepted_->Increment();
    return;
  }
  // At most one series per code: WithLabels fails only for a wrong number
  // of values, which one value is not.
  if (absl::StatusOr<metrics::Counter*> refused = scans_refused_->WithLabels({GrpcCodeName(outcome.code())});
      refused.ok()) {
    (*refused)->Increment();
  }
}

}  // namespace uavtrack::server
