#include "server/metrics_endpoint.h"

#include <httplib.h>

#include <utility>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "lib/http/exclusive_port.h"
#include "lib/http/listener_thread.h"
#include "lib/metrics/text_format.h"

namespace uavtrack::server {
namespace {

struct MetricsHostPort {
  std::string host;  // without brackets, as the socket takes it
  int port = 0;
};

absl::StatusOr<MetricsHostPort> ParseMetricsAddress(const std::string& address) {
  const auto bad = [&](absl::string_view why) {
    return absl::InvalidArgumentError(absl::StrCat("metrics_address \"", address, "\": ", why));
  };
  const size_t colon = address.rfind(':');
  if (colon == std::string::npos || colon == 0) return bad("not HOST:PORT");
  MetricsHostPort parsed;
  parsed.host = address.substr(0, colon);
  if (parsed.host.front() == '[') {
    if (parsed.host.size() < 3 || parsed.host.back() != ']') return bad("an IPv6 host goes in brackets: [::1]:9090");
    parsed.host = parsed.host.substr(1, parsed.host.size() - 2);
  } else if (parsed.host.find(':') != std::string::npos) {
    return bad("an IPv6 host goes in brackets: [::1]:9090");
  }
  if (!absl::SimpleAtoi(address.substr(colon + 1), &parsed.port) || parsed.port < 0 || parsed.port > 65535) {
    return bad("the port is not 0 to 65535");
  }
  return parsed;
}

class HttpMetricsEndpoint final : public MetricsEndpoint {
 public:
  explicit HttpMetricsEndpoint(std::function<std::string()> render) : render_(std::move(render)) {}

  absl::Status Listen(const MetricsHostPort& address);
  int port() const override { return port_; }
  std::string url() const override { return url_; }

 private:
  const std::function<std::string()> render_;
  httplib::Server server_;
  http::ListenerThread listener_;  // after server_, which it runs
  int port_ = 0;
  std::string url_;
};

absl::Status HttpMetricsEndpoint::Listen(const MetricsHostPort& address) {
  // A scrape is one short request every few seconds; a few threads serve
  // it and a second scraper beside it. An idle keep-alive connection holds
  // a thread for 2 s at most.
  server_.new_task_queue = [] { return new httplib::ThreadPool(4); };
  server_.set_keep_alive_timeout(2);
  server_.set_read_timeout(5, 0);
  server_.set_write_timeout(5, 0);
  server_.set_payload_max_length(4096);
  http::ListenExclusively(server_);
  server_.Get("/metrics", [this](const httplib::Request&, httplib::Response& response) {
    response.set_header("Cache-Control", "no-store");
    response.set_content(render_(), metrics::kTextFormatContentType);
  });
  port_ = address.port;
  const bool bound =
      port_ == 0 ? (port_ = server_.bind_to_any_port(address.host)) > 0 : server_.bind_to_port(address.host, port_);
  if (!bound) {
    return absl::UnavailableError(absl::StrCat("metrics_address: cannot listen on ", address.host, " port ",
                                               address.port, " (port in use, or not an address of this host)"));
  }
  const std::string host = address.host.find(':') == std::string::npos ? address.host : "[" + address.host + "]";
  url_ = absl::StrCat("http://", host, ":", port_, "/metrics");
  listener_.Start(server_);
  return absl::OkStatus();
}

}  // namespace

absl::StatusOr<std::unique_ptr<MetricsEndpoint>> MetricsEndpoint::Start(const std::string& address,
                                                                        std::function<std::string()> render) {
  absl::StatusOr<MetricsHostPort> parsed = ParseMetricsAddress(address);
  if (!parsed.ok()) return parsed.status();
  auto endpoint = std::make_unique<HttpMetricsEndpoint>(std::move(render));
  if (absl::Status listening = endpoint->Listen(*parsed); !listening.ok()) return listening;
  return endpoint;
}

}  // namespace uavtrack::server
