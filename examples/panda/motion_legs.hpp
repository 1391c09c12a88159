// SPDX-License-Identifier: BSD-3-Clause
/// @file
/// The goal and options of the handover move (docs/panda.md §6; the planner is motion.hpp).
/// Its legs, the joint-space one (a double-S profile in s from one posture to another, sampled
/// as the TCP's pose, twist and acceleration) and the straight Cartesian lines (PoseTrajectory)
/// with IK every millisecond by continuation, time-scaled to keep the joint rate limits, are
/// built in motion.cpp.
#pragma once

#include <ergohand/trajectory_types.hpp>
#include <ergohand/types.hpp>
#include "backend.hpp"
#include "ik.hpp"
#include "kinematics.hpp"

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cmath>
#include <string>
#include <utility>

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

}  // namespace ergohand::panda
