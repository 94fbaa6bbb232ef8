// Who may read the ground station's web map (--http, --http_token): where it
// listens and what every request must carry. The map shows where drones and
// the sensor are, so it stays on loopback unless a token guards it; the
// listener speaks plain HTTP (no TLS), so a token crossing a network is as
// private as that network: docs/clients.md says to tunnel it (ssh -L) or put
// a TLS proxy in front.
#ifndef UAVTRACK_CLIENT_STATION_WEB_MAP_ACCESS_H_
#define UAVTRACK_CLIENT_STATION_WEB_MAP_ACCESS_H_

#include <string>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"

namespace uavtrack::client {

struct HttpAddress {
  std::string host;  // as given, without the brackets of an IPv6 literal
  int port = 0;      // 0: any free port
};

// "HOST:PORT" or "[IPV6]:PORT", port in [0, 65535]; the error names the flag
// and the text.
absl::StatusOr<HttpAddress> ParseHttpAddress(absl::string_view text);

// 127.0.0.0/8, ::1 and "localhost": addresses no other machine reaches.
bool IsLoopbackHost(absl::string_view host);

// At least this many characters, from the URL- and cookie-safe set
// [A-Za-z0-9._~-] (RFC 3986 Sec. 2.3, unreserved), so that it travels
// unescaped in a query and a cookie.
inline constexpr size_t kMinTokenLength = 16;

// OK to listen on `address` with `token` (empty: none). Refused: a token that
// is too short or has other characters; a non-loopback address without a
// token (anyone on the network would see the tracks).
absl::Status CheckHttpExposure(const HttpAddress& address, absl::string_view token);

// What a request carries that decides whether it is answered.
struct RequestCredentials {
  bool has_query_token = false;
  std::string query_token;    // ?token=
  std::string cookie;         // the Cookie header
  std::string authorization;  // the Authorization header
  std::string host;           // the Host header; empty when absent
};

struct AccessVerdict {
  int status = 200;         // 200: answer; else 401 or 403 with `reason`
  bool set_cookie = false;  // the token came in the query: hand it back as a cookie
  std::string reason;
};

class AccessPolicy {
 public:
  // `token` empty: no token asked. `loopback`: the listener is on loopback,
  // so a request must name a loopback host: a page of another site that
  // re-binds its DNS name to 127.0.0.1 sends its own name as Host and is
  // refused (DNS rebinding; RFC 9110 Sec. 7.2 on Host).
  AccessPolicy(std::string token, bool loopback, int port);

  AccessVerdict Check(const RequestCredentials& request) const;
  // The cookie that carries the token after the first page load: named after
  // the port, since cookies are shared by every port of a host (RFC 6265
  // Sec. 8.5), so two stations on one host keep their own.
  std::string CookieName() const;
  std::string SetCookieHeader() const;

 private:
  bool Carries(const RequestCredentials& request) const;

  const std::string token_;
  const bool loopback_;
  const int port_;
};

// Equal strings, in a time that does not depend on where they first differ.
bool SameSecret(absl::string_view a, absl::string_view b);

}  // namespace uavtrack::client

#endif  // UAVTRACK_CLIENT_STATION_WEB_MAP_ACCESS_H_
