#include "server/perception_service_impl.h"

#include <chrono>
#include <cstring>
#include <string>
#include <vector>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "lib/wire/frame_codec.h"
#include "lib/wire/scan_codec.h"
#include "lib/wire/service_metadata.h"
#include "server/session_id.h"

namespace uavtrack::server {
namespace {

std::string TokenOf(const grpc::ServerContext& context) {
  const auto& metadata = context.client_metadata();
  const auto it = metadata.find(wire::kAuthorizationKey);
  if (it == metadata.end()) return "";
  const std::string value(it->second.data(), it->second.size());
  return absl::StartsWith(value, wire::kBearerPrefix) ? value.substr(std::strlen(wire::kBearerPrefix)) : "";
}

std::string Describe(const grpc::Status& status) {
  if (status.ok()) return "OK";
  return absl::StrCat(absl::StatusCodeToString(static_cast<absl::StatusCode>(status.error_code())), ": ",
                      status.error_message());
}

// An open stream of a session: counted (a session with one never expires),
// logged when it opens and when it ends.
class OpenStream {
 public:
  OpenStream(SessionRegistry& registry, HostedSession& hosted, std::string kind)
      : registry_(registry), hosted_(hosted), kind_(std::move(kind)) {
    const int open = hosted_.StreamOpened();
    registry_.Log(hosted_, absl::StrCat(kind_, " stream opened (", open, " open)"));
  }
  OpenStream(const OpenStream&) = delete;
  OpenStream& operator=(const OpenStream&) = delete;
  ~OpenStream() { hosted_.StreamClosed(); }

  // Logs how the stream ends, and returns that status.
  grpc::Status End(const grpc::Status& status) {
    registry_.Log(hosted_, absl::StrCat(kind_, " stream ended: ", Describe(status)));
    return status;
  }
  // The same for a library status; a session's end goes into the trailing
  // metadata as well (wire::kSessionEndedKey).
  grpc::Status End(grpc::ServerContext& context, const absl::Status& status) {
    if (const std::string reason = SessionEndedReason(status); !reason.empty()) {
      context.AddTrailingMetadata(wire::kSessionEndedKey, reason);
    }
    return End(ToGrpc(status));
  }

 private:
  SessionRegistry& registry_;
  HostedSession& hosted_;
  const std::string kind_;
};

// What a stream cut by the shutdown's deadline ends with in the event log
// (the client itself sees gRPC's CANCELLED, without kSessionEndedKey).
constexpr char kShuttingDown[] = "the server is shutting down";

// How a producer stream ended when its reads ran out: the client closed
// its side (OK), it left or its message was over the size limit
// (CANCELLED), or the server cut it at the end of its shutdown grace.
grpc::Status StreamEnd(grpc::ServerContext& context, bool shutting_down) {
  if (!context.IsCancelled()) return grpc::Status::OK;
  if (shutting_down) return grpc::Status(grpc::StatusCode::UNAVAILABLE, kShuttingDown);
  return grpc::Status(grpc::StatusCode::CANCELLED, "the client left");
}

// A refusal of a call naming session `id`, with the owner as trailing
// metadata when another replica owns it (the only FailedPrecondition of
// SessionRegistry::Find and Close).
void NameOwner(grpc::ServerContext& context, const std::string& id, const absl::Status& status) {
  if (absl::IsFailedPrecondition(status)) context.AddTrailingMetadata(wire::kOwnerKey, OwnerOfSessionId(id));
}

}  // namespace

grpc::Status ToGrpc(const absl::Status& status) {
  if (status.ok()) return grpc::Status::OK;
  return grpc::Status(static_cast<grpc::StatusCode>(status.code()), std::string(status.message()));
}

PerceptionServiceImpl::PerceptionServiceImpl(const ServerOptions& options, ServiceMetrics* metrics)
    : metrics_(metrics),
      registry_(RegistryLimits{options.max_sessions, options.max_subscribers_per_session, options.max_points_per_scan,
                               options.max_sensors_per_session},
                options.log, metrics == nullptr ? nullptr : &metrics->session_counters()) {}

void PerceptionServiceImpl::BeginShutdown() {
  shutting_down_ = true;
  registry_.BeginShutdown();
}

grpc::Status PerceptionServiceImpl::CreateSession(grpc::ServerContext*, const v1::CreateSessionRequest* request,
                                                  v1::CreateSessionResponse* response) {
  // PerceptionServer sets the owner once the port is bound: a session made
  // before would carry no owner, and other replicas could not send its
  // clients here.
  const std::string owner = registry_.owner();
  if (owner.empty()) return grpc::Status(grpc::StatusCode::UNAVAILABLE, "the server is starting");
  absl::StatusOr<std::shared_ptr<HostedSession>> hosted = registry_.Create(request->config());
  if (!hosted.ok()) return ToGrpc(hosted.status());
  response->set_session_id((*hosted)->id());
  response->set_access_token((*hosted)->token());
  response->set_owner_address(owner);
  return grpc::Status::OK;
}

grpc::Status PerceptionServiceImpl::CloseSession(grpc::ServerContext* context, const v1::SessionRef* request,
                                                 v1::CloseSessionResponse*) {
  const absl::Status closed = registry_.Close(request->session_id(), TokenOf(*context));
  NameOwner(*context, request->session_id(), closed);
  return ToGrpc(closed);
}

absl::StatusOr<std::shared_ptr<HostedSession>> PerceptionServiceImpl::FindNamed(grpc::ServerContext& context,
                                                                                const std::string& id) {
  absl::StatusOr<std::shared_ptr<HostedSession>> hosted = registry_.Find(id, TokenOf(context));
  NameOwner(context, id, hosted.status());
  return hosted;
}

absl::StatusOr<std::vector<v1::TrackFrame>> PerceptionServiceImpl::Submit(HostedSession& hosted,
                                                                           const v1::ScanMessage& scan) {
  absl::StatusOr<std::vector<v1::TrackFrame>> out = hosted.Submit(wire::DecodeScan(scan), shutting_down_);
  if (metrics_ != nullptr) metrics_->CountScan(out.status());
  // Logged outside the session's mutex: a slow log must not stall it.
  if (!out.ok() && SessionEndedReason(out.status()).empty()) {
    registry_.Log(hosted, absl::StrCat("scan refused: ", out.status().ToString()));
  }
  return out;
}

absl::StatusOr<std::shared_ptr<HostedSession>> PerceptionServiceImpl::OpenProducer(grpc::ServerContext& context,
                                                                                   const v1::ProcessRequest& first) {
  if (!first.has_session()) return absl::InvalidArgumentError("the first message must name the session");
  return FindNamed(context, first.session().session_id());
}

grpc::Status PerceptionServiceImpl::PublishScans(grpc::ServerContext* context,
                                                 grpc::ServerReader<v1::ProcessRequest>* reader,
                                                 v1::PublishScansResponse* response) {
  v1::ProcessRequest request;
  if (!reader->Read(&request)) return grpc::Status::OK;  // an empty stream
  absl::StatusOr<std::shared_ptr<HostedSession>> hosted = OpenProducer(*context, request);
  if (!hosted.ok()) return ToGrpc(hosted.status());
  OpenStream open(registry_, **hosted, "PublishScans");
  // A client-streaming call sends no response with an error, so the count
  // of what was taken goes into the status.
  const auto refused = [&](const absl::Status& why) {
    absl::Status counted(why.code(), absl::StrCat(why.message(), " (", response->scans_accepted(),
                                                  " scans of this stream were accepted before it)"));
    why.ForEachPayload([&](absl::string_view type, const absl::Cord& payload) { counted.SetPayload(type, payload); });
    return open.End(*context, counted);
  };
  while (reader->Read(&request)) {
    if (!request.has_scan()) {
      return refused(absl::InvalidArgumentError("after the first message, every message is a scan"));
    }
    absl::StatusOr<std::vector<v1::TrackFrame>> frames = Submit(**hosted, request.scan());
    if (!frames.ok()) return refused(frames.status());
    response->set_scans_accepted(response->scans_accepted() + 1);
  }
  return open.End(StreamEnd(*context, shutting_down_));
}

grpc::Status PerceptionServiceImpl::SubscribeTracks(grpc::ServerContext* context, const v1::SessionRef* request,
                                                    grpc::ServerWriter<v1::TrackFrame>* writer) {
  absl::StatusOr<std::shared_ptr<HostedSession>> hosted = FindNamed(*context, request->session_id());
  if (!hosted.ok()) return ToGrpc(hosted.status());
  FrameBroadcaster& broadcaster = (*hosted)->broadcaster();
  absl::StatusOr<std::shared_ptr<Subscription>> subscription = broadcaster.Subscribe();
  if (!subscription.ok()) return ToGrpc(subscription.status());
  OpenStream open(registry_, **hosted, "SubscribeTracks");
  // Initial metadata now tells the client that it is subscribed
  // (ClientReader::WaitForInitialMetadata, then the key below): from here
  // on it misses no frame.
  context->AddInitialMetadata(wire::kSubscribedKey, "1");
  writer->SendInitialMetadata();
  // Waits in short slices so that a client that left is noticed.
  while (!context->IsCancelled()) {
    std::optional<v1::TrackFrame> frame =
        (*subscription)->Next(std::chrono::steady_clock::now() + std::chrono::milliseconds(100));
    if (frame) {
      if (!writer->Write(*frame)) break;
      continue;
    }
    if ((*subscription)->closed()) return open.End(*context, (*subscription)->status());
  }
  broadcaster.Unsubscribe(*subscription);
  if (shutting_down_) return open.End(grpc::Status(grpc::StatusCode::UNAVAILABLE, kShuttingDown));
  return open.End(grpc::Status(grpc::StatusCode::CANCELLED, "the subscriber left"));
}

grpc::Status PerceptionServiceImpl::GetSession(grpc::ServerContext* context, const v1::SessionRef* request,
                                               v1::SessionInfo* response) {
  absl::StatusOr<std::shared_ptr<HostedSession>> hosted = FindNamed(*context, request->session_id());
  if (!hosted.ok()) return ToGrpc(hosted.status());
  response->set_session_id((*hosted)->id());
  *response->mutable_config() = (*hosted)->config();
  *response->mutable_stats() = (*hosted)->Stats();
  return grpc::Status::OK;
}

grpc::Status PerceptionServiceImpl::ListSessions(grpc::ServerContext*, const v1::ListSessionsRequest*,
                                                 v1::ListSessionsResponse* response) {
  for (const std::shared_ptr<HostedSession>& hosted : registry_.List()) {
    v1::SessionInfo* info = response->add_sessions();
    info->set_session_id(hosted->id());
    *info->mutable_config() = hosted->config();
  }
  return grpc::Status::OK;
}

grpc::Status PerceptionServiceImpl::GetStats(grpc::ServerContext* context, const v1::SessionRef* request,
                                             v1::SessionStatsMessage* response) {
  absl::StatusOr<std::shared_ptr<HostedSession>> hosted = FindNamed(*context, request->session_id());
  if (!hosted.ok()) return ToGrpc(hosted.status());
  *response = (*hosted)->Stats();
  return grpc::Status::OK;
}

grpc::Status PerceptionServiceImpl::Process(grpc::ServerContext* context,
                                            grpc::ServerReaderWriter<v1::TrackFrame, v1::ProcessRequest>* stream) {
  v1::ProcessRequest request;
  if (!stream->Read(&request)) return grpc::Status::OK;  // an empty stream
  absl::StatusOr<std::shared_ptr<HostedSession>> hosted = OpenProducer(*context, request);
  if (!hosted.ok()) return ToGrpc(hosted.status());
  OpenStream open(registry_, **hosted, "Process");
  const auto write_all = [&](const std::vector<v1::TrackFrame>& frames) {
    for (const v1::TrackFrame& frame : frames) {
      if (!stream->Write(frame)) return false;
    }
    return true;
  };
  const grpc::Status client_left(grpc::StatusCode::CANCELLED, "the client left");
  while (stream->Read(&request)) {
    if (!request.has_scan()) {
      return open.End(
          grpc::Status(grpc::StatusCode::INVALID_ARGUMENT, "after the first message, every message is a scan"));
    }
    absl::StatusOr<std::vector<v1::TrackFrame>> frames = Submit(**hosted, request.scan());
    if (!frames.ok()) return open.End(*context, frames.status());
    if (!write_all(*frames)) return open.End(client_left);
  }
  const grpc::Status end = StreamEnd(*context, shutting_down_);
  // A half-close is the end of the client's scans: what the session still
  // holds for re-ordering is processed now and comes back on this stream.
  if (end.ok() && !write_all((*hosted)->Flush())) return open.End(client_left);
  return open.End(end);
}

}  // namespace uavtrack::server
