// What every client program of the service shares: a channel to the server
// (plain on loopback, TLS or mutual TLS across a network), the session
// ticket (id and access token) passed between the programs that feed and
// read one session, and the translation of gRPC statuses into absl ones.
#ifndef UAVTRACK_CLIENT_SERVICE_CLIENT_H_
#define UAVTRACK_CLIENT_SERVICE_CLIENT_H_

#include <memory>
#include <string>

#include <grpcpp/grpcpp.h>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "uavtrack/v1/perception_service.grpc.pb.h"

namespace uavtrack::client {

struct ConnectionOptions {
  std::string address = "127.0.0.1:50051";  // host:port of uavtrack_server
  // PEM files. tls_ca set: TLS, trusting that CA for the server's
  // certificate. tls_cert and tls_key as well: mutual TLS.
  std::string tls_ca;
  std::string tls_cert;
  std::string tls_key;
  // The name the server's certificate must carry, when it is not the host
  // of `address` (e.g. dialling an IP address).
  std::string tls_server_name;
};

// InvalidArgument for half a client key pair or client files without
// tls_ca; NotFound for a file that cannot be read. Connects lazily.
absl::StatusOr<std::shared_ptr<grpc::Channel>> OpenChannel(const ConnectionOptions& options);

// Who may use a session: what CreateSession returned.
struct SessionTicket {
  std::string session_id;
  std::string access_token;
  // host:port of the server replica that owns the session, to which every
  // call naming it goes; empty when unknown (a ticket file of two fields).
  // The initializer keeps {id, token} free of missing-field warnings.
  std::string owner_address = {};
};

// The ticket file: one line "<session_id> <access_token>[ <owner_address>]\n",
// readable by its owner only (0600): it is the key to the session's
// tracks. Files of two fields (no owner) are read as well.
absl::Status WriteTicket(const std::string& path, const SessionTicket& ticket);
absl::StatusOr<SessionTicket> ReadTicket(const std::string& path);

// Adds the session's token to a call ("authorization: Bearer <token>").
void Authorize(grpc::ClientContext& context, const SessionTicket& ticket);

// A new session with `config`.
absl::StatusOr<SessionTicket> CreateSession(v1::PerceptionService::Stub& stub, const v1::SessionConfig& config);
absl::Status CloseSession(v1::PerceptionService::Stub& stub, const SessionTicket& ticket);

// The replica to connect to when a finished call failed because another
// replica owns its session (FAILED_PRECONDITION with wire::kOwnerKey);
// empty for any other outcome. Redial there with the same ticket.
std::string OwnerOf(const grpc::Status& status, const grpc::ClientContext& context);

// Why a finished stream's session ended, when that is why the stream
// ended (CANCELLED with wire::kSessionEndedKey): wire::kSessionClosed or
// kSessionExpired. Empty for any other outcome: a CANCELLED call without it
// was cut by gRPC, and its session may still be there.
std::string SessionEndedReason(const grpc::Status& status, const grpc::ClientContext& context);

// grpc::Status -> absl::Status (the same canonical codes), the message
// prefixed with what was being done: "CreateSession at 127.0.0.1:50051: ...".
absl::Status FromGrpc(const grpc::Status& status, const std::string& what);

}  // namespace uavtrack::client

#endif  // UAVTRACK_CLIENT_SERVICE_CLIENT_H_
