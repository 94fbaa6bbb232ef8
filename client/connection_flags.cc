#include "client/connection_flags.h"

#include <string>

#include "absl/flags/flag.h"
#include "absl/strings/match.h"

ABSL_FLAG(std::string, server, "127.0.0.1:50051", "host:port of uavtrack_server.");
ABSL_FLAG(std::string, tls_ca, "", "PEM CA certificate that signed the server's: turns TLS on.");
ABSL_FLAG(std::string, tls_cert, "", "PEM client certificate, for a server that asks for mutual TLS (with --tls_key).");
ABSL_FLAG(std::string, tls_key, "", "PEM private key of --tls_cert.");
ABSL_FLAG(std::string, tls_server_name, "",
          "Name the server's certificate carries, when it is not --server's host (e.g. dialling an IP).");

namespace uavtrack::client {

ConnectionOptions ConnectionFromFlags(const SessionTicket* ticket) {
  ConnectionOptions options;
  options.address = absl::GetFlag(FLAGS_server);
  // A server listening on all interfaces without --advertise_address names
  // itself 0.0.0.0 or [::], which is no address to dial: --server then.
  if (ticket != nullptr && !ticket->owner_address.empty() && !absl::StartsWith(ticket->owner_address, "0.0.0.0:") &&
      !absl::StartsWith(ticket->owner_address, "[::]:")) {
    options.address = ticket->owner_address;
  }
  options.tls_ca = absl::GetFlag(FLAGS_tls_ca);
  options.tls_cert = absl::GetFlag(FLAGS_tls_cert);
  options.tls_key = absl::GetFlag(FLAGS_tls_key);
  options.tls_server_name = absl::GetFlag(FLAGS_tls_server_name);
  return options;
}

}  // namespace uavtrack::client
