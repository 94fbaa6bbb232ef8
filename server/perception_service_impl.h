// The gRPC service over lib/session: it only translates between protobuf
// and library types (lib/wire) and checks access tokens; every decision
// about scans and tracks is the library's. It runs on gRPC's callback API:
// the unary calls answer on gRPC's threads, the streams are reactors
// (server/producer_streams.h, server/subscriber_stream.h) whose scans are
// processed on a bounded pool of workers, so no thread is held per stream.
// PerceptionServer hosts it with health, reflection, TLS and graceful
// shutdown.
#ifndef UAVTRACK_SERVER_PERCEPTION_SERVICE_IMPL_H_
#define UAVTRACK_SERVER_PERCEPTION_SERVICE_IMPL_H_

#include <grpcpp/grpcpp.h>

#include "server/server_options.h"
#include "server/service_core.h"
#include "server/service_metrics.h"
#include "server/session_registry.h"
#include "uavtrack/v1/perception_service.grpc.pb.h"

namespace uavtrack::server {

class PerceptionServiceImpl final : public v1::PerceptionService::CallbackService {
 public:
  // Scans and sessions are counted into `metrics` (null: not counted),
  // which outlives the service.
  explicit PerceptionServiceImpl(const ServerOptions& options, ServiceMetrics* metrics = nullptr);

  // Refuses new sessions, ends subscriber streams with UNAVAILABLE and
  // producer streams at their next message, refusing it (a scan being
  // processed is finished and answered).
  void BeginShutdown() { core_.BeginShutdown(); }

  SessionRegistry& registry() { return core_.registry(); }
  // The workers that process every stream's scans.
  const WorkerPool& workers() { return core_.workers(); }

  grpc::ServerUnaryReactor* CreateSession(grpc::CallbackServerContext* context, const v1::CreateSessionRequest* request,
                                          v1::CreateSessionResponse* response) override;
  // Answered from the session's queue of passes (it processes the held
  // scans), once the session is closed.
  grpc::ServerUnaryReactor* CloseSession(grpc::CallbackServerContext* context, const v1::SessionRef* request,
                                         v1::CloseSessionResponse* response) override;
  // The session's resolved config and stats; needs its token.
  grpc::ServerUnaryReactor* GetSession(grpc::CallbackServerContext* context, const v1::SessionRef* request,
                                       v1::SessionInfo* response) override;
  // Every session's id and config (no stats, no tracks): ids are not
  // secrets, tokens are.
  grpc::ServerUnaryReactor* ListSessions(grpc::CallbackServerContext* context, const v1::ListSessionsRequest* request,
                                         v1::ListSessionsResponse* response) override;
  grpc::ServerUnaryReactor* GetStats(grpc::CallbackServerContext* context, const v1::SessionRef* request,
                                     v1::SessionStatsMessage* response) override;
  // StartPublishStream (server/producer_streams.h).
  grpc::ServerReadReactor<v1::ProcessRequest>* PublishScans(grpc::CallbackServerContext* context,
                                                            v1::PublishScansResponse* response) override;
  // StartSubscriberStream (server/subscriber_stream.h).
  grpc::ServerWriteReactor<v1::TrackFrame>* SubscribeTracks(grpc::CallbackServerContext* context,
                                                            const v1::SessionRef* request) override;
  // StartProcessStream (server/producer_streams.h).
  grpc::ServerBidiReactor<v1::ProcessRequest, v1::TrackFrame>* Process(grpc::CallbackServerContext* context) override;

 private:
  ServiceCore core_;
};

}  // namespace uavtrack::server

#endif  // UAVTRACK_SERVER_PERCEPTION_SERVICE_IMPL_H_
