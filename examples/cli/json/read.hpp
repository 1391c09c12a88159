// SPDX-License-Identifier: BSD-3-Clause
/// @file
/// Readers for the values of a JSON request (docs/cli.md): each checks the JSON type and
/// throws Failure(field, reason), where `field` is the request path of the offending value
/// (`task.region.box_min`, `q_measured_deg[3]`). Degrees become radians here and nowhere else.
#pragma once

#include <ergohand/types.hpp>
#include "../failure.hpp"
#include "value.hpp"

#include <cmath>
#include <cstddef>
#include <string>

namespace ergohand::cli {

/// `parent.key`, or `key` at the top level.
[[nodiscard]] inline std::string member_path(const std::string& parent, const char* key) {
  return parent.empty() ? std::string(key) : parent + "." + key;
}

/// @param field request path of `j`, for the message
/// @return `j`, checked to be an object
/// @throws Failure when `j` is not an object
inline const json& expect_object(const json& j, const std::string& field) {
  if (!j.is_object())
    throw Failure(field, std::string("expected a JSON object, got ") + j.type_name());
  return j;
}

/// Member `key` of the object `obj`, or nullptr when absent.
[[nodiscard]] inline const json* find_member(const json& obj, const char* key) {
  const auto it = obj.find(key);
  return it == obj.end() ? nullptr : &*it;
}

/// Member `key` of `obj`. @throws Failure naming `parent.key` when it is missing.
[[nodiscard]] inline const json& require_member(const json& obj, const std::string& parent,
                                                const char* key) {
  const json* m = find_member(obj, key);
  if (!m) throw Failure(member_path(parent, key), "is required");
  return *m;
}

/// A finite number. @throws Failure for another JSON type or a non-finite value.
[[nodiscard]] inline double read_number(const json& j, const std::string& field) {
  if (!j.is_number()) throw Failure(field, std::string("expected a number, got ") + j.type_name());
  const double v = j.get<double>();
  if (!std::isfinite(v)) throw Failure(field, "must be finite");
  return v;
}

/// A string. @throws Failure for another JSON type.
[[nodiscard]] inline std::string read_string(const json& j, const std::string& field) {
  if (!j.is_string()) throw Failure(field, std::string("expected a string, got ") + j.type_name());
  return j.get<std::string>();
}

/// An array of exactly N finite numbers; element errors name `field[i]`.
template <int N>
[[nodiscard]] Eigen::Matrix<double, N, 1> read_vector(const json& j, const std::string& field) {
  if (!j.is_array())
    throw Failure(field,
                  "expected an array of " + std::to_string(N) + " numbers, got " + j.type_name());
  if (j.size() != static_cast<std::size_t>(N))
    throw Failure(field,
                  "expected " + std::to_string(N) + " numbers, got " + std::to_string(j.size()));
  Eigen::Matrix<double, N, 1> v;
  for (int i = 0; i < N; ++i)
    v(i) = read_number(j[static_cast<std::size_t>(i)], field + "[" + std::to_string(i) + "]");
  return v;
}

/// Optional number member, `fallback` when absent.
[[nodiscard]] inline double number_or(const json& obj, const std::string& parent, const char* key,
                                      double fallback) {
  const json* m = find_member(obj, key);
  return m ? read_number(*m, member_path(parent, key)) : fallback;
}

/// Optional vector member, `fallback` when absent.
template <int N>
[[nodiscard]] Eigen::Matrix<double, N, 1> vector_or(const json& obj, const std::string& parent,
                                                    const char* key,
                                                    const Eigen::Matrix<double, N, 1>& fallback) {
  const json* m = find_member(obj, key);
  return m ? read_vector<N>(*m, member_path(parent, key)) : fallback;
}

/// Joint angles given in degrees (`key` ends in `_deg`), returned in radians.
[[nodiscard]] inline JointVectord read_joints_deg(const json& obj, const char* key) {
  return deg_to_rad(read_vector<kNumJoints>(require_member(obj, "", key), key));
}

/// One of `names` (the `expected` text lists them for the message).
/// @return the index into `names`
/// @throws Failure for another JSON type or an unknown name
template <std::size_t N>
[[nodiscard]] std::size_t read_choice(const json& j, const std::string& field, const char* what,
                                      const char* const (&names)[N], const char* expected) {
  const std::string v = read_string(j, field);
  for (std::size_t i = 0; i < N; ++i)
    if (v == names[i]) return i;
  throw Failure(field,
                std::string("unknown ") + what + " " + quote(v) + " (expected " + expected + ")");
}

}  // namespace ergohand::cli
