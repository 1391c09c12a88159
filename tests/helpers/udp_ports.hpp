// SPDX-License-Identifier: BSD-3-Clause
/// @file
/// Loopback UDP ports for the tests and benchmarks that start a listener in another process:
/// a port that was free a moment ago, and whether some socket has bound a port. Catch2-free.
#pragma once

#include "../../examples/xsens/udp.hpp"

#include <cstdint>
#include <cstdio>
#include <fstream>
#include <string>

namespace ergohand::test {

/// A UDP port that was free a moment ago (bound to port 0, then released).
inline std::uint16_t free_udp_port() { return xsens::UdpReceiver(0, "127.0.0.1").port(); }

/// Whether some socket has UDP port `port` bound (Linux: /proc/net/udp lists local ports in
/// hex), so that a test can wait for a listener without binding the port itself.
inline bool udp_port_bound(std::uint16_t port) {
  std::ifstream in("/proc/net/udp");
  char needle[8];
  std::snprintf(needle, sizeof needle, ":%04X ", port);
  for (std::string line; std::getline(in, line);)
    if (line.find(needle) != std::string::npos && line.find(needle) < 24) return true;
  return false;
}

}  // namespace ergohand::test
