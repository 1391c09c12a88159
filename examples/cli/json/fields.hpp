// SPDX-License-Identifier: BSD-3-Clause
/// @file
/// The one table from the library's field names (ergohand::Error::field(), Validation::field)
/// to the request paths of the `ergohand` command-line tool (docs/cli.md).
#pragma once

#include <ergohand/types.hpp>

#include <string>
#include <string_view>
#include <utility>

namespace ergohand::cli {

/// The request path of a library field: `stature` → `subject.stature_m`, `q_measured[3]` →
/// `q_measured_deg[3]`, `options.max_time_s` → `solver.max_time_s`,
/// `via[1].orientation` → `via[1].quaternion_wxyz`. Names without an entry are the same in
/// both (`alpha`, `task.d_safe`, `impairment.diagonal[6]`, `start.velocity`). Applying it to a
/// request path returns the path unchanged.
[[nodiscard]] inline std::string request_field(const std::string& library_field) {
  // Library name (a whole name, or a prefix followed by '[' or '.') → request name.
  static constexpr std::pair<std::string_view, std::string_view> kPrefixes[] = {
      {"q_measured", "q_measured_deg"},
      {"q_nominal", "q_nominal_deg"},
      {"zeta", "zeta_deg"},
      {"warm_start", "warm_start_deg"},
      {"stature", "subject.stature_m"},
      {"shoulder_from_l5", "subject.shoulder_from_l5"},
      {"elbow_from_shoulder", "subject.elbow_from_shoulder"},
      {"wrist_from_elbow", "subject.wrist_from_elbow"},
      {"hand_length", "subject.hand_length"},
      {"carrying_angle", "subject.carrying_angle_deg"},
      {"options", "solver"},
  };
  const std::string_view f(library_field);
  for (const auto& [from, to] : kPrefixes)
    if (f.substr(0, from.size()) == from &&
        (f.size() == from.size() || f[from.size()] == '[' || f[from.size()] == '.'))
      return std::string(to) + library_field.substr(from.size());
  // Poses: the library's `orientation` is the request's `quaternion_wxyz`.
  constexpr std::string_view kOrientation = ".orientation";
  if (f.size() > kOrientation.size() && f.substr(f.size() - kOrientation.size()) == kOrientation)
    return library_field.substr(0, f.size() - kOrientation.size()) + ".quaternion_wxyz";
  return library_field;
}

}  // namespace ergohand::cli
