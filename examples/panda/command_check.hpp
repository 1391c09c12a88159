// SPDX-License-Identifier: BSD-3-Clause
/// @file
/// The rules that libfranka and the Panda check on a 1 kHz Cartesian pose stream
/// (docs/panda.md §5), applied to any stream before or while it is sent: the first command
/// equals the start pose; every command is a proper homogeneous transform; the backward-Euler
/// velocity, acceleration and jerk, translational and rotational, stay within the Cartesian
/// limits; the joints after IK stay within their position, velocity, acceleration and jerk
/// limits; the motion ends at rest. Sources: FCI documentation "Robot and interface
/// specifications" (limits, the backward-Euler rule) and "libfranka" (Errors); libfranka
/// 0.9.2 include/franka/control_tools.h (isHomogeneousTransformation).
#pragma once

#include <ergohand/trajectory_types.hpp>
#include <ergohand/types.hpp>
#include "backend.hpp"
#include "kinematics.hpp"

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <string>

namespace ergohand::panda {

/// A rule of the command stream; the comment names libfranka's error for it.
enum class Rule {
  StartPose,            ///< cartesian_position_motion_generator_start_pose_invalid
  InvalidFrame,         ///< cartesian_position_motion_generator_invalid_frame
  Velocity,             ///< cartesian_motion_generator_velocity_limits_violation
  Acceleration,         ///< cartesian_motion_generator_velocity_discontinuity
  Jerk,                 ///< cartesian_motion_generator_acceleration_discontinuity
  AngularVelocity,      ///< (the same three, rotational part)
  AngularAcceleration,  ///<
  AngularJerk,          ///<
  JointPosition,        ///< cartesian_motion_generator_joint_position_limits_violation
  JointVelocity,        ///< cartesian_motion_generator_joint_velocity_limits_violation
  JointAcceleration,    ///< cartesian_motion_generator_joint_velocity_discontinuity
  JointJerk,            ///< cartesian_motion_generator_joint_acceleration_discontinuity
  IkFailed,             ///< no joint solution for the command (the robot's IK would fail)
  NotAtRest,            ///< the last command is still moving (velocity or acceleration ≠ 0)
};

/// snake_case name of a rule, e.g. "angular_jerk".
[[nodiscard]] constexpr const char* to_string(Rule r) noexcept {
  constexpr const char* kNames[] = {"start_pose",
                                    "invalid_frame",
                                    "velocity",
                                    "acceleration",
                                    "jerk",
                                    "angular_velocity",
                                    "angular_acceleration",
                                    "angular_jerk",
                                    "joint_position",
                                    "joint_velocity",
                                    "joint_acceleration",
                                    "joint_jerk",
                                    "ik_failed",
                                    "not_at_rest"};
  const int i = static_cast<int>(r);
  return (i >= 0 && i <= static_cast<int>(Rule::NotAtRest)) ? kNames[i] : "unknown";
}

/// One broken rule: on cycle `cycle` (0 = the first command), `value` exceeded `limit`
/// (units of the rule: m, rad, m/s, …). `joint` is 1–7 for the joint rules, else 0.
struct Violation {
  Rule rule{Rule::StartPose};
  long cycle{0};
  double value{0.0};
  double limit{0.0};
  int joint{0};
};

/// "cycle 12: velocity 1.91 > 1.7 (m/s)". Real-time: no.
[[nodiscard]] inline std::string describe(const Violation& v) {
  constexpr const char* kUnits[] = {"m, rad",  "",        "m/s",     "m/s^2",     "m/s^3",
                                    "rad/s",   "rad/s^2", "rad/s^3", "rad",       "rad/s",
                                    "rad/s^2", "rad/s^3", "m",       "m/s, m/s^2"};
  char buf[160];
  const char* unit = kUnits[static_cast<int>(v.rule)];
  if (v.joint > 0)
    std::snprintf(buf, sizeof buf, "cycle %ld: %s of joint %d: %.6g outside %.6g (%s)", v.cycle,
                  to_string(v.rule), v.joint, v.value, v.limit, unit);
  else
    std::snprintf(buf, sizeof buf, "cycle %ld: %s %.6g > %.6g%s%s%s", v.cycle, to_string(v.rule),
                  v.value, v.limit, *unit != '\0' ? " (" : "", unit, *unit != '\0' ? ")" : "");
  return buf;
}

/// Tolerances of the rules that have no published threshold.
struct CheckOptions {
  /// First command vs start pose. libfranka does not publish its threshold; exact equality is
  /// the documented requirement, these absorb rounding only. [m], [rad]
  double start_position_tolerance{1e-6};
  double start_rotation_tolerance{1e-6};
  /// libfranka's row and column norm tolerance (control_tools.h, kOrthonormalThreshold).
  double frame_tolerance{1e-5};
  /// "At rest" at the end: |v|, |ω| [m/s, rad/s] and |a|, |ω̇| [m/s², rad/s²] of the last
  /// command by backward Euler.
  double rest_velocity{1e-4};
  double rest_acceleration{1e-3};
};

/// True when `T` passes libfranka's isHomogeneousTransformation (bottom row exactly 0 0 0 1,
/// every row and column norm of the rotation within `tol` of 1), is finite and has det > 0
/// (a rotation, not a reflection: stricter than libfranka). Real-time: yes.
[[nodiscard]] inline bool is_proper_transform(const Eigen::Matrix4d& T,
                                              double tol = 1e-5) noexcept {
  if (!T.allFinite()) return false;
  if (T(3, 0) != 0.0 || T(3, 1) != 0.0 || T(3, 2) != 0.0 || T(3, 3) != 1.0) return false;
  const Eigen::Matrix3d R = T.topLeftCorner<3, 3>();
  for (int i = 0; i < 3; ++i)
    if (std::abs(R.row(i).norm() - 1.0) > tol || std::abs(R.col(i).norm() - 1.0) > tol)
      return false;
  return R.determinant() > 0.0;
}

/// Rotation vector θ·u of a rotation matrix (|θ| ≤ π). Real-time: yes.
[[nodiscard]] inline Eigen::Vector3d rotation_vector(const Eigen::Matrix3d& R) noexcept {
  Eigen::Quaterniond q(R);
  q.normalize();
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();
  const double s = q.vec().norm();
  if (s < 1e-12) return 2.0 * q.vec();
  return (2.0 * std::atan2(s, q.w()) / s) * q.vec();
}

/// Applies every rule to a stream fed one cycle at a time (command(), then joints() when the
/// backend ran IK), and finish() after the last command. Keeps the first kMaxRecorded
/// violations and counts all. Real-time: command(), joints() and finish() are noexcept and
/// allocate nothing.
class CommandChecker {
 public:
  static constexpr int kMaxRecorded = 32;

  /// @param start_pose   R_T_G the robot stands at when the motion starts
  /// @param start_q      its joints [rad]
  /// @param cartesian    the robot's interface limits (the Panda's by default)
  CommandChecker(const Isometry3d& start_pose, const Joints& start_q,
                 const CartesianLimits<double>& cartesian = CartesianLimits<double>::panda(),
                 const JointLimits& joints = JointLimits::panda(), const CheckOptions& o = {})
      : limits_(cartesian), joint_limits_(joints), options_(o) {
    last_pose_ = start_pose.matrix();
    last_q_ = start_q;
  }

  /// Checks the command of the next cycle, `dt` [s] after the previous one (the start state,
  /// at rest, for the first). Real-time: yes.
  void command(const Eigen::Matrix4d& pose, double dt = kControlPeriod) noexcept {
    const long k = cycle_++;
    if (!is_proper_transform(pose, options_.frame_tolerance)) {
      const double err = pose.allFinite() ? frame_error(pose) : std::nan("");
      add({Rule::InvalidFrame, k, err, options_.frame_tolerance, 0});
      return;  // the derivatives continue from the last valid command
    }
    const Eigen::Vector3d dp = pose.topRightCorner<3, 1>() - last_pose_.topRightCorner<3, 1>();
    const Eigen::Matrix3d dR =
        pose.topLeftCorner<3, 3>() * last_pose_.topLeftCorner<3, 3>().transpose();
    const Eigen::Vector3d dphi = rotation_vector(dR);
    if (k == 0) {
      const double e = dp.norm(), r = dphi.norm();
      if (e > options_.start_position_tolerance)
        add({Rule::StartPose, k, e, options_.start_position_tolerance, 0});
      if (r > options_.start_rotation_tolerance)
        add({Rule::StartPose, k, r, options_.start_rotation_tolerance, 0});
    }
    const Eigen::Vector3d v = dp / dt, w = dphi / dt;
    const Eigen::Vector3d a = (v - v_) / dt, alpha = (w - w_) / dt;
    const Eigen::Vector3d j = (a - a_) / dt, zeta = (alpha - alpha_) / dt;
    limit(Rule::Velocity, k, v.norm(), limits_.velocity, max_.v);
    limit(Rule::Acceleration, k, a.norm(), limits_.acceleration, max_.a);
    limit(Rule::Jerk, k, j.norm(), limits_.jerk, max_.j);
    limit(Rule::AngularVelocity, k, w.norm(), limits_.angular_velocity, max_.w);
    limit(Rule::AngularAcceleration, k, alpha.norm(), limits_.angular_acceleration, max_.alpha);
    limit(Rule::AngularJerk, k, zeta.norm(), limits_.angular_jerk, max_.zeta);
    v_ = v;
    w_ = w;
    a_ = a;
    alpha_ = alpha;
    last_pose_ = pose;
  }

  /// Checks the joints the IK found for the last command (`ik_ok` false: no solution, with
  /// `ik_error_m` its position error). Real-time: yes.
  void joints(const Joints& q, bool ik_ok = true, double ik_error_m = 0.0,
              double dt = kControlPeriod) noexcept {
    const long k = cycle_ - 1;
    if (!ik_ok) add({Rule::IkFailed, k, ik_error_m, 0.0, 0});
    const Joints dq = (q - last_q_) / dt;
    const Joints ddq = (dq - dq_) / dt;
    const Joints dddq = (ddq - ddq_) / dt;
    for (int i = 0; i < 7; ++i) {
      if (!(q(i) >= joint_limits_.q_min(i)))
        add({Rule::JointPosition, k, q(i), joint_limits_.q_min(i), i + 1});
      if (!(q(i) <= joint_limits_.q_max(i)))
        add({Rule::JointPosition, k, q(i), joint_limits_.q_max(i), i + 1});
      if (!(std::abs(dq(i)) <= joint_limits_.dq_max(i)))
        add({Rule::JointVelocity, k, dq(i), joint_limits_.dq_max(i), i + 1});
      if (!(std::abs(ddq(i)) <= joint_limits_.ddq_max(i)))
        add({Rule::JointAcceleration, k, ddq(i), joint_limits_.ddq_max(i), i + 1});
      if (!(std::abs(dddq(i)) <= joint_limits_.dddq_max(i)))
        add({Rule::JointJerk, k, dddq(i), joint_limits_.dddq_max(i), i + 1});
    }
    last_q_ = q;
    dq_ = dq;
    ddq_ = ddq;
  }

  /// The end-at-rest rule on the last command. Real-time: yes.
  void finish() noexcept {
    const long k = cycle_ - 1;
    const double v = std::max(v_.norm(), w_.norm()), a = std::max(a_.norm(), alpha_.norm());
    if (v > options_.rest_velocity) add({Rule::NotAtRest, k, v, options_.rest_velocity, 0});
    if (a > options_.rest_acceleration) add({Rule::NotAtRest, k, a, options_.rest_acceleration, 0});
  }

  [[nodiscard]] long violation_count() const noexcept { return count_; }
  /// The first min(violation_count(), kMaxRecorded) violations, in order.
  [[nodiscard]] const std::array<Violation, kMaxRecorded>& violations() const noexcept {
    return recorded_;
  }
  [[nodiscard]] int recorded() const noexcept {
    return static_cast<int>(std::min<long>(count_, kMaxRecorded));
  }
  /// True when some recorded violation is of rule r.
  [[nodiscard]] bool has(Rule r) const noexcept {
    for (int i = 0; i < recorded(); ++i)
      if (recorded_[static_cast<std::size_t>(i)].rule == r) return true;
    return false;
  }
  [[nodiscard]] const CommandStats& max_commanded() const noexcept { return max_; }
  [[nodiscard]] long cycles() const noexcept { return cycle_; }
  /// "3 violations: cycle 0: start_pose …; …" (the first `n`). Real-time: no.
  [[nodiscard]] std::string report(int n = 3) const {
    if (count_ == 0) return "";
    std::string s = std::to_string(count_) + (count_ == 1 ? " violation: " : " violations: ");
    for (int i = 0; i < std::min(n, recorded()); ++i)
      s += (i ? "; " : "") + describe(recorded_[static_cast<std::size_t>(i)]);
    if (count_ > n) s += "; ...";
    return s;
  }

 private:
  void add(const Violation& v) noexcept {
    if (count_ < kMaxRecorded) recorded_[static_cast<std::size_t>(count_)] = v;
    ++count_;
  }
  void limit(Rule r, long k, double value, double bound, double& max) noexcept {
    max = std::max(max, value);
    if (!(value <= bound)) add({r, k, value, bound, 0});
  }
  static double frame_error(const Eigen::Matrix4d& T) noexcept {
    double e = (T.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff();
    const Eigen::Matrix3d R = T.topLeftCorner<3, 3>();
    for (int i = 0; i < 3; ++i)
      e = std::max({e, std::abs(R.row(i).norm() - 1.0), std::abs(R.col(i).norm() - 1.0)});
    return R.determinant() > 0.0 ? e : std::max(e, 2.0);  // a reflection counts as 2
  }

  CartesianLimits<double> limits_;
  JointLimits joint_limits_;
  CheckOptions options_;
  Eigen::Matrix4d last_pose_;
  Eigen::Vector3d v_{Eigen::Vector3d::Zero()}, a_{Eigen::Vector3d::Zero()};
  Eigen::Vector3d w_{Eigen::Vector3d::Zero()}, alpha_{Eigen::Vector3d::Zero()};
  Joints last_q_, dq_{Joints::Zero()}, ddq_{Joints::Zero()};
  std::array<Violation, kMaxRecorded> recorded_{};
  long count_{0};
  long cycle_{0};
  CommandStats max_;
};

}  // namespace ergohand::panda
