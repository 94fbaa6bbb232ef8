// A running perception service: the PerceptionService with the standard
// grpc.health.v1 health service and server reflection, on one address, with
// or without (mutual) TLS, expiring idle sessions, and shutting down
// gracefully. uavtrack_server is this class behind flags; tests and the load
// tool start it in-process on an ephemeral port.
#ifndef UAVTRACK_SERVER_PERCEPTION_SERVER_H_
#define UAVTRACK_SERVER_PERCEPTION_SERVER_H_

#include <memory>
#include <string>
#include <thread>

#include <grpcpp/grpcpp.h>

#include "absl/base/thread_annotations.h"
#include "absl/status/statusor.h"
#include "absl/synchronization/mutex.h"
#include "server/metrics_endpoint.h"
#include "server/perception_service_impl.h"
#include "server/server_options.h"
#include "server/service_metrics.h"

namespace uavtrack::server {

class PerceptionServer {
 public:
  // Listening when it returns. InvalidArgument for bad options (naming
  // them), NotFound for a TLS file that cannot be read, Unavailable when the
  // address or the metrics address cannot be bound.
  static absl::StatusOr<std::unique_ptr<PerceptionServer>> Start(const ServerOptions& options);

  PerceptionServer(const PerceptionServer&) = delete;
  PerceptionServer& operator=(const PerceptionServer&) = delete;
  ~PerceptionServer();  // shuts down

  // The bound port (the one picked, for port 0).
  int port() const { return port_; }
  // The host:port session ids carry and CreateSession answers with:
  // options.advertise_address, or the listening address with the bound
  // port.
  const std::string& advertise_address() const { return advertise_address_; }
  // The port GET /metrics is served on (options.metrics_address; the one
  // picked for port 0), 0 without one, and its URL ("" without one).
  int metrics_port() const { return metrics_port_; }
  const std::string& metrics_url() const { return metrics_url_; }
  // The server's Prometheus metrics; others may register theirs in its
  // registry() (docs/service.md#metrics).
  ServiceMetrics& metrics() { return *metrics_; }

  // Graceful shutdown: health turns NOT_SERVING; new sessions and calls are
  // refused; subscriber streams end with UNAVAILABLE; a scan being
  // processed is finished and answered, and a producer's next message is
  // refused with UNAVAILABLE; streams still open after shutdown_grace are
  // cancelled; then it returns. Idempotent: a second caller returns when
  // the first is done.
  void Shutdown() ABSL_LOCKS_EXCLUDED(mutex_);

  // A line in the server's event log.
  void Log(absl::string_view line);

  PerceptionServiceImpl& service() { return *service_; }

 private:
  PerceptionServer(const ServerOptions& options, std::unique_ptr<ServiceMetrics> metrics);
  // Registers the gauges read from the sessions and, with
  // options.metrics_address, starts serving GET /metrics.
  absl::Status ServeMetrics();
  // With options.state_dir: restores the sessions stored there and keeps
  // every session in it from now on (server/session_store.h).
  absl::Status KeepSessions();
  // Closes idle sessions until Shutdown.
  void ExpireIdleSessions() ABSL_LOCKS_EXCLUDED(mutex_);

  const ServerOptions options_;
  const std::unique_ptr<ServiceMetrics> metrics_;  // before the service, which counts into it
  std::unique_ptr<PerceptionServiceImpl> service_;
  // After the service and metrics it reads: destroyed before them.
  std::unique_ptr<MetricsEndpoint> metrics_endpoint_;
  int metrics_port_ = 0;
  std::string metrics_url_;
  std::unique_ptr<grpc::Server> server_;
  int port_ = 0;
  std::string advertise_address_;

  enum class State { kServing, kStopping, kStopped };
  // What the expirer and a second Shutdown wait for (absl::Condition).
  bool StoppingLocked() const ABSL_SHARED_LOCKS_REQUIRED(mutex_) { return state_ != State::kServing; }
  bool StoppedLocked() const ABSL_SHARED_LOCKS_REQUIRED(mutex_) { return state_ == State::kStopped; }

  absl::Mutex mutex_;
  State state_ ABSL_GUARDED_BY(mutex_) = State::kServing;
  std::thread expirer_;
};

}  // namespace uavtrack::server

#endif  // UAVTRACK_SERVER_PERCEPTION_SERVER_H_
