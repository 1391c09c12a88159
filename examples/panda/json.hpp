// SPDX-License-Identifier: BSD-3-Clause
/// @file
/// JSON readers and writers of `ergohand_panda` (docs/panda.md §9), on top of the `ergohand`
/// tool's (examples/cli/json): poses `{"position": [3], "quaternion_wxyz": [4]}`, joint vectors
/// in degrees, the scene, the Cartesian limits and the impedance gains. Every reader throws
/// cli::Failure(field, reason) naming the request path; degrees become radians here.
#pragma once

#include <ergohand/handover_target.hpp>
#include "cli/failure.hpp"
#include "cli/json/pose.hpp"
#include "cli/json/read.hpp"
#include "cli/json/value.hpp"
#include "cli/json/write.hpp"
#include "impedance_gains.hpp"
#include "kinematics.hpp"

#include <cmath>
#include <string>

namespace ergohand::panda::app {

using cli::expect_object;
using cli::Failure;
using cli::find_member;
using cli::json;
using cli::member_path;
using cli::pose_or;
using cli::read_number;
using cli::read_pose;
using cli::read_vector;
using cli::require_member;

/// `x` with up to 6 significant digits, for messages (cli::six_digits()).
[[nodiscard]] inline std::string num(double x) { return cli::six_digits(x); }

/// `[7]` joint angles [deg] → [rad], each within the Panda's limits.
/// @throws Failure naming `field` or `field[i]`, with the limits in degrees
[[nodiscard]] inline Joints read_joints_deg(const json& j, const std::string& field,
                                            const JointLimits& limits = JointLimits::panda()) {
  const Joints deg = read_vector<7>(j, field);
  const Joints q = deg_to_rad(deg);
  const Joints m = joint_margins(q, limits);
  for (int i = 0; i < 7; ++i)
    if (!(m(i) >= 0.0))
      throw Failure(field + "[" + std::to_string(i) + "]",
                    "joint " + std::to_string(i + 1) + " = " + num(deg(i)) +
                        " deg is outside the Panda's limits [" + num(rad_to_deg(limits.q_min(i))) +
                        ", " + num(rad_to_deg(limits.q_max(i))) + "] deg");
  return q;
}

/// Joint angles [rad] as a `[7]` array in degrees.
[[nodiscard]] inline json joints_deg_json(const Joints& q) { return cli::to_json(rad_to_deg(q)); }

/// The scene of a request: `R_T_B`, `H_T_obj`, `obj_T_G`, `F_T_G` (poses), and the optional
/// back-off distances `approach_distance`, `retreat_distance` [m] (default 0.10).
struct Scene {
  HandoverScened handover;
  Isometry3d F_T_G{default_F_T_G()};
  bool has_R_T_B{false}, has_obj_T_G{false};
};

/// Reads `scene` (an object; absent: every default). `R_T_B` and `obj_T_G` are required
/// when `require_handover` (the target command: calibration and grip are never guessed);
/// `H_T_obj` defaults to identity, `F_T_G` to default_F_T_G() (2F-85 on the flange).
/// The library checks plausibility (validate(HandoverScene)), named `scene.<member>`.
[[nodiscard]] inline Scene read_scene(const json& request, bool require_handover) {
  Scene s;
  const json* m = find_member(request, "scene");
  if (!m) {
    if (require_handover) throw Failure("scene", "is required");
    return s;
  }
  const json& j = expect_object(*m, "scene");
  s.handover = cli::read_handover_scene(j, require_handover, s.handover.H_T_obj, {"F_T_G"});
  s.has_R_T_B = find_member(j, "R_T_B") != nullptr;
  s.has_obj_T_G = find_member(j, "obj_T_G") != nullptr;
  s.F_T_G = pose_or(j, "scene", "F_T_G", s.F_T_G);
  if (const Validation v = validate_rigid_transform(s.F_T_G, "scene.F_T_G", 0.5); !v)
    throw Failure(v.field, v.reason);
  return s;
}

/// `limits` (optional; default the comfort preset, for moving near people): `"preset":
/// "comfort" | "panda"`, then any of velocity [m/s], acceleration [m/s²], jerk [m/s³],
/// angular_velocity [rad/s], angular_acceleration [rad/s²], angular_jerk [rad/s³], each
/// positive and no higher than the Panda's (CartesianLimits::panda()).
[[nodiscard]] inline CartesianLimitsd read_limits(const json& request) {
  CartesianLimitsd lim = CartesianLimitsd::comfort();
  const json* m = find_member(request, "limits");
  if (!m) return lim;
  const json& l = expect_object(*m, "limits");
  if (const json* p = find_member(l, "preset")) {
    static constexpr const char* kNames[] = {"comfort", "panda"};
    if (cli::read_choice(*p, "limits.preset", "preset", kNames, "comfort or panda") == 1)
      lim = CartesianLimitsd::panda();
  }
  const CartesianLimitsd panda = CartesianLimitsd::panda();
  struct Field {
    const char* name;
    double* value;
    double cap;
    const char* unit;
  };
  const Field fields[] = {
      {"velocity", &lim.velocity, panda.velocity, "m/s"},
      {"acceleration", &lim.acceleration, panda.acceleration, "m/s²"},
      {"jerk", &lim.jerk, panda.jerk, "m/s³"},
      {"angular_velocity", &lim.angular_velocity, panda.angular_velocity, "rad/s"},
      {"angular_acceleration", &lim.angular_acceleration, panda.angular_acceleration, "rad/s²"},
      {"angular_jerk", &lim.angular_jerk, panda.angular_jerk, "rad/s³"}};
  for (const auto& [key, value] : l.items()) {
    bool known = key == "preset";
    for (const Field& f : fields) known = known || key == f.name;
    if (!known)
      throw Failure(member_path("limits", key.c_str()),
                    "unknown member (expected preset, velocity, acceleration, jerk, "
                    "angular_velocity, angular_acceleration, angular_jerk)");
  }
  for (const Field& f : fields) {
    *f.value = cli::number_or(l, "limits", f.name, *f.value);
    const std::string field = member_path("limits", f.name);
    if (!(*f.value > 0.0)) throw Failure(field, "must be positive, got " + num(*f.value));
    if (*f.value > f.cap)
      throw Failure(field, num(*f.value) + " " + f.unit + " is above the Panda's limit of " +
                               num(f.cap) + " " + f.unit);
  }
  return lim;
}

/// `gains` (optional): the impedance law's gains (ImpedanceGains; defaults documented there).
/// A stiffness given without its damping gets the critical damping 2·√K. A translational or
/// rotational damping given means damping_ratio 0 (those dampings are used); both together
/// are refused.
[[nodiscard]] inline ImpedanceGains read_gains(const json& request) {
  ImpedanceGains g;
  const json* m = find_member(request, "gains");
  if (!m) return g;
  const json& j = expect_object(*m, "gains");
  struct Pair {
    const char* stiffness;
    const char* damping;
    double* k;
    double* d;
  };
  const Pair pairs[] = {
      {"translational_stiffness", "translational_damping", &g.translational_stiffness,
       &g.translational_damping},
      {"rotational_stiffness", "rotational_damping", &g.rotational_stiffness,
       &g.rotational_damping},
      {"nullspace_stiffness", "nullspace_damping", &g.nullspace_stiffness, &g.nullspace_damping}};
  for (const auto& [key, value] : j.items()) {
    bool known = key == "regularisation" || key == "damping_ratio";
    for (const Pair& p : pairs) known = known || key == p.stiffness || key == p.damping;
    if (!known) throw Failure(member_path("gains", key.c_str()), "unknown gain");
  }
  for (const Pair& p : pairs) {
    *p.k = cli::number_or(j, "gains", p.stiffness, *p.k);
    if (find_member(j, p.stiffness) && !find_member(j, p.damping) && *p.k >= 0.0)
      *p.d = 2.0 * std::sqrt(*p.k);
    *p.d = cli::number_or(j, "gains", p.damping, *p.d);
  }
  g.regularisation = cli::number_or(j, "gains", "regularisation", g.regularisation);
  const bool task_damping =
      find_member(j, "translational_damping") || find_member(j, "rotational_damping");
  if (task_damping && find_member(j, "damping_ratio"))
    throw Failure("gains.damping_ratio",
                  "cannot be combined with translational_damping or rotational_damping (the "
                  "ratio designs both from the arm's inertia)");
  g.damping_ratio =
      cli::number_or(j, "gains", "damping_ratio", task_damping ? 0.0 : g.damping_ratio);
  validate(g);  // Error("gains.<name>", …)
  return g;
}

}  // namespace ergohand::panda::app
