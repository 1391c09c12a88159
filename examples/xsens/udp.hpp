// SPDX-License-Identifier: BSD-3-Clause
/// @file
/// Minimal IPv4 UDP endpoints on POSIX sockets for the MVN network stream: a receiver that
/// waits with poll() (a timeout, no busy waiting) and a sender. MVN only sends, there is no
/// handshake (docs/xsens.md, "Transport").
#pragma once

#include <arpa/inet.h>
#include <netdb.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

namespace ergohand::xsens {

/// A socket call failed (bind, resolve, send): the message names the call and the errno text.
class UdpError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

namespace detail {

/// Owns a file descriptor.
class Fd {
 public:
  explicit Fd(int fd = -1) noexcept : fd_(fd) {}
  ~Fd() {
    if (fd_ >= 0) ::close(fd_);
  }
  Fd(Fd&& o) noexcept : fd_(o.fd_) { o.fd_ = -1; }
  Fd& operator=(Fd&& o) noexcept {
    if (this != &o) {
      if (fd_ >= 0) ::close(fd_);
      fd_ = o.fd_;
      o.fd_ = -1;
    }
    return *this;
  }
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  [[nodiscard]] int get() const noexcept { return fd_; }

 private:
  int fd_;
};

[[nodiscard]] inline std::string errno_text(const std::string& what) {
  return what + ": " + std::strerror(errno);
}

[[nodiscard]] inline Fd udp_socket() {
  Fd fd(::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0));
  if (fd.get() < 0) throw UdpError(errno_text("socket"));
  return fd;
}

/// IPv4 address of `host` (dotted quad or a name), port `port`.
[[nodiscard]] inline sockaddr_in resolve(const std::string& host, std::uint16_t port) {
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(port);
  if (::inet_pton(AF_INET, host.c_str(), &a.sin_addr) == 1) return a;
  addrinfo hints{};
  hints.ai_family = AF_INET;
  hints.ai_socktype = SOCK_DGRAM;
  addrinfo* found = nullptr;
  const int rc = ::getaddrinfo(host.c_str(), nullptr, &hints, &found);
  if (rc != 0 || found == nullptr)
    throw UdpError("cannot resolve host '" + host + "': " + ::gai_strerror(rc));
  a.sin_addr = reinterpret_cast<const sockaddr_in*>(found->ai_addr)->sin_addr;
  ::freeaddrinfo(found);
  return a;
}

}  // namespace detail

/// Outcome of UdpReceiver::receive().
enum class ReceiveStatus {
  Datagram,     ///< one datagram was received
  Timeout,      ///< nothing arrived in time
  Interrupted,  ///< a signal interrupted the wait (e.g. SIGINT): check your stop flag
};

/// Bound UDP socket that receives datagrams.
class UdpReceiver {
 public:
  /// Largest UDP payload over IPv4.
  static constexpr std::size_t kMaxDatagram = 65507;

  /// Binds `port` (0: any free port, see port()) on `address`.
  /// @param receive_buffer requested kernel receive buffer [bytes], so that bursts (a replay
  ///        faster than real time) are not dropped; the kernel may cap it
  /// @throws UdpError when the socket cannot be created or bound
  explicit UdpReceiver(std::uint16_t port, const std::string& address = "0.0.0.0",
                       int receive_buffer = 1 << 22)
      : fd_(detail::udp_socket()), buffer_(kMaxDatagram + 1) {
    // Best effort: a smaller buffer only risks drops under bursts.
    (void)::setsockopt(fd_.get(), SOL_SOCKET, SO_RCVBUF, &receive_buffer, sizeof receive_buffer);
    sockaddr_in a = detail::resolve(address, port);
    if (::bind(fd_.get(), reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0)
      throw UdpError(
          detail::errno_text("cannot bind UDP port " + std::to_string(port) + " on " + address));
    socklen_t len = sizeof a;
    if (::getsockname(fd_.get(), reinterpret_cast<sockaddr*>(&a), &len) != 0)
      throw UdpError(detail::errno_text("getsockname"));
    port_ = ntohs(a.sin_port);
  }

  /// The bound port (the one the kernel chose when constructed with 0).
  [[nodiscard]] std::uint16_t port() const noexcept { return port_; }

  /// Waits at most `timeout_s` (< 0: forever) for one datagram. The datagram is data()[0,
  /// size()) until the next call. Datagrams longer than kMaxDatagram cannot occur over IPv4.
  /// Real-time: no allocation; blocks in poll(), so it does not spin.
  /// @throws UdpError when poll() or recv() fail for another reason than a signal
  [[nodiscard]] ReceiveStatus receive(double timeout_s) {
    size_ = 0;
    int timeout_ms = -1;
    if (timeout_s >= 0)
      timeout_ms = static_cast<int>(std::ceil(std::min(timeout_s, 2.0e6) * 1000.0));
    pollfd p{fd_.get(), POLLIN, 0};
    const int ready = ::poll(&p, 1, timeout_ms);
    if (ready < 0) {
      if (errno == EINTR) return ReceiveStatus::Interrupted;
      throw UdpError(detail::errno_text("poll"));
    }
    if (ready == 0) return ReceiveStatus::Timeout;
    const ssize_t n = ::recv(fd_.get(), buffer_.data(), buffer_.size(), MSG_DONTWAIT);
    if (n < 0) {
      if (errno == EINTR) return ReceiveStatus::Interrupted;
      if (errno == EAGAIN || errno == EWOULDBLOCK) return receive(0.0);
      throw UdpError(detail::errno_text("recv"));
    }
    size_ = static_cast<std::size_t>(n);
    return ReceiveStatus::Datagram;
  }

  [[nodiscard]] const std::uint8_t* data() const noexcept { return buffer_.data(); }
  [[nodiscard]] std::size_t size() const noexcept { return size_; }

 private:
  detail::Fd fd_;
  std::vector<std::uint8_t> buffer_;
  std::size_t size_{0};
  std::uint16_t port_{0};
};

/// UDP socket that sends datagrams to one host and port.
class UdpSender {
 public:
  /// @throws UdpError when the host cannot be resolved or the socket not created
  UdpSender(const std::string& host, std::uint16_t port)
      : fd_(detail::udp_socket()), to_(detail::resolve(host, port)) {}

  /// Sends one datagram. A refused port (nobody listening) is not an error: UDP does not care.
  /// @throws UdpError when the datagram cannot be sent
  void send(const std::uint8_t* data, std::size_t size) {
    for (;;) {
      const ssize_t n =
          ::sendto(fd_.get(), data, size, 0, reinterpret_cast<const sockaddr*>(&to_), sizeof to_);
      if (n == static_cast<ssize_t>(size) || (n < 0 && errno == ECONNREFUSED)) return;
      if (n < 0 && errno == EINTR) continue;
      throw UdpError(detail::errno_text("sendto"));
    }
  }
  void send(const std::vector<std::uint8_t>& datagram) { send(datagram.data(), datagram.size()); }

 private:
  detail::Fd fd_;
  sockaddr_in to_;
};

}  // namespace ergohand::xsens
