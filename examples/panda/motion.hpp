// SPDX-License-Identifier: BSD-3-Clause
/// @file
/// The handover move (docs/panda.md §6): from the start posture to the approach pose in joint
/// space (a double-S s(t) from start_q to the IK solution of the approach pose; its FK is the
/// Cartesian command), a straight Cartesian line (ergohand::PoseTrajectory) to the target,
/// a hold, then optionally release and a straight retreat. Both legs are time-scaled so that
/// every 1 kHz command keeps the Cartesian limits given and a fraction of the joint limits by
/// backward Euler, the rule the robot applies. plan_move() gives a value; MoveSource streams
/// it as a CommandSource.
#pragma once

#include <ergohand/detail/jerk_profile.hpp>
#include <ergohand/trajectory.hpp>
#include <ergohand/types.hpp>
#include "backend.hpp"
#include "ik.hpp"
#include "kinematics.hpp"
#include "motion_legs.hpp"

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <string>
#include <utility>
#include <vector>

namespace ergohand::panda {

/// Outcome of plan_move().
enum class MoveStatus { Planned, StartOutsideLimits, InvalidGoal, Unreachable, PlanFailed };

/// snake_case name: "planned", "start_outside_limits", "invalid_goal", "unreachable",
/// "plan_failed".
[[nodiscard]] constexpr const char* to_string(MoveStatus s) noexcept {
  switch (s) {
    case MoveStatus::Planned:
      return "planned";
    case MoveStatus::StartOutsideLimits:
      return "start_outside_limits";
    case MoveStatus::InvalidGoal:
      return "invalid_goal";
    case MoveStatus::Unreachable:
      return "unreachable";
    case MoveStatus::PlanFailed:
      return "plan_failed";
  }
  return "unknown";
}

/// A planned move. Times are from the start of the motion [s].
struct MovePlan {
  MoveStatus status{MoveStatus::PlanFailed};
  std::string message;  ///< why not, when not Planned
  MoveOptions options;
  Joints start_q{Joints::Zero()}, approach_q{Joints::Zero()}, target_q{Joints::Zero()};
  double t_transfer{0.0};  ///< end of the joint-space leg (at the approach pose)
  double t_approach{0.0};  ///< end of the line (at the target)
  double t_hold{0.0};      ///< end of the hold
  double t_release{0.0};   ///< end of the wait after the release (= t_hold without release)
  double t_retreat{0.0};   ///< end of the retreat (= t_release without release)
  double t_end{0.0};       ///< the last command (after settle_s)
  ergohand::detail::JerkProfile<double> transfer;  ///< s(t) of the joint-space leg, 0 → 1
  PoseTrajectoryd line, retreat_line;
  std::vector<Joints> line_q, retreat_q;  ///< IK along the lines, one per ms
  [[nodiscard]] bool ok() const noexcept { return status == MoveStatus::Planned; }
};

/// Plans the move from `start_q` to `goal`. Every failure is a value (status and message);
/// throws Error only for invalid options (MoveOptions::validate). Real-time: no.
[[nodiscard]] MovePlan plan_move(const Joints& start_q, const MoveGoal& goal,
                                 const MoveOptions& o = {});

/// The command of `plan` at time t (no gripper or end flags: MoveSource sets them).
/// Real-time: yes (noexcept, no allocation).
void sample_move(const MovePlan& p, double t, Command& out) noexcept;

/// Streams a move as a CommandSource: plans in begin() from the start state's joints, then
/// samples at the accumulated time; end_of_hold on the first cycle at or after t_hold (still
/// in the hold phase); the gripper is told Release on the first cycle of the release phase;
/// finished on the first cycle at or after t_end.
class MoveSource final : public CommandSource {
 public:
  MoveSource(MoveGoal goal, MoveOptions options)
      : goal_(std::move(goal)), options_(std::move(options)) {
    options_.validate();
  }

  [[nodiscard]] StartResult begin(const RobotState& start) override {
    plan_ = plan_move(start.q, goal_, options_);
    hold_ended_ = released_ = false;
    last_orientation_ = Eigen::Quaterniond::Identity();
    if (!plan_.ok()) return {false, plan_.message};
    return {};
  }

  void next(const RobotState& state, Command& out) noexcept override {
    constexpr double eps = 1e-9;  // [s] rounding of the accumulated time
    const double t = state.t_s;
    sample_move(plan_, t, out);
    // Sign continuity of the quaternion (the transfer leg's comes from a rotation matrix).
    if (last_orientation_.coeffs().dot(out.sample.orientation.coeffs()) < 0.0)
      out.sample.orientation.coeffs() = -out.sample.orientation.coeffs();
    last_orientation_ = out.sample.orientation;
    out.gripper = GripperCommand::None;
    out.end_of_hold = false;
    if (!hold_ended_ && t >= plan_.t_hold - eps) out.end_of_hold = hold_ended_ = true;
    if (out.phase == Phase::Release && !released_) {
      out.gripper = GripperCommand::Release;
      released_ = true;
    }
    out.finished = t >= plan_.t_end - eps;
  }

  /// The plan of the last begin().
  [[nodiscard]] const MovePlan& plan() const noexcept { return plan_; }

 private:
  MoveGoal goal_;
  MoveOptions options_;
  MovePlan plan_;
  bool hold_ended_{false}, released_{false};
  Eigen::Quaterniond last_orientation_{Eigen::Quaterniond::Identity()};
};

}  // namespace ergohand::panda
