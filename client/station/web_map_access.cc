#include "client/station/web_map_access.h"

#include <arpa/inet.h>

#include <utility>

#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "absl/strings/strip.h"

namespace uavtrack::client {
namespace {

bool IsTokenCharacter(char c) { return absl::ascii_isalnum(c) || c == '.' || c == '_' || c == '~' || c == '-'; }

// The host part of a Host header ("name:port", "[::1]:port", "name").
absl::string_view HostOfHeader(absl::string_view host) {
  if (absl::ConsumePrefix(&host, "[")) return host.substr(0, host.find(']'));
  return host.substr(0, host.find(':'));
}

// The value of cookie `name` in a Cookie header ("a=1; b=2", RFC 6265
// Sec. 5.4); empty when absent.
std::string CookieValue(absl::string_view header, absl::string_view name) {
  for (absl::string_view pair : absl::StrSplit(header, ';')) {
    pair = absl::StripAsciiWhitespace(pair);
    if (absl::ConsumePrefix(&pair, name) && absl::ConsumePrefix(&pair, "=")) return std::string(pair);
  }
  return "";
}

}  // namespace

absl::StatusOr<HttpAddress> ParseHttpAddress(absl::string_view text) {
  const size_t colon = text.rfind(':');
  const auto bad = [&](absl::string_view why) {
    return absl::InvalidArgumentError(absl::StrCat("--http: ", why, ": '", text, "' (HOST:PORT, e.g. 127.0.0.1:8080)"));
  };
  if (colon == absl::string_view::npos) return bad("no port");
  HttpAddress address;
  absl::string_view host = text.substr(0, colon);
  if (absl::ConsumePrefix(&host, "[") && !absl::ConsumeSuffix(&host, "]")) return bad("unclosed [");
  if (host.empty()) return bad("no host");
  address.host = std::string(host);
  if (!absl::SimpleAtoi(text.substr(colon + 1), &address.port) || address.port < 0 || address.port > 65535) {
    return bad("port not in [0, 65535]");
  }
  return address;
}

bool IsLoopbackHost(absl::string_view host) {
  if (absl::EqualsIgnoreCase(host, "localhost")) return true;
  in_addr v4{};
  if (inet_pton(AF_INET, std::string(host).c_str(), &v4) == 1) return (ntohl(v4.s_addr) >> 24) == 127;
  in6_addr v6{};
  return inet_pton(AF_INET6, std::string(host).c_str(), &v6) == 1 && IN6_IS_ADDR_LOOPBACK(&v6);
}

absl::Status CheckHttpExposure(const HttpAddress& address, absl::string_view token) {
  if (!token.empty()) {
    if (token.size() < kMinTokenLength) {
      return absl::InvalidArgumentError(
          absl::StrCat("--http_token: ", token.size(), " characters; at least ", kMinTokenLength, " are needed"));
    }
    for (char c : token) {
      if (!IsTokenCharacter(c)) {
        return absl::InvalidArgumentError(
            "--http_token: only letters, digits and . _ ~ - (it travels unescaped in a URL and a cookie)");
      }
    }
    return absl::OkStatus();
  }
  if (IsLoopbackHost(address.host)) return absl::OkStatus();
  return absl::PermissionDeniedError(
      absl::StrCat("--http ", address.host, ":", address.port,
                   " is reachable from other machines and would show them every track: give --http_token TOKEN "
                   "(every request must then carry it), or listen on 127.0.0.1"));
}

AccessPolicy::AccessPolicy(std::string token, bool loopback, int port)
    : token_(std::move(token)), loopback_(loopback), port_(port) {}

AccessVerdict AccessPolicy::Check(const RequestCredentials& request) const {
  AccessVerdict verdict;
  if (loopback_ && !request.host.empty() && !IsLoopbackHost(HostOfHeader(request.host))) {
    verdict.status = 403;
    verdict.reason = "this web map answers only to a loopback host name (127.0.0.1, localhost, [::1])";
    return verdict;
  }
  if (token_.empty()) return verdict;
  if (!Carries(request)) {
    verdict.status = 401;
    verdict.reason = "this web map needs its token: open /?token=TOKEN (the --http_token of the station)";
    return verdict;
  }
  verdict.set_cookie = request.has_query_token;
  return verdict;
}

bool AccessPolicy::Carries(const RequestCredentials& request) const {
  if (request.has_query_token) return SameSecret(request.query_token, token_);
  absl::string_view authorization = request.authorization;
  if (absl::ConsumePrefix(&authorization, "Bearer ")) return SameSecret(authorization, token_);
  const std::string cookie = CookieValue(request.cookie, CookieName());
  return !cookie.empty() && SameSecret(cookie, token_);
}

std::string AccessPolicy::CookieName() const { return absl::StrCat("uavtrack_map_", port_); }

std::string AccessPolicy::SetCookieHeader() const {
  // HttpOnly: no script reads it; SameSite=Strict: no other site's page
  // sends it (draft-ietf-httpbis-rfc6265bis Sec. 4.1.2.7).
  return absl::StrCat(CookieName(), "=", token_, "; Path=/; HttpOnly; SameSite=Strict");
}

bool SameSecret(absl::string_view a, absl::string_view b) {
  if (b.empty()) return a.empty();
  unsigned char differ = a.size() == b.size() ? 0 : 1;
  for (size_t i = 0; i < a.size(); ++i) differ |= static_cast<unsigned char>(a[i] ^ b[i % b.size()]);
  return differ == 0;
}

}  // namespace uavtrack::client
