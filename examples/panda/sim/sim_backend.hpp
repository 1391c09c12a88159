// SPDX-License-Identifier: BSD-3-Clause
/// @file
/// The `sim` backend (docs/panda.md §7): the command stream of a CommandSource run on the
/// simulated Panda (panda_sim.hpp) at 1 kHz with the Cartesian impedance law in the loop
/// (controller.hpp: FK and J from kinematics.hpp, Coriolis torques and mass matrix from
/// MuJoCo; gravity compensated by the simulated robot), every command checked by the rules of
/// command_check.hpp, and the simulated robot's own limits watched: joint positions,
/// velocities and motor torques (a real Panda would stop with a reflex).
#pragma once

#include <ergohand/trajectory_types.hpp>
#include "../backend.hpp"
#include "../command_check.hpp"
#include "../impedance_gains.hpp"
#include "../kinematics.hpp"
#include "panda_sim.hpp"

#include <cmath>
#include <string>

namespace ergohand::panda::sim {

/// Setup of a sim run. validate() checks it.
struct SimOptions {
  ModelOptions model;                         ///< the model (F_T_G, gripper and object)
  ImpedanceGains gains;                       ///< the impedance law's gains
  Joints start_q{libfranka_start_posture()};  ///< where the robot stands at rest [rad]
  /// The gripper's object weight is compensated like a load given to the robot
  /// (franka::Robot::setLoad); false: the impedance law carries it.
  bool compensate_object{true};
  /// Acceleration feed-forward Λ·a_d with MuJoCo's mass matrix (libfranka: Model::mass).
  bool feed_forward{true};
  CartesianLimits<double> limits{CartesianLimits<double>::panda()};  ///< checked on commands
  CheckOptions check;
  double max_duration_s{600.0};  ///< a source that never finishes is aborted here [s]
  /// Run at the wall clock's pace (a live source, `ergohand_panda handover`; CyclePacer): a
  /// cycle that ends after its 1 ms counts in RunSummary::overruns. false: as fast as possible.
  bool realtime{false};
};

/// Throws Error(field, reason) for bad options: the model's (sim.*), the gains (gains.*), the
/// limits (limits.*), a start_q outside the joint limits (start_q), max_duration_s.
inline void validate(const SimOptions& o) {
  validate(o.model).throw_if_invalid();
  validate(o.gains);
  validate(o.limits).throw_if_invalid();
  require_within_limits(o.start_q, JointLimits::panda(), "start_q");
  if (!std::isfinite(o.max_duration_s) || !(o.max_duration_s > 0.0))
    throw Error("sim.max_duration_s", "must be a finite positive number of seconds");
}

/// Per-run figures beyond RunSummary.
struct SimRunInfo {
  double wall_time_s{0.0};        ///< wall-clock time of the control loop [s]
  double real_time_ratio{0.0};    ///< simulated / wall-clock time (> 1: faster than real time)
  long torque_saturations{0};     ///< cycles with a motor torque clamped at ±tau_max
  long joint_limit_cycles{0};     ///< cycles with a joint outside its position limits
  long joint_velocity_cycles{0};  ///< cycles with |q̇_i| > dq_max_i
  bool released{false};           ///< the gripper let the object go during the run
};

/// The sim backend. One instance runs motions one after another; each run() starts from
/// SimOptions::start_q at rest with the object held.
class SimBackend final : public Backend {
 public:
  /// Loads the model. Throws Error for bad options (validate) or a model MuJoCo refuses.
  explicit SimBackend(const SimOptions& options = {});

  /// Runs `source` until a command is `finished`. Status: reached; unreachable when
  /// source.begin() refuses; rejected when a command breaks a rule or the simulated robot
  /// leaves its joint position, velocity or torque limits; aborted when the simulation
  /// diverges or max_duration_s passes. Real-time: the loop allocates nothing (the log may).
  [[nodiscard]] RunSummary run(CommandSource& source, CycleLog* log) override;

  [[nodiscard]] const SimRunInfo& last_run() const noexcept { return info_; }
  [[nodiscard]] PandaSim& plant() noexcept { return sim_; }
  [[nodiscard]] Gripper& gripper() noexcept { return gripper_; }
  [[nodiscard]] const SimOptions& options() const noexcept { return options_; }

 private:
  SimOptions options_;
  PandaSim sim_;
  SimGripper gripper_;
  SimRunInfo info_;
};

}  // namespace ergohand::panda::sim
