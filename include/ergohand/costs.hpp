// SPDX-License-Identifier: BSD-3-Clause
/// @file
/// The compensation cost Ψ and the posture objective f, with analytic gradients
/// (docs/optimisation.md §1, Eq. 1–3).
#pragma once

#include <ergohand/impairment.hpp>
#include <ergohand/types.hpp>

namespace ergohand {

/// The nominal posture q_n: elbow flexed 90°, all else 0 (RULA's most ergonomic posture).
template <typename Scalar = double>
[[nodiscard]] JointVector<Scalar> nominal_posture() noexcept {
  JointVector<Scalar> q = JointVector<Scalar>::Zero();
  q(index(Joint::ElbowFlexion)) = kPi<Scalar> / Scalar(2);
  return q;
}

/// Compensation cost `Ψ(q) = ‖(I − W)(q − q_n)‖²` [rad²] (Eq. 1).
/// @param[out] grad optional gradient ∂Ψ/∂q
/// Real-time: yes.
template <typename Scalar>
[[nodiscard]] Scalar compensation_cost(const Impairment<Scalar>& W, const JointVector<Scalar>& q,
                                       const JointVector<Scalar>& q_nominal,
                                       JointVector<Scalar>* grad = nullptr) noexcept {
  const JointVector<Scalar> h = W.healthy();
  const JointVector<Scalar> r = h.cwiseProduct(q - q_nominal);
  if (grad) *grad = Scalar(2) * h.cwiseProduct(r);
  return r.squaredNorm();
}

/// Weights of the posture objective.
template <typename Scalar>
struct ObjectiveTerms {
  JointVector<Scalar> q_measured{JointVector<Scalar>::Zero()};  ///< q_m [rad]
  JointVector<Scalar> q_nominal{nominal_posture<Scalar>()};     ///< q_n [rad]
  Scalar alpha{Scalar(0.1)};  ///< weight of the compensation term, in (0, 1e3] (paper: 0.1)
};

/// Posture objective `f(q) = ‖W(q − q_m)‖² + α‖(I − W)(q − q_n)‖²` (Eq. 2): impaired joints
/// stay near what the user does, healthy ones move towards the nominal posture.
/// @param[out] grad optional gradient ∂f/∂q
/// Real-time: yes.
template <typename Scalar>
[[nodiscard]] Scalar objective(const Impairment<Scalar>& W, const ObjectiveTerms<Scalar>& t,
                               const JointVector<Scalar>& q,
                               JointVector<Scalar>* grad = nullptr) noexcept {
  const JointVector<Scalar> h = W.healthy();
  const JointVector<Scalar> rm = W.w.cwiseProduct(q - t.q_measured);
  const JointVector<Scalar> rn = h.cwiseProduct(q - t.q_nominal);
  if (grad) *grad = Scalar(2) * (W.w.cwiseProduct(rm) + t.alpha * h.cwiseProduct(rn));
  return rm.squaredNorm() + t.alpha * rn.squaredNorm();
}

/// The diagonal of f's Hessian, `∂²f/∂q_i² = 2(w_i² + α(1 − w_i)²)` (f is a sum of squares of
/// the single joints, so its Hessian is this diagonal, constant in q).
/// Real-time: yes.
template <typename Scalar>
[[nodiscard]] JointVector<Scalar> objective_hessian_diagonal(
    const Impairment<Scalar>& W, const ObjectiveTerms<Scalar>& t) noexcept {
  return Scalar(2) * (W.w.cwiseAbs2() + t.alpha * W.healthy().cwiseAbs2());
}

}  // namespace ergohand
