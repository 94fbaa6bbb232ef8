// uavtrack_server: the perception service (proto/uavtrack/v1/
// perception_service.proto) with health and reflection, until SIGINT or
// SIGTERM, then a graceful shutdown and exit 0.
#include <pthread.h>

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>

#include "absl/flags/flag.h"
#include "absl/synchronization/mutex.h"
#include "absl/time/time.h"
#include "lib/cli/command_line.h"
#include "server/perception_server.h"

namespace {
const uavtrack::server::ServerOptions kDefaults;
}  // namespace

ABSL_FLAG(std::string, address, kDefaults.address,
          "host:port to listen on; port 0 picks a free one (printed). Without TLS, keep it on loopback or a "
          "trusted network.");
ABSL_FLAG(std::string, advertise_address, "",
          "host:port clients dial to reach this replica when several serve one service; session ids carry it. "
          "Empty: $UAVTRACK_ADVERTISE_ADDRESS, else --address with the bound port.");
ABSL_FLAG(int, max_sessions, kDefaults.max_sessions, "Sessions at once; more is RESOURCE_EXHAUSTED.");
ABSL_FLAG(int, max_subscribers_per_session, kDefaults.max_subscribers_per_session,
          "SubscribeTracks streams per session at once; more is RESOURCE_EXHAUSTED.");
ABSL_FLAG(int, max_points_per_scan, kDefaults.max_points_per_scan,
          "Points in one scan; more is RESOURCE_EXHAUSTED (the detector's max_points may be lower).");
ABSL_FLAG(int, max_sensors_per_session, kDefaults.max_sensors_per_session,
          "Sensor ids (one detector each) per session; a scan from one more is RESOURCE_EXHAUSTED.");
ABSL_FLAG(int, max_message_bytes, kDefaults.max_message_bytes,
          "Largest request read, bytes; larger is RESOURCE_EXHAUSTED. A 20,000-point scan is 240 kB of xyz.");
ABSL_FLAG(absl::Duration, idle_timeout, kDefaults.idle_timeout,
          "A session without scans, calls or open streams this long is closed (e.g. 30s, 10m; inf: never).");
ABSL_FLAG(absl::Duration, shutdown_grace, kDefaults.shutdown_grace,
          "On SIGINT/SIGTERM, how long open producer streams may run before they are cancelled.");
ABSL_FLAG(std::string, metrics_address, "",
          "host:port to serve Prometheus metrics on (GET /metrics, plain HTTP); port 0 picks a free one (printed). "
          "Empty: none. Keep it on loopback or a trusted network.");
ABSL_FLAG(int, worker_threads, kDefaults.worker_threads,
          "Threads that process scans, shared by every stream first come, first served; 0: one per hardware "
          "thread (in a container limited to fewer CPUs, set it to that limit).");
ABSL_FLAG(std::string, state_dir, "",
          "Directory to keep every session's state in (one file each, replaced atomically): a server restarted on it "
          "serves the same sessions, ids and tokens. Empty: a restart loses every session.");
ABSL_FLAG(int, checkpoint_every_scans, kDefaults.checkpoint_every_scans,
          "With --state_dir: a session's state is written after this many scans (or --checkpoint_interval).");
ABSL_FLAG(absl::Duration, checkpoint_interval, kDefaults.checkpoint_interval,
          "With --state_dir: a session's state is written at its first scan this long after the previous write "
          "(or after --checkpoint_every_scans scans), e.g. 10s.");
ABSL_FLAG(std::string, tls_cert, "", "PEM certificate chain of the server; with --tls_key turns TLS on.");
ABSL_FLAG(std::string, tls_key, "", "PEM private key of the server.");
ABSL_FLAG(std::string, tls_client_ca, "",
          "PEM CA certificates; when set, clients must present a certificate signed by one (mutual TLS).");

namespace {

constexpr char kUsage[] =
    "uavtrack_server [--address 127.0.0.1:50051] [--advertise_address HOST:PORT] [--max_sessions 64]\n"
    "                [--idle_timeout 10m] [--state_dir DIR [--checkpoint_every_scans 50] [--checkpoint_interval 10s]]\n"
    "                [--metrics_address 127.0.0.1:9464] [--worker_threads 0]\n"
    "                [--tls_cert server.pem --tls_key server.key [--tls_client_ca ca.pem]] [--flagfile FILE]\n\n"
    "Serves the uavtrack perception service (proto/uavtrack/v1/perception_service.proto), the standard\n"
    "grpc.health.v1.Health service and server reflection. Prints \"listening on port N\" once it serves\n"
    "(then, with --metrics_address, \"metrics at http://HOST:PORT/metrics\"),\n"
    "logs one line per session event on stderr, and on SIGINT/SIGTERM shuts down gracefully and exits 0.\n"
    "Flags can be kept in a file, one --flag=value per line, read with --flagfile.";

}  // namespace

int main(int argc, char** argv) {
  uavtrack::cli::ParseCommandLine(argc, argv, kUsage);
  // Debian's abseil is built with absl::Mutex deadlock detection on: it
  // keeps one graph of every lock order taken, shared by all threads
  // (bench/README.md, the callback server: 0.7 % of a separate server's
  // CPU samples, and in one process with the load tool's client threads
  // 2.41 ms per scan instead of 1.74). The tests keep it on.
  absl::SetMutexDeadlockDetectionMode(absl::OnDeadlockCycle::kIgnore);
  uavtrack::server::ServerOptions options;
  options.address = absl::GetFlag(FLAGS_address);
  // The flag wins over the environment: a command line is the more
  // deliberate of the two.
  options.advertise_address = uavtrack::server::AdvertiseAddressFrom(
      absl::GetFlag(FLAGS_advertise_address), std::getenv(uavtrack::server::kAdvertiseAddressEnv));
  options.max_sessions = absl::GetFlag(FLAGS_max_sessions);
  options.max_subscribers_per_session = absl::GetFlag(FLAGS_max_subscribers_per_session);
  options.max_points_per_scan = absl::GetFlag(FLAGS_max_points_per_scan);
  options.max_sensors_per_session = absl::GetFlag(FLAGS_max_sensors_per_session);
  options.max_message_bytes = absl::GetFlag(FLAGS_max_message_bytes);
  options.idle_timeout = absl::GetFlag(FLAGS_idle_timeout);
  options.shutdown_grace = absl::GetFlag(FLAGS_shutdown_grace);
  options.state_dir = absl::GetFlag(FLAGS_state_dir);
  options.checkpoint_every_scans = absl::GetFlag(FLAGS_checkpoint_every_scans);
  options.checkpoint_interval = absl::GetFlag(FLAGS_checkpoint_interval);
  options.tls.certificate_chain = absl::GetFlag(FLAGS_tls_cert);
  options.tls.private_key = absl::GetFlag(FLAGS_tls_key);
  options.tls.client_ca = absl::GetFlag(FLAGS_tls_client_ca);
  options.metrics_address = absl::GetFlag(FLAGS_metrics_address);
  options.worker_threads = absl::GetFlag(FLAGS_worker_threads);

  // The signals are taken by sigwait below, never by a handler: every
  // thread the server starts inherits this mask.
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);

  absl::StatusOr<std::unique_ptr<uavtrack::server::PerceptionServer>> server =
      uavtrack::server::PerceptionServer::Start(options);
  if (!server.ok()) return uavtrack::cli::ReportError(server.status());
  std::printf("listening on port %d%s\n", (*server)->port(), options.tls.enabled() ? " (TLS)" : "");
  if (!(*server)->metrics_url().empty()) std::printf("metrics at %s\n", (*server)->metrics_url().c_str());
  std::fflush(stdout);

  int signal = 0;
  sigwait(&signals, &signal);
  (*server)->Log(signal == SIGINT ? "SIGINT: shutting down" : "SIGTERM: shutting down");
  (*server)->Shutdown();
  return 0;
}
