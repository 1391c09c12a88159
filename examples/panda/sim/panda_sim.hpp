// SPDX-License-Identifier: BSD-3-Clause
/// @file
/// The simulated Panda (docs/panda.md §7): the MJCF of model.hpp loaded into MuJoCo 2.2.2,
/// torque-controlled with the robot's own gravity compensation, and the 2F-85-like gripper.
/// The MuJoCo types stay in panda_sim.cpp (link ergohand_panda_sim).
///
/// One control cycle is sense() then actuate(τ): sense() computes the position- and
/// velocity-dependent terms of the current state (mj_step1), actuate() applies
///   ctrl = clamp(τ_rate-limited + g(q), ±tau_max)
/// and integrates one step (mj_step2, implicit). g(q) is the gravity torque of the links, the
/// gripper and — when ModelOptions' object is held and `compensate_object` — the object, as
/// the real Panda adds the gravity of its configured end effector and load itself (libfranka:
/// the torque command excludes gravity). τ's rate is limited to dtau_max as libfranka's
/// `limit_rate` does for torque commands.
#pragma once

#include <ergohand/types.hpp>
#include "../backend.hpp"
#include "../kinematics.hpp"
#include "model.hpp"

#include <memory>
#include <string>

namespace ergohand::panda::sim {

/// Dynamics terms at the state of the last sense(), in joint space [Nm].
struct Dynamics {
  Joints gravity{Joints::Zero()};   ///< compensated gravity torque (what the robot adds)
  Joints coriolis{Joints::Zero()};  ///< C(q, q̇)·q̇ (libfranka's Model::coriolis)
  /// Joint-space mass matrix M(q) [kg·m²], with the armature (libfranka's Model::mass).
  Eigen::Matrix<double, 7, 7> mass{Eigen::Matrix<double, 7, 7>::Identity()};
};

/// A simulated Panda with a gripper. Not copyable; movable.
class PandaSim {
 public:
  /// Builds and loads the model. Throws Error("sim.<field>", …) on bad options and
  /// Error("sim.model", MuJoCo's message) if MuJoCo refuses the model.
  explicit PandaSim(const ModelOptions& options = {}, bool compensate_object = true);
  ~PandaSim();
  PandaSim(PandaSim&&) noexcept;
  PandaSim& operator=(PandaSim&&) noexcept;
  PandaSim(const PandaSim&) = delete;
  PandaSim& operator=(const PandaSim&) = delete;

  /// Puts the robot at rest at q (time 0, the object held, last torque zero). Throws
  /// Error(field, …) when q is outside the joint limits.
  void reset(const Joints& q, const std::string& field = "start_q");

  /// Computes the terms of the current state. Real-time: yes.
  const Dynamics& sense() noexcept;
  /// Applies τ (on top of gravity compensation) and advances one step. Needs a sense() since
  /// the last step (else it calls it). Returns true when a motor torque was clamped at
  /// ±tau_max. Real-time: yes.
  bool actuate(const Joints& tau) noexcept;

  [[nodiscard]] double time() const noexcept;  ///< simulated time since reset() [s]
  [[nodiscard]] Joints q() const noexcept;     ///< [rad]
  [[nodiscard]] Joints dq() const noexcept;    ///< [rad/s]
  /// Last applied τ (after the rate limit, without gravity) [Nm].
  [[nodiscard]] const Joints& tau() const noexcept;
  /// R_T_F and R_T_G from MuJoCo's own kinematics (bodies/sites), at the state of the last
  /// sense() or reset().
  [[nodiscard]] Isometry3d flange_pose() const noexcept;
  [[nodiscard]] Isometry3d tcp_pose() const noexcept;
  /// Where the object is: attached at R_T_G·G_T_obj while held, else where it was released.
  [[nodiscard]] Isometry3d object_pose() const noexcept;

  /// Gripper: lets the object go (its mass leaves the robot on the next step).
  void release() noexcept;
  /// Gripper: takes the object again when G is within 1 cm and 5° of where it holds it.
  /// Returns whether it holds the object afterwards.
  bool grasp() noexcept;
  [[nodiscard]] bool holding() const noexcept;

  /// MuJoCo warnings since reset() (a diverging simulation: bad qacc, NaN). Real-time: yes.
  [[nodiscard]] long warnings() const noexcept;

  [[nodiscard]] const ModelOptions& options() const noexcept;
  /// The MJCF the model was built from.
  [[nodiscard]] const std::string& mjcf() const noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The sim's Gripper: Release/Open let the object go, Grasp takes it again (PandaSim::grasp).
class SimGripper final : public Gripper {
 public:
  explicit SimGripper(PandaSim& sim) noexcept : sim_(&sim) {}
  void command(GripperCommand c) noexcept override {
    if (c == GripperCommand::Release || c == GripperCommand::Open) sim_->release();
    if (c == GripperCommand::Grasp) (void)sim_->grasp();
  }
  [[nodiscard]] bool holding() const noexcept override { return sim_->holding(); }

 private:
  PandaSim* sim_;
};

/// mj_version() of the linked MuJoCo (222 for 2.2.2).
[[nodiscard]] int mujoco_version() noexcept;

}  // namespace ergohand::panda::sim
