// SPDX-License-Identifier: BSD-3-Clause
/// @file
/// The Cartesian impedance law of the Panda adapter (docs/panda.md §4), after libfranka 0.9.2's
/// examples/cartesian_impedance_control.cpp, extended to track a sampled trajectory:
///
///   τ = Jᵀ(−K·e − D·(J·q̇ − ẋ_d) + Λ·a_d) + N·(K_n·(q_n − q) − D_n·q̇) + c
///
/// e = (p − p_d; −R·vec(q⁻¹·q_d)) (libfranka's orientation error), ẋ_d = (v_d; ω_d) and
/// a_d = (a_d; ω̇_d) from the sample, Λ = (J·M⁻¹·Jᵀ)⁻¹ only when the mass matrix M is given
/// (else no acceleration feed-forward), c the Coriolis torques (C·q̇). D is diagonal (the
/// gains' dampings) or, with M and `damping_ratio` ζ > 0, designed from Λ so that every mode
/// of Λ·ë + D·ė + K·e = 0 has the ratio ζ (docs/panda.md §4). Gravity is not part of τ:
/// the robot (and the sim) compensates it. The null-space projector is the pseudo-inverse one
/// of franka_ros's cartesian_impedance_example_controller, N = I − Jᵀ·(J·Jᵀ + λ·I)⁻¹·J: a
/// torque through N makes no Cartesian force (Jᵀ)⁺·τ (up to λ).
#pragma once

#include <ergohand/trajectory_types.hpp>
#include <ergohand/types.hpp>
#include "impedance_gains.hpp"
#include "kinematics.hpp"

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>

namespace ergohand::panda {

using Matrix7 = Eigen::Matrix<double, 7, 7>;

/// What one step computed.
struct ImpedanceOutput {
  Joints tau{Joints::Zero()};            ///< commanded torque without gravity [Nm]
  Joints tau_task{Joints::Zero()};       ///< Jᵀ·F part [Nm]
  Joints tau_nullspace{Joints::Zero()};  ///< N·(…) part [Nm]
  Vector6 error{Vector6::Zero()};        ///< e (position [m]; orientation, libfranka's) in R
  Vector6 wrench{Vector6::Zero()};  ///< F = −K·e − D·(J·q̇ − ẋ_d) + Λ·a_d [N; Nm], in R
};

/// libfranka's orientation error: −R·vec(q⁻¹·q_d), with q_d's sign chosen nearest to q.
/// Small errors: −½ of the rotation vector from the measured to the desired orientation, in R.
/// Real-time: yes.
[[nodiscard]] Eigen::Vector3d orientation_error(const Eigen::Matrix3d& R,
                                                const Eigen::Quaterniond& q_d) noexcept;

/// The damping matrix that gives every mode of Λ·ë + D·ė + K·e = 0 (K = diag(stiffness)) the
/// damping ratio ζ: D = Λ·V·diag(2ζω)·Vᵀ·Λ with K·v = ω²·Λ·v and Vᵀ·Λ·V = I (the double
/// diagonalisation; Λ symmetric positive definite). Real-time: yes (fixed-size, no allocation).
[[nodiscard]] Eigen::Matrix<double, 6, 6> damping_from_inertia(
    const Vector6& stiffness, const Eigen::Matrix<double, 6, 6>& Lambda, double zeta) noexcept;

/// One step of the law with everything given: the measured TCP pose R_T_G and Jacobian J
/// (kinematics.hpp), q, q̇ [rad, rad/s], the desired sample, the null-space reference q_n
/// [rad], the Coriolis torques c [Nm] and, optionally, the mass matrix M (nullptr: no
/// acceleration feed-forward). Real-time: yes (noexcept, no allocation).
void impedance_step(const ImpedanceGains& g, const Isometry3d& R_T_G, const Jacobian& J,
                    const Joints& q, const Joints& dq, const TrajectorySample<double>& d,
                    const Joints& q_n, const Joints& coriolis, const Matrix7* mass,
                    ImpedanceOutput& out) noexcept;

/// The law with the Panda's kinematics: FK and Jacobian of G from q and F_T_G. Torques are
/// clipped to ±tau_max when `saturate` (the sim's actuators are limited the same way).
class ImpedanceController {
 public:
  /// @throws Error for invalid gains (validate) or a non-finite F_T_G (field "F_T_G").
  explicit ImpedanceController(const ImpedanceGains& gains = {},
                               const Isometry3d& F_T_G = default_F_T_G(),
                               const JointLimits& limits = JointLimits::panda(),
                               bool saturate = true)
      : gains_(gains), F_T_G_(F_T_G), limits_(limits), saturate_(saturate) {
    validate(gains_);
    if (!F_T_G_.matrix().allFinite()) throw Error("F_T_G", "must be finite");
  }

  /// One control step. Returns the torque [Nm] (without gravity); `out` has the parts.
  /// Real-time: yes (noexcept, no allocation).
  const Joints& step(const Joints& q, const Joints& dq, const TrajectorySample<double>& desired,
                     const Joints& q_n, const Joints& coriolis, const Matrix7* mass,
                     ImpedanceOutput& out) noexcept {
    tcp_pose_and_jacobian(q, F_T_G_, R_T_G_, J_);
    impedance_step(gains_, R_T_G_, J_, q, dq, desired, q_n, coriolis, mass, out);
    saturated_ = false;
    if (saturate_) {
      for (int i = 0; i < 7; ++i) {
        const double c = std::clamp(out.tau(i), -limits_.tau_max(i), limits_.tau_max(i));
        saturated_ = saturated_ || c != out.tau(i);
        out.tau(i) = c;
      }
    }
    return out.tau;
  }

  /// The TCP pose and Jacobian of the last step.
  [[nodiscard]] const Isometry3d& R_T_G() const noexcept { return R_T_G_; }
  [[nodiscard]] const Jacobian& jacobian() const noexcept { return J_; }
  /// True when the last step clipped a torque.
  [[nodiscard]] bool saturated() const noexcept { return saturated_; }
  [[nodiscard]] const ImpedanceGains& gains() const noexcept { return gains_; }
  [[nodiscard]] const Isometry3d& F_T_G() const noexcept { return F_T_G_; }

 private:
  ImpedanceGains gains_;
  Isometry3d F_T_G_;
  JointLimits limits_;
  bool saturate_;
  Isometry3d R_T_G_{Isometry3d::Identity()};
  Jacobian J_{Jacobian::Zero()};
  bool saturated_{false};
};

}  // namespace ergohand::panda
