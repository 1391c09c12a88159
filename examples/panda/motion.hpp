// SPDX-License-Identifier: BSD-3-Clause
/// @file
/// The handover move (docs/panda.md §6): from the start posture to the approach pose in joint
/// space (a double-S s(t) from start_q to the IK solution of the approach pose; its FK is the
/// Cartesian command), a straight Cartesian line (ergohand::PoseTrajectory) to the target,
/// a hold, then optionally release and a straight retreat. Both legs are time-scaled so that
/// every 1 kHz command keeps the Cartesian limits given and a fraction of the joint limits by
/// backward Euler, the rule the robot applies. plan_move() gives a value; MoveSource streams
/// it as a CommandSource.
#pragma once

#include <ergohand/trajectory.hpp>
#include <ergohand/types.hpp>
#include "backend.hpp"
#include "command_check.hpp"
#include "ik.hpp"
#include "kinematics.hpp"
#include "motion_legs.hpp"

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

namespace ergohand::panda {

/// Outcome of plan_move().
enum class MoveStatus { Planned, StartOutsideLimits, InvalidGoal, Unreachable, PlanFailed };

/// snake_case name: "planned", "start_outside_limits", "invalid_goal", "unreachable",
/// "plan_failed".
[[nodiscard]] constexpr const char* to_string(MoveStatus s) noexcept {
  switch (s) {
    case MoveStatus::Planned:
      return "planned";
    case MoveStatus::StartOutsideLimits:
      return "start_outside_limits";
    case MoveStatus::InvalidGoal:
      return "invalid_goal";
    case MoveStatus::Unreachable:
      return "unreachable";
    case MoveStatus::PlanFailed:
      return "plan_failed";
  }
  return "unknown";
}

/// A planned move. Times are from the start of the motion [s].
struct MovePlan {
  MoveStatus status{MoveStatus::PlanFailed};
  std::string message;  ///< why not, when not Planned
  MoveOptions options;
  Joints start_q{Joints::Zero()}, approach_q{Joints::Zero()}, target_q{Joints::Zero()};
  double t_transfer{0.0};  ///< end of the joint-space leg (at the approach pose)
  double t_approach{0.0};  ///< end of the line (at the target)
  double t_hold{0.0};      ///< end of the hold
  double t_release{0.0};   ///< end of the wait after the release (= t_hold without release)
  double t_retreat{0.0};   ///< end of the retreat (= t_release without release)
  double t_end{0.0};       ///< the last command (after settle_s)
  ergohand::detail::JerkProfile<double> transfer;  ///< s(t) of the joint-space leg, 0 → 1
  PoseTrajectoryd line, retreat_line;
  std::vector<Joints> line_q, retreat_q;  ///< IK along the lines, one per ms
  [[nodiscard]] bool ok() const noexcept { return status == MoveStatus::Planned; }
};

/// Plans the move from `start_q` to `goal`. Every failure is a value (status and message);
/// throws Error only for invalid options (MoveOptions::validate). Real-time: no.
[[nodiscard]] inline MovePlan plan_move(const Joints& start_q, const MoveGoal& goal,
                                        const MoveOptions& o = {}) {
  o.validate();
  MovePlan p;
  p.options = o;
  p.start_q = start_q;
  const auto fail = [&p](MoveStatus s, std::string m) {
    p.status = s;
    p.message = std::move(m);
    return p;
  };
  const Joints m = joint_margins(start_q, o.joint_limits);
  for (int i = 0; i < 7; ++i)
    if (!std::isfinite(start_q(i)) || m(i) < 0.0)
      return fail(MoveStatus::StartOutsideLimits,
                  "start_q: joint " + std::to_string(i + 1) + " = " + detail::num(start_q(i)) +
                      " rad is outside [" + detail::num(o.joint_limits.q_min(i)) + ", " +
                      detail::num(o.joint_limits.q_max(i)) + "] rad");
  const std::pair<const char*, const Isometry3d*> poses[] = {
      {"target", &goal.target}, {"approach", &goal.approach}, {"retreat", &goal.retreat}};
  for (const auto& [name, T] : poses) {
    const Eigen::Matrix3d R = T->linear();
    if (!T->matrix().allFinite() || !R.isUnitary(1e-6) || R.determinant() < 0.0)
      return fail(MoveStatus::InvalidGoal, std::string(name) + ": not a finite rigid transform");
  }
  // The target: IK toward q_ref from the start; the line back from it to the approach pose
  // by continuation, so that both are on the same branch.
  const Reachability rt = check_reachability(goal.target, o.F_T_G, start_q, o.ik);
  if (!rt.reachable) return fail(MoveStatus::Unreachable, "target: " + rt.message);
  p.target_q = rt.ik.q;
  if (std::string e = detail::plan_line(goal.approach, goal.target, p.target_q, true, o, "approach",
                                        p.line, p.line_q);
      !e.empty()) {
    // Else forward from an IK solution of the approach pose near the target's joints.
    IkOptions near = o.ik;
    near.q_ref = p.target_q;
    const Reachability ra = check_reachability(goal.approach, o.F_T_G, p.target_q, near);
    if (!ra.reachable) return fail(MoveStatus::Unreachable, "approach: " + ra.message);
    if (!detail::plan_line(goal.approach, goal.target, ra.ik.q, false, o, "approach", p.line,
                           p.line_q)
             .empty())
      return fail(MoveStatus::Unreachable, e);
  }
  p.approach_q = p.line_q.front();
  p.target_q = p.line_q.back();
  // Transfer: s from 0 to 1 by the time-optimal double-S profile under limits on ṡ, s̈, s⃛,
  // first those that keep every joint within joint_fraction of its limits; then each is cut by
  // its ratio of the 1 kHz stream's Cartesian peaks (5.1) to safety × limits until all are
  // within; if that stalls, the whole profile is slowed uniformly (limits × c, c², c³: the
  // same profile, stretched by 1/c in time, whose peaks scale as c, c², c³).
  const Joints delta = (p.approach_q - start_q).cwiseAbs();
  const JointLimits& jl = o.joint_limits;
  const double f = o.joint_fraction;
  ergohand::detail::AxisLimits<double> sl{1e3, 1e6, 1e9};
  for (int i = 0; i < 7; ++i) {
    if (!(delta(i) > 0.0)) continue;
    sl.v = std::min(sl.v, f * jl.dq_max(i) / delta(i));
    sl.a = std::min(sl.a, f * jl.ddq_max(i) / delta(i));
    sl.j = std::min(sl.j, f * jl.dddq_max(i) / delta(i));
  }
  if (delta.maxCoeff() > 0.0) {
    const Isometry3d start_pose = tcp_pose(start_q, o.F_T_G);
    bool within = false;
    for (int it = 0; it < 24 && !within; ++it) {
      p.transfer = ergohand::detail::plan_axis(0.0, 0.0, 0.0, 1.0, sl);
      CommandChecker c(start_pose, start_q, o.limits, jl);
      const long n = static_cast<long>(std::ceil(p.transfer.duration() / kControlPeriod)) + 1;
      for (long k = 0; k <= n; ++k)
        c.command(detail::transfer_pose(start_q, p.approach_q, p.transfer,
                                        static_cast<double>(k) * kControlPeriod, o.F_T_G));
      const std::array<double, 3> r = detail::peak_ratios(c.max_commanded(), o.limits, o.safety);
      within = r[0] <= 1.0 && r[1] <= 1.0 && r[2] <= 1.0;
      if (within) break;
      if (it < 12) {
        if (r[0] > 1.0) sl.v /= 1.01 * r[0];
        if (r[1] > 1.0) sl.a /= 1.01 * r[1];
        if (r[2] > 1.0) sl.j /= 1.01 * r[2];
      } else {
        const double cut = 1.0 / (1.01 * std::max({r[0], std::sqrt(r[1]), std::cbrt(r[2]), 1.0}));
        sl = {sl.v * cut, sl.a * cut * cut, sl.j * cut * cut * cut};
      }
    }
    if (!within)
      return fail(MoveStatus::PlanFailed,
                  "transfer: no time scaling keeps the Cartesian limits of the joint-space leg");
  }
  p.t_transfer = std::ceil(p.transfer.duration() / kControlPeriod) * kControlPeriod;
  p.t_approach = p.t_transfer + p.line.duration();
  p.t_hold = p.t_approach + o.hold_s;
  p.t_release = p.t_retreat = p.t_hold;
  if (o.release) {
    p.t_release = p.t_hold + o.release_s;
    const Isometry3d target_end(p.line.sample(p.line.duration()).pose);
    if (std::string e = detail::plan_line(target_end, goal.retreat, p.line_q.back(), false, o,
                                          "retreat", p.retreat_line, p.retreat_q);
        !e.empty())
      return fail(MoveStatus::Unreachable, e);
    p.t_retreat = p.t_release + p.retreat_line.duration();
  }
  p.t_end = p.t_retreat + o.settle_s;
  p.status = MoveStatus::Planned;
  return p;
}

/// The command of `plan` at time t (no gripper or end flags: MoveSource sets them).
/// Real-time: yes (noexcept, no allocation).
inline void sample_move(const MovePlan& p, double t, Command& out) noexcept {
  const auto q_at = [](const std::vector<Joints>& qs, double tl) -> const Joints& {
    const long k = std::lround(std::max(tl, 0.0) / kControlPeriod);
    return qs[static_cast<std::size_t>(std::min<long>(k, static_cast<long>(qs.size()) - 1))];
  };
  out.has_q_d = true;
  if (t < p.t_transfer) {
    out.phase = Phase::Transfer;
    detail::sample_transfer(p.start_q, p.approach_q, p.transfer, t, p.options.F_T_G, out.sample,
                            out.q_d);
  } else if (t < p.t_approach) {
    out.phase = Phase::Approach;
    p.line.sample(t - p.t_transfer, out.sample);
    out.q_d = q_at(p.line_q, t - p.t_transfer);
  } else if (t < p.t_hold + 0.5 * kControlPeriod || !p.options.release) {
    out.phase = Phase::Hold;
    p.line.sample(p.line.duration(), out.sample);
    out.q_d = p.target_q;
  } else if (t < p.t_release) {
    out.phase = Phase::Release;
    p.line.sample(p.line.duration(), out.sample);
    out.q_d = p.target_q;
  } else {
    out.phase = Phase::Retreat;
    p.retreat_line.sample(t - p.t_release, out.sample);
    out.q_d = q_at(p.retreat_q, t - p.t_release);
  }
}

/// Streams a move as a CommandSource: plans in begin() from the start state's joints, then
/// samples at the accumulated time; end_of_hold on the first cycle at or after t_hold (still
/// in the hold phase); the gripper is told Release on the first cycle of the release phase;
/// finished on the first cycle at or after t_end.
class MoveSource final : public CommandSource {
 public:
  MoveSource(MoveGoal goal, MoveOptions options)
      : goal_(std::move(goal)), options_(std::move(options)) {
    options_.validate();
  }

  [[nodiscard]] StartResult begin(const RobotState& start) override {
    plan_ = plan_move(start.q, goal_, options_);
    hold_ended_ = released_ = false;
    last_orientation_ = Eigen::Quaterniond::Identity();
    if (!plan_.ok()) return {false, plan_.message};
    return {};
  }

  void next(const RobotState& state, Command& out) noexcept override {
    constexpr double eps = 1e-9;  // [s] rounding of the accumulated time
    const double t = state.t_s;
    sample_move(plan_, t, out);
    // Sign continuity of the quaternion (the transfer leg's comes from a rotation matrix).
    if (last_orientation_.coeffs().dot(out.sample.orientation.coeffs()) < 0.0)
      out.sample.orientation.coeffs() = -out.sample.orientation.coeffs();
    last_orientation_ = out.sample.orientation;
    out.gripper = GripperCommand::None;
    out.end_of_hold = false;
    if (!hold_ended_ && t >= plan_.t_hold - eps) out.end_of_hold = hold_ended_ = true;
    if (out.phase == Phase::Release && !released_) {
      out.gripper = GripperCommand::Release;
      released_ = true;
    }
    out.finished = t >= plan_.t_end - eps;
  }

  /// The plan of the last begin().
  [[nodiscard]] const MovePlan& plan() const noexcept { return plan_; }

 private:
  MoveGoal goal_;
  MoveOptions options_;
  MovePlan plan_;
  bool hold_ended_{false}, released_{false};
  Eigen::Quaterniond last_orientation_{Eigen::Quaterniond::Identity()};
};

}  // namespace ergohand::panda
