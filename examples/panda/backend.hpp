// SPDX-License-Identifier: BSD-3-Clause
/// @file
/// The one small interface behind the three Panda backends (dry, sim, franka; docs/panda.md
/// §5, §7, §8): what a backend measures each 1 ms cycle (RobotState), what a command source
/// answers (Command), the gripper, the per-cycle log (--log) and the summary of a run
/// (RunSummary, with RunRecorder to fill it). Poses are of the TCP G in the base frame R
/// (libfranka's O), twists are (linear; angular) in R.
#pragma once

#include <ergohand/trajectory_types.hpp>
#include <ergohand/types.hpp>
#include "kinematics.hpp"

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <string>
#include <thread>
#include <utility>

namespace ergohand::panda {

/// Control period of every backend [s] (the Panda's 1 kHz).
inline constexpr double kControlPeriod = 1e-3;

/// What the backend measured at the start of a cycle.
struct RobotState {
  double t_s{0.0};             ///< time since the motion started [s]; 0 on the first cycle
  Joints q{Joints::Zero()};    ///< measured joint positions [rad]
  Joints dq{Joints::Zero()};   ///< measured joint velocities [rad/s]
  Joints tau{Joints::Zero()};  ///< last commanded joint torques [Nm] (zero when !has_tau)
  bool has_tau{false};         ///< false for dry (kinematic, no torques)
  Isometry3d R_T_G{Isometry3d::Identity()};  ///< measured TCP pose in R
  Vector6 twist{Vector6::Zero()};            ///< measured TCP twist (v [m/s]; ω [rad/s]) in R
  /// Magnitude of the estimated external force on the TCP [N] (franka: ‖O_F_ext_hat_K[0..2]‖);
  /// NaN when the backend does not know it (dry, sim: nobody touches the model).
  double external_force_n{std::numeric_limits<double>::quiet_NaN()};
  /// How late this cycle began [s]: > 0 when the one before it overran (dry, sim on the wall
  /// clock; CyclePacer::wait()), 0 on time and for franka.
  double late_s{0.0};
};

/// Gripper request carried by a command; None leaves the gripper as it is.
enum class GripperCommand { None, Open, Grasp, Release };

/// snake_case name: "none", "open", "grasp", "release".
[[nodiscard]] constexpr const char* to_string(GripperCommand c) noexcept {
  switch (c) {
    case GripperCommand::None:
      return "none";
    case GripperCommand::Open:
      return "open";
    case GripperCommand::Grasp:
      return "grasp";
    case GripperCommand::Release:
      return "release";
  }
  return "unknown";
}

/// Phase of the move a command belongs to (docs/panda.md §6).
enum class Phase { Transfer, Approach, Hold, Release, Retreat };

/// snake_case name: "transfer", "approach", "hold", "release", "retreat".
[[nodiscard]] constexpr const char* to_string(Phase p) noexcept {
  switch (p) {
    case Phase::Transfer:
      return "transfer";
    case Phase::Approach:
      return "approach";
    case Phase::Hold:
      return "hold";
    case Phase::Release:
      return "release";
    case Phase::Retreat:
      return "retreat";
  }
  return "unknown";
}

/// One 1 kHz command: the desired TCP pose (sample.pose, a proper homogeneous transform; its
/// column-major data() is libfranka's CartesianPose O_T_EE layout), twist and acceleration in R.
struct Command {
  TrajectorySample<double> sample;
  GripperCommand gripper{GripperCommand::None};
  Phase phase{Phase::Transfer};
  /// Planned joint positions for this sample [rad] when the source knows them (the joint-space
  /// leg and IK of the line); backends may use them as IK seed or null-space reference.
  Joints q_d{Joints::Zero()};
  bool has_q_d{false};
  /// This command ends the hold: final_* errors of the summary are measured on this cycle,
  /// against this command's pose (before any release or retreat).
  bool end_of_hold{false};
  /// The last command: the backend sends it and ends the motion (libfranka MotionFinished).
  bool finished{false};
};

/// Outcome of CommandSource::begin.
struct StartResult {
  bool ok{true};
  std::string message;  ///< why not, when !ok
};

/// Produces the 1 kHz command stream. begin() is called once, outside the control loop, with
/// the state the motion starts from (it may plan and allocate); then next() once per cycle with
/// the state measured at state.t_s (the accumulated time, not a call count).
class CommandSource {
 public:
  virtual ~CommandSource() = default;
  /// Prepares the motion from `start`. Real-time: no.
  [[nodiscard]] virtual StartResult begin(const RobotState& start) = 0;
  /// Writes the command for time state.t_s into `out`. The first command (t_s = 0) must equal
  /// the start pose. Real-time: yes (noexcept, no allocation).
  virtual void next(const RobotState& state, Command& out) noexcept = 0;
};

/// A parallel gripper (the 2F-85): commands are requests that take effect over the next cycles.
class Gripper {
 public:
  virtual ~Gripper() = default;
  /// Real-time: yes (non-blocking, no allocation). None is ignored.
  virtual void command(GripperCommand c) noexcept = 0;
  /// True while the fingers hold an object. Real-time: yes.
  [[nodiscard]] virtual bool holding() const noexcept = 0;
};

/// A gripper that only remembers what it was told (dry, and franka without a gripper driver):
/// Grasp makes it "hold", Open and Release let go.
class RecordingGripper final : public Gripper {
 public:
  explicit RecordingGripper(bool holding = true) noexcept : holding_(holding) {}
  void command(GripperCommand c) noexcept override {
    if (c == GripperCommand::None) return;
    last_ = c;
    holding_ = c == GripperCommand::Grasp;
  }
  [[nodiscard]] bool holding() const noexcept override { return holding_; }
  [[nodiscard]] GripperCommand last() const noexcept { return last_; }

 private:
  bool holding_;
  GripperCommand last_{GripperCommand::None};
};

/// What --log writes for one cycle (one JSON line).
struct CycleRecord {
  double t_s{0.0};                               ///< [s]
  Isometry3d commanded{Isometry3d::Identity()};  ///< commanded TCP pose in R
  Isometry3d measured{Isometry3d::Identity()};   ///< measured TCP pose in R
  Joints q{Joints::Zero()};                      ///< [rad]
  Joints tau{Joints::Zero()};                    ///< [Nm], valid when has_tau
  bool has_tau{false};
  Phase phase{Phase::Transfer};
};

/// Receives every cycle's record. A backend with a hard real-time loop (franka) buffers the
/// records and hands them over after the motion; dry and sim call it from the loop.
class CycleLog {
 public:
  virtual ~CycleLog() = default;
  virtual void record(const CycleRecord& r) = 0;
};

/// Maximum commanded values over a run, by backward Euler at 1 ms (docs/panda.md §5).
struct CommandStats {
  double v{0.0};      ///< translational velocity [m/s]
  double a{0.0};      ///< translational acceleration [m/s²]
  double j{0.0};      ///< translational jerk [m/s³]
  double w{0.0};      ///< rotational velocity [rad/s]
  double alpha{0.0};  ///< rotational acceleration [rad/s²]
  double zeta{0.0};   ///< rotational jerk [rad/s³]
};

/// How a run ended.
enum class RunStatus {
  Reached,      ///< the whole stream ran, no rule was broken
  Unreachable,  ///< refused before moving: the target (or the way to it) is out of reach
  Aborted,      ///< stopped during the motion (an exception, the robot's reflex, a time-out)
  Rejected,     ///< the stream broke a rule the robot checks (docs/panda.md §5)
};

/// snake_case name: "reached", "unreachable", "aborted", "rejected".
[[nodiscard]] constexpr const char* to_string(RunStatus s) noexcept {
  switch (s) {
    case RunStatus::Reached:
      return "reached";
    case RunStatus::Unreachable:
      return "unreachable";
    case RunStatus::Aborted:
      return "aborted";
    case RunStatus::Rejected:
      return "rejected";
  }
  return "unknown";
}

/// The summary of a run: the last stdout line of `ergohand_panda move`.
struct RunSummary {
  RunStatus status{RunStatus::Aborted};
  double duration_s{0.0};  ///< time of the last cycle [s]
  /// Measured vs commanded TCP at the end of the hold (Command::end_of_hold; else the last
  /// cycle) [m], [deg]; NaN when no cycle ran.
  double final_position_error_m{std::numeric_limits<double>::quiet_NaN()};
  double final_rotation_error_deg{std::numeric_limits<double>::quiet_NaN()};
  double max_tracking_error_m{0.0};  ///< max |p_measured − p_commanded| over all cycles [m]
  CommandStats max_commanded;
  long limit_violations{0};  ///< number of rule violations (docs/panda.md §5)
  long cycles{0};
  long overruns{
      0};  ///< cycles longer than one period (franka: Duration > 1 ms; dry, sim: when paced)
  std::string message;  ///< human-readable detail: the first violations, the exception text
};

/// One control loop on a robot (or a model of one). run() calls source.begin() with the
/// start state, then next() every cycle until a command is `finished` or the run is stopped.
class Backend {
 public:
  virtual ~Backend() = default;
  /// Runs the motion; run-time outcomes (including a refused start) are the summary's status.
  /// @param log may be null. Real-time: the loop is (apart from the log for dry and sim).
  [[nodiscard]] virtual RunSummary run(CommandSource& source, CycleLog* log) = 0;
};

/// Wall-clock pacing of a 1 kHz loop that is not driven by a robot (dry, sim with a live
/// source): cycle k starts k·kControlPeriod after the first call. A cycle that ends after the
/// next one should have started is an overrun; the loop then catches up without sleeping, so
/// the cycle times stay k ms. It sleeps until kSpin before the cycle's start and spins the rest,
/// so that cycles start within microseconds of their millisecond: a plain sleep wakes tens of
/// microseconds late, by a varying amount (docs/online.md §5). Real-time: yes (the steady clock,
/// no allocation); the spin costs up to kSpin of CPU per cycle.
class CyclePacer {
 public:
  static constexpr std::chrono::microseconds kSpin{200};

  /// Waits for cycle k's start (the first call, k = 0, starts the clock).
  /// @return how late cycle k begins [s]: > 0 when cycle k − 1 ended after cycle k's start
  ///         (an overrun), 0 on time
  double wait(long k) noexcept {
    using Clock = std::chrono::steady_clock;
    const Clock::time_point now = Clock::now();
    if (k == 0 || !started_) {
      start_ = now;
      started_ = true;
      return 0.0;
    }
    const Clock::time_point due =
        start_ + std::chrono::duration_cast<Clock::duration>(
                     std::chrono::duration<double>(static_cast<double>(k) * kControlPeriod));
    if (now > due) return std::chrono::duration<double>(now - due).count();
    if (due - now > kSpin) std::this_thread::sleep_until(due - kSpin);
    while (Clock::now() < due) {
    }
    return 0.0;
  }

 private:
  std::chrono::steady_clock::time_point start_{};
  bool started_{false};
};

/// Translational distance between two poses [m].
[[nodiscard]] inline double position_error(const Isometry3d& a, const Isometry3d& b) noexcept {
  return (a.translation() - b.translation()).norm();
}

/// Rotation angle of aᵀ·b ∈ [0, π] [rad].
[[nodiscard]] inline double rotation_error(const Isometry3d& a, const Isometry3d& b) noexcept {
  const Eigen::Matrix3d r = a.linear().transpose() * b.linear();
  const double c = std::clamp(0.5 * (r.trace() - 1.0), -1.0, 1.0);
  const Eigen::Vector3d s(r(2, 1) - r(1, 2), r(0, 2) - r(2, 0), r(1, 0) - r(0, 1));
  return std::atan2(0.5 * s.norm(), c);
}

/// The per-cycle bookkeeping every backend shares: cycles, duration, tracking error and the
/// final errors. Real-time: cycle() is (noexcept, no allocation).
class RunRecorder {
 public:
  /// Called once per cycle, after the command for `measured` was produced.
  void cycle(const RobotState& measured, const Command& command) noexcept {
    const Isometry3d commanded(command.sample.pose);
    ++summary_.cycles;
    summary_.duration_s = measured.t_s;
    summary_.max_tracking_error_m =
        std::max(summary_.max_tracking_error_m, position_error(measured.R_T_G, commanded));
    if (!final_taken_) {
      last_position_error_ = position_error(measured.R_T_G, commanded);
      last_rotation_error_ = rotation_error(measured.R_T_G, commanded);
      if (command.end_of_hold) final_taken_ = true;
    }
  }
  void overrun() noexcept { ++summary_.overruns; }
  /// The summary so far, with the given status and message.
  [[nodiscard]] RunSummary finish(RunStatus status, std::string message) const {
    RunSummary s = summary_;
    s.status = status;
    s.message = std::move(message);
    if (s.cycles > 0) {
      s.final_position_error_m = last_position_error_;
      s.final_rotation_error_deg = last_rotation_error_ * 180.0 / 3.14159265358979323846;
    }
    return s;
  }
  /// Writable summary (max_commanded, limit_violations are set by the backend's checker).
  [[nodiscard]] RunSummary& summary() noexcept { return summary_; }

 private:
  RunSummary summary_;
  bool final_taken_{false};
  double last_position_error_{0.0};
  double last_rotation_error_{0.0};
};

}  // namespace ergohand::panda
