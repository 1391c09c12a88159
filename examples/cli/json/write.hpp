// SPDX-License-Identifier: BSD-3-Clause
/// @file
/// Library values → JSON answers of the `ergohand` command-line tool (docs/cli.md), and the
/// check that no answer carries a non-finite number.
#pragma once

#include <ergohand/solution.hpp>
#include <ergohand/types.hpp>
#include "../failure.hpp"
#include "value.hpp"

#include <cmath>
#include <string>

namespace ergohand::cli {

/// A vector as a JSON array.
template <typename Derived>
[[nodiscard]] json to_json(const Eigen::MatrixBase<Derived>& v) {
  json a = json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(static_cast<double>(v(i)));
  return a;
}

/// `{"position": [3], "quaternion_wxyz": [4]}`, the quaternion normalised with w ≥ 0.
[[nodiscard]] inline json pose_to_json(const Isometry3d& T) {
  Eigen::Quaterniond q(T.linear());
  q.normalize();
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  return {{"position", to_json(T.translation())},
          {"quaternion_wxyz", {q.w(), q.x(), q.y(), q.z()}}};
}

/// One entry of a solution's `"constraints"`: joint bounds in degrees (`*_deg`), everything
/// else in metres.
[[nodiscard]] inline json constraint_to_json(const ConstraintReport<double>& c) {
  json j = {{"kind", to_string(c.kind)}, {"index", c.index}};
  const bool bound = c.kind == ConstraintKind::LowerBound || c.kind == ConstraintKind::UpperBound;
  if (bound) {
    j["joint"] = joint_name(c.index);
    j["value_deg"] = rad_to_deg(c.value);
    j["limit_deg"] = rad_to_deg(c.limit);
    j["margin_deg"] = rad_to_deg(c.margin);
    return j;
  }
  if (c.kind == ConstraintKind::Equality) j["axis"] = to_string(static_cast<Axis>(c.index));
  j["value"] = c.value;
  j["limit"] = c.limit;
  j["margin"] = c.margin;
  return j;
}

namespace detail {

/// The path of the first non-finite number in `j` (`constraints[12].value`), or empty.
[[nodiscard]] inline std::string first_non_finite(const json& j, const std::string& path) {
  if (j.is_number_float()) return std::isfinite(j.get<double>()) ? std::string() : path;
  if (j.is_array()) {
    for (std::size_t i = 0; i < j.size(); ++i) {
      std::string p = first_non_finite(j[i], path + "[" + std::to_string(i) + "]");
      if (!p.empty()) return p;
    }
  } else if (j.is_object()) {
    for (const auto& [key, value] : j.items()) {
      std::string p = first_non_finite(value, path.empty() ? key : path + "." + key);
      if (!p.empty()) return p;
    }
  }
  return {};
}

}  // namespace detail

/// Every answer passes here before it is written: JSON has no NaN or infinity (nlohmann
/// writes `null`), and no numeric answer field may be anything but a finite number.
/// @throws Failure("internal", …, kExitInternal) naming the first non-finite field
inline void require_finite(const json& answer) {
  const std::string p = detail::first_non_finite(answer, "");
  if (!p.empty())
    throw Failure("internal", "the answer field " + p + " is not a finite number", kExitInternal);
}

}  // namespace ergohand::cli
