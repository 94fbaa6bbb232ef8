#include "server/service_core.h"

#include <cstring>
#include <utility>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "lib/wire/scan_codec.h"
#include "lib/wire/service_metadata.h"
#include "server/session_id.h"

namespace uavtrack::server {
namespace {

std::string TokenOf(const grpc::ServerContextBase& context) {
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

// A refusal of a call naming session `id`, with the owner as trailing
// metadata when another replica owns it (the only FailedPrecondition of
// SessionRegistry::Find and Close).
void NameOwner(grpc::ServerContextBase& context, const std::string& id, const absl::Status& status) {
  if (absl::IsFailedPrecondition(status)) context.AddTrailingMetadata(wire::kOwnerKey, OwnerOfSessionId(id));
}

}  // namespace

grpc::Status ToGrpc(const absl::Status& status) {
  if (status.ok()) return grpc::Status::OK;
  return grpc::Status(static_cast<grpc::StatusCode>(status.code()), std::string(status.message()));
}

ServiceCore::ServiceCore(const ServerOptions& options, ServiceMetrics* metrics)
    : metrics_(metrics),
      registry_(RegistryLimits{options.max_sessions, options.max_subscribers_per_session, options.max_points_per_scan,
                               options.max_sensors_per_session},
                options.log, metrics == nullptr ? nullptr : &metrics->session_counters()),
      workers_(WorkerThreadsFor(options.worker_threads)) {}

void ServiceCore::BeginShutdown() {
  shutting_down_ = true;
  registry_.BeginShutdown();
}

absl::StatusOr<std::shared_ptr<HostedSession>> ServiceCore::FindNamed(grpc::ServerContextBase& context,
                                                                      const std::string& id) {
  absl::StatusOr<std::shared_ptr<HostedSession>> hosted = registry_.Find(id, TokenOf(context));
  NameOwner(context, id, hosted.status());
  return hosted;
}

absl::StatusOr<std::shared_ptr<HostedSession>> ServiceCore::OpenProducer(grpc::ServerContextBase& context,
                                                                         const v1::ProcessRequest& first) {
  if (!first.has_session()) return absl::InvalidArgumentError("the first message must name the session");
  return FindNamed(context, first.session().session_id());
}

absl::StatusOr<std::vector<v1::TrackFrame>> ServiceCore::Submit(HostedSession& hosted, const v1::ScanMessage& scan) {
  absl::StatusOr<std::vector<v1::TrackFrame>> out = hosted.Submit(wire::DecodeScan(scan), shutting_down_);
  if (metrics_ != nullptr) metrics_->CountScan(out.status());
  // Logged outside the session's mutex: a slow log must not stall it.
  if (!out.ok() && SessionEndedReason(out.status()).empty()) {
    registry_.Log(hosted, absl::StrCat("scan refused: ", out.status().ToString()));
  }
  return out;
}

absl::Status ServiceCore::Close(grpc::ServerContextBase& context, const std::string& id) {
  const absl::Status closed = registry_.Close(id, TokenOf(context));
  NameOwner(context, id, closed);
  return closed;
}

OpenStream::OpenStream(SessionRegistry& registry, HostedSession& hosted, std::string kind)
    : registry_(registry), hosted_(hosted), kind_(std::move(kind)) {
  const int open = hosted_.StreamOpened();
  registry_.Log(hosted_, absl::StrCat(kind_, " stream opened (", open, " open)"));
}

grpc::Status OpenStream::End(const grpc::Status& status) {
  // Counted before it is logged: whoever reads the line sees the count.
  if (!ended_) hosted_.StreamClosed();
  ended_ = true;
  registry_.Log(hosted_, absl::StrCat(kind_, " stream ended: ", Describe(status)));
  return status;
}

grpc::Status CallStatus(grpc::ServerContextBase& context, const absl::Status& status) {
  if (const std::string reason = SessionEndedReason(status); !reason.empty()) {
    context.AddTrailingMetadata(wire::kSessionEndedKey, reason);
  }
  return ToGrpc(status);
}

grpc::Status OpenStream::End(grpc::ServerContextBase& context, const absl::Status& status) {
  return End(CallStatus(context, status));
}

grpc::Status StreamEnd(grpc::ServerContextBase& context, bool shutting_down) {
  if (!context.IsCancelled()) return grpc::Status::OK;
  if (shutting_down) return grpc::Status(grpc::StatusCode::UNAVAILABLE, kShuttingDown);
  return grpc::Status(grpc::StatusCode::CANCELLED, "the client left");
}

}  // namespace uavtrack::server
