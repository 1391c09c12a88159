// SPDX-License-Identifier: BSD-3-Clause
/// @file
/// The control thread's side of `ergohand_panda handover` (docs/online.md §4): a
/// panda::CommandSource over an ergohand::HandoverSession. Each 1 kHz cycle it builds the
/// SessionInput from the backend's RobotState (time on the session clock, measured pose,
/// twist, external force), calls step(), turns the output into the backend's Command and
/// pushes the log records of the cycle (no I/O). The motion finishes when the session is done
/// or aborted and its trajectory has come to rest; `timeout_s` asks the session to abort.
#pragma once

#include <ergohand/online/handover_session.hpp>
#include "../backend.hpp"
#include "session_clock.hpp"
#include "session_log.hpp"
#include "solve_in_flight.hpp"

#include <algorithm>
#include <cmath>
#include <csignal>
#include <cstdint>
#include <limits>

namespace ergohand::panda::online {

/// What the control thread found out, beyond the session's counters.
struct SourceResult {
  bool timed_out{false};    ///< the timeout asked the session to abort
  bool interrupted{false};  ///< the stop flag (a signal) asked it to abort
  double time_to_present_s{std::numeric_limits<double>::quiet_NaN()};  ///< first Present [s]
  /// |measured − target grasp position| when the hold ended (the grasp was detected) [m]
  double final_position_error_m{std::numeric_limits<double>::quiet_NaN()};
  SessionState state{SessionState::Idle};  ///< the last cycle's
  HoldReason hold{HoldReason::None};       ///< the last cycle's
};

/// The control cycles that waited for a solve in flight (SolveInFlight).
struct SolveWaits {
  std::uint64_t cycles{0};  ///< cycles that waited
  double max_s{0.0};        ///< the longest wait [s]
};

/// The backend phase of a session state (for the backends' logs and checks).
[[nodiscard]] constexpr Phase phase_of(SessionState s) noexcept {
  switch (s) {
    case SessionState::Approach:
      return Phase::Approach;
    case SessionState::Release:
      return Phase::Release;
    case SessionState::Retreat:
    case SessionState::Done:
      return Phase::Retreat;
    default:
      return Phase::Hold;
  }
}

/// CommandSource over a session. Real-time: next() is (noexcept, no allocation, no lock).
class SessionSource final : public CommandSource {
 public:
  /// @param t0_s the session clock at the backend's first cycle is t0_s + state.t_s; begin()
  ///        reads `clock` for it
  /// @param timeout_s session time after which it is asked to abort [s] (∞: none)
  /// @param stop a flag (set by a signal) that also asks for the abort; may be null
  /// @param log may be null
  /// @param in_flight the receiver's sample in flight, waited for before each step (may be
  ///        null: no wait)
  SessionSource(HandoverSession& session, const SessionClock& clock, double timeout_s,
                const volatile std::sig_atomic_t* stop, SessionLog* log,
                const SolveInFlight* in_flight = nullptr) noexcept
      : session_(session),
        clock_(clock),
        timeout_s_(timeout_s),
        stop_(stop),
        log_(log),
        in_flight_(in_flight) {}

  StartResult begin(const RobotState&) override {
    t0_ = clock_.now();
    return {};
  }

  void next(const RobotState& state, Command& cmd) noexcept override {
    in_.t_s = t0_ + state.t_s;
    in_.R_T_G = state.R_T_G;
    in_.velocity = state.twist.head<3>();
    in_.angular_velocity = state.twist.tail<3>();
    in_.external_force_n = state.external_force_n;
    if (!result_.timed_out && in_.t_s >= timeout_s_) {
      result_.timed_out = true;
      session_.request_abort();
    }
    if (!result_.interrupted && stop_ != nullptr && *stop_ != 0) {
      result_.interrupted = true;
      session_.request_abort();
    }
    const SessionState before = out_.state;
    if (in_flight_ != nullptr) {
      const double waited = in_flight_->wait(clock_);
      if (waited > 0.0) {
        ++waits_.cycles;
        waits_.max_s = std::max(waits_.max_s, waited);
      }
    }
    session_.step(in_, out_);
    // The session measures latency on the cycle's nominal time (t0 + k ms, what the trajectory
    // is sampled at); the summary's is the wall clock's, from the arrival to this cycle.
    latency_s_ = std::numeric_limits<double>::quiet_NaN();
    if (std::isfinite(out_.latency_s)) {
      latency_s_ = clock_.now() - (in_.t_s - out_.latency_s);
      latency_.add(latency_s_);
    }
    cmd.sample = out_.command;
    cmd.phase = phase_of(out_.state);
    cmd.has_q_d = false;
    cmd.gripper = GripperCommand::None;
    if (out_.gripper == ergohand::GripperAction::Open && !opened_) {
      cmd.gripper = GripperCommand::Release;
      opened_ = true;
    }
    cmd.end_of_hold = false;
    if (out_.state == SessionState::Present && std::isnan(result_.time_to_present_s))
      result_.time_to_present_s = in_.t_s - t0_;
    if (before == SessionState::Present && out_.state == SessionState::Release) {
      cmd.end_of_hold = true;
      result_.final_position_error_m = position_error(state.R_T_G, out_.target.grasp);
    }
    // Done or aborted, and the command has stood still (the command check needs the last
    // commanded cycle at rest, also after an abort in motion).
    cmd.finished = session_.finished(in_.t_s);
    result_.state = out_.state;
    result_.hold = out_.hold;
    if (log_ != nullptr) record(state, before);
  }

  [[nodiscard]] const SourceResult& result() const noexcept { return result_; }
  /// Arrival → the wall-clock time of the cycle that first used it, of every consumed update.
  [[nodiscard]] const LatencyHistogram& latency() const noexcept { return latency_; }
  /// The last cycle's output.
  [[nodiscard]] const SessionOutput& output() const noexcept { return out_; }
  [[nodiscard]] const SolveWaits& solve_waits() const noexcept { return waits_; }

 private:
  void event(const char* name, const char* detail = nullptr) noexcept {
    ev_ = EventRecord{};
    ev_.t_s = in_.t_s;
    ev_.event = name;
    ev_.detail = detail;
  }
  void emit(const char* name, const char* detail = nullptr) noexcept {
    event(name, detail);
    log_->push_control(ev_);
  }
  void record(const RobotState& state, SessionState before) noexcept {
    const std::uint32_t e = out_.events;
    // One line per sample the session used: refused samples are the solver's events.
    if (std::isfinite(out_.latency_s) && out_.sample == SampleVerdict::Accepted) {
      SampleRecord& r = sample_;
      r.t_s = in_.t_s - out_.latency_s;
      r.cycle_s = in_.t_s;
      for (int i = 0; i < kNumJoints; ++i) {
        r.q_m[static_cast<std::size_t>(i)] = out_.q_m(i);
        r.q_star[static_cast<std::size_t>(i)] = out_.q_star(i);
      }
      r.has_q_star = out_.q_star.allFinite();
      r.psi_measured = out_.psi_measured;
      r.psi = out_.psi;
      r.has_target = out_.has_target;
      if (out_.has_target) r.target = pose_array(out_.target.grasp);
      r.robot = pose_array(state.R_T_G);
      r.state = to_string(out_.state);
      r.verdict = to_string(out_.verdict);
      r.latency_us = latency_s_ * 1e6;
      log_->push(r);
    }
    if (e & kEventStateChanged) {
      event("state", to_string(out_.state));
      ev_.from = to_string(before);
      log_->push_control(ev_);
    }
    if (e & kEventReplanned) {
      event("replan");
      ev_.has_pose = true;
      ev_.pose = pose_array(Isometry3d(out_.command.pose));
      log_->push_control(ev_);
    }
    if (e & kEventReplanFailed) emit("replan_failed");
    if (e & kEventTargetChanged) {
      event("target");
      ev_.has_pose = true;
      ev_.pose = pose_array(out_.target.grasp);
      log_->push_control(ev_);
    }
    // Refused samples and targets are logged by the solver thread, with the reason.
    if (e & kEventWatchdogTripped) emit("watchdog", to_string(out_.hold));
    if (e & kEventWatchdogCleared) emit("watchdog_cleared");
    if (e & kEventUpdatesSkipped) {
      event("updates_skipped");
      ev_.has_value = true;
      ev_.value_name = "total";
      ev_.value = static_cast<double>(out_.counters.updates_skipped);
      log_->push_control(ev_);
    }
    if (e & kEventArrivalTimeout) {
      event("arrival_timeout");
      ev_.has_value = true;
      ev_.value_name = "position_error_m";
      ev_.value = position_error(state.R_T_G, out_.target.grasp);
      log_->push_control(ev_);
    }
    if (state.late_s > 0.0) {  // the cycle before this one overran
      event("overrun");
      ev_.has_value = true;
      ev_.value_name = "late_us";
      ev_.value = state.late_s * 1e6;
      log_->push_control(ev_);
    }
    if (e & kEventGraspDetected) {
      event("grasp");
      ev_.has_value = true;
      ev_.value_name = "grasp_distance_m";
      ev_.value = out_.grasp_distance_m;
      log_->push_control(ev_);
    }
  }

  HandoverSession& session_;
  const SessionClock& clock_;
  double timeout_s_;
  const volatile std::sig_atomic_t* stop_;
  SessionLog* log_;
  const SolveInFlight* in_flight_;
  SolveWaits waits_{};
  double t0_{0.0};
  SessionInput in_{};
  SessionOutput out_{};
  SourceResult result_{};
  SampleRecord sample_{};
  EventRecord ev_{};
  LatencyHistogram latency_{};
  double latency_s_{0.0};
  bool opened_{false};
};

}  // namespace ergohand::panda::online
