#include "server/perception_service_impl.h"

#include <string>
#include <vector>

#include "absl/strings/match.h"
#include "lib/wire/frame_codec.h"
#include "lib/wire/scan_codec.h"

namespace uavtrack::server {
namespace {

std::string TokenOf(const grpc::ServerContext& context) {
  const auto& metadata = context.client_metadata();
  const auto it = metadata.find(kAuthorizationKey);
  if (it == metadata.end()) return "";
  const std::string value(it->second.data(), it->second.size());
  constexpr absl::string_view kBearer = "Bearer ";
  return absl::StartsWith(value, kBearer) ? value.substr(kBearer.size()) : "";
}

}  // namespace

grpc::Status ToGrpc(const absl::Status& status) {
  if (status.ok()) return grpc::Status::OK;
  return grpc::Status(static_cast<grpc::StatusCode>(status.code()), std::string(status.message()));
}

grpc::Status PerceptionServiceImpl::CreateSession(grpc::ServerContext*, const v1::CreateSessionRequest* request,
                                                  v1::CreateSessionResponse* response) {
  absl::StatusOr<std::shared_ptr<HostedSession>> hosted = registry_.Create(request->config());
  if (!hosted.ok()) return ToGrpc(hosted.status());
  response->set_session_id((*hosted)->id);
  response->set_access_token((*hosted)->token);
  return grpc::Status::OK;
}

grpc::Status PerceptionServiceImpl::CloseSession(grpc::ServerContext* context, const v1::SessionRef* request,
                                                 v1::CloseSessionResponse*) {
  return ToGrpc(registry_.Close(request->session_id(), TokenOf(*context)));
}

grpc::Status PerceptionServiceImpl::Process(grpc::ServerContext* context,
                                            grpc::ServerReaderWriter<v1::TrackFrame, v1::ProcessRequest>* stream) {
  v1::ProcessRequest request;
  if (!stream->Read(&request)) return grpc::Status::OK;  // an empty stream
  if (!request.has_session()) {
    return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT, "the first message must name the session");
  }
  absl::StatusOr<std::shared_ptr<HostedSession>> hosted =
      registry_.Find(request.session().session_id(), TokenOf(*context));
  if (!hosted.ok()) return ToGrpc(hosted.status());
  while (stream->Read(&request)) {
    if (!request.has_scan()) {
      return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT, "after the first message, every message is a scan");
    }
    absl::StatusOr<wire::DecodedScan> decoded = wire::DecodeScan(request.scan());
    if (!decoded.ok()) return ToGrpc(decoded.status());
    absl::StatusOr<std::vector<session::Frame>> frames;
    {
      std::lock_guard<std::mutex> lock((*hosted)->mutex);
      frames = (*hosted)->session->Submit(std::move(decoded->scan), decoded->pose);
    }
    if (!frames.ok()) return ToGrpc(frames.status());
    for (const session::Frame& frame : *frames) {
      if (!stream->Write(wire::EncodeFrame(frame))) return grpc::Status(grpc::StatusCode::CANCELLED, "client gone");
    }
  }
  return grpc::Status::OK;
}

}  // namespace uavtrack::server
