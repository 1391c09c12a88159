// SPDX-License-Identifier: BSD-3-Clause
/// @file
/// Stand-ins for a Panda's Control on a loopback address, for test_panda_franka
/// (docs/panda.md §8.4): FakeCommandServer answers only the Connect handshake, FakeRobot also
/// streams the UDP robot state, answers the setters and runs a Move. They speak libfranka
/// 0.9.2's research interface 5; the byte layout is given where it is used.
#pragma once

#include "../../examples/panda/kinematics.hpp"

#include <Eigen/Core>
#include <arpa/inet.h>
#include <catch2/catch.hpp>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstdint>
#include <cstring>
#include <mutex>
#include <thread>
#include <vector>

namespace ergohand::test {

using ergohand::Isometry3d;
using ergohand::panda::Joints;
using ergohand::panda::libfranka_start_posture;

/// A stand-in for the robot's command server (TCP port 1337 of `address`, libfranka 0.9.2's
/// research_interface: packed 12-byte header {command, command_id, size}, then the payload).
/// It accepts one connection, reads the Connect request (header + version u16 + udp_port u16)
/// and answers as `mode` says. Each test uses its own loopback address, so that ctest can run
/// them in parallel.
class FakeCommandServer {
 public:
  enum class Mode { RefuseVersion, AcceptButSendNoState };

  FakeCommandServer(const char* address, Mode mode) : mode_(mode) {
    fd_ = ::socket(AF_INET, SOCK_STREAM, 0);
    REQUIRE(fd_ >= 0);
    const int one = 1;
    ::setsockopt(fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(1337);
    REQUIRE(::inet_pton(AF_INET, address, &a.sin_addr) == 1);
    if (::bind(fd_, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0)
      FAIL("bind " << address << ":1337: " << std::strerror(errno));
    REQUIRE(::listen(fd_, 1) == 0);
    thread_ = std::thread([this] { serve(); });
  }
  ~FakeCommandServer() {
    stop_ = true;
    thread_.join();
    ::close(fd_);
  }
  FakeCommandServer(const FakeCommandServer&) = delete;
  FakeCommandServer& operator=(const FakeCommandServer&) = delete;

  /// The version the client announced in its Connect request (0 before it).
  [[nodiscard]] std::uint16_t client_version() const noexcept { return client_version_; }
  /// True once the Connect response was written.
  [[nodiscard]] bool answered() const noexcept { return answered_; }

 private:
  bool wait_readable(int fd) const {
    pollfd p{fd, POLLIN, 0};
    while (!stop_) {
      if (::poll(&p, 1, 20) > 0) return true;
    }
    return false;
  }
  void serve() {
    if (!wait_readable(fd_)) return;
    const int c = ::accept(fd_, nullptr, nullptr);
    if (c < 0) return;
    unsigned char request[16];
    std::size_t got = 0;
    while (got < sizeof request && wait_readable(c)) {
      const ssize_t n = ::read(c, request + got, sizeof request - got);
      if (n <= 0) break;
      got += static_cast<std::size_t>(n);
    }
    if (got == sizeof request) {
      std::uint32_t command_id = 0;
      std::memcpy(&command_id, request + 4, 4);
      std::uint16_t version = 0;
      std::memcpy(&version, request + 12, 2);
      client_version_ = version;
      // Connect response: header {kConnect = 0, id, size 15}, status u8, version u16.
      unsigned char response[15] = {};
      const std::uint32_t size = sizeof response;
      std::memcpy(response + 4, &command_id, 4);
      std::memcpy(response + 8, &size, 4);
      response[12] = mode_ == Mode::RefuseVersion ? 1 : 0;  // 1: kIncompatibleLibraryVersion
      const std::uint16_t server_version = mode_ == Mode::RefuseVersion ? 4 : 5;
      std::memcpy(response + 13, &server_version, 2);
      answered_ = ::write(c, response, sizeof response) == static_cast<ssize_t>(sizeof response);
      // Then no robot state on UDP: hold the connection until the client gives up.
      while (wait_readable(c)) {
        unsigned char sink[64];
        if (::read(c, sink, sizeof sink) <= 0) break;
      }
    }
    ::close(c);
  }

  int fd_{-1};
  Mode mode_;
  std::atomic<bool> stop_{false};
  std::atomic<std::uint16_t> client_version_{0};
  std::atomic<bool> answered_{false};
  std::thread thread_;
};

/// A stand-in for a whole idle Panda: the command port (TCP 1337) answers Connect and every
/// setter with success, and a Move with `move_status`; a UDP stream sends an idle robot state
/// every millisecond to the port the client announced. With move_status 0 it runs the motion:
/// "motion started", the Cartesian modes in the state, every UDP RobotCommand's O_T_EE_c
/// (370 bytes: O_T_EE_c at 120, motion_generation_finished at 313) echoed as the measured and
/// commanded pose, and after the finished command the idle modes and "success". Byte layout of
/// libfranka 0.9.2's research interface 5 (common/include/research_interface/robot/rbk_types.h and
/// service_types.h, all `#pragma pack(1)`): RobotState is 2373 bytes, with message_id at 0,
/// O_T_EE at 8, F_T_NE at 520, tau_J_d at 1072, q at 1184, O_T_EE_c at 1944, robot_mode at
/// 2364 (1 = idle); a response is the 12-byte header and a status byte. Commands: 1 Move,
/// 4 SetCollisionBehavior, 6 SetCartesianImpedance, 8 SetEEToK, 9 SetNEToEE,
/// 12 AutomaticErrorRecovery.
class FakeRobot {
 public:
  FakeRobot(const char* address, const Isometry3d& O_T_EE, const Isometry3d& O_T_EE_c,
            std::uint8_t move_status)
      : address_(address), move_status_(move_status) {
    state_.fill(0);
    put_matrix(8, O_T_EE.matrix());
    put_matrix(520, Eigen::Matrix4d::Identity());  // F_T_NE
    put_matrix(1944, O_T_EE_c.matrix());
    const Joints q = libfranka_start_posture();
    std::memcpy(state_.data() + 1184, q.data(), 7 * sizeof(double));
    state_[2364] = 1;  // RobotMode::kIdle
    const double rate = 1.0;
    std::memcpy(state_.data() + 2365, &rate, sizeof rate);

    tcp_ = ::socket(AF_INET, SOCK_STREAM, 0);
    udp_ = ::socket(AF_INET, SOCK_DGRAM, 0);
    REQUIRE(tcp_ >= 0);
    REQUIRE(udp_ >= 0);
    const int one = 1;
    ::setsockopt(tcp_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(1337);
    REQUIRE(::inet_pton(AF_INET, address, &a.sin_addr) == 1);
    if (::bind(tcp_, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0)
      FAIL("bind " << address << ":1337: " << std::strerror(errno));
    REQUIRE(::listen(tcp_, 1) == 0);
    thread_ = std::thread([this] { serve(); });
  }
  ~FakeRobot() {
    stop_ = true;
    thread_.join();
    ::close(tcp_);
    ::close(udp_);
  }
  FakeRobot(const FakeRobot&) = delete;
  FakeRobot& operator=(const FakeRobot&) = delete;

  /// The commands received, in order (the Connect first).
  [[nodiscard]] std::vector<std::uint32_t> commands() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return commands_;
  }
  /// The finished flag of every motion command received over UDP, in order.
  [[nodiscard]] std::vector<bool> motion_commands() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return motion_commands_;
  }
  /// O_T_EE_c of the first motion command (column-major).
  [[nodiscard]] std::array<double, 16> first_command() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return first_command_;
  }
  /// The payload of the last SetNEToEE (column-major NE_T_EE).
  [[nodiscard]] Eigen::Matrix4d ne_t_ee() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return ne_t_ee_;
  }

 private:
  void put_matrix(std::size_t offset, const Eigen::Matrix4d& M) {
    std::memcpy(state_.data() + offset, M.data(), 16 * sizeof(double));
  }
  bool readable(int fd, int timeout_ms) const {
    pollfd p{fd, POLLIN, 0};
    return ::poll(&p, 1, timeout_ms) > 0;
  }
  bool read_exactly(int fd, unsigned char* out, std::size_t n) {
    std::size_t got = 0;
    while (got < n && !stop_) {
      if (!readable(fd, 1)) {
        send_state();
        continue;
      }
      const ssize_t r = ::read(fd, out + got, n - got);
      if (r <= 0) return false;
      got += static_cast<std::size_t>(r);
    }
    return got == n;
  }
  void receive_commands() {
    unsigned char cmd[370];
    while (::recv(udp_, cmd, sizeof cmd, MSG_DONTWAIT) == static_cast<ssize_t>(sizeof cmd)) {
      std::lock_guard<std::mutex> lock(mutex_);
      if (motion_commands_.empty()) std::memcpy(first_command_.data(), cmd + 120, 128);
      motion_commands_.push_back(cmd[313] != 0);
      std::memcpy(state_.data() + 8, cmd + 120, 128);     // measured = commanded
      std::memcpy(state_.data() + 1944, cmd + 120, 128);  // O_T_EE_c
      if (cmd[313] != 0 && state_[2280] != 0) {
        state_[2280] = 0;  // idle again
        state_[2281] = 0;
        state_[2364] = 1;
        finish_pending_ = true;
      }
    }
  }
  void send_state() {
    if (client_.sin_port == 0) return;
    receive_commands();
    if (finish_pending_ && connection_ >= 0) {
      finish_pending_ = false;
      reply(connection_, 1, motion_id_, 0);  // the Move's final response: success
    }
    const auto now = std::chrono::steady_clock::now();
    if (now - last_sent_ < std::chrono::milliseconds(1)) return;
    last_sent_ = now;
    ++message_id_;
    std::memcpy(state_.data(), &message_id_, sizeof message_id_);
    ::sendto(udp_, state_.data(), state_.size(), 0, reinterpret_cast<const sockaddr*>(&client_),
             sizeof client_);
  }
  void reply(int c, std::uint32_t command, std::uint32_t id, std::uint8_t status) {
    unsigned char r[13] = {};
    const std::uint32_t size = sizeof r;
    std::memcpy(r, &command, 4);
    std::memcpy(r + 4, &id, 4);
    std::memcpy(r + 8, &size, 4);
    r[12] = status;
    if (::write(c, r, sizeof r) != static_cast<ssize_t>(sizeof r)) stop_ = true;
  }
  void serve() {
    while (!stop_ && !readable(tcp_, 20)) {
    }
    if (stop_) return;
    sockaddr_in peer{};
    socklen_t len = sizeof peer;
    const int c = ::accept(tcp_, reinterpret_cast<sockaddr*>(&peer), &len);
    if (c < 0) return;
    connection_ = c;
    std::vector<unsigned char> buffer;
    while (!stop_) {
      unsigned char header[12];
      if (!read_exactly(c, header, sizeof header)) break;
      std::uint32_t command = 0, id = 0, size = 0;
      std::memcpy(&command, header, 4);
      std::memcpy(&id, header + 4, 4);
      std::memcpy(&size, header + 8, 4);
      if (size < 12 || size > 4096) break;
      buffer.assign(size - 12, 0);
      if (!read_exactly(c, buffer.data(), buffer.size())) break;
      {
        std::lock_guard<std::mutex> lock(mutex_);
        commands_.push_back(command);
        if (command == 9 && buffer.size() >= 128) std::memcpy(ne_t_ee_.data(), buffer.data(), 128);
      }
      if (command == 0) {  // Connect: version u16, udp_port u16
        std::uint16_t port = 0;
        std::memcpy(&port, buffer.data() + 2, 2);
        client_.sin_family = AF_INET;
        client_.sin_port = htons(port);
        ::inet_pton(AF_INET, address_, &client_.sin_addr);
        unsigned char r[15] = {};
        const std::uint32_t rsize = sizeof r;
        std::memcpy(r + 4, &id, 4);
        std::memcpy(r + 8, &rsize, 4);
        const std::uint16_t version = 5;
        std::memcpy(r + 13, &version, 2);
        if (::write(c, r, sizeof r) != static_cast<ssize_t>(sizeof r)) break;
        send_state();
      } else if (command == 1 && move_status_ == 0) {
        reply(c, command, id, 1);  // kMotionStarted
        motion_id_ = id;
        state_[2280] = 3;  // MotionGeneratorMode::kCartesianPosition
        state_[2281] = 1;  // ControllerMode::kCartesianImpedance
        state_[2364] = 2;  // RobotMode::kMove
      } else if (command == 1 && move_status_ != 1) {
        // A reflex during the motion comes after "motion started" (1); a refusal (3, 5, …)
        // comes at once.
        if (move_status_ >= 6) {
          reply(c, command, id, 1);
          const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(5);
          while (std::chrono::steady_clock::now() < until) {
            send_state();
            std::this_thread::sleep_for(std::chrono::microseconds(200));
          }
        }
        reply(c, command, id, move_status_);
      } else {
        reply(c, command, id, 0);
      }
    }
    connection_ = -1;
    ::close(c);
  }

  const char* address_;
  std::uint8_t move_status_;
  std::array<unsigned char, 2373> state_{};
  int tcp_{-1}, udp_{-1};
  sockaddr_in client_{};
  std::uint64_t message_id_{0};
  std::chrono::steady_clock::time_point last_sent_{};
  std::atomic<bool> stop_{false};
  mutable std::mutex mutex_;
  std::vector<std::uint32_t> commands_;
  Eigen::Matrix4d ne_t_ee_{Eigen::Matrix4d::Zero()};
  std::vector<bool> motion_commands_;  // one per UDP command: its finished flag
  std::array<double, 16> first_command_{};
  std::uint32_t motion_id_{0};
  bool finish_pending_{false};
  int connection_{-1};
  std::thread thread_;
};

}  // namespace ergohand::test
