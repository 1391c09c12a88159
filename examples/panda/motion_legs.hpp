// SPDX-License-Identifier: BSD-3-Clause
/// @file
/// The pieces of the handover move (docs/panda.md §6; the planner is motion.hpp): its goal and
/// options, the joint-space leg (a double-S profile in s from one posture to another, sampled
/// as the TCP's pose, twist and acceleration) and the straight Cartesian lines (PoseTrajectory)
/// with IK every millisecond by continuation, time-scaled to keep the joint rate limits.
#pragma once

#include <ergohand/detail/jerk_profile.hpp>
#include <ergohand/trajectory.hpp>
#include <ergohand/types.hpp>
#include "backend.hpp"
#include "ik.hpp"
#include "kinematics.hpp"

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

namespace ergohand::panda {

/// Where the move goes: poses of G in R (handover_target.hpp computes all three).
struct MoveGoal {
  Isometry3d target{Isometry3d::Identity()};
  Isometry3d approach{Isometry3d::Identity()};  ///< start of the straight final line
  Isometry3d retreat{Isometry3d::Identity()};   ///< end of the retreat (after a release)

  /// Approach and retreat backed off from `target` along −z_G by the given distances [m].
  [[nodiscard]] static MoveGoal backed_off(const Isometry3d& target, double approach_m = 0.10,
                                           double retreat_m = 0.10) {
    MoveGoal g;
    g.target = target;
    g.approach = target * Eigen::Translation3d(0.0, 0.0, -approach_m);
    g.retreat = target * Eigen::Translation3d(0.0, 0.0, -retreat_m);
    return g;
  }
};

/// Options of the move. validate() throws Error("move.<field>" or "limits.<field>", …).
struct MoveOptions {
  Isometry3d F_T_G{default_F_T_G()};
  /// Cartesian limits of the plan (no higher than the Panda's); gentle by default, near people.
  CartesianLimits<double> limits{CartesianLimits<double>::comfort()};
  JointLimits joint_limits{JointLimits::panda()};
  double joint_fraction{0.5};  ///< planned |q̇|, |q̈|, |q⃛| ≤ this × the joint limits
  double safety{0.9};          ///< planned Cartesian peaks ≤ this × `limits`
  double hold_s{1.0};          ///< time at the target before release (or the end) [s]
  bool release{false};         ///< release the object and retreat after the hold
  double release_s{0.5};       ///< wait after the release command before retreating [s]
  double settle_s{0.05};       ///< dwell at rest at the very end [s]
  IkOptions ik{};              ///< q_ref and margin for the approach and target poses

  void validate() const {
    if (Validation v = ergohand::validate(limits); !v.ok()) throw Error(v.field, v.reason);
    const CartesianLimits<double> p = CartesianLimits<double>::panda();
    const std::pair<const char*, std::pair<double, double>> caps[] = {
        {"velocity", {limits.velocity, p.velocity}},
        {"acceleration", {limits.acceleration, p.acceleration}},
        {"jerk", {limits.jerk, p.jerk}},
        {"angular_velocity", {limits.angular_velocity, p.angular_velocity}},
        {"angular_acceleration", {limits.angular_acceleration, p.angular_acceleration}},
        {"angular_jerk", {limits.angular_jerk, p.angular_jerk}}};
    for (const auto& [name, vc] : caps)
      if (vc.first > vc.second)
        throw Error(std::string("limits.") + name, std::to_string(vc.first) +
                                                       " exceeds the Panda's limit of " +
                                                       std::to_string(vc.second));
    const auto in01 = [](double x) { return x > 0.0 && x <= 1.0; };
    if (!in01(joint_fraction)) throw Error("move.joint_fraction", "must be in (0, 1]");
    if (!in01(safety)) throw Error("move.safety", "must be in (0, 1]");
    const std::pair<const char*, double> times[] = {
        {"hold_s", hold_s}, {"release_s", release_s}, {"settle_s", settle_s}};
    for (const auto& [name, t] : times)
      if (!(t >= 0.0 && t <= 600.0))
        throw Error(std::string("move.") + name, "must be in [0, 600] s");
    if (!F_T_G.matrix().allFinite()) throw Error("F_T_G", "must be finite");
    ik.validate();
  }
};

namespace detail {

/// The joint-space leg at time t: q = q0 + s(t)·(q1 − q0) with s from `prof` (a double-S
/// profile from 0 to 1, at rest at both ends), and the TCP sample (pose, twist J·q̇,
/// acceleration J·q̈ + J̇·q̇ with J̇·q̇ by a central difference, jerk ≈ J·q⃛). Real-time: yes.
inline void sample_transfer(const Joints& q0, const Joints& q1,
                            const ergohand::detail::JerkProfile<double>& prof, double t,
                            const Isometry3d& F_T_G, TrajectorySample<double>& out,
                            Joints& q) noexcept {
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
[[nodiscard]] inline Eigen::Matrix4d transfer_pose(
    const Joints& q0, const Joints& q1, const ergohand::detail::JerkProfile<double>& prof, double t,
    const Isometry3d& F_T_G) noexcept {
  return tcp_pose(q0 + prof.at(t).p * (q1 - q0), F_T_G).matrix();
}

/// Ratios of the commanded backward-Euler peaks to safety × their limits: velocity,
/// acceleration, jerk (each the larger of the translational and the rotational one).
inline std::array<double, 3> peak_ratios(const CommandStats& m, const CartesianLimits<double>& l,
                                         double safety) {
  return {std::max(m.v / l.velocity, m.w / l.angular_velocity) / safety,
          std::max(m.a / l.acceleration, m.alpha / l.angular_acceleration) / safety,
          std::max(m.j / l.jerk, m.zeta / l.angular_jerk) / safety};
}

/// %.4g of x.
inline std::string num(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", x);
  return b;
}

/// Every limit times f.
inline CartesianLimits<double> scaled(const CartesianLimits<double>& l, double f) noexcept {
  return {f * l.velocity,         f * l.acceleration,         f * l.jerk,
          f * l.angular_velocity, f * l.angular_acceleration, f * l.angular_jerk};
}

/// A straight line from `from` to `to` at rest, with IK every ms by continuation from the
/// joints `q_anchor` at its start (or, when `anchor_at_end`, at its end, walking backwards),
/// slowed down (time stretched by 2, up to 5 times) until its joints keep joint_fraction × the
/// joint limits by backward Euler. Empty message on success.
inline std::string plan_line(const Isometry3d& from, const Isometry3d& to, const Joints& q_anchor,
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

}  // namespace detail

}  // namespace ergohand::panda
