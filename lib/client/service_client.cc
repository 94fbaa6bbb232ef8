#include "lib/client/service_client.h"

#include <sys/stat.h>

#include <fstream>
#include <sstream>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "absl/strings/strip.h"
#include "lib/wire/service_metadata.h"

namespace uavtrack::client {
namespace {

absl::StatusOr<std::string> ReadFile(const std::string& path, const char* what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return absl::NotFoundError(absl::StrCat(what, ": cannot read \"", path, "\""));
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace

absl::StatusOr<std::shared_ptr<grpc::Channel>> OpenChannel(const ConnectionOptions& options) {
  if (options.address.empty()) return absl::InvalidArgumentError("server address: empty");
  if (options.tls_cert.empty() != options.tls_key.empty()) {
    return absl::InvalidArgumentError("tls_cert and tls_key go together (mutual TLS)");
  }
  grpc::ChannelArguments arguments;
  // Matches the server's keepalive policy (a ping at most every 10 s).
  arguments.SetInt(GRPC_ARG_KEEPALIVE_TIME_MS, 20'000);
  arguments.SetInt(GRPC_ARG_KEEPALIVE_TIMEOUT_MS, 10'000);
  if (options.tls_ca.empty()) {
    if (!options.tls_cert.empty()) return absl::InvalidArgumentError("tls_cert and tls_key need tls_ca");
    return grpc::CreateCustomChannel(options.address, grpc::InsecureChannelCredentials(), arguments);
  }
  grpc::SslCredentialsOptions ssl;
  absl::StatusOr<std::string> ca = ReadFile(options.tls_ca, "tls_ca");
  if (!ca.ok()) return ca.status();
  ssl.pem_root_certs = *ca;
  if (!options.tls_cert.empty()) {
    absl::StatusOr<std::string> cert = ReadFile(options.tls_cert, "tls_cert");
    if (!cert.ok()) return cert.status();
    absl::StatusOr<std::string> key = ReadFile(options.tls_key, "tls_key");
    if (!key.ok()) return key.status();
    ssl.pem_cert_chain = *cert;
    ssl.pem_private_key = *key;
  }
  if (!options.tls_server_name.empty()) arguments.SetSslTargetNameOverride(options.tls_server_name);
  return grpc::CreateCustomChannel(options.address, grpc::SslCredentials(ssl), arguments);
}

absl::Status WriteTicket(const std::string& path, const SessionTicket& ticket) {
  {
    std::ofstream out(path, std::ios::trunc);
    if (!out) return absl::PermissionDeniedError(absl::StrCat("ticket: cannot write \"", path, "\""));
    out << ticket.session_id << " " << ticket.access_token;
    // Without an owner the file stays the two-field format older readers take.
    if (!ticket.owner_address.empty()) out << " " << ticket.owner_address;
    out << "\n";
    if (!out) return absl::DataLossError(absl::StrCat("ticket: writing \"", path, "\" failed"));
  }
  if (chmod(path.c_str(), S_IRUSR | S_IWUSR) != 0) {
    return absl::PermissionDeniedError(absl::StrCat("ticket: cannot make \"", path, "\" private"));
  }
  return absl::OkStatus();
}

absl::StatusOr<SessionTicket> ReadTicket(const std::string& path) {
  absl::StatusOr<std::string> text = ReadFile(path, "ticket");
  if (!text.ok()) return text.status();
  const std::vector<std::string> fields =
      absl::StrSplit(absl::StripAsciiWhitespace(*text), ' ', absl::SkipEmpty());
  if (fields.size() != 2 && fields.size() != 3) {
    return absl::InvalidArgumentError(absl::StrCat(
        "ticket \"", path, "\": expected one line \"<session_id> <access_token> [<owner_address>]\""));
  }
  return SessionTicket{fields[0], fields[1], fields.size() == 3 ? fields[2] : ""};
}

void Authorize(grpc::ClientContext& context, const SessionTicket& ticket) {
  context.AddMetadata(wire::kAuthorizationKey, wire::kBearerPrefix + ticket.access_token);
}

absl::StatusOr<SessionTicket> CreateSession(v1::PerceptionService::Stub& stub, const v1::SessionConfig& config) {
  grpc::ClientContext context;
  v1::CreateSessionRequest request;
  *request.mutable_config() = config;
  v1::CreateSessionResponse response;
  const grpc::Status status = stub.CreateSession(&context, request, &response);
  if (!status.ok()) return FromGrpc(status, "CreateSession");
  return SessionTicket{response.session_id(), response.access_token(), response.owner_address()};
}

absl::Status CloseSession(v1::PerceptionService::Stub& stub, const SessionTicket& ticket) {
  grpc::ClientContext context;
  Authorize(context, ticket);
  v1::SessionRef ref;
  ref.set_session_id(ticket.session_id);
  v1::CloseSessionResponse response;
  return FromGrpc(stub.CloseSession(&context, ref, &response), "CloseSession");
}

std::string OwnerOf(const grpc::Status& status, const grpc::ClientContext& context) {
  if (status.error_code() != grpc::StatusCode::FAILED_PRECONDITION) return "";
  const auto& trailing = context.GetServerTrailingMetadata();
  const auto it = trailing.find(wire::kOwnerKey);
  if (it == trailing.end()) return "";
  return std::string(it->second.data(), it->second.size());
}

std::string SessionEndedReason(const grpc::Status& status, const grpc::ClientContext& context) {
  if (status.error_code() != grpc::StatusCode::CANCELLED) return "";
  const auto& trailing = context.GetServerTrailingMetadata();
  const auto it = trailing.find(wire::kSessionEndedKey);
  if (it == trailing.end()) return "";
  return std::string(it->second.data(), it->second.size());
}

absl::Status FromGrpc(const grpc::Status& status, const std::string& what) {
  if (status.ok()) return absl::OkStatus();
  return absl::Status(static_cast<absl::StatusCode>(status.error_code()),
                      absl::StrCat(what, ": ", status.error_message()));
}

}  // namespace uavtrack::client
