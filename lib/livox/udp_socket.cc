#include "lib/livox/udp_socket.h"

#include <arpa/inet.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"

namespace uavtrack::livox {
namespace {

absl::Status Errno(const std::string& what) {
  return absl::InternalError(absl::StrCat(what, ": ", std::strerror(errno)));
}

}  // namespace

absl::StatusOr<sockaddr_in> ParseHostPort(const std::string& text) {
  const size_t colon = text.rfind(':');
  if (colon == std::string::npos) {
    return absl::InvalidArgumentError(absl::StrCat("\"", text, "\": expected host:port"));
  }
  std::string host = text.substr(0, colon);
  int port = 0;
  if (!absl::SimpleAtoi(text.substr(colon + 1), &port) || port < 0 || port > 65535) {
    return absl::InvalidArgumentError(absl::StrCat("\"", text, "\": bad port"));
  }
  if (host.empty() || host == "*") host = "0.0.0.0";
  if (host == "localhost") host = "127.0.0.1";
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<uint16_t>(port));
  if (inet_pton(AF_INET, host.c_str(), &addr.sin_addr) != 1) {
    return absl::InvalidArgumentError(absl::StrCat("\"", text, "\": host is not an IPv4 address"));
  }
  return addr;
}

absl::StatusOr<UdpSocket> UdpSocket::Bind(const std::string& address) {
  absl::StatusOr<sockaddr_in> addr = ParseHostPort(address);
  if (!addr.ok()) return addr.status();
  const int fd = socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd < 0) return Errno("socket");
  UdpSocket sock(fd);
  const int buffer = 4 << 20;  // capped by net.core.rmem_max; best effort
  setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &buffer, sizeof buffer);
  if (bind(fd, reinterpret_cast<const sockaddr*>(&*addr), sizeof *addr) != 0) {
    return Errno(absl::StrCat("bind ", address));
  }
  return sock;
}

UdpSocket::UdpSocket(UdpSocket&& other) noexcept : fd_(other.fd_) { other.fd_ = -1; }

UdpSocket& UdpSocket::operator=(UdpSocket&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) close(fd_);
    fd_ = other.fd_;
    other.fd_ = -1;
  }
  return *this;
}

UdpSocket::~UdpSocket() {
  if (fd_ >= 0) close(fd_);
}

int UdpSocket::port() const {
  sockaddr_in addr{};
  socklen_t len = sizeof addr;
  if (getsockname(fd_, reinterpret_cast<sockaddr*>(&addr), &len) != 0) return -1;
  return ntohs(addr.sin_port);
}

absl::StatusOr<std::optional<std::vector<uint8_t>>> UdpSocket::Receive(int timeout_ms, sockaddr_in* from) {
  pollfd p{fd_, POLLIN, 0};
  const int ready = poll(&p, 1, timeout_ms);
  if (ready < 0) {
    if (errno == EINTR) return std::nullopt;
    return Errno("poll");
  }
  if (ready == 0) return std::nullopt;
  // 65,535: the largest UDP payload; a Mid-360 packet is at most 1,380 B.
  std::vector<uint8_t> buffer(65536);
  sockaddr_in sender{};
  socklen_t len = sizeof sender;
  const ssize_t n = recvfrom(fd_, buffer.data(), buffer.size(), 0, reinterpret_cast<sockaddr*>(&sender), &len);
  if (n < 0) {
    if (errno == EINTR || errno == EAGAIN) return std::nullopt;
    return Errno("recvfrom");
  }
  buffer.resize(static_cast<size_t>(n));
  if (from != nullptr) *from = sender;
  return buffer;
}

absl::Status UdpSocket::SendTo(absl::Span<const uint8_t> bytes, const sockaddr_in& to) {
  const ssize_t n = sendto(fd_, bytes.data(), bytes.size(), 0, reinterpret_cast<const sockaddr*>(&to), sizeof to);
  if (n < 0 || static_cast<size_t>(n) != bytes.size()) return Errno("sendto");
  return absl::OkStatus();
}

}  // namespace uavtrack::livox
