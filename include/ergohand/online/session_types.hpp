// SPDX-License-Identifier: BSD-3-Clause
/// @file
/// Value types of the online handover session (docs/online.md): its parameters and their
/// check, the states, the posture samples that come in, the target updates the solver thread
/// publishes, the control cycle's input and output, the counters and the latency histogram.
/// Robot- and sensor-agnostic; Eigen only. Time is seconds on one steady clock shared by
/// every thread (docs/online.md §1); poses are `R_T_G`, the gripper TCP G in the robot base
/// frame R (docs/handover.md).
#pragma once

#include <ergohand/handover_target.hpp>
#include <ergohand/trajectory_types.hpp>
#include <ergohand/types.hpp>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>
#include <string>
#include <utility>

namespace ergohand {

/// Parameters of a session (docs/online.md §2 gives the reason for every default).
struct SessionParameters {
  double hysteresis_position_m{0.01};                      ///< [m] a new target must move more, or
  double hysteresis_angle_rad{3.0 * kPi<double> / 180.0};  ///< [rad] turn more, to replace
  double watchdog_s{0.1};              ///< [s] no valid sample for longer: brake and hold
  double abort_s{2.0};                 ///< [s] no valid sample for longer: abort (> watchdog_s)
  double grasp_radius_m{0.05};         ///< [m] hand within this of the object …
  double grasp_dwell_s{0.5};           ///< [s] … for this long: release
  double grasp_force_n{5.0};           ///< [N] or an external force above this: release
  double release_s{1.0};               ///< [s] the gripper opens for this long before the retreat
  double arrival_tolerance_m{0.0005};  ///< [m] present once the measured TCP is this near …
  double arrival_timeout_s{2.0};       ///< [s] … or this long after the command arrived
  double max_joint_speed_rad_s{15.0};  ///< [rad/s] faster joint jumps are implausible
  double rom_margin_rad{20.0 * kPi<double> / 180.0};  ///< [rad] beyond the ROM by more: refused
  /// Cartesian limits of every commanded motion, the watchdog's stop included.
  CartesianLimitsd limits{CartesianLimitsd::comfort()};
};

/// Bounds of SessionParameters (docs/online.md §2). Inclusive.
struct SessionLimits {
  static constexpr double kMaxHysteresisPosition = 0.1;            ///< [m]
  static constexpr double kMaxHysteresisAngle = 0.5;               ///< [rad]
  static constexpr double kMinWatchdog = 0.005;                    ///< [s] a few control cycles
  static constexpr double kMaxWatchdog = 1.0;                      ///< [s]
  static constexpr double kMaxAbort = 60.0;                        ///< [s]
  static constexpr double kMaxGraspRadius = 0.3;                   ///< [m]
  static constexpr double kMaxDwell = 10.0;                        ///< [s]
  static constexpr double kMaxForce = 100.0;                       ///< [N]
  static constexpr double kMaxRelease = 10.0;                      ///< [s]
  static constexpr double kMaxArrivalTolerance = 0.05;             ///< [m]
  static constexpr double kMaxArrivalTimeout = 10.0;               ///< [s]
  static constexpr double kMaxJointSpeed = 100.0;                  ///< [rad/s]
  static constexpr double kMaxRomMargin = 3.14159265358979323846;  ///< [rad]
};

/// Checks every field; the field is `session.<member>` (`session.limits.<name>` for limits).
[[nodiscard]] inline Validation validate(const SessionParameters& p) {
  using L = SessionLimits;
  const auto fmt = [](double v) {
    std::ostringstream os;
    os << v;
    return os.str();
  };
  struct Range {
    const char* name;
    double value, lo, hi;
    bool open_lo;  ///< lo excluded
  };
  const Range ranges[] = {
      {"hysteresis_position_m", p.hysteresis_position_m, 0.0, L::kMaxHysteresisPosition, false},
      {"hysteresis_angle_rad", p.hysteresis_angle_rad, 0.0, L::kMaxHysteresisAngle, false},
      {"watchdog_s", p.watchdog_s, L::kMinWatchdog, L::kMaxWatchdog, false},
      {"abort_s", p.abort_s, 0.0, L::kMaxAbort, true},
      {"grasp_radius_m", p.grasp_radius_m, 0.0, L::kMaxGraspRadius, true},
      {"grasp_dwell_s", p.grasp_dwell_s, 0.0, L::kMaxDwell, false},
      {"grasp_force_n", p.grasp_force_n, 0.0, L::kMaxForce, true},
      {"release_s", p.release_s, 0.0, L::kMaxRelease, false},
      {"arrival_tolerance_m", p.arrival_tolerance_m, 0.0, L::kMaxArrivalTolerance, true},
      {"arrival_timeout_s", p.arrival_timeout_s, 0.0, L::kMaxArrivalTimeout, false},
      {"max_joint_speed_rad_s", p.max_joint_speed_rad_s, 0.0, L::kMaxJointSpeed, true},
      {"rom_margin_rad", p.rom_margin_rad, 0.0, L::kMaxRomMargin, false}};
  for (const Range& r : ranges) {
    const std::string field = std::string("session.") + r.name;
    if (!std::isfinite(r.value)) return {field, "must be finite, got " + fmt(r.value)};
    if (r.value < r.lo || (r.open_lo && r.value == r.lo) || r.value > r.hi)
      return {field, fmt(r.value) + " is outside " + (r.open_lo ? "(" : "[") + fmt(r.lo) + ", " +
                         fmt(r.hi) + "]"};
  }
  if (!(p.abort_s > p.watchdog_s))
    return {"session.abort_s",
            fmt(p.abort_s) + " s must exceed session.watchdog_s (" + fmt(p.watchdog_s) + " s)"};
  if (Validation v = validate(p.limits); !v) return {"session." + v.field, v.reason};
  return {};
}

/// States of a session (docs/online.md §1).
enum class SessionState : std::uint8_t {
  Idle,      ///< at home, no valid target yet
  Approach,  ///< moving to the approach pose, then in to the grasp pose, following the target
  Present,   ///< at the grasp pose, holding the object out, waiting for the grasp
  Release,   ///< the gripper opens
  Retreat,   ///< backing off to the retreat pose
  Done,      ///< handed over, at rest at the retreat pose
  Aborted,   ///< stopped (jerk-limited) and holding; the object was not handed over
};

[[nodiscard]] constexpr const char* to_string(SessionState s) noexcept {
  switch (s) {
    case SessionState::Idle:
      return "idle";
    case SessionState::Approach:
      return "approach";
    case SessionState::Present:
      return "present";
    case SessionState::Release:
      return "release";
    case SessionState::Retreat:
      return "retreat";
    case SessionState::Done:
      return "done";
    case SessionState::Aborted:
      return "aborted";
  }
  return "unknown";
}

/// Why the session holds still instead of following the target (docs/online.md §3).
enum class HoldReason : std::uint8_t {
  None,             ///< not holding
  NoSample,         ///< no posture sample for longer than watchdog_s
  RejectedSamples,  ///< samples arrive, but none was plausible for longer than watchdog_s
  StreamTimeout,    ///< no valid sample for longer than abort_s: aborted
  AbortRequested,   ///< HandoverSession::request_abort()
  InvalidStart,     ///< the first cycle's robot pose could not be planned from: aborted
};

[[nodiscard]] constexpr const char* to_string(HoldReason r) noexcept {
  switch (r) {
    case HoldReason::None:
      return "none";
    case HoldReason::NoSample:
      return "no_sample";
    case HoldReason::RejectedSamples:
      return "rejected_samples";
    case HoldReason::StreamTimeout:
      return "stream_timeout";
    case HoldReason::AbortRequested:
      return "abort_requested";
    case HoldReason::InvalidStart:
      return "invalid_start";
  }
  return "unknown";
}

/// The plausibility check's verdict on one posture sample (sample_check.hpp).
enum class SampleVerdict : std::uint8_t {
  Accepted,
  NotFinite,   ///< a joint angle or the time stamp is NaN or infinite
  NotNewer,    ///< its time stamp is not after the last accepted sample's
  JointSpeed,  ///< a joint moved faster than max_joint_speed_rad_s since the last accepted
  OutsideRom,  ///< a joint lies beyond the healthy range of motion by more than rom_margin_rad
};

[[nodiscard]] constexpr const char* to_string(SampleVerdict v) noexcept {
  switch (v) {
    case SampleVerdict::Accepted:
      return "accepted";
    case SampleVerdict::NotFinite:
      return "not_finite";
    case SampleVerdict::NotNewer:
      return "not_newer";
    case SampleVerdict::JointSpeed:
      return "joint_speed";
    case SampleVerdict::OutsideRom:
      return "outside_rom";
  }
  return "unknown";
}

/// What became of an accepted sample's target (target_solver.hpp).
enum class TargetVerdict : std::uint8_t {
  Valid,           ///< an optimal q* and a reachable target
  SampleRejected,  ///< the sample failed the plausibility check: no solve
  Infeasible,      ///< the solve found no feasible posture (Status::Infeasible)
  SolveFailed,     ///< any other non-optimal status (time or evaluations ran out, failure)
  InvalidTarget,   ///< handover_target() refused the hand pose
  Unreachable,     ///< the robot side's reachability check refused the target
};

[[nodiscard]] constexpr const char* to_string(TargetVerdict v) noexcept {
  switch (v) {
    case TargetVerdict::Valid:
      return "valid";
    case TargetVerdict::SampleRejected:
      return "sample_rejected";
    case TargetVerdict::Infeasible:
      return "infeasible";
    case TargetVerdict::SolveFailed:
      return "solve_failed";
    case TargetVerdict::InvalidTarget:
      return "invalid_target";
    case TargetVerdict::Unreachable:
      return "unreachable";
  }
  return "unknown";
}

/// One complete measured posture, as the receiver thread hands it on.
struct PostureSample {
  double arrival_s{0};                   ///< [s] session clock when its last datagram arrived
  JointVectord q{JointVectord::Zero()};  ///< q_m [rad], library convention (docs/model.md)
  /// [s] when the sensor captured it, on the sensor's clock (MVN's time stamp); NaN when
  /// unknown. The joint-speed check uses it: arrival times bunch up when the network or the
  /// receiving thread is delayed, capture times do not.
  double capture_s{std::numeric_limits<double>::quiet_NaN()};
};

/// Counts of the solver thread, cumulative since its start (carried by every TargetUpdate, so
/// that updates the control thread never sees still count).
struct SolverCounters {
  std::uint64_t samples{0};      ///< samples given to TargetSolver::update()
  std::uint64_t rejected{0};     ///< of them refused by the plausibility check
  std::uint64_t solves{0};       ///< posture solves run
  std::uint64_t infeasible{0};   ///< solves with TargetVerdict Infeasible or SolveFailed
  std::uint64_t unreachable{0};  ///< targets refused (InvalidTarget or Unreachable)
};

/// What the solver thread publishes per sample: the sample's verdict and, when it got that
/// far, the solve's posture and target. Plain data, copied through LatestValue.
struct TargetUpdate {
  std::uint64_t sequence{0};  ///< 1, 2, …: the sample's index at TargetSolver::update()
  double arrival_s{std::numeric_limits<double>::quiet_NaN()};  ///< [s] of the sample
  SampleVerdict sample{SampleVerdict::NotFinite};
  TargetVerdict verdict{TargetVerdict::SampleRejected};
  JointVectord q_m{JointVectord::Constant(std::numeric_limits<double>::quiet_NaN())};  ///< [rad]
  /// [rad] the solve's posture (the last valid one when this solve did not give one)
  JointVectord q_star{JointVectord::Constant(std::numeric_limits<double>::quiet_NaN())};
  double psi_measured{std::numeric_limits<double>::quiet_NaN()};  ///< Ψ(q_m) [rad²]
  double psi{std::numeric_limits<double>::quiet_NaN()};           ///< Ψ(q*) [rad²]
  HandoverTargetd target{};  ///< R_T_G poses for q*; meaningful when verdict is Valid
  /// [m] in R: where the object would be if it sat in the user's hand now,
  /// R_T_B · B_T_H(q_m) · H_T_obj (grasp detection); NaN unless the sample was accepted
  Vector3d R_p_obj_hand{Vector3d::Constant(std::numeric_limits<double>::quiet_NaN())};
  double solve_time_us{0};  ///< wall time of this update's solve
  SolverCounters counters{};
  [[nodiscard]] bool plausible() const noexcept { return sample == SampleVerdict::Accepted; }
  [[nodiscard]] bool valid() const noexcept { return verdict == TargetVerdict::Valid; }
};

/// The control cycle's input, built by the robot side every cycle.
struct SessionInput {
  double t_s{0};                                ///< [s] session clock at this cycle
  Isometry3d R_T_G{Isometry3d::Identity()};     ///< measured TCP pose in R
  Vector3d velocity{Vector3d::Zero()};          ///< [m/s] measured, in R
  Vector3d angular_velocity{Vector3d::Zero()};  ///< [rad/s] measured, in R
  /// [N] magnitude of the estimated external force at the TCP; NaN when unknown
  double external_force_n{std::numeric_limits<double>::quiet_NaN()};
};

/// What the gripper must do.
enum class GripperAction : std::uint8_t {
  Hold,  ///< keep the object gripped
  Open,  ///< release it
};

[[nodiscard]] constexpr const char* to_string(GripperAction g) noexcept {
  return g == GripperAction::Hold ? "hold" : "open";
}

// Event bits of one cycle (SessionOutput::events), for the log (docs/online.md §3).

/// SessionOutput::state differs from the last cycle's
inline constexpr std::uint32_t kEventStateChanged = 1u << 0;
/// a new target beyond the hysteresis replaced the old
inline constexpr std::uint32_t kEventTargetChanged = 1u << 1;
/// the trajectory was replanned (or first planned)
inline constexpr std::uint32_t kEventReplanned = 1u << 2;
/// a replan failed: the old trajectory continues
inline constexpr std::uint32_t kEventReplanFailed = 1u << 3;
/// a plausible sample gave no valid target: kept the last
inline constexpr std::uint32_t kEventTargetKept = 1u << 4;
/// a consumed update's sample was implausible
inline constexpr std::uint32_t kEventSampleRejected = 1u << 5;
/// the stream stopped: braking
inline constexpr std::uint32_t kEventWatchdogTripped = 1u << 6;
/// valid samples are back
inline constexpr std::uint32_t kEventWatchdogCleared = 1u << 7;
/// updates were published but overwritten before this cycle
inline constexpr std::uint32_t kEventUpdatesSkipped = 1u << 8;
/// dwell or force: release starts
inline constexpr std::uint32_t kEventGraspDetected = 1u << 9;
/// present began although the measured TCP was not within arrival_tolerance_m
inline constexpr std::uint32_t kEventArrivalTimeout = 1u << 10;

/// Counts of the control thread, cumulative; `solver` is the newest update's.
struct SessionCounters {
  SolverCounters solver{};
  std::uint64_t cycles{0};            ///< step() calls
  std::uint64_t updates{0};           ///< updates consumed by step()
  std::uint64_t updates_skipped{0};   ///< published but overwritten before a step() saw them
  std::uint64_t targets_accepted{0};  ///< valid targets that replaced the current one
  std::uint64_t targets_within_hysteresis{0};  ///< valid targets too close to the current one
  std::uint64_t targets_kept{0};               ///< plausible samples without a valid target
  std::uint64_t replans{0};                    ///< plans and replans that succeeded
  std::uint64_t replan_failures{0};            ///< replans refused by the planner
  std::uint64_t stream_gaps{0};                ///< watchdog trips
  std::uint64_t arrival_timeouts{0};           ///< kEventArrivalTimeout cycles
  std::uint64_t overruns{0};                   ///< HandoverSession::count_overrun() calls
  double max_gap_s{0};  ///< [s] longest time between consecutive valid samples (or to now)
};

/// Fixed-size histogram of latencies: kBins bins of kBinS, the last one open-ended.
/// Real-time: add() yes.
class LatencyHistogram {
 public:
  static constexpr int kBins = 2000;
  static constexpr double kBinS = 5e-6;  ///< [s] 5 µs: 10 ms before the open-ended bin

  void add(double latency_s) noexcept {
    if (!(latency_s >= 0.0)) latency_s = 0.0;  // clock skew between threads; NaN
    const double b = latency_s / kBinS;
    const int k = b >= double(kBins - 1) ? kBins - 1 : static_cast<int>(b);
    ++bins_[static_cast<std::size_t>(k)];
    ++count_;
    if (latency_s > max_s_) max_s_ = latency_s;
  }
  [[nodiscard]] std::uint64_t count() const noexcept { return count_; }
  [[nodiscard]] double max_s() const noexcept { return max_s_; }  ///< [s] exact
  /// [s] upper edge of the bin holding the p-quantile (p in [0, 1]); the open-ended bin
  /// reports max_s(). NaN when empty.
  [[nodiscard]] double quantile(double p) const noexcept {
    if (count_ == 0) return std::numeric_limits<double>::quiet_NaN();
    p = p < 0.0 ? 0.0 : (p > 1.0 ? 1.0 : p);
    const auto rank = static_cast<std::uint64_t>(std::ceil(p * double(count_)));
    std::uint64_t seen = 0;
    for (int k = 0; k < kBins; ++k) {
      seen += bins_[static_cast<std::size_t>(k)];
      if (seen >= rank && seen > 0)
        return k == kBins - 1 ? max_s_ : std::min(double(k + 1) * kBinS, max_s_);
    }
    return max_s_;
  }

 private:
  std::array<std::uint32_t, kBins> bins_{};
  std::uint64_t count_{0};
  double max_s_{0};
};

/// The control cycle's output.
struct SessionOutput {
  /// The commanded pose (R_T_G), twist and acceleration for this cycle.
  TrajectorySample<double> command{};
  GripperAction gripper{GripperAction::Hold};
  SessionState state{SessionState::Idle};
  HoldReason hold{HoldReason::None};  ///< why the session holds (None while following)
  std::uint32_t events{0};            ///< kEvent* bits of this cycle
  bool has_target{false};             ///< `target` holds a valid target
  HandoverTargetd target{};           ///< the target in use (R_T_G poses)
  JointVectord q_m{JointVectord::Constant(std::numeric_limits<double>::quiet_NaN())};
  JointVectord q_star{JointVectord::Constant(std::numeric_limits<double>::quiet_NaN())};
  double psi_measured{std::numeric_limits<double>::quiet_NaN()};  ///< Ψ(q_m) [rad²]
  double psi{std::numeric_limits<double>::quiet_NaN()};           ///< Ψ(q*) [rad²]
  /// [s] arrival → this cycle, of the update consumed this cycle; NaN when none was
  double latency_s{std::numeric_limits<double>::quiet_NaN()};
  /// The update consumed this cycle (valid when `latency_s` is not NaN)
  TargetVerdict verdict{TargetVerdict::SampleRejected};
  SampleVerdict sample{SampleVerdict::NotFinite};
  /// [m] distance of the user's hand's object point to the held object; NaN when unknown
  double grasp_distance_m{std::numeric_limits<double>::quiet_NaN()};
  SessionCounters counters{};
};

}  // namespace ergohand
