#include "server/perception_service_impl.h"

#include <chrono>
#include <string>
#include <vector>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "lib/wire/frame_codec.h"
#include "lib/wire/scan_codec.h"
#include "server/session_id.h"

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

// Call with the session's mutex held.
v1::SessionStatsMessage StatsOf(const HostedSession& hosted) {
  const session::SessionStats& s = hosted.session->stats();
  v1::SessionStatsMessage out;
  out.set_scans(s.scans);
  out.set_points(s.points);
  out.set_detections(s.detections);
  out.set_frames(s.frames);
  out.set_rejected_scans(s.rejected_scans + hosted.scans_refused_by_server);
  out.set_detections_not_tracked(s.detections_not_tracked);
  out.set_late_scans(s.late_scans);
  out.set_sensors(s.sensors);
  out.set_live_tracks(hosted.live_tracks);
  out.set_subscribers(static_cast<int>(hosted.broadcaster.subscribers()));
  out.set_frames_dropped_for_subscribers(hosted.broadcaster.frames_dropped());
  out.set_processing_us_p50(hosted.processing_us.Quantile(0.5));
  out.set_processing_us_p99(hosted.processing_us.Quantile(0.99));
  return out;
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
    const int open = ++hosted_.open_streams;
    registry_.Log(hosted_, absl::StrCat(kind_, " stream opened (", open, " open)"));
  }
  OpenStream(const OpenStream&) = delete;
  OpenStream& operator=(const OpenStream&) = delete;
  ~OpenStream() {
    hosted_.Touch();
    --hosted_.open_streams;
  }

  // Logs how the stream ends, and returns that status.
  grpc::Status End(const grpc::Status& status) {
    registry_.Log(hosted_, absl::StrCat(kind_, " stream ended: ", Describe(status)));
    return status;
  }

 private:
  SessionRegistry& registry_;
  HostedSession& hosted_;
  const std::string kind_;
};

// How a producer stream ended when its reads ran out: the client closed
// its side, or it left (or its message was over the size limit).
grpc::Status StreamEnd(grpc::ServerContext& context) {
  if (context.IsCancelled()) return grpc::Status(grpc::StatusCode::CANCELLED, "the client left");
  return grpc::Status::OK;
}

// A refusal of a call naming session `id`, with the owner as trailing
// metadata when another replica owns it (the only FailedPrecondition of
// SessionRegistry::Find and Close).
void NameOwner(grpc::ServerContext& context, const std::string& id, const absl::Status& status) {
  if (absl::IsFailedPrecondition(status)) context.AddTrailingMetadata(kOwnerKey, OwnerOfSessionId(id));
}

constexpr char kShuttingDown[] = "the server is shutting down; every scan before this message was processed";

}  // namespace

grpc::Status ToGrpc(const absl::Status& status) {
  if (status.ok()) return grpc::Status::OK;
  return grpc::Status(static_cast<grpc::StatusCode>(status.code()), std::string(status.message()));
}

PerceptionServiceImpl::PerceptionServiceImpl(const ServerOptions& options)
    : registry_(RegistryLimits{options.max_sessions, options.max_subscribers_per_session, options.max_points_per_scan},
                options.log) {}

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
  response->set_session_id((*hosted)->id);
  response->set_access_token((*hosted)->token);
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
  absl::StatusOr<wire::DecodedScan> decoded = wire::DecodeScan(scan);
  absl::StatusOr<std::vector<v1::TrackFrame>> out = SubmitDecoded(hosted, std::move(decoded));
  // Logged outside the session's mutex: a slow log must not stall it.
  if (!out.ok() && !absl::IsCancelled(out.status())) {
    registry_.Log(hosted, absl::StrCat("scan refused: ", out.status().ToString()));
  }
  return out;
}

absl::StatusOr<std::vector<v1::TrackFrame>> PerceptionServiceImpl::SubmitDecoded(
    HostedSession& hosted, absl::StatusOr<wire::DecodedScan> decoded) {
  std::lock_guard<std::mutex> lock(hosted.mutex);
  hosted.Touch();
  if (!hosted.ended.ok()) return hosted.ended;
  if (shutting_down_) {
    ++hosted.scans_refused_by_server;
    return absl::UnavailableError(kShuttingDown);
  }
  if (!decoded.ok()) {
    ++hosted.scans_refused_by_server;
    return decoded.status();
  }
  const auto start = std::chrono::steady_clock::now();
  absl::StatusOr<std::vector<session::Frame>> frames = hosted.session->Submit(std::move(decoded->scan), decoded->pose);
  if (!frames.ok()) return frames.status();
  hosted.processing_us.Add(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count());
  std::vector<v1::TrackFrame> out = hosted.PublishLocked(*frames);  // in order: under the session's mutex
  // A shutdown that began while this scan was processed has flushed the
  // session already, or will; this scan may have been held after it.
  if (shutting_down_) hosted.FlushLocked();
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
    return open.End(grpc::Status(static_cast<grpc::StatusCode>(why.code()),
                                 absl::StrCat(why.message(), " (", response->scans_accepted(),
                                              " scans of this stream were accepted before it)")));
  };
  while (reader->Read(&request)) {
    if (!request.has_scan()) {
      return refused(absl::InvalidArgumentError("after the first message, every message is a scan"));
    }
    absl::StatusOr<std::vector<v1::TrackFrame>> frames = Submit(**hosted, request.scan());
    if (!frames.ok()) return refused(frames.status());
    response->set_scans_accepted(response->scans_accepted() + 1);
  }
  return open.End(StreamEnd(*context));
}

grpc::Status PerceptionServiceImpl::SubscribeTracks(grpc::ServerContext* context, const v1::SessionRef* request,
                                                    grpc::ServerWriter<v1::TrackFrame>* writer) {
  absl::StatusOr<std::shared_ptr<HostedSession>> hosted = FindNamed(*context, request->session_id());
  if (!hosted.ok()) return ToGrpc(hosted.status());
  FrameBroadcaster& broadcaster = (*hosted)->broadcaster;
  absl::StatusOr<std::shared_ptr<Subscription>> subscription = broadcaster.Subscribe();
  if (!subscription.ok()) return ToGrpc(subscription.status());
  OpenStream open(registry_, **hosted, "SubscribeTracks");
  // Initial metadata now tells the client that it is subscribed
  // (ClientReader::WaitForInitialMetadata, then the key below): from here
  // on it misses no frame.
  context->AddInitialMetadata(kSubscribedKey, "1");
  writer->SendInitialMetadata();
  // Waits in short slices so that a client that left is noticed.
  while (!context->IsCancelled()) {
    std::optional<v1::TrackFrame> frame =
        (*subscription)->Next(std::chrono::steady_clock::now() + std::chrono::milliseconds(100));
    if (frame) {
      if (!writer->Write(*frame)) break;
      continue;
    }
    if ((*subscription)->closed()) return open.End(ToGrpc((*subscription)->status()));
  }
  broadcaster.Unsubscribe(*subscription);
  return open.End(grpc::Status(grpc::StatusCode::CANCELLED, "the subscriber left"));
}

grpc::Status PerceptionServiceImpl::GetSession(grpc::ServerContext* context, const v1::SessionRef* request,
                                               v1::SessionInfo* response) {
  absl::StatusOr<std::shared_ptr<HostedSession>> hosted = FindNamed(*context, request->session_id());
  if (!hosted.ok()) return ToGrpc(hosted.status());
  response->set_session_id((*hosted)->id);
  *response->mutable_config() = (*hosted)->config;
  std::lock_guard<std::mutex> lock((*hosted)->mutex);
  *response->mutable_stats() = StatsOf(**hosted);
  return grpc::Status::OK;
}

grpc::Status PerceptionServiceImpl::ListSessions(grpc::ServerContext*, const v1::ListSessionsRequest*,
                                                 v1::ListSessionsResponse* response) {
  for (const std::shared_ptr<HostedSession>& hosted : registry_.List()) {
    v1::SessionInfo* info = response->add_sessions();
    info->set_session_id(hosted->id);
    *info->mutable_config() = hosted->config;
  }
  return grpc::Status::OK;
}

grpc::Status PerceptionServiceImpl::GetStats(grpc::ServerContext* context, const v1::SessionRef* request,
                                             v1::SessionStatsMessage* response) {
  absl::StatusOr<std::shared_ptr<HostedSession>> hosted = FindNamed(*context, request->session_id());
  if (!hosted.ok()) return ToGrpc(hosted.status());
  std::lock_guard<std::mutex> lock((*hosted)->mutex);
  *response = StatsOf(**hosted);
  return grpc::Status::OK;
}

grpc::Status PerceptionServiceImpl::Process(grpc::ServerContext* context,
                                            grpc::ServerReaderWriter<v1::TrackFrame, v1::ProcessRequest>* stream) {
  v1::ProcessRequest request;
  if (!stream->Read(&request)) return grpc::Status::OK;  // an empty stream
  absl::StatusOr<std::shared_ptr<HostedSession>> hosted = OpenProducer(*context, request);
  if (!hosted.ok()) return ToGrpc(hosted.status());
  OpenStream open(registry_, **hosted, "Process");
  while (stream->Read(&request)) {
    if (!request.has_scan()) {
      return open.End(
          grpc::Status(grpc::StatusCode::INVALID_ARGUMENT, "after the first message, every message is a scan"));
    }
    absl::StatusOr<std::vector<v1::TrackFrame>> frames = Submit(**hosted, request.scan());
    if (!frames.ok()) return open.End(ToGrpc(frames.status()));
    for (const v1::TrackFrame& frame : *frames) {
      if (!stream->Write(frame)) return open.End(grpc::Status(grpc::StatusCode::CANCELLED, "the client left"));
    }
  }
  return open.End(StreamEnd(*context));
}

}  // namespace uavtrack::server
