// SPDX-License-Identifier: BSD-3-Clause
/// @file
/// The JSON value type of the `ergohand` command-line tool (docs/cli.md).
#pragma once

#include <nlohmann/json.hpp>

#include <string>

namespace ergohand::cli {

/// Insertion-ordered, so that responses list their fields in the documented order.
using json = nlohmann::ordered_json;

namespace detail {

/// nlohmann's messages start with "[json.exception.parse_error.101] "; the CLI drops that tag.
[[nodiscard]] inline std::string without_exception_tag(const char* what) {
  std::string s(what);
  if (!s.empty() && s.front() == '[') {
    const std::size_t end = s.find("] ");
    if (end != std::string::npos) s.erase(0, end + 2);
  }
  return s;
}

}  // namespace detail
}  // namespace ergohand::cli
