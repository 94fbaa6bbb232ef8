// A bound IPv4 UDP socket: what the bridge receives the sensor's packets and
// the live pose feed on, and what tests send from.
#ifndef UAVTRACK_LIVOX_UDP_SOCKET_H_
#define UAVTRACK_LIVOX_UDP_SOCKET_H_

#include <netinet/in.h>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/types/span.h"

namespace uavtrack::livox {

// "host:port" -> address; host empty or "*" is 0.0.0.0. InvalidArgument
// for anything else than a dotted IPv4 address and a port 0-65535.
absl::StatusOr<sockaddr_in> ParseHostPort(const std::string& text);

class UdpSocket {
 public:
  // Binds `address` ("0.0.0.0:56301", "127.0.0.1:0" for an ephemeral port).
  // Asks for a 4 MiB receive buffer: a Mid-360 sends ~2,900 kB/s in bursts,
  // and the kernel's default (about 200 kB) holds well under 100 ms of it.
  static absl::StatusOr<UdpSocket> Bind(const std::string& address);

  UdpSocket(UdpSocket&& other) noexcept;
  UdpSocket& operator=(UdpSocket&& other) noexcept;
  UdpSocket(const UdpSocket&) = delete;
  UdpSocket& operator=(const UdpSocket&) = delete;
  ~UdpSocket();

  int port() const;  // the bound port (the ephemeral one for port 0)

  // Waits up to timeout_ms (-1: forever) for one datagram. nullopt on a
  // timeout (or EINTR); Internal on a socket error. *from, when given, gets
  // the sender.
  absl::StatusOr<std::optional<std::vector<uint8_t>>> Receive(int timeout_ms, sockaddr_in* from = nullptr);

  absl::Status SendTo(absl::Span<const uint8_t> bytes, const sockaddr_in& to);

 private:
  explicit UdpSocket(int fd) : fd_(fd) {}
  int fd_ = -1;
};

}  // namespace uavtrack::livox

#endif  // UAVTRACK_LIVOX_UDP_SOCKET_H_
