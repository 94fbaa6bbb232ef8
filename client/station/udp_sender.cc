#include "client/station/udp_sender.h"

#include <netdb.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <utility>

#include "absl/strings/str_cat.h"

namespace uavtrack::client {

absl::StatusOr<UdpSender> UdpSender::Open(const std::string& host, uint16_t port, std::string what) {
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_DGRAM;
  hints.ai_flags = AI_NUMERICSERV;
  addrinfo* found = nullptr;
  const std::string service = std::to_string(port);
  if (const int error = getaddrinfo(host.c_str(), service.c_str(), &hints, &found); error != 0) {
    return absl::InvalidArgumentError(absl::StrCat(what, ": cannot resolve ", host, ": ", gai_strerror(error)));
  }
  const int fd = socket(found->ai_family, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd < 0) {
    freeaddrinfo(found);
    return absl::InternalError(absl::StrCat(what, ": socket: ", std::strerror(errno)));
  }
  const int on = 1;
  if (found->ai_family == AF_INET) setsockopt(fd, SOL_SOCKET, SO_BROADCAST, &on, sizeof(on));
  sockaddr_storage to{};
  std::memcpy(&to, found->ai_addr, found->ai_addrlen);
  const socklen_t to_size = found->ai_addrlen;
  freeaddrinfo(found);
  return UdpSender(fd, to, to_size, std::move(what));
}

UdpSender::UdpSender(UdpSender&& other) noexcept
    : fd_(std::exchange(other.fd_, -1)), to_(other.to_), to_size_(other.to_size_), what_(std::move(other.what_)) {}

UdpSender& UdpSender::operator=(UdpSender&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) close(fd_);
    fd_ = std::exchange(other.fd_, -1);
    to_ = other.to_;
    to_size_ = other.to_size_;
    what_ = std::move(other.what_);
  }
  return *this;
}

UdpSender::~UdpSender() {
  if (fd_ >= 0) close(fd_);
}

absl::Status UdpSender::Send(absl::Span<const uint8_t> datagram) {
  const ssize_t sent =
      sendto(fd_, datagram.data(), datagram.size(), MSG_DONTWAIT, reinterpret_cast<const sockaddr*>(&to_), to_size_);
  if (sent == static_cast<ssize_t>(datagram.size())) return absl::OkStatus();
  if (sent >= 0) return absl::UnavailableError(absl::StrCat(what_, ": a datagram went out cut short"));
  if (errno == EAGAIN || errno == EWOULDBLOCK) {
    return absl::UnavailableError(absl::StrCat(what_, ": the socket's send buffer is full: messages dropped"));
  }
  return absl::UnavailableError(absl::StrCat(what_, ": cannot send: ", std::strerror(errno)));
}

}  // namespace uavtrack::client
