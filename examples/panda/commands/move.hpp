// SPDX-License-Identifier: BSD-3-Clause
/// @file
/// `ergohand_panda move --backend dry|sim|franka` (docs/panda.md §9): reads and checks the
/// whole request, plans the move (motion.hpp) before anything moves, runs it on the chosen
/// backend and answers with the run's summary; `--log FILE` writes one JSON line per cycle.
#pragma once

#include "../dry_backend.hpp"
#include "../json.hpp"
#include "../json_lines.hpp"
#include "../motion.hpp"
#if ERGOHAND_PANDA_HAVE_SIM
#include "../sim/sim_backend.hpp"
#endif
#if ERGOHAND_PANDA_HAVE_FRANKA
#include "../franka/franka_backend.hpp"
#endif

#include <memory>
#include <string>

namespace ergohand::panda::app {

/// The command line of `move`.
struct MoveCommandLine {
  std::string backend;         ///< "dry", "sim" or "franka"
  std::string host;            ///< franka: the robot's address
  std::string log;             ///< --log FILE, empty: none
  std::string input;           ///< --input FILE, empty: stdin
  bool error_recovery{false};  ///< franka: automaticErrorRecovery after a reflex
  bool no_realtime{false};     ///< franka: RealtimeConfig::kIgnore
};

/// A parsed `move` request.
struct MoveRequest {
  Scene scene;
  MoveGoal goal;
  Joints start_q{libfranka_start_posture()};  ///< [rad] (dry, sim)
  bool has_start_q{false};
  MoveOptions options;
  ImpedanceGains gains;
  bool has_gains{false};
};

/// Whether this build has the backend; "" or why not.
[[nodiscard]] inline std::string backend_missing(const std::string& b) {
  if (b == "dry") return "";
  if (b == "sim") {
#if ERGOHAND_PANDA_HAVE_SIM
    return "";
#else
    return "sim is not in this build: MuJoCo 2.2.2 was not found (install libmujoco-dev and "
           "libqhull-dev, then configure again)";
#endif
  }
  if (b == "franka") {
#if ERGOHAND_PANDA_HAVE_FRANKA
    return "";
#else
    return "franka is not in this build: libfranka 0.9.2 was not found "
           "(scripts/install-libfranka.sh, then configure with -DCMAKE_PREFIX_PATH=<prefix>)";
#endif
  }
  return "unknown backend " + cli::quote(b) + " (expected dry, sim or franka)";
}

/// `target`: a pose of G in R (approach and retreat backed off by the scene's distances), or
/// a `target` answer (its R_T_G, approach and retreat; its q_deg becomes IK's q_ref).
inline void read_goal(const json& request, MoveRequest& r) {
  const json& t = require_member(request, "", "target");
  expect_object(t, "target");
  if (!find_member(t, "R_T_G")) {
    r.goal = MoveGoal::backed_off(read_pose(t, "target"), r.scene.handover.approach_distance,
                                  r.scene.handover.retreat_distance);
  } else {
    if (const json* reach = find_member(t, "reachable");
        reach && reach->is_boolean() && !reach->get<bool>()) {
      const json* why = find_member(t, "message");
      throw Failure(
          "target.reachable",
          "the target answer says the Panda cannot reach it" +
              (why && why->is_string() ? " (" + why->get<std::string>() + ")" : std::string()));
    }
    r.goal.target = read_pose(t["R_T_G"], "target.R_T_G");
    r.goal.approach = read_pose(require_member(t, "target", "approach"), "target.approach");
    r.goal.retreat = read_pose(require_member(t, "target", "retreat"), "target.retreat");
    if (const json* q = find_member(t, "q_deg"); q && !q->is_null())
      r.options.ik.q_ref = read_joints_deg(*q, "target.q_deg");
  }
}

[[nodiscard]] inline MoveRequest read_move_request(const json& request, const MoveCommandLine& cl) {
  MoveRequest r;
  r.scene = read_scene(request, false);
  read_goal(request, r);
  const json* q = find_member(request, "start_q_deg");
  if (cl.backend == "franka") {
    if (q)
      throw Failure("start_q_deg",
                    "not used by --backend franka: the robot's measured posture is the start");
  } else {
    r.start_q = read_joints_deg(require_member(request, "", "start_q_deg"), "start_q_deg");
    r.has_start_q = true;
  }
  r.options.F_T_G = r.scene.F_T_G;
  r.options.limits = read_limits(request);
  r.options.release = cl.backend == "sim";
  if (const json* rel = find_member(request, "release")) {
    if (!rel->is_boolean())
      throw Failure("release", std::string("expected true or false, got ") + rel->type_name());
    r.options.release = rel->get<bool>();
  }
  r.options.hold_s = cli::number_or(request, "", "hold_s", r.options.hold_s);
  if (!(r.options.hold_s >= 0.0 && r.options.hold_s <= 600.0))
    throw Failure("hold_s", num(r.options.hold_s) + " s is outside [0, 600] s");
  r.has_gains = find_member(request, "gains") != nullptr;
  r.gains = read_gains(request);
  r.options.validate();
  return r;
}

/// Plans once before anything moves (dry, sim: from start_q; franka: the reachability of the
/// target and the approach pose from q_ref, the start being the robot's).
/// @throws Failure("target" | "start_q_deg", reason) for a move that cannot be made
inline void check_before_moving(const MoveRequest& r) {
  if (r.has_start_q) {
    const MovePlan p = plan_move(r.start_q, r.goal, r.options);
    if (p.ok()) return;
    throw Failure(p.status == MoveStatus::StartOutsideLimits ? "start_q_deg" : "target",
                  std::string(to_string(p.status)) + ": " + p.message);
  }
  const IkOptions& ik = r.options.ik;
  const Reachability at = check_reachability(r.goal.target, r.options.F_T_G, ik.q_ref, ik);
  if (!at.reachable) throw Failure("target", "unreachable: target: " + at.message);
  IkOptions near = ik;
  near.q_ref = at.ik.q;
  const Reachability ap = check_reachability(r.goal.approach, r.options.F_T_G, at.ik.q, near);
  if (!ap.reachable) throw Failure("target", "unreachable: approach: " + ap.message);
}

/// --log: one JSON line per cycle (json_lines.hpp).
class JsonLinesLog final : public CycleLog {
 public:
  /// @throws Failure("--log", …) when the file cannot be created
  explicit JsonLinesLog(const std::string& path) {
    if (const std::string why = file_.open(path); !why.empty())
      throw Failure("--log", "cannot open " + cli::quote(path) + " for writing: " + why);
  }

  void record(const CycleRecord& c) override {
    file_.text("{\"t_s\":");
    file_.number(c.t_s);
    file_.text(",\"phase\":");
    file_.string(to_string(c.phase));
    file_.text(",\"commanded\":");
    file_.pose(pose_array(c.commanded));
    file_.text(",\"measured\":");
    file_.pose(pose_array(c.measured));
    file_.text(",\"q_deg\":");
    file_.array(rad_to_deg(c.q));
    if (c.has_tau) {
      file_.text(",\"tau\":");
      file_.array(c.tau);
    }
    file_.text("}\n");
  }
  /// Flushes and closes. @return false on a write error
  bool close() { return file_.close(); }

 private:
  JsonLinesFile file_;
};

/// The summary line of §9: non-finite final errors (no cycle ran) are null.
[[nodiscard]] inline json summary_to_json(const RunSummary& s) {
  const auto finite_or_null = [](double x) { return std::isfinite(x) ? json(x) : json(nullptr); };
  const CommandStats& m = s.max_commanded;
  return {{"status", to_string(s.status)},
          {"duration_s", s.duration_s},
          {"final_position_error_m", finite_or_null(s.final_position_error_m)},
          {"final_rotation_error_deg", finite_or_null(s.final_rotation_error_deg)},
          {"max_tracking_error_m", s.max_tracking_error_m},
          {"max_commanded",
           {{"v", m.v}, {"a", m.a}, {"j", m.j}, {"w", m.w}, {"alpha", m.alpha}, {"zeta", m.zeta}}},
          {"limit_violations", s.limit_violations},
          {"cycles", s.cycles},
          {"overruns", s.overruns},
          {"message", s.message}};
}

/// Runs the checked request on the backend. @return the summary
[[nodiscard]] inline RunSummary run_move(const MoveRequest& r, const MoveCommandLine& cl,
                                         CycleLog* log) {
  MoveSource source(r.goal, r.options);
  if (cl.backend == "dry") {
    DryOptions o;
    o.F_T_G = r.options.F_T_G;
    DryBackend backend(r.start_q, o);
    return backend.run(source, log);
  }
#if ERGOHAND_PANDA_HAVE_SIM
  if (cl.backend == "sim") {
    sim::SimOptions o;
    o.model.F_T_G = r.options.F_T_G;
    if (r.scene.has_obj_T_G) o.model.G_T_obj = r.scene.handover.obj_T_G.inverse();
    o.gains = r.gains;
    o.start_q = r.start_q;
    sim::SimBackend backend(o);
    return backend.run(source, log);
  }
#endif
#if ERGOHAND_PANDA_HAVE_FRANKA
  if (cl.backend == "franka") {
    FrankaOptions o;
    o.host = cl.host;
    o.F_T_G = r.options.F_T_G;
    o.automatic_error_recovery = cl.error_recovery;
    o.enforce_realtime = !cl.no_realtime;
    if (r.has_gains) {
      for (int i = 0; i < 3; ++i) {
        o.cartesian_stiffness[static_cast<std::size_t>(i)] = r.gains.translational_stiffness;
        o.cartesian_stiffness[static_cast<std::size_t>(i + 3)] = r.gains.rotational_stiffness;
      }
    }
    FrankaBackend backend(o);
    return backend.run(source, log);
  }
#endif
  throw Failure("--backend", backend_missing(cl.backend));
}

}  // namespace ergohand::panda::app
