// SPDX-License-Identifier: BSD-3-Clause
// The move planner and its sampling (motion.hpp, motion_legs.hpp; docs/panda.md §5), compiled
// once in ergohand_panda_core.
#include "motion.hpp"

#include "command_check.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

namespace ergohand::panda {

namespace detail {
namespace {

/// The joint-space leg at time t: q = q0 + s(t)·(q1 − q0) with s from `prof` (a double-S
/// profile from 0 to 1, at rest at both ends), and the TCP sample (pose, twist J·q̇,
/// acceleration J·q̈ + J̇·q̇ with J̇·q̇ by a central difference, jerk ≈ J·q⃛). Real-time: yes.
void sample_transfer(const Joints& q0, const Joints& q1,
                     const ergohand::detail::JerkProfile<double>& prof, double t,
                     const Isometry3d& F_T_G, TrajectorySample<double>& out, Joints& q) noexcept {
  const ergohand::detail::AxisState<double> s = prof.at(t);
  const Joints dq_path = q1 - q0;
  q = q0 + s.p * dq_path;
  const Joints dq = s.v * dq_path, ddq = s.a * dq_path, dddq = s.j * dq_path;
  Isometry3d T_G, T_unused;
  Jacobian J, Jp, Jm;
  tcp_pose_and_jacobian(q, F_T_G, T_G, J);
  constexpr double h = 1e-4;  // [s] along q̇
  tcp_pose_and_jacobian(q + h * dq, F_T_G, T_unused, Jp);
  tcp_pose_and_jacobian(q - h * dq, F_T_G, T_unused, Jm);
  const Vector6 V = J * dq, A = J * ddq + (Jp - Jm) * dq / (2.0 * h), Jk = J * dddq;
  out.pose = T_G.matrix();
  out.position = T_G.translation();
  out.orientation = Eigen::Quaterniond(T_G.linear());
  out.velocity = V.head<3>();
  out.angular_velocity = V.tail<3>();
  out.acceleration = A.head<3>();
  out.angular_acceleration = A.tail<3>();
  out.jerk = Jk.head<3>();
  out.angular_jerk = Jk.tail<3>();
}

/// Only the pose of sample_transfer (R_T_G as a 4 × 4 matrix). Real-time: yes.
[[nodiscard]] Eigen::Matrix4d transfer_pose(const Joints& q0, const Joints& q1,
                                            const ergohand::detail::JerkProfile<double>& prof,
                                            double t, const Isometry3d& F_T_G) noexcept {
  return tcp_pose(q0 + prof.at(t).p * (q1 - q0), F_T_G).matrix();
}

/// Ratios of the commanded backward-Euler peaks to safety × their limits: velocity,
/// acceleration, jerk (each the larger of the translational and the rotational one).
std::array<double, 3> peak_ratios(const CommandStats& m, const CartesianLimits<double>& l,
                                  double safety) {
  return {std::max(m.v / l.velocity, m.w / l.angular_velocity) / safety,
          std::max(m.a / l.acceleration, m.alpha / l.angular_acceleration) / safety,
          std::max(m.j / l.jerk, m.zeta / l.angular_jerk) / safety};
}

/// %.4g of x.
std::string num(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", x);
  return b;
}

/// Every limit times f.
CartesianLimits<double> scaled(const CartesianLimits<double>& l, double f) noexcept {
  return {f * l.velocity,         f * l.acceleration,         f * l.jerk,
          f * l.angular_velocity, f * l.angular_acceleration, f * l.angular_jerk};
}

/// A straight line from `from` to `to` at rest, with IK every ms by continuation from the
/// joints `q_anchor` at its start (or, when `anchor_at_end`, at its end, walking backwards),
/// slowed down (time stretched by 2, up to 5 times) until its joints keep joint_fraction × the
/// joint limits by backward Euler. Empty message on success.
std::string plan_line(const Isometry3d& from, const Isometry3d& to, const Joints& q_anchor,
                      bool anchor_at_end, const MoveOptions& o, const char* what,
                      PoseTrajectoryd& line, std::vector<Joints>& qs) {
  CartesianStated start;
  start.position = from.translation();
  start.orientation = Eigen::Quaterniond(from.linear());
  CartesianPosed goal{to.translation(), Eigen::Quaterniond(to.linear())};
  CartesianLimits<double> l = scaled(o.limits, o.safety);
  IkOptions ik = o.ik;
  ik.restarts = 0;
  ik.null_space_rounds = 0;  // continuation: q_ref is the seed
  // Joint jerk by backward Euler amplifies IK rounding by 8/dt³: solve to 1e-10 (m, rad).
  ik.position_tolerance = ik.rotation_tolerance = 1e-10;
  const JointLimits& jl = o.joint_limits;
  double worst = 0.0;
  for (int attempt = 0; attempt < 6; ++attempt) {
    if (const PlanResult r = PoseTrajectoryd::plan(line, start, goal, l); !r.ok())
      return std::string(what) + ": " + r.error.field + ": " + r.error.reason;
    const long n = static_cast<long>(std::ceil(line.duration() / kControlPeriod)) + 1;
    qs.assign(static_cast<std::size_t>(n), q_anchor);
    Joints q = q_anchor;
    for (long i = 0; i < n; ++i) {
      const long k = anchor_at_end ? n - 1 - i : i;
      const double t = std::min(static_cast<double>(k) * kControlPeriod, line.duration());
      ik.q_ref = q;
      const IkResult r = solve_ik(Isometry3d(line.sample(t).pose), o.F_T_G, q, ik);
      if (!r.success)
        return std::string(what) + ": the straight line leaves the joint limits (with the " +
               num(rad_to_deg(ik.margin)) + " deg margin) at " + num(t) + " s of " +
               num(line.duration()) + " s";
      if (const double jump = (r.q - q).cwiseAbs().maxCoeff(); jump > 0.05)
        return std::string(what) + ": the joints jump by " + num(jump) + " rad at " + num(t) +
               " s of the straight line (a singularity or a joint limit on the way)";
      q = r.q;
      qs[static_cast<std::size_t>(k)] = q;
    }
    Joints dq = Joints::Zero(), ddq = Joints::Zero();
    worst = 0.0;
    for (std::size_t k = 1; k < qs.size(); ++k) {
      const Joints v = (qs[k] - qs[k - 1]) / kControlPeriod, a = (v - dq) / kControlPeriod;
      const Joints j = (a - ddq) / kControlPeriod;
      worst = std::max({worst, (v.cwiseAbs().cwiseQuotient(jl.dq_max)).maxCoeff(),
                        (a.cwiseAbs().cwiseQuotient(jl.ddq_max)).maxCoeff(),
                        (j.cwiseAbs().cwiseQuotient(jl.dddq_max)).maxCoeff()});
      dq = v;
      ddq = a;
    }
    if (worst <= o.joint_fraction) return "";
    l = {0.5 * l.velocity,         0.25 * l.acceleration,         0.125 * l.jerk,
         0.5 * l.angular_velocity, 0.25 * l.angular_acceleration, 0.125 * l.angular_jerk};
  }
  return std::string(what) + ": the joints of the straight line need " + num(worst) +
         " of their rate limits even at 1/32 of the speed (near a singularity)";
}

}  // namespace
}  // namespace detail

MovePlan plan_move(const Joints& start_q, const MoveGoal& goal, const MoveOptions& o) {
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

void sample_move(const MovePlan& p, double t, Command& out) noexcept {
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

}  // namespace ergohand::panda
