// What every call of the PerceptionService shares, and the small pieces of
// call handling the unary handlers (perception_service_impl.cc) and the
// stream reactors (producer_streams.cc, subscriber_stream.cc) have in
// common: the sessions, the worker pool scans are processed on, the
// metrics, whether the server is shutting down, and the translation of
// library errors into call statuses.
#ifndef UAVTRACK_SERVER_SERVICE_CORE_H_
#define UAVTRACK_SERVER_SERVICE_CORE_H_

#include <grpcpp/grpcpp.h>

#include <atomic>
#include <memory>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "server/server_options.h"
#include "server/service_metrics.h"
#include "server/session_registry.h"
#include "server/worker_pool.h"
#include "uavtrack/v1/perception_service.pb.h"

namespace uavtrack::server {

// absl::Status -> grpc::Status: the codes are the same canonical codes.
grpc::Status ToGrpc(const absl::Status& status);
// The same as a call's status: a session's end (SessionEndedError) also
// goes into the call's trailing metadata (wire::kSessionEndedKey), so that
// a client knows not to come back.
grpc::Status CallStatus(grpc::ServerContextBase& context, const absl::Status& status);

// What a stream cut by the shutdown's deadline ends with in the event log
// (the client itself sees gRPC's CANCELLED, without kSessionEndedKey).
inline constexpr char kShuttingDown[] = "the server is shutting down";

class ServiceCore {
 public:
  // Scans and sessions are counted into `metrics` (null: not counted),
  // which outlives the core.
  ServiceCore(const ServerOptions& options, ServiceMetrics* metrics);

  SessionRegistry& registry() { return registry_; }
  WorkerPool& workers() { return workers_; }
  bool shutting_down() const { return shutting_down_; }
  // Refuses new sessions, ends subscriber streams with UNAVAILABLE and
  // producer scans from now on (SessionRegistry::BeginShutdown).
  void BeginShutdown();

  // The session a call names, its token checked (SessionRegistry::Find);
  // when another replica owns it, the owner also goes into the call's
  // trailing metadata (wire::kOwnerKey).
  absl::StatusOr<std::shared_ptr<HostedSession>> FindNamed(grpc::ServerContextBase& context, const std::string& id);
  // The session named by a producer stream's first message, or why not.
  absl::StatusOr<std::shared_ptr<HostedSession>> OpenProducer(grpc::ServerContextBase& context,
                                                              const v1::ProcessRequest& first);
  // Decodes a scan, submits it to the session and publishes its frames;
  // counts it and logs a refusal. Runs a detector and tracker pass: call it
  // on a worker, not on one of gRPC's threads.
  absl::StatusOr<std::vector<v1::TrackFrame>> Submit(HostedSession& hosted, const v1::ScanMessage& scan);
  // A session's end of CloseSession, naming the owner like FindNamed.
  absl::Status Close(grpc::ServerContextBase& context, const std::string& id);

 private:
  ServiceMetrics* const metrics_;
  SessionRegistry registry_;
  std::atomic<bool> shutting_down_{false};
  WorkerPool workers_;
};

// An open stream of a session: counted (a session with one never expires),
// logged when it opens and when it ends. It stops counting at End, before
// the client can see the status (a reactor lives on for a while after it
// finished), or when destroyed without one.
class OpenStream {
 public:
  OpenStream(SessionRegistry& registry, HostedSession& hosted, std::string kind);
  OpenStream(const OpenStream&) = delete;
  OpenStream& operator=(const OpenStream&) = delete;
  ~OpenStream() {
    if (!ended_) hosted_.StreamClosed();
  }

  // Logs how the stream ends, stops counting it, and returns that status.
  // Called once.
  grpc::Status End(const grpc::Status& status);
  // The same for a library status; a session's end goes into the trailing
  // metadata as well (wire::kSessionEndedKey).
  grpc::Status End(grpc::ServerContextBase& context, const absl::Status& status);

 private:
  SessionRegistry& registry_;
  HostedSession& hosted_;
  const std::string kind_;
  bool ended_ = false;
};

// How a producer stream ended when its reads ran out: the client closed
// its side (OK), it left or its message was over the size limit
// (CANCELLED), or the server cut it at the end of its shutdown grace.
grpc::Status StreamEnd(grpc::ServerContextBase& context, bool shutting_down);

// A call refused before it started: finished at once, deleted when done.
template <class Reactor>
class Refusal final : public Reactor {
 public:
  explicit Refusal(const absl::Status& why) { this->Finish(ToGrpc(why)); }
  void OnDone() override { delete this; }
};

}  // namespace uavtrack::server

#endif  // UAVTRACK_SERVER_SERVICE_CORE_H_
