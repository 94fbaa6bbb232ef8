// uavtrack_health_check: asks a server's standard gRPC health service
// (grpc.health.v1.Health/Check) whether it serves, prints the answer and
// exits 0 for SERVING, 1 for anything else. What a container's HEALTHCHECK,
// a compose healthcheck or an operator runs; Kubernetes probes speak the
// same protocol natively.
#include <cstdio>
#include <memory>
#include <string>

#include "absl/flags/flag.h"
#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "absl/time/time.h"
#include "lib/cli/command_line.h"
#include "lib/client/health.h"
#include "lib/client/service_client.h"

ABSL_FLAG(std::string, address, "127.0.0.1:50051", "host:port of the server to check.");
ABSL_FLAG(std::string, service, "",
          "Service to ask about: empty for the server as a whole, or uavtrack.v1.PerceptionService.");
ABSL_FLAG(std::string, tls_ca, "", "PEM CA certificate that signed the server's: turns TLS on.");
ABSL_FLAG(std::string, tls_cert, "", "PEM client certificate, for a server that asks for mutual TLS (with --tls_key).");
ABSL_FLAG(std::string, tls_key, "", "PEM private key of --tls_cert.");
ABSL_FLAG(std::string, tls_server_name, "",
          "Name the server's certificate carries, when it is not --address's host (e.g. 127.0.0.1 in a container).");
ABSL_FLAG(absl::Duration, timeout, absl::Seconds(5), "Give up after this long (e.g. 500ms, 5s).");

namespace {

constexpr char kUsage[] =
    "uavtrack_health_check [--address 127.0.0.1:50051] [--service NAME] [--timeout 5s]\n"
    "                      [--tls_ca ca.pem [--tls_cert client.pem --tls_key client.key] [--tls_server_name NAME]]\n\n"
    "Calls grpc.health.v1.Health/Check on a uavtrack_server and prints the serving status (SERVING,\n"
    "NOT_SERVING, ...). Exit status 0 when SERVING, 1 otherwise: the server is shutting down, does not\n"
    "know the service, cannot be reached within --timeout, or a flag is wrong (the error on stderr).";

}  // namespace

int main(int argc, char** argv) {
  uavtrack::cli::ParseCommandLine(argc, argv, kUsage);
  uavtrack::client::ConnectionOptions connection;
  connection.address = absl::GetFlag(FLAGS_address);
  connection.tls_ca = absl::GetFlag(FLAGS_tls_ca);
  connection.tls_cert = absl::GetFlag(FLAGS_tls_cert);
  connection.tls_key = absl::GetFlag(FLAGS_tls_key);
  connection.tls_server_name = absl::GetFlag(FLAGS_tls_server_name);
  const absl::Duration timeout = absl::GetFlag(FLAGS_timeout);
  if (timeout <= absl::ZeroDuration()) {
    return uavtrack::cli::ReportError(absl::InvalidArgumentError("--timeout must be positive"));
  }
  absl::StatusOr<std::shared_ptr<grpc::Channel>> channel = uavtrack::client::OpenChannel(connection);
  if (!channel.ok()) return uavtrack::cli::ReportError(channel.status());

  const std::string service = absl::GetFlag(FLAGS_service);
  absl::StatusOr<uavtrack::client::HealthStatus> status =
      uavtrack::client::HealthCheck(*channel, service, timeout);
  if (!status.ok()) {
    // The canonical code says why (UNAVAILABLE: nothing listens; NOT_FOUND:
    // unknown service), so it leads the message.
    return uavtrack::cli::ReportError(absl::Status(
        status.status().code(),
        absl::StrCat(connection.address, " service \"", service,
                     "\": ", absl::StatusCodeToString(status.status().code()), ": ", status.status().message())));
  }
  std::printf("%s\n", uavtrack::client::HealthStatusName(*status).c_str());
  return *status == uavtrack::client::health::HealthCheckResponse::SERVING ? 0 : 1;
}
