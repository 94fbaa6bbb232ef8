#include "server/perception_server.h"

#include <algorithm>
#include <chrono>
#include <fstream>
#include <sstream>
#include <string>

#include <grpcpp/ext/proto_server_reflection_plugin.h>
#include <grpcpp/health_check_service_interface.h>

#include "absl/strings/str_cat.h"
#include "absl/time/clock.h"
#include "absl/time/time.h"
#include "server/session_id.h"

namespace uavtrack::server {
namespace {

absl::StatusOr<std::string> ReadPem(const std::string& path, const char* flag) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return absl::NotFoundError(absl::StrCat(flag, ": cannot read \"", path, "\""));
  std::ostringstream text;
  text << in.rdbuf();
  if (text.str().find("-----BEGIN ") == std::string::npos) {
    return absl::InvalidArgumentError(absl::StrCat(flag, ": \"", path, "\" is not a PEM file"));
  }
  return text.str();
}

absl::StatusOr<std::shared_ptr<grpc::ServerCredentials>> CredentialsFor(const TlsFiles& tls) {
  if (!tls.enabled()) return grpc::InsecureServerCredentials();
  grpc::SslServerCredentialsOptions ssl(tls.client_ca.empty()
                                            ? GRPC_SSL_DONT_REQUEST_CLIENT_CERTIFICATE
                                            : GRPC_SSL_REQUEST_AND_REQUIRE_CLIENT_CERTIFICATE_AND_VERIFY);
  absl::StatusOr<std::string> chain = ReadPem(tls.certificate_chain, "tls_cert");
  if (!chain.ok()) return chain.status();
  absl::StatusOr<std::string> key = ReadPem(tls.private_key, "tls_key");
  if (!key.ok()) return key.status();
  ssl.pem_key_cert_pairs.push_back({*key, *chain});
  if (!tls.client_ca.empty()) {
    absl::StatusOr<std::string> ca = ReadPem(tls.client_ca, "tls_client_ca");
    if (!ca.ok()) return ca.status();
    ssl.pem_root_certs = *ca;
  }
  return grpc::SslServerCredentials(ssl);
}

}  // namespace

PerceptionServer::PerceptionServer(const ServerOptions& options, std::unique_ptr<ServiceMetrics> metrics)
    : options_(options),
      metrics_(std::move(metrics)),
      service_(std::make_unique<PerceptionServiceImpl>(options, metrics_.get())) {}

absl::Status PerceptionServer::ServeMetrics() {
  if (absl::Status watched = metrics_->WatchSessions(service_->registry()); !watched.ok()) return watched;
  if (options_.metrics_address.empty()) return absl::OkStatus();
  absl::StatusOr<std::unique_ptr<MetricsEndpoint>> endpoint =
      MetricsEndpoint::Start(options_.metrics_address, [metrics = metrics_.get()] { return metrics->Render(); });
  if (!endpoint.ok()) return endpoint.status();
  metrics_endpoint_ = *std::move(endpoint);
  metrics_port_ = metrics_endpoint_->port();
  metrics_url_ = metrics_endpoint_->url();
  return absl::OkStatus();
}

absl::StatusOr<std::unique_ptr<PerceptionServer>> PerceptionServer::Start(const ServerOptions& options) {
  if (absl::Status valid = ValidateServerOptions(options); !valid.ok()) return valid;
  absl::StatusOr<std::shared_ptr<grpc::ServerCredentials>> credentials = CredentialsFor(options.tls);
  if (!credentials.ok()) return credentials.status();

  absl::StatusOr<std::unique_ptr<ServiceMetrics>> metrics = ServiceMetrics::Create();
  if (!metrics.ok()) return metrics.status();
  std::unique_ptr<PerceptionServer> server(new PerceptionServer(options, *std::move(metrics)));
  // Before the port opens: a client reconnecting after a restart finds its
  // session at once, and a state directory that cannot be read stops the
  // server before anything listens.
  if (absl::Status kept = server->KeepSessions(); !kept.ok()) return kept;
  // Before the gRPC port: a bad --metrics_address is refused before
  // anything listens there.
  if (absl::Status serving = server->ServeMetrics(); !serving.ok()) return serving;
  // Both are process-wide switches that the builder reads.
  grpc::EnableDefaultHealthCheckService(true);
  grpc::reflection::InitProtoReflectionServerBuilderPlugin();
  grpc::ServerBuilder builder;
  builder.AddListeningPort(options.address, *credentials, &server->port_);
  builder.SetMaxReceiveMessageSize(options.max_message_bytes);
  // A client that vanishes without closing its connection (a radio link
  // lost) would otherwise hold its streams, threads and session for the
  // default two hours: ping idle connections every 20 s, drop them after
  // 10 s without an answer. Clients may ping every 10 s.
  builder.AddChannelArgument(GRPC_ARG_KEEPALIVE_TIME_MS, 20'000);
  builder.AddChannelArgument(GRPC_ARG_KEEPALIVE_TIMEOUT_MS, 10'000);
  builder.AddChannelArgument(GRPC_ARG_KEEPALIVE_PERMIT_WITHOUT_CALLS, 1);
  builder.AddChannelArgument(GRPC_ARG_HTTP2_MIN_RECV_PING_INTERVAL_WITHOUT_DATA_MS, 10'000);
  // Back-pressure: what a producer can have in flight is its stream's HTTP/2
  // window. gRPC grows windows with bandwidth probes, which under overload
  // let every stream queue megabytes (2 GB at 120 sessions of 10 Hz scans,
  // bench/README.md); a fixed 1 MiB window holds about three 20k-point
  // scans, ample for 10 Hz at radio round trips, and then slows the
  // producer's Write instead.
  builder.AddChannelArgument(GRPC_ARG_HTTP2_BDP_PROBE, 0);
  builder.AddChannelArgument(GRPC_ARG_HTTP2_STREAM_LOOKAHEAD_BYTES, 1 << 20);
  builder.RegisterService(server->service_.get());
  server->server_ = builder.BuildAndStart();
  if (server->server_ == nullptr || server->port_ == 0) {
    return absl::UnavailableError(absl::StrCat("cannot listen on ", options.address));
  }
  // Until this is set CreateSession answers UNAVAILABLE: the port of
  // "host:0" is known only now, and before it no client can know it either.
  server->advertise_address_ = options.advertise_address.empty()
                                   ? DefaultAdvertiseAddress(options.address, server->port_)
                                   : options.advertise_address;
  server->service_->registry().SetOwner(server->advertise_address_);
  server->Log(absl::StrCat("listening on port ", server->port_, ", advertised as ", server->advertise_address_));
  if (!server->metrics_url_.empty()) server->Log(absl::StrCat("metrics at ", server->metrics_url_));
  // "" is the whole server; the service's own name too, for clients that
  // ask for it.
  server->server_->GetHealthCheckService()->SetServingStatus(true);
  server->server_->GetHealthCheckService()->SetServingStatus(v1::PerceptionService::service_full_name(), true);
  if (options.idle_timeout != absl::InfiniteDuration()) {
    server->expirer_ = std::thread([s = server.get()] { s->ExpireIdleSessions(); });
  }
  return server;
}

void PerceptionServer::ExpireIdleSessions() {
  const auto idle = absl::ToChronoNanoseconds(options_.idle_timeout);
  // A tenth of the timeout, within [10 ms, 1 s]: a session lives at most
  // that much past its timeout.
  const auto period = std::clamp<std::chrono::nanoseconds>(idle / 10, std::chrono::milliseconds(10),
                                                           std::chrono::seconds(1));
  const absl::Duration wait = absl::FromChrono(period);
  while (true) {
    {
      // Shutdown's change of state_ wakes the wait when it releases mutex_.
      absl::MutexLock lock(&mutex_);
      if (mutex_.AwaitWithTimeout(absl::Condition(this, &PerceptionServer::StoppingLocked), wait)) return;
    }
    service_->registry().ExpireIdle(std::chrono::steady_clock::now(), idle);
  }
}

void PerceptionServer::Log(absl::string_view line) { service_->registry().Log(line); }

absl::Status PerceptionServer::KeepSessions() {
  if (options_.state_dir.empty()) return absl::OkStatus();
  absl::StatusOr<SessionStore> store = SessionStore::Open(options_.state_dir);
  if (!store.ok()) return store.status();
  const CheckpointPolicy policy{options_.checkpoint_every_scans, options_.checkpoint_interval};
  absl::StatusOr<int> restored =
      service_->registry().KeepSessionsIn(std::make_shared<const SessionStore>(*std::move(store)), policy);
  if (!restored.ok()) return restored.status();
  if (absl::Status watched = metrics_->WatchCheckpoints(service_->registry()); !watched.ok()) return watched;
  Log(absl::StrCat("state directory ", options_.state_dir, ": ", *restored, " sessions restored"));
  return absl::OkStatus();
}

void PerceptionServer::Shutdown() {
  {
    absl::MutexLock lock(&mutex_);
    if (state_ != State::kServing) {
      // Another caller is shutting down: return when it is done.
      mutex_.Await(absl::Condition(this, &PerceptionServer::StoppedLocked));
      return;
    }
    state_ = State::kStopping;  // the expirer sees it once mutex_ is released
  }
  if (expirer_.joinable()) expirer_.join();
  Log(absl::StrCat("shutting down: ", service_->registry().List().size(), " sessions open"));
  server_->GetHealthCheckService()->SetServingStatus(false);
  service_->BeginShutdown();
  server_->Shutdown(std::chrono::system_clock::now() + absl::ToChronoNanoseconds(options_.shutdown_grace));
  server_->Wait();
  // A scrape during the grace still sees the counts; none after.
  metrics_endpoint_.reset();
  Log("shut down");
  absl::MutexLock lock(&mutex_);
  state_ = State::kStopped;  // a second caller's Await returns once mutex_ is released
}

PerceptionServer::~PerceptionServer() {
  if (server_ != nullptr) Shutdown();
}

}  // namespace uavtrack::server
