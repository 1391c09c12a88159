// SPDX-License-Identifier: BSD-3-Clause
/// @file
/// The solver thread's work per posture sample (docs/online.md §1): the plausibility check, a
/// warm solve from the last good q*, the handover target of q* (handover_target.hpp), the
/// robot side's reachability check, and the object point of the user's hand for grasp
/// detection, packed into a TargetUpdate for HandoverSession::publish(). Needs NLopt (link
/// ergohand::optimizer). Real-time: no.
#pragma once

#include <ergohand/arm_model.hpp>
#include <ergohand/costs.hpp>
#include <ergohand/handover_target.hpp>
#include <ergohand/online/sample_check.hpp>
#include <ergohand/online/session_types.hpp>
#include <ergohand/optimizer.hpp>
#include <ergohand/problem.hpp>
#include <ergohand/solution.hpp>
#include <ergohand/types.hpp>

#include <chrono>
#include <exception>
#include <functional>
#include <optional>
#include <string>
#include <utility>

namespace ergohand {

/// The robot side's check of a target (for the Panda: panda::check_reachability of
/// `target.grasp` and `target.approach`). Returns true when the robot can reach it; otherwise
/// false with `reason` set. May throw: a throw counts as unreachable, its what() the reason.
using ReachabilityCheck = std::function<bool(const HandoverTargetd& target, std::string& reason)>;

/// Turns posture samples into target updates. One per solver thread; not thread-safe.
class TargetSolver {
 public:
  /// @param problem the user and the task; `problem.terms.q_measured` is replaced by each
  ///        sample's posture
  /// @param scene the fixed transforms of the handover (its H_T_obj normally
  ///        object_pose_in_hand(problem.task))
  /// @param params the plausibility bounds (max_joint_speed_rad_s, rom_margin_rad)
  /// @param options the optimiser's options (max_time_s bounds every solve)
  /// @param reachable the robot side's check; empty: every valid target is reachable
  /// @throws Error naming the field when the problem (validate(problem) with
  ///         q_measured as given), the scene, the parameters or the options are invalid
  TargetSolver(HandoverProblemd problem, HandoverScened scene, const SessionParameters& params,
               SolverOptions options = {}, ReachabilityCheck reachable = {})
      : problem_(std::move(problem)),
        scene_(std::move(scene)),
        checker_(problem_.range_of_motion, params),
        optimizer_(options),
        reachable_(std::move(reachable)) {
    validate(problem_).throw_if_invalid();
    validate(scene_).throw_if_invalid();
    validate(params).throw_if_invalid();
    validate(options).throw_if_invalid();
    targeter_.emplace(scene_);
  }

  /// Checks `s`, solves for it when it is plausible (warm from the last valid q*, cold while
  /// there is none), and returns the update to publish. A sample that gives no valid target
  /// leaves the last valid q* and target in place: `q_star` of the update is then the last
  /// valid one (NaN while there is none). Never throws for run-time outcomes; last_reason()
  /// says why an update is not valid.
  [[nodiscard]] TargetUpdate update(const PostureSample& s) {
    TargetUpdate u;
    u.sequence = ++counters_.samples;
    u.arrival_s = s.arrival_s;
    u.q_m = s.q;
    u.q_star = last_q_star_;
    u.psi = last_psi_;
    int joint = -1;
    u.sample = checker_.check(s, joint);
    if (u.sample != SampleVerdict::Accepted) {
      ++counters_.rejected;
      reason_ = std::string("sample ") + to_string(u.sample);
      if (joint >= 0)
        reason_ +=
            std::string(": joint ") + std::to_string(joint + 1) + " (" + joint_name(joint) + ")";
      u.verdict = TargetVerdict::SampleRejected;
      u.counters = counters_;
      return u;
    }
    forward_kinematics(problem_.arm, s.q, frames_);
    u.R_p_obj_hand = (scene_.R_T_B * hand_pose(frames_) * scene_.H_T_obj).translation();
    problem_.terms.q_measured = s.q;
    ++counters_.solves;
    solution_ =
        have_q_star_ ? optimizer_.solve(problem_, last_q_star_) : optimizer_.solve(problem_);
    u.solve_time_us = solution_.solve_time_us;
    u.psi_measured = solution_.psi_measured;
    u.verdict = judge(u);
    if (u.verdict == TargetVerdict::Valid) {
      have_q_star_ = true;
      last_q_star_ = solution_.q;
      last_psi_ = solution_.psi;
      u.q_star = last_q_star_;
      u.psi = last_psi_;
      reason_.clear();
    } else if (u.verdict == TargetVerdict::Infeasible || u.verdict == TargetVerdict::SolveFailed) {
      ++counters_.infeasible;
    } else {
      ++counters_.unreachable;
    }
    u.counters = counters_;
    return u;
  }

  /// Why the last update was not valid (empty when it was).
  [[nodiscard]] const std::string& last_reason() const noexcept { return reason_; }
  /// The last solve's full result.
  [[nodiscard]] const Solution& last_solution() const noexcept { return solution_; }
  [[nodiscard]] const SolverCounters& counters() const noexcept { return counters_; }
  [[nodiscard]] const HandoverProblemd& problem() const noexcept { return problem_; }
  [[nodiscard]] const HandoverScened& scene() const noexcept { return scene_; }

 private:
  TargetVerdict judge(TargetUpdate& u) {
    if (solution_.status == Status::Infeasible) {
      reason_ = "infeasible: no posture meets the task's constraints (max violation " +
                std::to_string(solution_.max_violation) + ")";
      return TargetVerdict::Infeasible;
    }
    if (!solution_.ok()) {
      reason_ = std::string("solve ") + to_string(solution_.status);
      if (!solution_.validation.ok()) reason_ += ": " + solution_.validation.message();
      return TargetVerdict::SolveFailed;
    }
    try {
      u.target = (*targeter_)(solution_.hand_pose);
    } catch (const std::exception& e) {
      reason_ = std::string("invalid target: ") + e.what();
      return TargetVerdict::InvalidTarget;
    }
    if (reachable_) {
      std::string why;
      bool ok = false;
      try {
        ok = reachable_(u.target, why);
      } catch (const std::exception& e) {
        why = e.what();
      }
      if (!ok) {
        reason_ = "unreachable: " + (why.empty() ? std::string("refused by the robot side") : why);
        return TargetVerdict::Unreachable;
      }
    }
    return TargetVerdict::Valid;
  }

  HandoverProblemd problem_;
  HandoverScened scene_;
  std::optional<HandoverTargeter<double>> targeter_;  ///< of scene_, once it is validated
  SampleChecker checker_;
  HandoverOptimizer optimizer_;
  ReachabilityCheck reachable_;
  ArmFrames<double> frames_{};
  Solution solution_{};
  SolverCounters counters_{};
  bool have_q_star_{false};
  JointVectord last_q_star_{JointVectord::Constant(std::numeric_limits<double>::quiet_NaN())};
  double last_psi_{std::numeric_limits<double>::quiet_NaN()};
  std::string reason_;
};

}  // namespace ergohand
