// SPDX-License-Identifier: BSD-3-Clause
/// @file
/// Option parsing and the counter summary shared by `ergohand listen` and `ergohand replay`
/// (docs/cli.md; the stream itself is examples/xsens, docs/xsens.md).
#pragma once

#include <ergohand/types.hpp>
#include "../../xsens/reassembler.hpp"
#include "../failure.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <locale>
#include <sstream>
#include <string>
#include <system_error>

namespace ergohand::cli::detail {

/// A whole-string integer in [lo, hi]. @throws Failure naming `field` (exit 2)
[[nodiscard]] inline long long parse_integer(const std::string& field, const std::string& text,
                                             long long lo, long long hi) {
  long long v = 0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, v);
  if (ec != std::errc() || ptr != end || v < lo || v > hi)
    throw Failure(field, "must be an integer in [" + std::to_string(lo) + ", " +
                             std::to_string(hi) + "], got " + quote(text));
  return v;
}

/// A whole-string finite number in (0, hi], or in [lo, hi] when lo > 0.
/// @throws Failure naming `field` (exit 2)
[[nodiscard]] inline double parse_positive(const std::string& field, const std::string& text,
                                           double hi, double lo = 0) {
  std::istringstream is(text);
  is.imbue(std::locale::classic());
  double v = 0;
  is >> v;
  const bool low_ok = lo > 0 ? v >= lo : v > 0;
  if (!is || !is.eof() || !std::isfinite(v) || !low_ok || v > hi) {
    std::ostringstream os;
    os << "must be a number in " << (lo > 0 ? "[" : "(") << lo << ", " << hi << "], got "
       << quote(text);
    throw Failure(field, os.str());
  }
  return v;
}

/// `--side`: right or left. @throws Failure (exit 2)
[[nodiscard]] inline Side parse_side(const std::string& text) {
  if (text == "right") return Side::Right;
  if (text == "left") return Side::Left;
  throw Failure("--side", "must be 'right' or 'left', got " + quote(text));
}

/// `--bind`: a dotted IPv4 address of this machine's interfaces, or 0.0.0.0 for all of them.
/// @throws Failure (exit 2)
[[nodiscard]] inline std::string parse_ipv4(const std::string& field, const std::string& text) {
  in_addr a{};
  if (::inet_pton(AF_INET, text.c_str(), &a) != 1)
    throw Failure(field,
                  "must be an IPv4 address such as 127.0.0.1 or 0.0.0.0, got " + quote(text));
  return text;
}

/// Checks, without creating or truncating anything, that `path` could be opened for writing,
/// so that a bad --output is reported at once while the file itself is opened only with the
/// first line. @throws Failure("--output", …) (exit 2)
inline void check_writable(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path p(path);
  const auto fail = [&](const char* why) {
    throw Failure("--output", "cannot open " + quote(path) + " for writing: " + why);
  };
  if (fs::exists(p, ec)) {
    if (fs::is_directory(p, ec)) fail("it is a directory");
    if (::access(path.c_str(), W_OK) != 0) fail(std::strerror(errno));
    return;
  }
  const fs::path dir = p.has_parent_path() ? p.parent_path() : fs::path(".");
  if (!fs::is_directory(dir, ec)) fail("no such directory");
  if (::access(dir.c_str(), W_OK | X_OK) != 0) fail(std::strerror(errno));
}

/// "116 datagrams, 2 rejected (truncated 1, other_character 1)".
[[nodiscard]] inline std::string datagram_summary(const xsens::Reassembler& r) {
  std::ostringstream os;
  os << r.datagrams() << " datagrams, " << r.rejected().total() << " rejected";
  bool first = true;
  for (std::size_t i = 1; i < xsens::kRejectReasons; ++i) {
    const auto why = static_cast<xsens::Reject>(i);
    if (r.rejected()[why] == 0) continue;
    os << (first ? " (" : ", ") << to_string(why) << ' ' << r.rejected()[why];
    first = false;
  }
  if (!first) os << ')';
  return os.str();
}

}  // namespace ergohand::cli::detail
