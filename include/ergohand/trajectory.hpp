// SPDX-License-Identifier: BSD-3-Clause
/// @file
/// Jerk-limited Cartesian pose trajectories for the robot's handover motion (docs/trajectory.md):
/// from the robot's current state (pose, twist, acceleration) to a target pose, optionally
/// through via poses, within the Panda's Cartesian limits; online replanning from a sampled
/// state; allocation-free sampling at 1 kHz. All quantities are in the robot base frame R
/// (docs/model.md §1). The value types are in trajectory_types.hpp.
#pragma once

#include <ergohand/detail/assert.hpp>
#include <ergohand/detail/pose_piece.hpp>
#include <ergohand/trajectory_types.hpp>
#include <ergohand/types.hpp>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace ergohand {

/// A pose trajectory: segments that each end at rest at a via pose or at the target. Within a
/// segment, position and the rotation vector φ of R(t)·R_startᵀ each run a three-axis
/// jerk-limited motion (detail/axis_group.hpp); R(t) = exp([φ(t)]×)·R_start. Position and
/// orientation arrive together (the group that starts at rest is time-stretched). C² with
/// piecewise-constant jerk (φ's jerk; ω̈ is continuous wherever φ⃛ is).
///
/// Time t runs from 0 (the start state) to duration(); sample() clamps t outside [0, T]: before
/// 0 it returns the start, after T the target at rest. The sample at T is the target exactly.
template <typename Scalar>
class PoseTrajectory {
 public:
  static constexpr int kMaxViaPoses = 4;
  /// Relative excess over a limit tolerated in the angular check (rounding of sampled states).
  static constexpr double kCheckTol = detail::PosePlanner<Scalar>::kCheckTol;
  /// Pieces a motion to one goal may be re-planned into (see plan()).
  static constexpr int kPiecesPerGoal = 6;
  /// Bound on |position| of the start, the target and every via pose [m] (docs/trajectory.md
  /// §6): a position beyond it is InvalidInput.
  static constexpr double kMaxPosition = 1e3;
  using Limits = CartesianLimits<Scalar>;
  using Pose = CartesianPose<Scalar>;
  using State = CartesianState<Scalar>;
  using Sample = TrajectorySample<Scalar>;

  /// Empty trajectory: at rest at the identity pose, duration 0.
  PoseTrajectory() = default;

  /// Plans from `start` to `target` through up to kMaxViaPoses via poses (reached at rest) and
  /// writes the trajectory to `out`. Run-time outcomes are returned, never thrown: InvalidInput
  /// when a `start.*`, `target.*` or `via[i].*` value is not finite, a position lies beyond
  /// kMaxPosition, or an orientation is not a unit quaternion within 1e-3 (it is normalised
  /// otherwise); StartBeyondLimits when |start.velocity| etc. exceeds its limit;
  /// StartUnstoppable when the start acceleration cannot be brought to zero by the jerk limit
  /// before the velocity limit (Σ_i w_i² > 1, docs/trajectory.md Eq. 6). On a non-Ok status
  /// `out` is unchanged.
  /// @throws Error for setup-time misuse only: invalid `limits` (validate(limits), field
  ///         `limits.<name>`) or more than kMaxViaPoses via poses (field `via`).
  /// Real-time: no allocation on the Ok path (tests/test_no_alloc_motion.cpp), bounded work;
  /// not noexcept (a failure builds its message).
  [[nodiscard]] static PlanResult plan(PoseTrajectory& out, const State& start, const Pose& target,
                                       const Limits& limits = Limits{},
                                       const std::vector<Pose>& via = {}) {
    return plan_impl(out, start, target, limits, via, Hints{}, PlanDiagnostics::Message);
  }
  /// plan() without via poses; with PlanDiagnostics::StatusOnly a failure sets only the status,
  /// so that no path allocates (tests/test_no_alloc_motion.cpp).
  [[nodiscard]] static PlanResult plan(PoseTrajectory& out, const State& start, const Pose& target,
                                       const Limits& limits, PlanDiagnostics diagnostics) {
    return plan_impl(out, start, target, limits, std::vector<Pose>{}, Hints{}, diagnostics);
  }

  /// A new plan from this trajectory's state at time t (clamped to [0, duration()]; position,
  /// velocity and acceleration continue exactly; the new trajectory's time 0 is that instant),
  /// same limits, written to `out` (which may be *this). Outcomes as for plan().
  [[nodiscard]] PlanResult replan(PoseTrajectory& out, Scalar t, const Pose& target,
                                  const std::vector<Pose>& via = {}) const {
    return replan(out, t, target, Limits(limits_), via);
  }
  /// replan() under other limits (e.g. comfort() when a person comes close). The state at t
  /// must be within them: StartBeyondLimits (or StartUnstoppable) otherwise.
  [[nodiscard]] PlanResult replan(PoseTrajectory& out, Scalar t, const Pose& target,
                                  const Limits& limits, const std::vector<Pose>& via = {}) const {
    return replan_impl(out, t, target, limits, via, PlanDiagnostics::Message);
  }
  /// replan() without via poses; with PlanDiagnostics::StatusOnly a failure sets only the
  /// status, so that no path allocates (tests/test_no_alloc_motion.cpp).
  [[nodiscard]] PlanResult replan(PoseTrajectory& out, Scalar t, const Pose& target,
                                  const Limits& limits, PlanDiagnostics diagnostics) const {
    return replan_impl(out, t, target, limits, std::vector<Pose>{}, diagnostics);
  }

  /// Setup-time convenience: plan() that returns the trajectory.
  /// @throws Error carrying PlanResult::error on any non-Ok status, and as plan().
  [[nodiscard]] static PoseTrajectory plan(const State& start, const Pose& target,
                                           const Limits& limits = Limits{},
                                           const std::vector<Pose>& via = {}) {
    PoseTrajectory out;
    throw_unless(plan(out, start, target, limits, via));
    return out;
  }
  /// Setup-time convenience: replan() that returns the trajectory.
  /// @throws Error carrying PlanResult::error on any non-Ok status.
  [[nodiscard]] PoseTrajectory replan(Scalar t, const Pose& target,
                                      const std::vector<Pose>& via = {}) const {
    PoseTrajectory out;
    throw_unless(replan(out, t, target, via));
    return out;
  }

  [[nodiscard]] Scalar duration() const noexcept { return duration_; }
  [[nodiscard]] const Limits& limits() const noexcept { return limits_; }
  [[nodiscard]] int num_segments() const noexcept { return num_segments_; }
  /// Time at which segment i (0 ≤ i < num_segments()) ends. A segment ends at rest at a via
  /// pose or the target, or, when the start's motion is re-planned part way (see plan()), in
  /// motion.
  [[nodiscard]] Scalar segment_end(int i) const noexcept {
    ERGOHAND_ASSERT(i >= 0 && i < num_segments_, "segment index out of range");
    const Piece& s = segments_[static_cast<std::size_t>(std::clamp(i, 0, num_segments_ - 1))];
    return s.t0 + s.duration;
  }
  /// Largest ratio of |ω|, |ω̇| or |ω̈| to its limit found when the first segment was checked at
  /// 0.5 ms steps (only a start with angular motion is checked; ≤ 1 means within the limits).
  [[nodiscard]] Scalar checked_angular_ratio() const noexcept { return angular_ratio_; }

  /// Pose, twist, acceleration and jerk at time t, clamped to [0, duration()] (NaN: 0).
  /// Real-time: yes (noexcept, no allocation).
  void sample(Scalar t, Sample& out) const noexcept {
    if (!(t >= Scalar(0))) t = Scalar(0);  // also NaN
    const Piece& seg = segment_at(t);
    out = Impl::sample_segment(seg, std::min(t, duration_) - seg.t0);
  }
  [[nodiscard]] Sample sample(Scalar t) const noexcept {
    Sample s;
    sample(t, s);
    return s;
  }

  /// The state at time t, for replanning or for libfranka's first command. Real-time: yes.
  [[nodiscard]] State state(Scalar t) const noexcept {
    const Sample s = sample(t);
    return {s.position,     s.orientation,      s.velocity,
            s.acceleration, s.angular_velocity, s.angular_acceleration};
  }

 private:
  using Impl = detail::PosePlanner<Scalar>;
  using Hints = typename Impl::Hints;
  using Piece = typename Impl::Piece;
  static void throw_unless(const PlanResult& r) {
    if (!r.ok()) throw Error(r.error.field, r.error.reason);
  }
  PlanResult replan_impl(PoseTrajectory& out, Scalar t, const Pose& target, const Limits& limits,
                         const std::vector<Pose>& via, PlanDiagnostics d) const {
    if (!(t >= Scalar(0))) t = Scalar(0);
    t = std::min(t, duration_);
    const Piece& seg = segment_at(t);
    const State s = state(t);
    const Limits copy = limits;  // out may be *this, and limits its limits()
    return plan_impl(out, s, target, copy, via, Impl::hints_at(seg, t - seg.t0), d);
  }
  /// Name of goal i of n: "target" for the last, else "via[i]"; "start" for i < 0. Built only
  /// for a message.
  static std::string goal_name(int i, int n) {
    if (i < 0) return "start";
    return i == n - 1 ? std::string("target") : "via[" + std::to_string(i) + "]";
  }

  static PlanResult plan_impl(PoseTrajectory& out, const State& start, const Pose& target,
                              const Limits& limits, const std::vector<Pose>& via, Hints hints,
                              PlanDiagnostics d) {
    validate(limits).throw_if_invalid();
    if (via.size() > static_cast<std::size_t>(kMaxViaPoses))
      throw Error("via", "at most " + std::to_string(kMaxViaPoses) + " via poses, got " +
                             std::to_string(via.size()));
    const int n = static_cast<int>(via.size()) + 1;
    State s = start;
    if (PlanResult r = check_state(s, limits, n, d); !r) return r;
    std::array<Pose, kMaxViaPoses + 1> goals;
    for (int i = 0; i < n; ++i) {
      Pose g = i == n - 1 ? target : via[static_cast<std::size_t>(i)];
      if (PlanResult r = check_position(g.position, i, n, d); !r) return r;
      if (PlanResult r = checked_unit(g.orientation, i, n, d); !r) return r;
      goals[static_cast<std::size_t>(i)] = g;
    }
    PoseTrajectory traj;
    traj.limits_ = limits;
    Scalar t0(0);
    int k = 0;
    for (int i = 0; i < n; ++i) {
      const Pose& goal = goals[static_cast<std::size_t>(i)];
      // Up to kPiecesPerGoal pieces per goal: a start admissible only in the frame it was produced
      // in runs there until it is admissible in the frame aligned with the move; a start moving
      // sideways to the target ties part of the limits to the normal axes, so once those have
      // settled the rest is planned afresh, straight at the target with the full limits
      // (docs/trajectory.md §3). Each piece starts from the exact state where the last stopped.
      for (int piece = 0; piece < kPiecesPerGoal; ++piece) {
        Piece& seg = traj.segments_[static_cast<std::size_t>(k++)];
        Scalar ratio(0);
        if (PlanResult r = Impl::plan_segment(s, goal, limits, seg, hints, ratio, d); !r) return r;
        if (i == 0 && piece == 0) traj.angular_ratio_ = ratio;
        seg.t0 = t0;
        // The last but one piece is cut only when it would not arrive, at its end, where the
        // state is at rest: the last piece then always arrives.
        const bool incomplete = seg.lin.incomplete || seg.ang.incomplete;
        const Scalar cut = piece + 2 < kPiecesPerGoal ? Impl::cut_time(seg, goal, limits)
                           : (piece + 2 == kPiecesPerGoal && incomplete) ? seg.motion
                                                                         : Scalar(0);
        if (cut > Scalar(0)) {
          seg.duration = cut;
          const Sample at = Impl::sample_segment(seg, cut);
          s = {at.position,     at.orientation,      at.velocity,
               at.acceleration, at.angular_velocity, at.angular_acceleration};
          hints = Impl::hints_at(seg, cut);
          t0 += cut;
          continue;
        }
        t0 += seg.duration;
        break;
      }
      s = State{};
      s.position = traj.segments_[static_cast<std::size_t>(k - 1)].p_end;
      s.orientation = traj.segments_[static_cast<std::size_t>(k - 1)].q_end;
      hints = {};
    }
    traj.num_segments_ = k;
    traj.duration_ = t0;
    out = traj;
    return {};
  }

  /// Checks the start state (finite, positions within kMaxPosition, unit orientation, norms
  /// within the limits) and normalises its orientation.
  static PlanResult check_state(State& s, const Limits& limits, int n, PlanDiagnostics d) {
    if (PlanResult r = check_position(s.position, -1, n, d); !r) return r;
    if (PlanResult r = checked_unit(s.orientation, -1, n, d); !r) return r;
    const std::pair<const Vector3<Scalar>*, const char*> vectors[] = {
        {&s.velocity, "velocity"},
        {&s.acceleration, "acceleration"},
        {&s.angular_velocity, "angular_velocity"},
        {&s.angular_acceleration, "angular_acceleration"}};
    for (const auto& [v, name] : vectors)
      if (!v->allFinite())
        return detail::plan_failure(PlanStatus::InvalidInput, d, [name = name] {
          return Validation{std::string("start.") + name, "must be finite"};
        });
    const std::pair<Scalar, const char*> bounds[] = {
        {limits.velocity, "velocity"},
        {limits.acceleration, "acceleration"},
        {limits.angular_velocity, "angular_velocity"},
        {limits.angular_acceleration, "angular_acceleration"}};
    for (int i = 0; i < 4; ++i) {
      const Scalar norm = vectors[i].first->norm(), limit = bounds[i].first;
      if (norm > limit * (Scalar(1) + Scalar(1e-7)))
        return detail::plan_failure(PlanStatus::StartBeyondLimits, d, [&] {
          return Validation{std::string("start.") + vectors[i].second,
                            "norm " + std::to_string(norm) + " exceeds limits." + bounds[i].second +
                                " " + std::to_string(limit)};
        });
    }
    return {};
  }

  /// A position must be finite and within kMaxPosition of R's origin: beyond it the planner's
  /// squared distances and times lose the target (docs/trajectory.md §6).
  static PlanResult check_position(const Vector3<Scalar>& p, int goal, int n, PlanDiagnostics d) {
    if (!p.allFinite())
      return detail::plan_failure(PlanStatus::InvalidInput, d, [&] {
        return Validation{goal_name(goal, n) + ".position", "must be finite"};
      });
    const Scalar norm = p.stableNorm();
    if (!(norm <= Scalar(kMaxPosition)))
      return detail::plan_failure(PlanStatus::InvalidInput, d, [&] {
        char buf[96];
        std::snprintf(buf, sizeof buf, "norm %.6g m exceeds the planner's bound of %g m",
                      static_cast<double>(norm), kMaxPosition);
        return Validation{goal_name(goal, n) + ".position", buf};
      });
    return {};
  }

  /// Requires q finite and unit within 1e-3; normalises it unless it is unit to rounding (then
  /// it is kept bit for bit: the first sample is the start).
  static PlanResult checked_unit(Eigen::Quaternion<Scalar>& q, int goal, int n, PlanDiagnostics d) {
    if (!q.coeffs().allFinite())
      return detail::plan_failure(PlanStatus::InvalidInput, d, [&] {
        return Validation{goal_name(goal, n) + ".orientation", "must be finite"};
      });
    const Scalar norm = q.norm();
    if (std::abs(norm - Scalar(1)) > Scalar(1e-3))
      return detail::plan_failure(PlanStatus::InvalidInput, d, [&] {
        return Validation{goal_name(goal, n) + ".orientation",
                          "not a unit quaternion (norm " + std::to_string(norm) + ")"};
      });
    if (std::abs(norm - Scalar(1)) > Scalar(8) * std::numeric_limits<Scalar>::epsilon())
      q.normalize();
    return {};
  }

  [[nodiscard]] const Piece& segment_at(Scalar t) const noexcept {
    if (!(t >= Scalar(0))) t = Scalar(0);  // also NaN
    int k = 0;
    while (k + 1 < num_segments_ && t >= segments_[static_cast<std::size_t>(k) + 1].t0) ++k;
    return segments_[static_cast<std::size_t>(k)];
  }

  Limits limits_{};
  std::array<Piece, std::size_t{kPiecesPerGoal} * (kMaxViaPoses + 1)> segments_{};
  int num_segments_{1};
  Scalar duration_{0};
  Scalar angular_ratio_{0};
};

using PoseTrajectoryd = PoseTrajectory<double>;

}  // namespace ergohand
