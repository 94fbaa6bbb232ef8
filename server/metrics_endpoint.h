// GET /metrics over plain HTTP for Prometheus (uavtrack_server
// --metrics_address): the text exposition format 0.0.4, from a function
// called at each scrape, served by cpp-httplib on threads of its own. No TLS
// and no authentication, as the scrape of a node's exporters usually is:
// keep it on loopback or a trusted network. It shows counts and times only,
// never a session id or token.
#ifndef UAVTRACK_SERVER_METRICS_ENDPOINT_H_
#define UAVTRACK_SERVER_METRICS_ENDPOINT_H_

#include <functional>
#include <memory>
#include <string>

#include "absl/status/statusor.h"

namespace uavtrack::server {

class MetricsEndpoint {
 public:
  // Listening when it returns. `address` is HOST:PORT (an IPv6 host in
  // brackets; port 0 picks a free one): InvalidArgument naming it when it
  // is not one, Unavailable when it cannot be bound.
  static absl::StatusOr<std::unique_ptr<MetricsEndpoint>> Start(const std::string& address,
                                                                std::function<std::string()> render);

  virtual ~MetricsEndpoint() = default;  // stops serving

  // The bound port (the one picked, for port 0).
  virtual int port() const = 0;
  // "http://HOST:PORT/metrics", the port the bound one.
  virtual std::string url() const = 0;
};

}  // namespace uavtrack::server

#endif  // UAVTRACK_SERVER_METRICS_ENDPOINT_H_
