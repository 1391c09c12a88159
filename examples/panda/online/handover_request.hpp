// SPDX-License-Identifier: BSD-3-Clause
/// @file
/// The request of `ergohand_panda handover` (docs/cli.md, "ergohand_panda handover"): the person
/// and the task as for `ergohand solve` (subject optional: without it the model comes from the
/// stream), the `scene` of `ergohand_panda target`, `start_q_deg` (dry, sim), the Cartesian
/// `limits` and `gains` of `ergohand_panda move`, and the `session` parameters. Every reader is
/// the existing one of examples/cli/json and examples/panda/json.hpp; a bad field throws
/// cli::Failure naming its request path (exit 2).
#pragma once

#include <ergohand/online/session_types.hpp>
#include <ergohand/problem.hpp>
#include "../json.hpp"
#include "cli/json/model.hpp"

#include <optional>
#include <string>

namespace ergohand::panda::app {

/// A parsed `handover` request.
struct HandoverRequest {
  /// The request's subject; nullopt: the model from the stream (type 13 and γ).
  std::optional<Anthropometryd> subject;
  Side side{Side::Right};
  JointMap joint_map{JointMap::Anatomical};
  /// Everything but the arm (set when the model is known) and q_measured (each sample's).
  HandoverProblemd problem;
  SolverOptions solver;
  Scene scene;
  Joints start_q{libfranka_start_posture()};  ///< [rad] dry, sim
  bool has_start_q{false};
  Joints q_ref{libfranka_start_posture()};  ///< IK's reference for the reachability check [rad]
  SessionParameters session;
  ImpedanceGains gains;
  bool has_gains{false};
  int calibration_samples{30};  ///< poses for the carrying-angle estimate (model from stream)
};

/// The wall-time budget of one online solve when the request gives none [s]: a solve slower
/// than the watchdog's 100 ms is of no use to a moving person (docs/online.md §4).
inline constexpr double kOnlineMaxTimeS = 0.1;

/// `session` (optional): SessionParameters with angles in degrees. Every member is optional
/// (the library's defaults, docs/online.md §2); unknown members are refused. The Cartesian
/// limits are the request's top-level `limits` (read_limits, as for `move`).
[[nodiscard]] inline SessionParameters read_session(const json& request) {
  SessionParameters p;
  p.limits = read_limits(request);
  const json* m = find_member(request, "session");
  if (!m) return p;
  const json& s = expect_object(*m, "session");
  constexpr double kDeg = 180.0 / kPi<double>;
  using L = SessionLimits;
  struct Field {
    const char* name;
    double* value;
    double scale;    ///< request unit → library unit
    double max_deg;  ///< for the degree fields: the library's bound in degrees; 0: none
  };
  const Field fields[] = {
      {"hysteresis_position_m", &p.hysteresis_position_m, 1.0, 0.0},
      {"hysteresis_angle_deg", &p.hysteresis_angle_rad, 1.0 / kDeg, L::kMaxHysteresisAngle * kDeg},
      {"watchdog_s", &p.watchdog_s, 1.0, 0.0},
      {"abort_s", &p.abort_s, 1.0, 0.0},
      {"grasp_radius_m", &p.grasp_radius_m, 1.0, 0.0},
      {"grasp_dwell_s", &p.grasp_dwell_s, 1.0, 0.0},
      {"grasp_force_n", &p.grasp_force_n, 1.0, 0.0},
      {"release_s", &p.release_s, 1.0, 0.0},
      {"arrival_tolerance_m", &p.arrival_tolerance_m, 1.0, 0.0},
      {"arrival_timeout_s", &p.arrival_timeout_s, 1.0, 0.0},
      {"max_joint_speed_deg_s", &p.max_joint_speed_rad_s, 1.0 / kDeg, L::kMaxJointSpeed * kDeg},
      {"rom_margin_deg", &p.rom_margin_rad, 1.0 / kDeg, L::kMaxRomMargin * kDeg}};
  for (const auto& [key, value] : s.items()) {
    bool known = false;
    for (const Field& f : fields) known = known || key == f.name;
    if (!known)
      throw Failure(member_path("session", key.c_str()),
                    "unknown member (expected hysteresis_position_m, hysteresis_angle_deg, "
                    "watchdog_s, abort_s, grasp_radius_m, grasp_dwell_s, grasp_force_n, "
                    "release_s, arrival_tolerance_m, arrival_timeout_s, max_joint_speed_deg_s, "
                    "rom_margin_deg)");
  }
  for (const Field& f : fields) {
    const json* v = find_member(s, f.name);
    if (!v) continue;
    const std::string field = member_path("session", f.name);
    const double x = read_number(*v, field);
    // The degree fields are checked here, so that the message is in the request's unit.
    if (f.max_deg > 0.0) {
      const bool open_lo = std::string(f.name) == "max_joint_speed_deg_s";
      if (x < 0.0 || (open_lo && x == 0.0) || x > f.max_deg)
        throw Failure(
            field, num(x) + " is outside " + (open_lo ? "(" : "[") + "0, " + num(f.max_deg) + "]");
    }
    *f.value = x * f.scale;
  }
  if (const Validation v = validate(p); !v) {
    // session.limits.<name> is the request's limits.<name>
    const std::string prefix = "session.limits.";
    throw Failure(
        v.field.rfind(prefix, 0) == 0 ? "limits." + v.field.substr(prefix.size()) : v.field,
        v.reason);
  }
  return p;
}

/// Reads and checks the whole request (nothing listens or moves before it passed).
/// @param backend "dry", "sim" or "franka" (start_q_deg: required for dry and sim, refused for
///        franka)
[[nodiscard]] inline HandoverRequest read_handover_request(const json& request,
                                                           const std::string& backend) {
  HandoverRequest r;
  r.side = cli::read_side(request);
  r.joint_map = cli::read_joint_map(request);
  HandoverProblemd& p = r.problem;
  if (find_member(request, "subject")) {
    r.subject = cli::read_subject(request, r.side);
    if (const Validation v = validate(*r.subject, r.side); !v)
      throw Failure(cli::request_field(v.field), v.reason);
    p.arm = make_arm_model(*r.subject, r.side, r.joint_map);
  } else {
    // A stand-in for the checks below; the stream's model replaces it.
    p.arm = make_arm_model(from_stature(1.75, r.side), r.side, r.joint_map);
  }
  p.impairment = cli::read_impairment(request);
  p.range_of_motion = cli::read_range_of_motion(request);
  if (find_member(request, "q_nominal_deg"))
    p.terms.q_nominal = cli::read_joints_deg(request, "q_nominal_deg");
  p.terms.alpha = cli::number_or(request, "", "alpha", p.terms.alpha);
  if (const json* zeta = find_member(request, "zeta_deg"))
    p.zeta = deg_to_rad(read_number(*zeta, "zeta_deg"));
  p.task = cli::read_task(request);
  if (find_member(request, "q_measured_deg"))
    throw Failure("q_measured_deg", "comes from the stream, not from the request");
  if (const Validation v = validate(p); !v) throw Failure(cli::request_field(v.field), v.reason);

  r.solver = cli::read_solver_options(request);
  const json* solver = find_member(request, "solver");
  if (!solver || !find_member(*solver, "max_time_s")) r.solver.max_time_s = kOnlineMaxTimeS;

  r.scene = read_scene(request, true);
  if (!find_member(*find_member(request, "scene"), "H_T_obj"))
    r.scene.handover.H_T_obj = object_pose_in_hand(p.task);

  const json* q = find_member(request, "start_q_deg");
  if (backend == "franka") {
    if (q)
      throw Failure("start_q_deg",
                    "not used by --backend franka: the robot's measured posture is the start");
  } else {
    r.start_q = read_joints_deg(require_member(request, "", "start_q_deg"), "start_q_deg");
    r.has_start_q = true;
    r.q_ref = r.start_q;
  }
  if (const json* ref = find_member(request, "q_ref_deg"))
    r.q_ref = read_joints_deg(*ref, "q_ref_deg");

  r.session = read_session(request);
  r.has_gains = find_member(request, "gains") != nullptr;
  r.gains = read_gains(request);

  if (const json* n = find_member(request, "calibration_samples")) {
    const double x = read_number(*n, "calibration_samples");
    if (!(x >= 1 && x <= 10000 && x == std::floor(x)))
      throw Failure("calibration_samples", "must be an integer in [1, 10000], got " + num(x));
    if (r.subject)
      throw Failure("calibration_samples",
                    "only without a subject (the carrying angle is then measured from the stream)");
    r.calibration_samples = static_cast<int>(x);
  }
  return r;
}

}  // namespace ergohand::panda::app
