// What a perception server is configured with: where it listens, its
// limits, its TLS files and where its event log goes. Every field has a
// default a user on loopback can keep; uavtrack_server sets each from a flag
// of the same name.
#ifndef UAVTRACK_SERVER_SERVER_OPTIONS_H_
#define UAVTRACK_SERVER_SERVER_OPTIONS_H_

#include <functional>
#include <string>

#include "absl/status/status.h"
#include "absl/strings/string_view.h"
#include "absl/time/time.h"

namespace uavtrack::server {

// PEM files. TLS is on when both certificate_chain and private_key are
// set; mutual TLS when client_ca is set too: every client must then present
// a certificate signed by it.
struct TlsFiles {
  std::string certificate_chain;
  std::string private_key;
  std::string client_ca;

  bool enabled() const { return !certificate_chain.empty() || !private_key.empty(); }
};

// One line per session event (created, closed, expired, a stream attached
// or left, a scan refused). Called from RPC threads, one call at a time.
using EventLog = std::function<void(absl::string_view line)>;

// Lines on stderr, each prefixed with the UTC time.
EventLog StderrEventLog();

struct ServerOptions {
  // host:port; port 0 picks a free one (PerceptionServer::port()).
  std::string address = "127.0.0.1:50051";
  // host:port that clients dial to reach this server, when several replicas
  // serve one service: session ids carry it (server/session_id.h), and a
  // replica sends a client holding another's session there. Empty: the
  // listening address with the bound port, which is right for one server
  // but not behind a wildcard host (0.0.0.0) or a load balancer.
  std::string advertise_address;
  int max_sessions = 64;
  int max_subscribers_per_session = 16;
  // More points in one scan is RESOURCE_EXHAUSTED; a detector's own
  // max_points may refuse fewer.
  int max_points_per_scan = 200'000;
  // Sensor ids per session (each gets its own detector and static-scene
  // model); a scan from one more is RESOURCE_EXHAUSTED.
  int max_sensors_per_session = 16;
  // Largest request the server reads: 200,000 points with intensities and
  // time offsets are 4 MB, so 8 MB leaves room. Past it the call fails with
  // RESOURCE_EXHAUSTED (gRPC's own check).
  int max_message_bytes = 8 << 20;
  // A session without scans, calls or open streams for this long is closed.
  // absl::InfiniteDuration() keeps sessions until they are closed.
  absl::Duration idle_timeout = absl::Minutes(10);
  // On shutdown, how long open producer streams may still run before they
  // are cancelled. gRPC also waits, up to this long, for clients to drop
  // their connections.
  absl::Duration shutdown_grace = absl::Seconds(5);
  TlsFiles tls;
  // Where every session's state is kept (server/session_store.h), so that
  // a restarted server serves the same sessions; empty: nowhere, a restart
  // loses them. A session writes its checkpoint after
  // checkpoint_every_scans scans or the first scan checkpoint_interval after
  // the previous one, and at shutdown.
  std::string state_dir;
  int checkpoint_every_scans = 50;
  absl::Duration checkpoint_interval = absl::Seconds(10);
  // host:port of the Prometheus endpoint, GET /metrics over plain HTTP
  // (server/metrics_endpoint.h); port 0 picks a free one. Empty: none (the
  // metrics are still counted, PerceptionServer::metrics()).
  std::string metrics_address;
  // Threads that process scans (detector and tracker passes), shared by
  // every stream first come, first served (server/worker_pool.h); 0: one
  // per hardware thread. More than the cores only time-slices the passes:
  // each scan's latency grows with the number of passes sharing a core.
  int worker_threads = 0;
  EventLog log = StderrEventLog();
};

// InvalidArgument naming the field for a limit below 1, a non-positive
// duration, half a TLS pair or an advertise_address that is not host:port.
absl::Status ValidateServerOptions(const ServerOptions& options);

// The environment variable a replica's advertised address may come from:
// in a Kubernetes StatefulSet the pod's name is known from its environment,
// not when its command line is written.
inline constexpr char kAdvertiseAddressEnv[] = "UAVTRACK_ADVERTISE_ADDRESS";

// The advertise address a server is given: the flag when it is set, else
// the environment variable's value (`environment`, null when unset), else
// empty (the bound address).
std::string AdvertiseAddressFrom(absl::string_view flag, const char* environment);

}  // namespace uavtrack::server

#endif  // UAVTRACK_SERVER_SERVER_OPTIONS_H_
