// SPDX-License-Identifier: BSD-3-Clause
/// @file
/// The pieces PoseTrajectory (trajectory.hpp) is made of: one jerk-limited motion of position
/// and of the rotation vector towards a goal, how it is planned from a state, sampled, and
/// where it is cut for a re-plan (docs/trajectory.md §2–§3). Internal: not part of the API.
#pragma once

#include <ergohand/detail/axis_group.hpp>
#include <ergohand/detail/so3_jet.hpp>
#include <ergohand/trajectory_types.hpp>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

namespace ergohand::detail {

/// Planning, sampling and cutting of one piece of a pose trajectory, in R.
template <typename Scalar>
struct PosePlanner {
  /// Relative excess over a limit tolerated in the angular check (rounding of sampled states).
  static constexpr double kCheckTol = 1e-8;
  using Limits = CartesianLimits<Scalar>;
  using Pose = CartesianPose<Scalar>;
  using State = CartesianState<Scalar>;
  using Sample = TrajectorySample<Scalar>;

  /// Where a state came from, when it was sampled from a piece: its frames, and its rotation
  /// coordinates (reference orientation, φ, φ̇, φ̈), in which the state is admissible exactly.
  struct Hints {
    bool valid{false};
    Eigen::Matrix<Scalar, 3, 3> lin{Eigen::Matrix<Scalar, 3, 3>::Identity()};
    Eigen::Matrix<Scalar, 3, 3> ang{Eigen::Matrix<Scalar, 3, 3>::Identity()};
    Eigen::Quaternion<Scalar> q_ref{Eigen::Quaternion<Scalar>::Identity()};
    Eigen::Matrix<Scalar, 3, 4> phi{Eigen::Matrix<Scalar, 3, 4>::Zero()};
  };

  struct Piece {
    Scalar t0{0};
    Scalar duration{0};  ///< time this segment is used (≤ motion when cut short for a replan)
    Scalar motion{0};    ///< time its motion takes to reach the goal at rest
    AxisGroup<Scalar> lin, ang;
    Eigen::Quaternion<Scalar> q_ref{Eigen::Quaternion<Scalar>::Identity()};
    Vector3<Scalar> p_end{Vector3<Scalar>::Zero()};
    Eigen::Quaternion<Scalar> q_end{Eigen::Quaternion<Scalar>::Identity()};
  };

  static Hints hints_at(const Piece& seg, Scalar tau) noexcept {
    Hints h;
    if (tau >= seg.motion && !seg.lin.incomplete && !seg.ang.incomplete) return h;  // at rest
    h.valid = true;
    h.lin = seg.lin.frame;
    h.ang = seg.ang.frame;
    h.q_ref = seg.q_ref;
    seg.ang.evaluate(tau, h.phi);
    return h;
  }
  /// Where a piece planned outside the aligned frame, or with normal axes to settle, is cut and
  /// re-planned; 0 for no cut.
  static Scalar cut_time(const Piece& seg, const Pose& goal, const Limits& lim) noexcept {
    const Scalar settle = std::max(seg.lin.side_duration(), seg.ang.side_duration());
    const bool incomplete = seg.lin.incomplete || seg.ang.incomplete;
    if (seg.lin.aligned && seg.ang.aligned) {
      if (incomplete) return settle > Scalar(0) ? std::min(settle, seg.motion) : seg.motion;
      return settle > Scalar(0) && settle < Scalar(0.9) * seg.duration ? settle : Scalar(0);
    }
    // First instant (5 ms steps) at which the state is admissible in the aligned frames.
    const AxisLimits<Scalar> ll{lim.velocity, lim.acceleration, lim.jerk};
    const AxisLimits<Scalar> la{lim.angular_velocity, lim.angular_acceleration, lim.angular_jerk};
    for (auto tau = Scalar(5e-3); tau < Scalar(0.9) * seg.motion; tau += Scalar(5e-3)) {
      const Sample x = sample_segment(seg, tau);
      const Vector3<Scalar> dp = goal.position - x.position;
      const Vector3<Scalar> dphi = log(relative(goal.orientation, x.orientation));
      if (scale_needed(aligned_frame(dp, x.velocity, x.acceleration), x.velocity, x.acceleration,
                       ll) <= Scalar(1) &&
          scale_needed(aligned_frame(dphi, x.angular_velocity, x.angular_acceleration),
                       x.angular_velocity, x.angular_acceleration, la) <= Scalar(1))
        return tau;
    }
    return incomplete ? seg.motion : Scalar(0);
  }

  /// Rotation from `from` to `to` in R, with the sign of `to` nearest `from`.
  static Eigen::Quaternion<Scalar> relative(const Eigen::Quaternion<Scalar>& to,
                                            const Eigen::Quaternion<Scalar>& from) noexcept {
    return nearest_sign(to, from) * from.conjugate();
  }

  /// Sample of a segment at its local time tau ≥ 0 (at rest at the goal after its motion).
  static Sample sample_segment(const Piece& seg, Scalar tau) noexcept {
    Sample out;
    if (tau >= seg.motion && !seg.lin.incomplete && !seg.ang.incomplete) {
      out.position = seg.p_end;
      out.orientation = seg.q_end;
    } else {
      Eigen::Matrix<Scalar, 3, 4> x, phi;
      seg.lin.evaluate(tau, x);
      seg.ang.evaluate(tau, phi);
      out.position = x.col(0);
      out.velocity = x.col(1);
      out.acceleration = x.col(2);
      out.jerk = x.col(3);
      rotation_derivatives(phi, seg.q_ref, out.orientation, out.angular_velocity,
                           out.angular_acceleration, out.angular_jerk);
    }
    out.pose.template topLeftCorner<3, 3>() = out.orientation.toRotationMatrix();
    out.pose.template topRightCorner<3, 1>() = out.position;
    return out;
  }

  /// Rotation vector of a unit quaternion with w ≥ 0 (angle in [0, π]).
  static Vector3<Scalar> log(const Eigen::Quaternion<Scalar>& q) noexcept {
    const Vector3<Scalar> v = q.vec();
    const Scalar s = v.norm();
    if (s == Scalar(0)) return Vector3<Scalar>::Zero();
    return (Scalar(2) * std::atan2(s, q.w()) / s) * v;
  }

  /// Largest |ω̇|/limit, |ω̈|/limit of the angular group over its motion, at 0.5 ms steps.
  static Scalar angular_ratio(const Piece& seg, const Limits& lim) noexcept {
    Scalar worst(0);
    // 0.5 ms steps, at most 4000 of them (a piece that is cut short is checked up to its cut).
    const Scalar horizon = seg.duration;
    const int steps = std::min(4000, static_cast<int>(std::ceil(horizon / Scalar(5e-4))));
    const Scalar dt = horizon / Scalar(std::max(steps, 1));
    Eigen::Matrix<Scalar, 3, 4> phi;
    Eigen::Quaternion<Scalar> q;
    Vector3<Scalar> w, a, z;
    for (int i = 0; i <= steps; ++i) {
      seg.ang.evaluate(std::min(Scalar(i) * dt, seg.duration), phi);
      rotation_derivatives(phi, seg.q_ref, q, w, a, z);
      worst = std::max({worst, w.norm() / lim.angular_velocity, a.norm() / lim.angular_acceleration,
                        z.norm() / lim.angular_jerk});
      if (worst > Scalar(1) + Scalar(kCheckTol)) return worst;  // enough to reject this plan
    }
    return worst;
  }

  /// Plans one piece from s to goal; StartUnstoppable when s cannot be planned. `ratio` is the
  /// piece's checked angular ratio (PoseTrajectory::checked_angular_ratio()).
  static PlanResult plan_segment(const State& s, const Pose& goal, const Limits& lim, Piece& seg,
                                 Hints hints, Scalar& ratio, PlanDiagnostics d) {
    using AxisLim = AxisLimits<Scalar>;
    Scalar need(0);
    if (!plan_group<Scalar>(s.position, goal.position - s.position, s.velocity, s.acceleration,
                            AxisLim{lim.velocity, lim.acceleration, lim.jerk},
                            hints.valid ? &hints.lin : nullptr, seg.lin, need))
      return plan_failure(PlanStatus::StartUnstoppable, d, [need] {
        return Validation{"start.acceleration",
                          "cannot be brought to zero within limits.jerk before the speed exceeds "
                          "limits.velocity (needs " +
                              std::to_string(std::sqrt(need)) + " times the limits)"};
      });
    seg.q_ref = s.orientation;
    seg.p_end = goal.position;
    // The target's sign nearest the start: the shorter rotation, and sign-continuous samples.
    seg.q_end = nearest_sign(goal.orientation, s.orientation);
    const Vector3<Scalar> phi_end = log(seg.q_end * s.orientation.conjugate());
    // φ̇(0) = ω and φ̈(0) = ω̇ because the exponential's Jacobian is I at φ = 0. Away from
    // φ = 0 with φ ∦ φ̇, ω̇ gains a term ∝ |φ||φ̇|²: a start with angular motion is checked, and
    // the angular acceleration and jerk limits shrunk until it fits (docs/trajectory.md §3).
    const bool spinning =
        !s.angular_velocity.isZero(Scalar(0)) || !s.angular_acceleration.isZero(Scalar(0));
    // 1 % of the angular acceleration and jerk limits is held back for that coupling; a start
    // that already uses more is planned with the full limits.
    constexpr std::array<double, 10> kShrink{0.99, 1.0, 0.97, 0.93, 0.88, 0.8, 0.7, 0.6, 0.5, 0.4};
    Scalar best_ratio(-1);
    AxisGroup<Scalar> best;
    Eigen::Quaternion<Scalar> best_ref = s.orientation;
    for (const double k : kShrink) {
      const AxisLim al{lim.angular_velocity, Scalar(k) * lim.angular_acceleration,
                       Scalar(k) * lim.angular_jerk};
      // Rotation coordinates reset at the current orientation (φ = 0) in the frame aligned with
      // the move; else those the state was produced in (exactly admissible there); else reset,
      // in a frame aligned with ω or ω̇.
      seg.q_ref = s.orientation;
      bool ok =
          plan_group<Scalar>(Vector3<Scalar>::Zero(), phi_end, s.angular_velocity,
                             s.angular_acceleration, al, nullptr, seg.ang, need, kAlignedFrame);
      if (!ok && hints.valid) {
        Scalar unused(0);
        const Vector3<Scalar> phi0 = hints.phi.col(0);
        const Vector3<Scalar> goal_phi = log(relative(goal.orientation, hints.q_ref));
        ok = plan_group<Scalar>(phi0, goal_phi - phi0, hints.phi.col(1), hints.phi.col(2), al,
                                &hints.ang, seg.ang, unused, kHintFrame);
        if (ok) seg.q_ref = hints.q_ref;
      }
      if (!ok)
        ok = plan_group<Scalar>(Vector3<Scalar>::Zero(), phi_end, s.angular_velocity,
                                s.angular_acceleration, al, nullptr, seg.ang, need, kStateFrames);
      if (!ok) {
        if (k == 1.0 && best_ratio < Scalar(0))
          return plan_failure(PlanStatus::StartUnstoppable, d, [need] {
            return Validation{"start.angular_acceleration",
                              "cannot be brought to zero within limits.angular_jerk before the "
                              "angular speed exceeds limits.angular_velocity (needs " +
                                  std::to_string(std::sqrt(need)) + " times the limits)"};
          });
        continue;
      }
      if (!spinning) {
        best = seg.ang;
        best_ratio = Scalar(0);
        break;
      }
      seg.motion = seg.duration = seg.ang.duration;
      const Scalar r = angular_ratio(seg, lim);
      if (best_ratio < Scalar(0) || r < best_ratio) {
        best = seg.ang;
        best_ref = seg.q_ref;
        best_ratio = r;
      }
      if (r <= Scalar(1) + Scalar(kCheckTol)) break;
    }
    seg.ang = best;
    seg.q_ref = best_ref;
    // The sign of the target the rotation coordinates arrive at: samples stay sign-continuous.
    seg.q_end = nearest_sign(goal.orientation, seg.q_ref);
    ratio = best_ratio;
    seg.motion = seg.duration = std::max(seg.lin.duration, seg.ang.duration);
    for (AxisGroup<Scalar>* g : {&seg.lin, &seg.ang})
      g->stretch =
          (g->at_rest_start && g->duration > Scalar(0)) ? g->duration / seg.duration : Scalar(1);
    return {};
  }
};

}  // namespace ergohand::detail
