// SPDX-License-Identifier: BSD-3-Clause
/// @file
/// Readers for the person, the impairment, the range of motion, the task and the solver
/// options of `ergohand fk` / `ergohand solve` requests (docs/cli.md). The library checks the
/// values themselves (plausibility ranges: docs/model.md); its errors are renamed to request
/// paths by request_field().
#pragma once

#include <ergohand/anthropometry.hpp>
#include <ergohand/arm_model.hpp>
#include <ergohand/impairment.hpp>
#include <ergohand/range_of_motion.hpp>
#include <ergohand/solution.hpp>
#include <ergohand/task.hpp>
#include <ergohand/types.hpp>
#include "../failure.hpp"
#include "fields.hpp"
#include "pose.hpp"
#include "read.hpp"

#include <climits>
#include <cmath>
#include <cstddef>
#include <string>

namespace ergohand::cli {

/// The wall-time budget of a solve when the request gives none [s]: a safety stop only. The
/// CLI's answers are bounded by evaluations (SolverOptions::max_evaluations), so that they do
/// not depend on the machine's load; a request opts into a time budget with
/// `"solver": {"max_time_s": ...}` (docs/cli.md, "Determinism").
inline constexpr double kDefaultMaxTimeS = 60.0;

/// `"side"`: "right" (default) or "left".
[[nodiscard]] inline Side read_side(const json& request) {
  const json* s = find_member(request, "side");
  if (!s) return Side::Right;
  static constexpr const char* kNames[] = {"right", "left"};
  return read_choice(*s, "side", "side", kNames, "right or left") == 0 ? Side::Right : Side::Left;
}

/// `"joint_map"`: "anatomical" (default) or "paper_table" (the paper's printed Table I).
[[nodiscard]] inline JointMap read_joint_map(const json& request) {
  const json* m = find_member(request, "joint_map");
  if (!m) return JointMap::Anatomical;
  static constexpr const char* kNames[] = {"anatomical", "paper_table"};
  return read_choice(*m, "joint_map", "joint map", kNames, "anatomical or paper_table") == 0
             ? JointMap::Anatomical
             : JointMap::PaperTable;
}

/// `"subject"`: `{"stature_m": H}` or the three segment vectors [m, B, N-pose], either with an
/// optional `"carrying_angle_deg"`; the vector form may add `"hand_length"` [m].
/// @param side the arm the vectors describe
/// @throws Failure naming the field; the library checks the anthropometry itself (Error)
[[nodiscard]] inline Anthropometryd read_subject(const json& request, Side side) {
  const json& s = expect_object(require_member(request, "", "subject"), "subject");
  const double gamma = deg_to_rad(number_or(s, "subject", "carrying_angle_deg", 0.0));
  static constexpr const char* kVectors[] = {"shoulder_from_l5", "elbow_from_shoulder",
                                             "wrist_from_elbow"};
  bool any_vector = false;
  for (const char* k : kVectors) any_vector = any_vector || find_member(s, k);
  if (const json* h = find_member(s, "stature_m")) {
    if (any_vector)
      throw Failure("subject", "give either stature_m or the segment vectors, not both");
    return from_stature(read_number(*h, "subject.stature_m"), side, gamma);
  }
  if (!any_vector)
    throw Failure("subject",
                  "needs stature_m, or shoulder_from_l5, elbow_from_shoulder and wrist_from_elbow");
  Anthropometryd a;
  Vector3d* const slots[] = {&a.shoulder_from_l5, &a.elbow_from_shoulder, &a.wrist_from_elbow};
  for (std::size_t i = 0; i < 3; ++i)
    *slots[i] = read_vector<3>(require_member(s, "subject", kVectors[i]),
                               member_path("subject", kVectors[i]));
  a.hand_length = number_or(s, "subject", "hand_length", 0.0);
  a.carrying_angle = gamma;
  return a;
}

/// The arm model of the request's `subject`, `side` and `joint_map`.
[[nodiscard]] inline ArmModeld read_arm(const json& request) {
  const Side side = read_side(request);
  const Anthropometryd a = read_subject(request, side);
  return make_arm_model(a, side, read_joint_map(request));
}

/// `"impairment"`: `{"preset": "none" | "wrist_blocked" | "elbow_blocked"}`,
/// `{"diagonal": [8 values in [0, 1]]}` or `{"percent": [8 values in [0, 100]]}`.
[[nodiscard]] inline Impairmentd read_impairment(const json& request) {
  const json& im = expect_object(require_member(request, "", "impairment"), "impairment");
  const json* preset = find_member(im, "preset");
  const json* diagonal = find_member(im, "diagonal");
  const json* percent = find_member(im, "percent");
  if ((preset != nullptr) + (diagonal != nullptr) + (percent != nullptr) != 1)
    throw Failure("impairment", "give exactly one of preset, diagonal or percent");
  if (diagonal) return make_impairment(read_vector<kNumJoints>(*diagonal, "impairment.diagonal"));
  if (percent)
    return impairment_from_percent(read_vector<kNumJoints>(*percent, "impairment.percent"));
  static constexpr const char* kNames[] = {"none", "wrist_blocked", "elbow_blocked"};
  switch (read_choice(*preset, "impairment.preset", "preset", kNames,
                      "none, wrist_blocked or elbow_blocked")) {
    case 0:
      return impairment_none();
    case 1:
      return impairment_wrist_blocked();
    default:
      return impairment_elbow_blocked();
  }
}

/// `"range_of_motion"` (default NASA-STD-3000): `{"preset": "nasa_std_3000" | "aaos"}` or
/// `{"lower_deg": [8], "upper_deg": [8]}`.
[[nodiscard]] inline RangeOfMotiond read_range_of_motion(const json& request) {
  const json* r = find_member(request, "range_of_motion");
  if (!r) return rom_nasa_std_3000();
  expect_object(*r, "range_of_motion");
  const json* preset = find_member(*r, "preset");
  const bool custom = find_member(*r, "lower_deg") || find_member(*r, "upper_deg");
  if ((preset != nullptr) == custom)
    throw Failure("range_of_motion", "give either preset or lower_deg and upper_deg");
  if (preset) {
    static constexpr const char* kNames[] = {"nasa_std_3000", "aaos"};
    return read_choice(*preset, "range_of_motion.preset", "preset", kNames,
                       "nasa_std_3000 or aaos") == 0
               ? rom_nasa_std_3000()
               : rom_aaos();
  }
  const JointVectord lo = read_vector<kNumJoints>(
      require_member(*r, "range_of_motion", "lower_deg"), "range_of_motion.lower_deg");
  const JointVectord hi = read_vector<kNumJoints>(
      require_member(*r, "range_of_motion", "upper_deg"), "range_of_motion.upper_deg");
  // Checked here too, because the library reports the bounds in radians.
  for (int i = 0; i < kNumJoints; ++i)
    if (lo(i) > hi(i))
      throw Failure("range_of_motion.lower_deg[" + std::to_string(i) + "]",
                    "joint " + std::to_string(i + 1) + " (" + joint_name(i) + "): lower bound " +
                        json(lo(i)).dump() + " deg exceeds upper bound " + json(hi(i)).dump() +
                        " deg");
  return make_range_of_motion_deg(lo, hi, "request");
}

/// The object's pose in the hand frame: its centre H_p_obj [m] and orientation H_R_obj.
struct ObjectInHand {
  Vector3d position{Vector3d::Zero()};
  Eigen::Quaterniond orientation{Eigen::Quaterniond::Identity()};  ///< unit (normalised)
};

/// `object_in_hand` of `obj` (absent: the default, at the wrist centre, aligned with H):
/// either `[x, y, z]` (the position; orientation aligned with H) or a pose
/// `{"position": [3], "quaternion_wxyz": [4]}` (read_cartesian_pose(): unit within
/// kQuaternionTolerance, normalised; docs/handover.md §1).
/// @param parent request path of `obj` ("" at the top level, "task")
/// @throws Failure naming `parent.object_in_hand[.position|.quaternion_wxyz]`
[[nodiscard]] inline ObjectInHand read_object_in_hand(const json& obj, const std::string& parent) {
  ObjectInHand o;
  const json* m = find_member(obj, "object_in_hand");
  if (!m) return o;
  const std::string field = member_path(parent, "object_in_hand");
  if (m->is_array()) {
    o.position = read_vector<3>(*m, field);
    return o;
  }
  if (!m->is_object())
    throw Failure(field, std::string("expected [x, y, z] or {\"position\": [3], "
                                     "\"quaternion_wxyz\": [4]}, got ") +
                             m->type_name());
  const CartesianPosed pose = read_cartesian_pose(*m, field);
  o.position = pose.position;
  o.orientation = pose.orientation;
  return o;
}

/// `"task"`: region (box or halfspaces `[a1, a2, a3, b]`, A·x ≤ b), optional equality,
/// distances [m] and the object's position (or pose) in the hand frame (read_object_in_hand).
[[nodiscard]] inline Taskd read_task(const json& request) {
  const json& t = expect_object(require_member(request, "", "task"), "task");
  const json& region = expect_object(require_member(t, "task", "region"), "task.region");
  Taskd task;
  const bool box = find_member(region, "box_min") || find_member(region, "box_max");
  const json* halfspaces = find_member(region, "halfspaces");
  if (box == (halfspaces != nullptr))
    throw Failure("task.region", "give either box_min and box_max, or halfspaces");
  if (box) {
    task.region = box_region(
        read_vector<3>(require_member(region, "task.region", "box_min"), "task.region.box_min"),
        read_vector<3>(require_member(region, "task.region", "box_max"), "task.region.box_max"));
  } else {
    if (!halfspaces->is_array())
      throw Failure(
          "task.region.halfspaces",
          std::string("expected an array of [a1, a2, a3, b], got ") + halfspaces->type_name());
    for (std::size_t i = 0; i < halfspaces->size(); ++i) {
      const Eigen::Vector4d h =
          read_vector<4>((*halfspaces)[i], "task.region.halfspaces[" + std::to_string(i) + "]");
      task.region.add_halfspace(h.head<3>(), h(3));
    }
  }
  if (const json* eq = find_member(t, "equality")) {
    expect_object(*eq, "task.equality");
    CoordinateEquality<double> c;
    static constexpr const char* kAxes[] = {"x", "y", "z"};
    c.axis = static_cast<Axis>(read_choice(require_member(*eq, "task.equality", "axis"),
                                           "task.equality.axis", "axis", kAxes, "x, y or z"));
    c.value = read_number(require_member(*eq, "task.equality", "value"), "task.equality.value");
    task.equality = c;
  }
  task.d_safe = number_or(t, "task", "d_safe", task.d_safe);
  task.d_elbow = number_or(t, "task", "d_elbow", task.d_elbow);
  const ObjectInHand object = read_object_in_hand(t, "task");
  task.object_in_hand = object.position;
  task.object_orientation_in_hand = object.orientation;
  return task;
}

/// `"solver"` (optional): `max_time_s` [s] (default kDefaultMaxTimeS) and `max_evaluations`
/// (an integer, default the library's); the library validates both (validate(SolverOptions)).
[[nodiscard]] inline SolverOptions read_solver_options(const json& request) {
  SolverOptions o;
  o.max_time_s = kDefaultMaxTimeS;
  const json* s = find_member(request, "solver");
  if (!s) return o;
  expect_object(*s, "solver");
  o.max_time_s = number_or(*s, "solver", "max_time_s", o.max_time_s);
  // An integer first (the conversion is the CLI's); its range is the library's.
  const double n = number_or(*s, "solver", "max_evaluations", o.max_evaluations);
  if (!(n >= 1 && n <= INT_MAX && n == std::floor(n)))
    throw Failure("solver.max_evaluations",
                  "must be an integer in [1, " + std::to_string(INT_MAX) + "]");
  o.max_evaluations = static_cast<int>(n);
  if (const Validation v = validate(o); !v) throw Failure(request_field(v.field), v.reason);
  return o;
}

}  // namespace ergohand::cli
