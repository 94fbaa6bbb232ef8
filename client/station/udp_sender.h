// A UDP socket that sends datagrams to one destination without ever
// blocking, for outputs that send under the ground station's lock
// (frame_sink.h). The destination is resolved once, when it is opened; an
// IPv4 broadcast address (255.255.255.255, a subnet's) is allowed. lib/livox's
// UdpSocket is the bridge's receiving socket: dotted IPv4 only, blocking.
#ifndef UAVTRACK_CLIENT_STATION_UDP_SENDER_H_
#define UAVTRACK_CLIENT_STATION_UDP_SENDER_H_

#include <sys/socket.h>

#include <cstdint>
#include <string>
#include <utility>

#include "absl/status/statusor.h"
#include "absl/types/span.h"

namespace uavtrack::client {

class UdpSender {
 public:
  // `host` a name or a numeric IPv4 / IPv6 address. `what` names the
  // destination in errors ("--mavlink udp:host:port").
  static absl::StatusOr<UdpSender> Open(const std::string& host, uint16_t port, std::string what);

  UdpSender(UdpSender&& other) noexcept;
  UdpSender& operator=(UdpSender&& other) noexcept;
  UdpSender(const UdpSender&) = delete;
  UdpSender& operator=(const UdpSender&) = delete;
  ~UdpSender();

  // One datagram. Unavailable when it cannot go now (a full send buffer:
  // it is dropped) or at all; the message names the destination and the
  // reason, and is the same every time for the same reason.
  absl::Status Send(absl::Span<const uint8_t> datagram);

 private:
  UdpSender(int fd, const sockaddr_storage& to, socklen_t to_size, std::string what)
      : fd_(fd), to_(to), to_size_(to_size), what_(std::move(what)) {}
  int fd_ = -1;
  sockaddr_storage to_{};
  socklen_t to_size_ = 0;
  std::string what_;
};

}  // namespace uavtrack::client

#endif  // UAVTRACK_CLIENT_STATION_UDP_SENDER_H_
