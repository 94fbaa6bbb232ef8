#include "server/session_id.h"

#include <algorithm>
#include <cstdint>

#include "absl/strings/ascii.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"

namespace uavtrack::server {
namespace {

constexpr char kOwnerSeparator = '@';
// A DNS name is at most 253 characters; with brackets and a port an address
// stays well under this.
constexpr size_t kMaxAddressLength = 270;

bool IsHostNameChar(char c) { return absl::ascii_isalnum(c) || c == '-' || c == '.' || c == '_'; }
bool IsIpv6Char(char c) { return absl::ascii_isxdigit(c) || c == ':' || c == '.'; }

}  // namespace

absl::Status ValidateReplicaAddress(absl::string_view address) {
  const auto invalid = [address](absl::string_view why) {
    return absl::InvalidArgumentError(absl::StrCat("replica address \"", address, "\": ", why));
  };
  if (address.empty()) return invalid("empty");
  if (address.size() > kMaxAddressLength) return invalid("too long");
  const size_t colon = address.rfind(':');
  if (colon == absl::string_view::npos) return invalid("expected <host>:<port>");
  const absl::string_view host = address.substr(0, colon);
  const absl::string_view port = address.substr(colon + 1);
  uint32_t port_number = 0;
  if (port.empty() || port.size() > 5 || !absl::SimpleAtoi(port, &port_number) || port_number < 1 ||
      port_number > 65535 || !absl::ascii_isdigit(port.front())) {
    return invalid("the port must be a number from 1 to 65535");
  }
  if (host.empty()) return invalid("no host");
  if (host.front() == '[') {
    if (host.size() < 3 || host.back() != ']') return invalid("an IPv6 host goes in brackets: [::1]:50051");
    for (const char c : host.substr(1, host.size() - 2)) {
      if (!IsIpv6Char(c)) return invalid("an IPv6 host has hex digits, ':' and '.' only");
    }
    return absl::OkStatus();
  }
  for (const char c : host) {
    if (!IsHostNameChar(c)) return invalid("a host has letters, digits, '-', '.' and '_' only");
  }
  return absl::OkStatus();
}

std::string MakeSessionId(absl::string_view local, absl::string_view owner) {
  if (owner.empty()) return std::string(local);
  return absl::StrCat(local, std::string(1, kOwnerSeparator), owner);
}

std::string OwnerOfSessionId(absl::string_view id) {
  const size_t at = id.find(kOwnerSeparator);
  if (at == absl::string_view::npos) return "";
  const absl::string_view owner = id.substr(at + 1);
  if (!ValidateReplicaAddress(owner).ok()) return "";
  return std::string(owner);
}

std::string DefaultAdvertiseAddress(absl::string_view listen_address, int bound_port) {
  const size_t colon = listen_address.rfind(':');
  if (colon == absl::string_view::npos) return "";
  const absl::string_view port = listen_address.substr(colon + 1);
  // "unix:/path", "vsock:...": gRPC listens there, but no client elsewhere
  // could dial it.
  if (port.empty() || !std::all_of(port.begin(), port.end(), absl::ascii_isdigit)) return "";
  const std::string advertised = absl::StrCat(listen_address.substr(0, colon), ":", bound_port);
  return ValidateReplicaAddress(advertised).ok() ? advertised : "";
}

}  // namespace uavtrack::server
