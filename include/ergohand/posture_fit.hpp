// SPDX-License-Identifier: BSD-3-Clause
/// @file
/// Fits the 8-DoF model to a measured posture: the elbow, the wrist and a hand point taken
/// relative to the shoulder, and the shoulder relative to L5/S1, all in B. For any motion-capture
/// system; the Xsens adapter (examples/xsens) feeds it MVN data (docs/xsens.md).
///
/// Two damped Gauss–Newton (Levenberg–Marquardt) solves on the chain, both warm-started,
/// bounded by projection and regularised towards prior joint angles:
///   1. trunk:  q1 minimises ‖p_S(q) − m_S‖² + w₁²(q1 − q̄1)²,
///   2. arm:    q2…q8 (q1 fixed) minimise Σ_k ‖(p_k(q) − p_S(q)) − m_k‖² + Σ_i w_i²(q_i − q̄_i)²,
/// with k ∈ {elbow, wrist, hand point}, p_S the shoulder and q̄ the prior. A rigid one-joint trunk
/// cannot follow every spine and shoulder-girdle motion, so the arm is fitted relative to the
/// shoulder and the trunk's miss is reported separately.
#pragma once

#include <ergohand/arm_model.hpp>
#include <ergohand/range_of_motion.hpp>
#include <ergohand/types.hpp>

#include <Eigen/Cholesky>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <utility>

namespace ergohand {

/// A measured posture, in B [m].
template <typename Scalar>
struct PostureMeasurement {
  Vector3<Scalar> elbow_from_shoulder{Vector3<Scalar>::Zero()};
  Vector3<Scalar> wrist_from_shoulder{Vector3<Scalar>::Zero()};
  /// The point `hand_point_distance` distal of the wrist along the hand's long axis.
  Vector3<Scalar> hand_point_from_shoulder{Vector3<Scalar>::Zero()};
  Vector3<Scalar> shoulder_from_l5{Vector3<Scalar>::Zero()};
};

/// Settings of fit_posture().
template <typename Scalar>
struct PostureFitOptions {
  /// Joint bounds; every iterate is projected into them. Default: (−π, π) for every joint.
  RangeOfMotion<Scalar> bounds{};
  /// Regularisation weights w_i [m/rad]: a deviation of 1 rad from the prior costs as much as a
  /// point missing by w_i metres. With the default 1 mm/rad, 3° away from the prior costs as
  /// much as a 0.05 mm miss, so determined joints follow the points and undetermined ones
  /// (e.g. the humeral and forearm rotations of a straight arm) stay at the prior.
  JointVector<Scalar> prior_weight{JointVector<Scalar>::Constant(Scalar(1e-3))};
  /// Distance of the hand point from the wrist along the hand's long axis (−z of the hand
  /// frame) [m].
  Scalar hand_point_distance{Scalar(0.08)};
  int max_iterations{30};                ///< per stage (trunk, arm), accepted or rejected
  Scalar initial_damping{Scalar(1e-4)};  ///< λ₀, relative to the diagonal of JᵀJ + W²
  Scalar step_tolerance{Scalar(1e-10)};  ///< stop when ‖Δq‖ [rad] falls below it
  /// Largest step ‖Δq‖ [rad] per iteration: keeps a poor start from jumping to another branch
  /// of the inverse kinematics.
  Scalar max_step{Scalar(0.25)};
};

using PostureFitOptionsd = PostureFitOptions<double>;

enum class PostureFitStatus {
  Converged,      ///< the step fell below step_tolerance in both stages
  MaxIterations,  ///< the iteration budget ran out; q is the best iterate
  InvalidInput,   ///< a measurement, prior, start or option was not finite or out of range
};

[[nodiscard]] constexpr const char* to_string(PostureFitStatus s) noexcept {
  switch (s) {
    case PostureFitStatus::Converged:
      return "converged";
    case PostureFitStatus::MaxIterations:
      return "max_iterations";
    case PostureFitStatus::InvalidInput:
      return "invalid_input";
  }
  return "unknown";
}

/// Result of fit_posture().
template <typename Scalar>
struct PostureFit {
  JointVector<Scalar> q{JointVector<Scalar>::Zero()};  ///< fitted angles [rad], within bounds
  /// Largest distance between a measured and a modelled arm point (elbow, wrist, hand point),
  /// both relative to the shoulder [m].
  Scalar arm_residual{0};
  /// Distance between the measured and the modelled shoulder, both relative to L5/S1 [m].
  Scalar trunk_residual{0};
  Scalar cost{0};     ///< final value of both stages' objectives together [m²]
  int iterations{0};  ///< both stages together
  PostureFitStatus status{PostureFitStatus::InvalidInput};
  /// Empty unless status is InvalidInput: the offending input (`measured.elbow_from_shoulder`,
  /// `prior[4]`, `warm_start[0]`, `posture_fit.max_step`, ...) and why.
  Validation error;
};

/// Checks the options (finite ordered bounds, finite non-negative weights and distance,
/// non-negative iteration count, positive damping).
template <typename Scalar>
[[nodiscard]] Validation validate(const PostureFitOptions<Scalar>& o) {
  if (Validation v = validate(o.bounds, "posture_fit.bounds"); !v) return v;
  for (int i = 0; i < kNumJoints; ++i) {
    using std::isfinite;
    if (!isfinite(o.prior_weight(i)) || o.prior_weight(i) < Scalar(0)) {
      std::ostringstream os;
      os << "joint " << i + 1 << " (" << joint_name(i) << "): " << o.prior_weight(i)
         << " m/rad must be finite and non-negative";
      return {"posture_fit.prior_weight[" + std::to_string(i) + "]", os.str()};
    }
  }
  using std::isfinite;
  if (!isfinite(o.hand_point_distance) || o.hand_point_distance < Scalar(0))
    return {"posture_fit.hand_point_distance", "must be finite and non-negative"};
  if (o.max_iterations < 0) return {"posture_fit.max_iterations", "must be non-negative"};
  if (!isfinite(o.initial_damping) || !(o.initial_damping > Scalar(0)))
    return {"posture_fit.initial_damping", "must be finite and positive"};
  if (!isfinite(o.step_tolerance) || o.step_tolerance < Scalar(0))
    return {"posture_fit.step_tolerance", "must be finite and non-negative"};
  if (!isfinite(o.max_step) || !(o.max_step > Scalar(0)))
    return {"posture_fit.max_step", "must be finite and positive"};
  return {};
}

namespace detail {

/// Modelled points of the fit at the frames of one posture: shoulder − L5, then elbow, wrist and
/// hand point − shoulder, stacked (12).
template <typename Scalar>
using PostureResidual = Eigen::Matrix<Scalar, 12, 1>;
template <typename Scalar>
using PostureJacobian = Eigen::Matrix<Scalar, 12, kNumJoints>;

/// Residuals (modelled − measured) of both stages and their Jacobian ∂r/∂q, built from the
/// library's point Jacobians. Rows 0–2 trunk, 3–11 arm. Real-time: yes.
template <typename Scalar>
void posture_residuals(const ArmFrames<Scalar>& f, const PostureMeasurement<Scalar>& m,
                       Scalar hand_point_distance, PostureResidual<Scalar>& r,
                       PostureJacobian<Scalar>* J) noexcept {
  const Vector3<Scalar>& shoulder = landmark(f, Landmark::Shoulder);
  const Vector3<Scalar>& elbow = landmark(f, Landmark::Elbow);
  const Vector3<Scalar>& wrist = landmark(f, Landmark::Wrist);
  const Vector3<Scalar> hand =
      segment_point(f, Segment::Hand, Vector3<Scalar>(Scalar(0), Scalar(0), -hand_point_distance));
  r.template segment<3>(0) = shoulder - landmark(f, Landmark::L5S1) - m.shoulder_from_l5;
  r.template segment<3>(3) = elbow - shoulder - m.elbow_from_shoulder;
  r.template segment<3>(6) = wrist - shoulder - m.wrist_from_shoulder;
  r.template segment<3>(9) = hand - shoulder - m.hand_point_from_shoulder;
  if (!J) return;
  // The shoulder centre moves with q1 only (joints 2 and 3 turn about axes through it).
  PointJacobian<Scalar> Js, Jp;
  point_jacobian(f, Segment::Trunk, shoulder, Js);
  J->template block<3, kNumJoints>(0, 0) = Js;
  point_jacobian(f, Segment::UpperArm, elbow, Jp);
  J->template block<3, kNumJoints>(3, 0) = Jp - Js;
  point_jacobian(f, Segment::Forearm, wrist, Jp);
  J->template block<3, kNumJoints>(6, 0) = Jp - Js;
  point_jacobian(f, Segment::Hand, hand, Jp);
  J->template block<3, kNumJoints>(9, 0) = Jp - Js;
}

/// Checks every input of fit_posture() and names the first bad one; validate(options) first.
/// Strings are built on the error path only. Real-time: yes when the inputs are valid.
template <typename Scalar>
[[nodiscard]] Validation check_posture_fit_inputs(const PostureMeasurement<Scalar>& m,
                                                  const JointVector<Scalar>& prior,
                                                  const JointVector<Scalar>& warm_start,
                                                  const PostureFitOptions<Scalar>& o) {
  if (Validation v = validate(o); !v) return v;
  const std::pair<const Vector3<Scalar>*, const char*> points[] = {
      {&m.elbow_from_shoulder, "measured.elbow_from_shoulder"},
      {&m.wrist_from_shoulder, "measured.wrist_from_shoulder"},
      {&m.hand_point_from_shoulder, "measured.hand_point_from_shoulder"},
      {&m.shoulder_from_l5, "measured.shoulder_from_l5"}};
  for (const auto& [p, name] : points)
    if (!all_finite(*p)) return {name, "must be finite"};
  const std::pair<const JointVector<Scalar>*, const char*> angles[] = {{&prior, "prior"},
                                                                       {&warm_start, "warm_start"}};
  for (const auto& [v, name] : angles)
    for (int i = 0; i < kNumJoints; ++i) {
      using std::isfinite;
      if (!isfinite((*v)(i)))
        return {std::string(name) + "[" + std::to_string(i) + "]",
                "joint " + std::to_string(i + 1) + " (" + joint_name(i) + "): must be finite"};
    }
  return {};
}

/// One stage: joints [First, Last) free, the others fixed; residual rows [Row, Row + Rows).
/// Returns the stage's final cost and adds its iterations to `iterations`.
template <int Row, int Rows, int First, int Last, typename Scalar>
Scalar posture_stage(const ArmModel<Scalar>& model, const PostureMeasurement<Scalar>& m,
                     const JointVector<Scalar>& prior, const PostureFitOptions<Scalar>& o,
                     JointVector<Scalar>& q, int& iterations, bool& converged) noexcept {
  ArmFrames<Scalar> frames;
  PostureResidual<Scalar> r;
  PostureJacobian<Scalar> J;
  const JointVector<Scalar> w2 = o.prior_weight.cwiseAbs2();
  const auto cost_of = [&](const JointVector<Scalar>& x, bool with_jacobian) {
    forward_kinematics(model, x, frames);
    posture_residuals(frames, m, o.hand_point_distance, r, with_jacobian ? &J : nullptr);
    Scalar c = r.template segment<Rows>(Row).squaredNorm();
    for (int i = First; i < Last; ++i) c += w2(i) * (x(i) - prior(i)) * (x(i) - prior(i));
    return c;
  };
  Scalar cost = cost_of(q, true);
  Scalar lambda = o.initial_damping;
  converged = false;
  for (int it = 0; it < o.max_iterations; ++it) {
    ++iterations;
    // Normal equations on the free joints; fixed joints get an identity row (zero step).
    Eigen::Matrix<Scalar, kNumJoints, kNumJoints> H =
        Eigen::Matrix<Scalar, kNumJoints, kNumJoints>::Identity();
    JointVector<Scalar> g = JointVector<Scalar>::Zero();
    const Eigen::Matrix<Scalar, Rows, kNumJoints> Jf = J.template block<Rows, kNumJoints>(Row, 0);
    const Eigen::Matrix<Scalar, Rows, 1> rf = r.template segment<Rows>(Row);
    for (int i = First; i < Last; ++i) {
      g(i) = Jf.col(i).dot(rf) + w2(i) * (q(i) - prior(i));
      for (int j = First; j < Last; ++j) H(i, j) = Jf.col(i).dot(Jf.col(j));
      H(i, i) += w2(i);
    }
    for (int i = First; i < Last; ++i) H(i, i) += lambda * (H(i, i) + Scalar(1e-12));
    JointVector<Scalar> step = -H.ldlt().solve(g);
    const Scalar step_norm = step.norm();
    if (step_norm > o.max_step) step *= o.max_step / step_norm;
    JointVector<Scalar> trial = (q + step).cwiseMax(o.bounds.lower).cwiseMin(o.bounds.upper);
    for (int i = 0; i < kNumJoints; ++i)
      if (i < First || i >= Last) trial(i) = q(i);
    const Scalar moved = (trial - q).norm();
    if (!(moved > o.step_tolerance)) {
      converged = true;
      break;
    }
    const Scalar trial_cost = cost_of(trial, true);
    if (trial_cost < cost) {
      q = trial;
      cost = trial_cost;
      lambda = std::max(lambda / Scalar(3), Scalar(1e-12));
    } else {
      cost_of(q, true);  // restore r and J at the current iterate
      lambda *= Scalar(4);
      if (lambda > Scalar(1e12)) {  // no descent left at this precision
        converged = true;
        break;
      }
    }
  }
  return cost;
}

}  // namespace detail

/// Fits q to a measured posture (see the file comment for the two objectives).
/// @param model the person's arm model (side and carrying angle included)
/// @param measured points in B [m]
/// @param prior joint angles q̄ [rad] the fit is regularised towards (e.g. MVN's own angles)
/// @param warm_start first iterate [rad] (e.g. the previous frame's fit), projected into bounds
/// @return the fit; status InvalidInput with `error` naming the first bad input (the options
///         as validate(options), then `measured.*`, `prior[i]`, `warm_start[i]` not finite),
///         and q = prior projected into the bounds when those are usable
/// Real-time: yes (no exceptions, fixed iteration budget; allocates only for an error message).
template <typename Scalar>
[[nodiscard]] PostureFit<Scalar> fit_posture(
    const ArmModel<Scalar>& model, const PostureMeasurement<Scalar>& measured,
    const detail::NonDeduced_t<JointVector<Scalar>>& prior,
    const detail::NonDeduced_t<JointVector<Scalar>>& warm_start,
    const PostureFitOptions<Scalar>& options) noexcept {
  PostureFit<Scalar> out;
  if (Validation v = detail::check_posture_fit_inputs(measured, prior, warm_start, options); !v) {
    out.status = PostureFitStatus::InvalidInput;
    out.error = std::move(v);
    if (all_finite(prior) && all_finite(options.bounds.lower) && all_finite(options.bounds.upper))
      out.q = prior.cwiseMax(options.bounds.lower).cwiseMin(options.bounds.upper);
    return out;
  }
  JointVector<Scalar> q = warm_start.cwiseMax(options.bounds.lower).cwiseMin(options.bounds.upper);
  bool trunk_done = false, arm_done = false;
  out.cost = detail::posture_stage<0, 3, 0, 1>(model, measured, prior, options, q, out.iterations,
                                               trunk_done);
  out.cost += detail::posture_stage<3, 9, 1, kNumJoints>(model, measured, prior, options, q,
                                                         out.iterations, arm_done);
  ArmFrames<Scalar> frames;
  forward_kinematics(model, q, frames);
  detail::PostureResidual<Scalar> r;
  detail::posture_residuals(frames, measured, options.hand_point_distance, r,
                            static_cast<detail::PostureJacobian<Scalar>*>(nullptr));
  out.q = q;
  out.trunk_residual = r.template segment<3>(0).norm();
  using std::max;
  out.arm_residual = max(max(r.template segment<3>(3).norm(), r.template segment<3>(6).norm()),
                         r.template segment<3>(9).norm());
  out.status =
      trunk_done && arm_done ? PostureFitStatus::Converged : PostureFitStatus::MaxIterations;
  return out;
}

/// The measured points a posture `q` of `model` would produce (for tests, synthetic data and
/// reporting the modelled points of a fit). Real-time: yes.
template <typename Scalar>
[[nodiscard]] PostureMeasurement<Scalar> posture_points(
    const ArmModel<Scalar>& model, const JointVector<Scalar>& q,
    Scalar hand_point_distance = Scalar(0.08)) noexcept {
  ArmFrames<Scalar> f;
  forward_kinematics(model, q, f);
  PostureMeasurement<Scalar> m;
  const Vector3<Scalar>& s = landmark(f, Landmark::Shoulder);
  m.shoulder_from_l5 = s - landmark(f, Landmark::L5S1);
  m.elbow_from_shoulder = landmark(f, Landmark::Elbow) - s;
  m.wrist_from_shoulder = landmark(f, Landmark::Wrist) - s;
  m.hand_point_from_shoulder =
      segment_point(f, Segment::Hand, Vector3<Scalar>(Scalar(0), Scalar(0), -hand_point_distance)) -
      s;
  return m;
}

#if defined(ERGOHAND_SEPARATE_COMPILATION)
// Instantiated once, in src/posture_fit.cpp (docs/performance.md, "Separate compilation").
extern template PostureFit<double> fit_posture<double>(
    const ArmModel<double>&, const PostureMeasurement<double>&,
    const detail::NonDeduced_t<JointVector<double>>&,
    const detail::NonDeduced_t<JointVector<double>>&, const PostureFitOptions<double>&) noexcept;
#endif

}  // namespace ergohand
