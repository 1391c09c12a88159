// SPDX-License-Identifier: BSD-3-Clause
/// @file
/// The online handover's real-time state machine (docs/online.md §1–§3): idle → approach →
/// present → release → retreat → done, plus aborted. The solver thread publishes TargetUpdates
/// (lock-free, newest wins); the control thread calls step() once per cycle (1 kHz), which
/// consumes the newest update, applies the hysteresis, replans the jerk-limited trajectory
/// continuously from its commanded state, runs the watchdog and the grasp detection, and writes
/// the command. All poses are `R_T_G` (the gripper TCP G in R).
#pragma once

#include <ergohand/online/latest_value.hpp>
#include <ergohand/online/session_types.hpp>
#include <ergohand/online/stopping.hpp>
#include <ergohand/trajectory.hpp>
#include <ergohand/types.hpp>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <limits>

namespace ergohand {

/// The session. Threads: publish() from one solver thread, step() from one control thread,
/// count_overrun() and request_abort() from any thread; the accessors from the control thread
/// (or after it stopped).
class HandoverSession {
 public:
  /// @param params validated (validate(SessionParameters))
  /// @param obj_T_G where the gripper holds the object (HandoverScene::obj_T_G): the held
  ///        object's position for grasp detection is (R_T_G · obj_T_G⁻¹).translation()
  /// @throws Error naming the field for invalid parameters or a non-rigid obj_T_G
  HandoverSession(const SessionParameters& params, const Isometry3d& obj_T_G) : params_(params) {
    validate(params).throw_if_invalid();
    validate_rigid_transform(obj_T_G, "scene.obj_T_G", HandoverLimits::kMaxGripperInObject)
        .throw_if_invalid();
    G_T_obj_ = orthonormalised(obj_T_G).inverse(Eigen::Isometry);
  }
  HandoverSession(const HandoverSession&) = delete;
  HandoverSession& operator=(const HandoverSession&) = delete;

  /// Solver thread: hands an update to the control thread (the newest wins). Real-time: yes.
  void publish(const TargetUpdate& update) noexcept { inbox_.publish(update); }

  /// Control thread, once per cycle: consumes the newest update, runs the state machine and
  /// writes the command for `in.t_s` to `out`. The first call fixes home: the session starts
  /// at rest at `in.R_T_G`. A `t_s` that is not finite or runs backwards is taken as the last
  /// cycle's. Replans start from the commanded state (what the robot follows), so the command
  /// is continuous in pose, twist and acceleration. Real-time: yes (noexcept, no allocation,
  /// also when the planner refuses a replan, no lock, bounded work).
  void step(const SessionInput& in, SessionOutput& out) noexcept;

  /// Counts a control cycle that missed its deadline (the caller measures). Any thread.
  void count_overrun() noexcept { overruns_.fetch_add(1, std::memory_order_relaxed); }
  /// Asks for an abort: the next step() brakes and ends Aborted (unless Done). Any thread.
  void request_abort() noexcept { abort_requested_.store(true, std::memory_order_relaxed); }

  /// [s] how long the command stands still at the end of the retreat before Done: a robot
  /// that differentiates the commanded poses twice (libfranka) then sees it at rest.
  static constexpr double kSettleS = 0.005;
  /// True once the session is Done or Aborted and the command has stood still for kSettleS at
  /// `t_s`: the motion may end. Real-time: yes.
  [[nodiscard]] bool finished(double t_s) const noexcept {
    return (state_ == SessionState::Done || state_ == SessionState::Aborted) &&
           t_s - traj_t0_ >= traj_.duration() + kSettleS;
  }
  [[nodiscard]] SessionState state() const noexcept { return state_; }
  [[nodiscard]] const SessionCounters& counters() const noexcept { return counters_; }
  /// Arrival → first cycle using it, of every consumed update.
  [[nodiscard]] const LatencyHistogram& latency() const noexcept { return latency_; }
  [[nodiscard]] const SessionParameters& parameters() const noexcept { return params_; }
  /// The trajectory being followed and its start on the session clock [s].
  [[nodiscard]] const PoseTrajectoryd& trajectory() const noexcept { return traj_; }
  [[nodiscard]] double trajectory_start_s() const noexcept { return traj_t0_; }

 private:
  enum class Leg : std::uint8_t { Home, ToApproach, ToGrasp, ToRetreat };
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

  static CartesianPosed pose_of(const Isometry3d& T) noexcept {
    CartesianPosed p;
    p.position = T.translation();
    p.orientation = Eigen::Quaterniond(T.linear()).normalized();
    return p;
  }
  [[nodiscard]] const Isometry3d& leg_goal() const noexcept {
    return leg_ == Leg::ToApproach ? target_.approach
                                   : (leg_ == Leg::ToRetreat ? target_.retreat : target_.grasp);
  }
  [[nodiscard]] bool beyond_hysteresis(const HandoverTargetd& t) const noexcept {
    const double dp = (t.grasp.translation() - target_.grasp.translation()).norm();
    const double da = Eigen::Quaterniond(t.grasp.linear())
                          .angularDistance(Eigen::Quaterniond(target_.grasp.linear()));
    return dp > params_.hysteresis_position_m || da > params_.hysteresis_angle_rad;
  }
  /// Replans from the commanded state at `t` to `goal`; false (counted) when refused.
  bool replan_to(double t, const CartesianPosed& goal, std::uint32_t& events) noexcept;
  void consume(double t, SessionOutput& out) noexcept;
  void watchdog(double t, std::uint32_t& events) noexcept;
  void brake(double t, std::uint32_t& events) noexcept;
  void abort(double t, HoldReason why, std::uint32_t& events) noexcept;
  void advance(double t, const SessionInput& in, SessionOutput& out) noexcept;
  /// The command is at the grasp pose: true once the measured TCP is within
  /// arrival_tolerance_m of it, or arrival_timeout_s after the command arrived (an event).
  bool robot_arrived(double t, const SessionInput& in, std::uint32_t& events) noexcept;

  SessionParameters params_;
  Isometry3d G_T_obj_{Isometry3d::Identity()};  // NOLINT(readability-identifier-naming): frames
  LatestValue<TargetUpdate> inbox_;
  TargetUpdate update_{};
  std::atomic<std::uint64_t> overruns_{0};
  std::atomic<bool> abort_requested_{false};

  PoseTrajectoryd traj_{};
  double traj_t0_{0};
  double last_t_{0};
  bool started_{false};
  SessionState state_{SessionState::Idle};
  Leg leg_{Leg::Home};
  HoldReason hold_{HoldReason::None};
  bool braking_{false};  ///< the trajectory is the watchdog's stop
  bool tripped_{false};
  bool resume_{false};  ///< valid samples are back: replan towards the target
  bool has_target_{false};
  bool target_changed_{false};
  HandoverTargetd target_{};
  bool seen_valid_{false};
  double last_valid_s_{kNaN};
  double last_rejected_s_{kNaN};
  std::uint64_t last_sequence_{0};
  JointVectord q_m_{JointVectord::Constant(kNaN)};
  JointVectord q_star_{JointVectord::Constant(kNaN)};
  double psi_m_{kNaN}, psi_{kNaN};
  Vector3d R_p_obj_hand_{Vector3d::Constant(kNaN)};
  double dwell_start_s_{kNaN};
  double release_start_s_{kNaN};
  SessionCounters counters_{};
  LatencyHistogram latency_{};
};

// --- Implementation ----------------------------------------------------------------------------

inline bool HandoverSession::replan_to(double t, const CartesianPosed& goal,
                                       std::uint32_t& events) noexcept {
  // The planner throws only for invalid limits or too many via poses, both excluded here.
  if (traj_.replan(traj_, t - traj_t0_, goal, traj_.limits(), PlanDiagnostics::StatusOnly).ok()) {
    traj_t0_ = t;
    ++counters_.replans;
    events |= kEventReplanned;
    return true;
  }
  ++counters_.replan_failures;
  events |= kEventReplanFailed;
  return false;
}

inline void HandoverSession::consume(double t, SessionOutput& out) noexcept {
  const TargetUpdate& u = update_;
  ++counters_.updates;
  if (u.sequence > last_sequence_ + 1) {
    counters_.updates_skipped += u.sequence - last_sequence_ - 1;
    out.events |= kEventUpdatesSkipped;
  }
  last_sequence_ = std::max(last_sequence_, u.sequence);
  counters_.solver = u.counters;
  out.latency_s = t - u.arrival_s;
  latency_.add(out.latency_s);
  out.verdict = u.verdict;
  out.sample = u.sample;
  if (!u.plausible()) {
    last_rejected_s_ = u.arrival_s;
    out.events |= kEventSampleRejected;
    return;
  }
  if (seen_valid_) counters_.max_gap_s = std::max(counters_.max_gap_s, u.arrival_s - last_valid_s_);
  if (!seen_valid_ || u.arrival_s > last_valid_s_) last_valid_s_ = u.arrival_s;
  seen_valid_ = true;
  q_m_ = u.q_m;
  psi_m_ = u.psi_measured;
  R_p_obj_hand_ = u.R_p_obj_hand;
  if (tripped_) {
    tripped_ = false;
    resume_ = true;
    hold_ = HoldReason::None;
    out.events |= kEventWatchdogCleared;
  }
  const bool following = state_ == SessionState::Idle || state_ == SessionState::Approach ||
                         state_ == SessionState::Present;
  if (!u.valid()) {
    ++counters_.targets_kept;
    out.events |= kEventTargetKept;
    return;
  }
  q_star_ = u.q_star;
  psi_ = u.psi;
  if (!following) return;
  if (!has_target_ || beyond_hysteresis(u.target)) {
    target_ = u.target;
    has_target_ = true;
    target_changed_ = true;
    ++counters_.targets_accepted;
    out.events |= kEventTargetChanged;
  } else {
    ++counters_.targets_within_hysteresis;
  }
}

inline void HandoverSession::brake(double t, std::uint32_t& events) noexcept {
  // The stop pose: where the time-optimal one-axis stop along the current velocity (and the
  // angular velocity) ends; the planner brakes there from the exact commanded state.
  const CartesianStated s = traj_.state(t - traj_t0_);
  const CartesianLimitsd& l = traj_.limits();
  CartesianPosed goal{s.position, s.orientation};
  const double v = s.velocity.norm(), w = s.angular_velocity.norm();
  if (v > 0.0) {
    const Vector3d u = s.velocity / v;
    goal.position += stopping_distance(v, s.acceleration.dot(u), l.acceleration, l.jerk) * u;
  }
  if (w > 0.0) {
    const Vector3d u = s.angular_velocity / w;
    const double angle =
        stopping_distance(w, s.angular_acceleration.dot(u), l.angular_acceleration, l.angular_jerk);
    goal.orientation =
        (Eigen::Quaterniond(Eigen::AngleAxisd(angle, u)) * s.orientation).normalized();
  }
  braking_ = replan_to(t, goal, events) || braking_;
}

inline void HandoverSession::abort(double t, HoldReason why, std::uint32_t& events) noexcept {
  if (!braking_) brake(t, events);
  state_ = SessionState::Aborted;
  hold_ = why;
}

inline void HandoverSession::watchdog(double t, std::uint32_t& events) noexcept {
  const bool following = state_ == SessionState::Idle || state_ == SessionState::Approach ||
                         state_ == SessionState::Present;
  if (!following || !seen_valid_) return;
  const double gap = t - last_valid_s_;
  counters_.max_gap_s = std::max(counters_.max_gap_s, gap);
  if (gap > params_.abort_s) {
    abort(t, HoldReason::StreamTimeout, events);
    return;
  }
  if (tripped_ || !(gap > params_.watchdog_s)) return;
  tripped_ = true;
  resume_ = false;
  ++counters_.stream_gaps;
  events |= kEventWatchdogTripped;
  hold_ = last_rejected_s_ > last_valid_s_ ? HoldReason::RejectedSamples : HoldReason::NoSample;
  dwell_start_s_ = kNaN;
  if (state_ == SessionState::Approach) brake(t, events);
}

inline void HandoverSession::advance(double t, const SessionInput& in,
                                     SessionOutput& out) noexcept {
  std::uint32_t& ev = out.events;
  const bool arrived = t - traj_t0_ >= traj_.duration();
  switch (state_) {
    case SessionState::Idle:
      if (has_target_ && !tripped_) {
        leg_ = Leg::ToApproach;
        if (replan_to(t, pose_of(leg_goal()), ev)) state_ = SessionState::Approach;
      }
      break;
    case SessionState::Approach:
      if (tripped_) break;
      if (resume_ || target_changed_) {
        if (replan_to(t, pose_of(leg_goal()), ev)) braking_ = false;
      } else if (arrived && !braking_) {
        if (leg_ == Leg::ToApproach) {
          leg_ = Leg::ToGrasp;
          replan_to(t, pose_of(leg_goal()), ev);
        } else if (robot_arrived(t, in, ev)) {
          state_ = SessionState::Present;
          dwell_start_s_ = kNaN;
        }
      }
      break;
    case SessionState::Present: {
      if (!tripped_ && target_changed_) {
        leg_ = Leg::ToGrasp;
        if (replan_to(t, pose_of(leg_goal()), ev)) state_ = SessionState::Approach;
        break;
      }
      const Vector3d R_p_obj = (in.R_T_G * G_T_obj_).translation();
      out.grasp_distance_m = (R_p_obj_hand_ - R_p_obj).norm();
      bool grasp =
          std::isfinite(in.external_force_n) && in.external_force_n > params_.grasp_force_n;
      if (!tripped_ && out.grasp_distance_m <= params_.grasp_radius_m) {
        if (std::isnan(dwell_start_s_)) dwell_start_s_ = t;
        grasp = grasp || t - dwell_start_s_ >= params_.grasp_dwell_s;
      } else {
        dwell_start_s_ = kNaN;
      }
      if (grasp) {
        ev |= kEventGraspDetected;
        state_ = SessionState::Release;
        release_start_s_ = t;
      }
      break;
    }
    case SessionState::Release:
      if (t - release_start_s_ >= params_.release_s) {
        leg_ = Leg::ToRetreat;
        if (replan_to(t, pose_of(leg_goal()), ev)) state_ = SessionState::Retreat;
      }
      break;
    case SessionState::Retreat:
      if (t - traj_t0_ >= traj_.duration() + kSettleS) state_ = SessionState::Done;
      break;
    case SessionState::Done:
    case SessionState::Aborted:
      break;
  }
  resume_ = false;
  target_changed_ = false;
}

inline bool HandoverSession::robot_arrived(double t, const SessionInput& in,
                                           std::uint32_t& events) noexcept {
  const double error = (in.R_T_G.translation() - leg_goal().translation()).norm();
  if (error <= params_.arrival_tolerance_m) return true;
  if (t - traj_t0_ - traj_.duration() < params_.arrival_timeout_s) return false;
  ++counters_.arrival_timeouts;
  events |= kEventArrivalTimeout;
  return true;
}

inline void HandoverSession::step(const SessionInput& in, SessionOutput& out) noexcept {
  double t = in.t_s;
  if (!std::isfinite(t) || (started_ && t < last_t_)) t = last_t_;
  last_t_ = t;
  out.events = 0;
  out.latency_s = kNaN;
  out.grasp_distance_m = kNaN;
  const SessionState before = state_;
  ++counters_.cycles;
  if (!started_) {
    started_ = true;
    traj_t0_ = t;
    last_valid_s_ = t;
    CartesianStated home;
    home.position = in.R_T_G.translation();
    home.orientation = Eigen::Quaterniond(in.R_T_G.linear());
    const CartesianPosed goal{home.position, home.orientation};
    if (!PoseTrajectoryd::plan(traj_, home, goal, params_.limits, PlanDiagnostics::StatusOnly)
             .ok()) {
      state_ = SessionState::Aborted;
      hold_ = HoldReason::InvalidStart;
    }
  }
  if (inbox_.take(update_)) consume(t, out);
  if (abort_requested_.load(std::memory_order_relaxed) && state_ != SessionState::Done &&
      state_ != SessionState::Aborted)
    abort(t, HoldReason::AbortRequested, out.events);
  watchdog(t, out.events);
  advance(t, in, out);
  traj_.sample(t - traj_t0_, out.command);
  if (state_ != before) out.events |= kEventStateChanged;
  counters_.overruns = overruns_.load(std::memory_order_relaxed);
  out.gripper = (state_ == SessionState::Release || state_ == SessionState::Retreat ||
                 state_ == SessionState::Done)
                    ? GripperAction::Open
                    : GripperAction::Hold;
  out.state = state_;
  out.hold = hold_;
  out.has_target = has_target_;
  out.target = target_;
  out.q_m = q_m_;
  out.q_star = q_star_;
  out.psi_measured = psi_m_;
  out.psi = psi_;
  out.counters = counters_;
}

}  // namespace ergohand
