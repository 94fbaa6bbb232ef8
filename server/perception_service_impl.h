// The gRPC service over lib/session: it only translates between protobuf
// and library types (lib/wire) and checks access tokens; every decision
// about scans and tracks is the library's. PerceptionServer hosts it with
// health, reflection, TLS and graceful shutdown.
#ifndef UAVTRACK_SERVER_PERCEPTION_SERVICE_IMPL_H_
#define UAVTRACK_SERVER_PERCEPTION_SERVICE_IMPL_H_

#include <atomic>
#include <vector>

#include <grpcpp/grpcpp.h>

#include "lib/wire/scan_codec.h"
#include "server/server_options.h"
#include "server/service_metrics.h"
#include "server/session_registry.h"
#include "uavtrack/v1/perception_service.grpc.pb.h"

namespace uavtrack::server {

class PerceptionServiceImpl final : public v1::PerceptionService::Service {
 public:
  // Scans and sessions are counted into `metrics` (null: not counted),
  // which outlives the service.
  explicit PerceptionServiceImpl(const ServerOptions& options, ServiceMetrics* metrics = nullptr);

  // Refuses new sessions, ends subscriber streams with UNAVAILABLE and
  // producer streams at their next message, refusing it (a scan being
  // processed is finished and answered).
  void BeginShutdown();

  SessionRegistry& registry() { return registry_; }

  grpc::Status CreateSession(grpc::ServerContext* context, const v1::CreateSessionRequest* request,
                             v1::CreateSessionResponse* response) override;
  grpc::Status CloseSession(grpc::ServerContext* context, const v1::SessionRef* request,
                            v1::CloseSessionResponse* response) override;
  // The session's resolved config and stats; needs its token.
  grpc::Status GetSession(grpc::ServerContext* context, const v1::SessionRef* request,
                          v1::SessionInfo* response) override;
  // Every session's id and config (no stats, no tracks): ids are not
  // secrets, tokens are.
  grpc::Status ListSessions(grpc::ServerContext* context, const v1::ListSessionsRequest* request,
                            v1::ListSessionsResponse* response) override;
  grpc::Status GetStats(grpc::ServerContext* context, const v1::SessionRef* request,
                        v1::SessionStatsMessage* response) override;
  // Like Process, without frames back: they go to the subscribers.
  grpc::Status PublishScans(grpc::ServerContext* context, grpc::ServerReader<v1::ProcessRequest>* reader,
                            v1::PublishScansResponse* response) override;
  // The session's frames from now on (the latest one first), until the
  // client leaves or the session ends (then CANCELLED with
  // wire::kSessionEndedKey in the trailing metadata).
  grpc::Status SubscribeTracks(grpc::ServerContext* context, const v1::SessionRef* request,
                               grpc::ServerWriter<v1::TrackFrame>* writer) override;
  // The first message names the session; each later one is a scan, answered
  // with the frames that became ready. A bad scan ends the stream with its
  // status; the session keeps everything before it. A half-close flushes
  // the session's held scans, their frames back on this stream.
  grpc::Status Process(grpc::ServerContext* context,
                       grpc::ServerReaderWriter<v1::TrackFrame, v1::ProcessRequest>* stream) override;

 private:
  // Decodes a scan, submits it to the session and publishes its frames;
  // logs a refusal.
  absl::StatusOr<std::vector<v1::TrackFrame>> Submit(HostedSession& hosted, const v1::ScanMessage& scan);
  // The session a call names, its token checked (SessionRegistry::Find);
  // when another replica owns it, the owner also goes into the call's
  // trailing metadata (wire::kOwnerKey).
  absl::StatusOr<std::shared_ptr<HostedSession>> FindNamed(grpc::ServerContext& context, const std::string& id);
  // The session named by a producer stream's first message, or why not.
  absl::StatusOr<std::shared_ptr<HostedSession>> OpenProducer(grpc::ServerContext& context,
                                                              const v1::ProcessRequest& first);

  ServiceMetrics* const metrics_;
  SessionRegistry registry_;
  std::atomic<bool> shutting_down_{false};
};

// absl::Status -> grpc::Status: the codes are the same canonical codes.
grpc::Status ToGrpc(const absl::Status& status);

}  // namespace uavtrack::server

#endif  // UAVTRACK_SERVER_PERCEPTION_SERVICE_IMPL_H_
