#include "server/perception_service_impl.h"

#include <memory>
#include <string>

#include "server/producer_streams.h"
#include "server/subscriber_stream.h"

namespace uavtrack::server {
namespace {

// A unary call's answer, given at once on gRPC's thread: the unary calls
// but CloseSession only look sessions up and copy what they hold (a
// session's stats wait at most for the pass under way).
grpc::ServerUnaryReactor* Answer(grpc::CallbackServerContext* context, const grpc::Status& status) {
  grpc::ServerUnaryReactor* reactor = context->DefaultReactor();
  reactor->Finish(status);
  return reactor;
}

}  // namespace

PerceptionServiceImpl::PerceptionServiceImpl(const ServerOptions& options, ServiceMetrics* metrics)
    : core_(options, metrics) {}

grpc::ServerUnaryReactor* PerceptionServiceImpl::CreateSession(grpc::CallbackServerContext* context,
                                                               const v1::CreateSessionRequest* request,
                                                               v1::CreateSessionResponse* response) {
  // PerceptionServer sets the owner once the port is bound: a session made
  // before would carry no owner, and other replicas could not send its
  // clients here.
  const std::string owner = core_.registry().owner();
  if (owner.empty()) return Answer(context, grpc::Status(grpc::StatusCode::UNAVAILABLE, "the server is starting"));
  absl::StatusOr<std::shared_ptr<HostedSession>> hosted = core_.registry().Create(request->config());
  if (!hosted.ok()) return Answer(context, ToGrpc(hosted.status()));
  response->set_session_id((*hosted)->id());
  response->set_access_token((*hosted)->token());
  response->set_owner_address(owner);
  return Answer(context, grpc::Status::OK);
}

grpc::ServerUnaryReactor* PerceptionServiceImpl::CloseSession(grpc::CallbackServerContext* context,
                                                              const v1::SessionRef* request,
                                                              v1::CloseSessionResponse*) {
  absl::StatusOr<std::shared_ptr<HostedSession>> hosted = core_.FindNamed(*context, request->session_id());
  if (!hosted.ok()) return Answer(context, ToGrpc(hosted.status()));
  // Closing waits for a pass under way and processes the held scans: on
  // the session's queue, as its last pass, not on gRPC's thread.
  grpc::ServerUnaryReactor* reactor = context->DefaultReactor();
  (*hosted)->passes().Post(core_.workers(), [this, context, reactor, id = request->session_id()] {
    reactor->Finish(ToGrpc(core_.Close(*context, id)));
  });
  return reactor;
}

grpc::ServerUnaryReactor* PerceptionServiceImpl::GetSession(grpc::CallbackServerContext* context,
                                                            const v1::SessionRef* request, v1::SessionInfo* response) {
  absl::StatusOr<std::shared_ptr<HostedSession>> hosted = core_.FindNamed(*context, request->session_id());
  if (!hosted.ok()) return Answer(context, ToGrpc(hosted.status()));
  response->set_session_id((*hosted)->id());
  *response->mutable_config() = (*hosted)->config();
  *response->mutable_stats() = (*hosted)->Stats();
  return Answer(context, grpc::Status::OK);
}

grpc::ServerUnaryReactor* PerceptionServiceImpl::ListSessions(grpc::CallbackServerContext* context,
                                                              const v1::ListSessionsRequest*,
                                                              v1::ListSessionsResponse* response) {
  for (const std::shared_ptr<HostedSession>& hosted : core_.registry().List()) {
    v1::SessionInfo* info = response->add_sessions();
    info->set_session_id(hosted->id());
    *info->mutable_config() = hosted->config();
  }
  return Answer(context, grpc::Status::OK);
}

grpc::ServerUnaryReactor* PerceptionServiceImpl::GetStats(grpc::CallbackServerContext* context,
                                                          const v1::SessionRef* request,
                                                          v1::SessionStatsMessage* response) {
  absl::StatusOr<std::shared_ptr<HostedSession>> hosted = core_.FindNamed(*context, request->session_id());
  if (!hosted.ok()) return Answer(context, ToGrpc(hosted.status()));
  *response = (*hosted)->Stats();
  return Answer(context, grpc::Status::OK);
}

grpc::ServerReadReactor<v1::ProcessRequest>* PerceptionServiceImpl::PublishScans(grpc::CallbackServerContext* context,
                                                                                 v1::PublishScansResponse* response) {
  return StartPublishStream(core_, context, response);
}

grpc::ServerWriteReactor<v1::TrackFrame>* PerceptionServiceImpl::SubscribeTracks(grpc::CallbackServerContext* context,
                                                                                 const v1::SessionRef* request) {
  return StartSubscriberStream(core_, context, *request);
}

grpc::ServerBidiReactor<v1::ProcessRequest, v1::TrackFrame>* PerceptionServiceImpl::Process(
    grpc::CallbackServerContext* context) {
  return StartProcessStream(core_, context);
}

}  // namespace uavtrack::server
