// SPDX-License-Identifier: BSD-3-Clause
/// @file
/// Value types of the robot's Cartesian trajectories (docs/trajectory.md): limits, poses,
/// states and samples of the end effector in the robot base frame R (docs/model.md §1), the
/// check of a set of limits, and the outcome of planning (PlanStatus, PlanResult). The planner
/// itself is in trajectory.hpp.
#pragma once

#include <ergohand/types.hpp>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cmath>
#include <string>
#include <utility>

namespace ergohand {

/// Bounds on the Euclidean norms of the end effector's linear and angular velocity,
/// acceleration and jerk, in R. Defaults: the Panda's Cartesian limits (docs/trajectory.md §4;
/// Franka's "Robot and interface specifications").
template <typename Scalar>
struct CartesianLimits {
  Scalar velocity{Scalar(1.7)};               ///< [m/s]
  Scalar acceleration{Scalar(13.0)};          ///< [m/s²]
  Scalar jerk{Scalar(6500.0)};                ///< [m/s³]
  Scalar angular_velocity{Scalar(2.5)};       ///< [rad/s]
  Scalar angular_acceleration{Scalar(25.0)};  ///< [rad/s²]
  Scalar angular_jerk{Scalar(12500.0)};       ///< [rad/s³]

  /// The Panda's interface limits (the defaults).
  [[nodiscard]] static CartesianLimits panda() noexcept { return {}; }
  /// Lower limits for moving near people: 0.25 m/s (the reduced speed of ISO 10218-1),
  /// 1 m/s², 5 m/s³; 0.5 rad/s, 2 rad/s², 10 rad/s³. The low jerk makes the motion look like a
  /// human minimum-jerk reach rather than a machine move (docs/trajectory.md §4).
  [[nodiscard]] static CartesianLimits comfort() noexcept {
    return {Scalar(0.25), Scalar(1.0), Scalar(5.0), Scalar(0.5), Scalar(2.0), Scalar(10.0)};
  }
};

/// A pose of the end effector (the gripper frame G) in R.
template <typename Scalar>
struct CartesianPose {
  Vector3<Scalar> position{Vector3<Scalar>::Zero()};                             ///< [m]
  Eigen::Quaternion<Scalar> orientation{Eigen::Quaternion<Scalar>::Identity()};  ///< unit
};

/// The end effector's pose, twist and acceleration in R (what libfranka calls O_T_EE_c,
/// O_dP_EE_c, O_ddP_EE_c: libfranka's base frame O is R).
template <typename Scalar>
struct CartesianState {
  Vector3<Scalar> position{Vector3<Scalar>::Zero()};                             ///< [m]
  Eigen::Quaternion<Scalar> orientation{Eigen::Quaternion<Scalar>::Identity()};  ///< unit
  Vector3<Scalar> velocity{Vector3<Scalar>::Zero()};                             ///< [m/s]
  Vector3<Scalar> acceleration{Vector3<Scalar>::Zero()};                         ///< [m/s²]
  Vector3<Scalar> angular_velocity{Vector3<Scalar>::Zero()};      ///< ω [rad/s], in R
  Vector3<Scalar> angular_acceleration{Vector3<Scalar>::Zero()};  ///< ω̇ [rad/s²], in R
};

/// One sample of a trajectory. `pose` is `R_T_G` as a proper homogeneous transform (rotation
/// orthonormal to rounding, bottom row exactly 0 0 0 1); its column-major `data()` is
/// libfranka's `std::array<double, 16>` layout. Derivatives are in R.
template <typename Scalar>
struct TrajectorySample {
  Eigen::Matrix<Scalar, 4, 4> pose{Eigen::Matrix<Scalar, 4, 4>::Identity()};
  Vector3<Scalar> position{Vector3<Scalar>::Zero()};  ///< [m]
  /// Sign-continuous along the trajectory, starting with the start state's sign.
  Eigen::Quaternion<Scalar> orientation{Eigen::Quaternion<Scalar>::Identity()};
  Vector3<Scalar> velocity{Vector3<Scalar>::Zero()};              ///< [m/s]
  Vector3<Scalar> acceleration{Vector3<Scalar>::Zero()};          ///< [m/s²]
  Vector3<Scalar> jerk{Vector3<Scalar>::Zero()};                  ///< [m/s³]
  Vector3<Scalar> angular_velocity{Vector3<Scalar>::Zero()};      ///< ω [rad/s]
  Vector3<Scalar> angular_acceleration{Vector3<Scalar>::Zero()};  ///< ω̇ [rad/s²]
  Vector3<Scalar> angular_jerk{Vector3<Scalar>::Zero()};          ///< ω̈ [rad/s³]
};

/// Checks that every limit is finite and positive; the field is `limits.<name>`.
template <typename Scalar>
[[nodiscard]] Validation validate(const CartesianLimits<Scalar>& l) {
  const std::pair<const char*, Scalar> fields[] = {{"velocity", l.velocity},
                                                   {"acceleration", l.acceleration},
                                                   {"jerk", l.jerk},
                                                   {"angular_velocity", l.angular_velocity},
                                                   {"angular_acceleration", l.angular_acceleration},
                                                   {"angular_jerk", l.angular_jerk}};
  for (const auto& [name, value] : fields)
    if (!std::isfinite(value) || !(value > Scalar(0)))
      return {std::string("limits.") + name,
              "must be a finite positive number, got " + std::to_string(value)};
  return {};
}

/// Run-time outcome of planning a trajectory (PoseTrajectory::plan / replan).
enum class PlanStatus {
  Ok,                 ///< planned
  InvalidInput,       ///< a start, target or via value is not finite, a quaternion is not unit
                      ///< within 1e-3, or a position lies beyond the planner's bound
                      ///< (PoseTrajectory::kMaxPosition)
  StartBeyondLimits,  ///< |v|, |a|, |ω| or |ω̇| of the start exceeds its limit
  StartUnstoppable,   ///< the start's (angular) acceleration cannot be brought to zero within
                      ///< the jerk limit before the velocity limit (docs/trajectory.md Eq. 6)
};

/// snake_case name of a status: "ok", "invalid_input", "start_beyond_limits",
/// "start_unstoppable".
[[nodiscard]] constexpr const char* to_string(PlanStatus s) noexcept {
  switch (s) {
    case PlanStatus::Ok:
      return "ok";
    case PlanStatus::InvalidInput:
      return "invalid_input";
    case PlanStatus::StartBeyondLimits:
      return "start_beyond_limits";
    case PlanStatus::StartUnstoppable:
      return "start_unstoppable";
  }
  return "unknown";
}

/// Whether a plan that fails describes why (PlanResult::error, which allocates) or only sets
/// its status: StatusOnly is for 1 kHz loops, where no path may allocate.
enum class PlanDiagnostics { Message, StatusOnly };

/// What planning did: the status and, unless Ok, the offending input (`start.velocity`,
/// `target.position`, `via[1].orientation`, ...) with the reason (empty with
/// PlanDiagnostics::StatusOnly).
struct PlanResult {
  PlanStatus status{PlanStatus::Ok};
  Validation error;  ///< empty when Ok
  [[nodiscard]] bool ok() const noexcept { return status == PlanStatus::Ok; }
  explicit operator bool() const noexcept { return ok(); }
};

namespace detail {
/// A refused plan with `status`; `describe()`, which gives the Validation (and allocates), runs
/// only with PlanDiagnostics::Message.
template <typename Describe>
PlanResult plan_failure(PlanStatus status, PlanDiagnostics d, Describe&& describe) {
  if (d == PlanDiagnostics::StatusOnly) return {status, {}};
  return {status, describe()};
}
}  // namespace detail

using CartesianLimitsd = CartesianLimits<double>;
using CartesianPosed = CartesianPose<double>;
using CartesianStated = CartesianState<double>;

}  // namespace ergohand
