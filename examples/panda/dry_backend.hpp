// SPDX-License-Identifier: BSD-3-Clause
/// @file
/// The dry backend (docs/panda.md §5): kinematic, the robot follows every command exactly as
/// far as IK allows. Each cycle it checks the command with command_check.hpp, solves IK warm
/// started from the planned joints (or the last ones) as the robot's own kinematic completion
/// would, checks those joints, and logs. No torques. Nothing moves; it shows what the robot
/// would refuse.
#pragma once

#include "backend.hpp"
#include "command_check.hpp"
#include "ik.hpp"
#include "kinematics.hpp"

#include <Eigen/Core>

#include <algorithm>
#include <string>

namespace ergohand::panda {

struct DryOptions {
  Isometry3d F_T_G{default_F_T_G()};
  /// The limits the commands are checked against: the robot's (Panda) interface limits.
  CartesianLimits<double> limits{CartesianLimits<double>::panda()};
  JointLimits joint_limits{JointLimits::panda()};
  CheckOptions check{};
  /// The per-cycle IK may leave the joint limits by this much [rad], so that the joint rules,
  /// not the IK's bounds, report a command beyond them (the robot's IK is not bounded either).
  double ik_slack{0.5};
  double ik_tolerance{1e-9};     ///< per-cycle IK position and rotation tolerance [m, rad]
  double max_duration_s{600.0};  ///< aborted when the source has not finished by then [s]
  /// Run at the wall clock's pace (a live source, `ergohand_panda handover`): cycle k starts
  /// k ms after the first (CyclePacer); a cycle that ends after its 1 ms is an overrun. false:
  /// as fast as possible, no overruns counted.
  bool realtime{false};
};

/// Kinematic backend. run() may be called more than once; each run starts at start_q.
class DryBackend final : public Backend {
 public:
  /// @throws Error("start_q", …) when start_q is outside the joint limits.
  explicit DryBackend(const Joints& start_q, const DryOptions& o = {})
      : start_q_(start_q), options_(o), checker_(Isometry3d::Identity(), start_q) {
    require_within_limits(start_q, o.joint_limits, "start_q");
    ik_.limits = o.joint_limits;
    ik_.limits.q_min.array() -= o.ik_slack;
    ik_.limits.q_max.array() += o.ik_slack;
    ik_.margin = 0.0;
    ik_.restarts = 0;
    ik_.position_tolerance = ik_.rotation_tolerance = o.ik_tolerance;
    ik_.null_space_gain = 0.0;
    ik_.null_space_rounds = 0;
  }

  [[nodiscard]] RunSummary run(CommandSource& source, CycleLog* log) override {
    RobotState state;
    state.q = start_q_;
    state.R_T_G = tcp_pose(start_q_, options_.F_T_G);
    checker_ = CommandChecker(state.R_T_G, start_q_, options_.limits, options_.joint_limits,
                              options_.check);
    RunRecorder rec;
    if (const StartResult s = source.begin(state); !s.ok)
      return rec.finish(RunStatus::Unreachable, s.message);
    Command cmd;
    CycleRecord r;
    bool finished = false;
    const long max_cycles = static_cast<long>(options_.max_duration_s / kControlPeriod);
    CyclePacer pacer;
    for (long k = 0; k <= max_cycles && !finished; ++k) {
      state.late_s = options_.realtime ? pacer.wait(k) : 0.0;
      if (state.late_s > 0.0) rec.overrun();
      state.t_s = static_cast<double>(k) * kControlPeriod;
      source.next(state, cmd);
      finished = cmd.finished;
      gripper_.command(cmd.gripper);
      checker_.command(cmd.sample.pose);
      // The robot's kinematic completion: joints for the command, continuous from the last.
      const Joints seed = cmd.has_q_d ? cmd.q_d : state.q;
      ik_.q_ref = seed;
      const Isometry3d commanded(cmd.sample.pose);
      const bool valid = is_proper_transform(cmd.sample.pose, options_.check.frame_tolerance);
      IkResult ik;
      if (valid) {
        ik = solve_ik(commanded, options_.F_T_G, seed, ik_);
        if (!ik.success && cmd.has_q_d) ik = solve_ik(commanded, options_.F_T_G, state.q, ik_);
      }
      if (valid) {
        checker_.joints(ik.q, ik.success, ik.position_error_m);
        const Joints q_prev = state.q;
        state.q = ik.q;
        state.dq = (state.q - q_prev) / kControlPeriod;
        state.R_T_G = tcp_pose(state.q, options_.F_T_G);
        state.twist << cmd.sample.velocity, cmd.sample.angular_velocity;
      }
      rec.cycle(state, cmd);
      if (log != nullptr) {
        r.t_s = state.t_s;
        r.commanded = valid ? commanded : Isometry3d::Identity();
        r.measured = state.R_T_G;
        r.q = state.q;
        r.has_tau = false;
        r.phase = cmd.phase;
        log->record(r);
      }
    }
    checker_.finish();
    RunSummary& s = rec.summary();
    s.max_commanded = checker_.max_commanded();
    s.limit_violations = checker_.violation_count();
    if (!finished)
      return rec.finish(RunStatus::Aborted, "the command source did not finish within " +
                                                std::to_string(options_.max_duration_s) + " s");
    if (checker_.violation_count() > 0) return rec.finish(RunStatus::Rejected, checker_.report());
    return rec.finish(RunStatus::Reached, "");
  }

  /// The checker of the last run (every violation it recorded).
  [[nodiscard]] const CommandChecker& checker() const noexcept { return checker_; }
  /// The gripper as last told (starts holding).
  [[nodiscard]] const RecordingGripper& gripper() const noexcept { return gripper_; }

 private:
  Joints start_q_;
  DryOptions options_;
  CommandChecker checker_;
  IkOptions ik_{};
  RecordingGripper gripper_{true};
};

}  // namespace ergohand::panda
