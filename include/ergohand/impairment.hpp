// SPDX-License-Identifier: BSD-3-Clause
/// @file
/// The impairment matrix W: diagonal, one weight in [0, 1] per joint, 1 = blocked, 0 = healthy
/// (docs/model.md §9).
#pragma once

#include <ergohand/types.hpp>

#include <sstream>

namespace ergohand {

/// Diagonal impairment matrix `W = diag(w)`. `w_i = 1`: the joint is blocked (complete
/// functional loss, it stays within ±ζ of the measured posture); `w_i = 0`: healthy; values in
/// between mean "use only if essential".
template <typename Scalar>
struct Impairment {
  JointVector<Scalar> w{JointVector<Scalar>::Zero()};  ///< diagonal of W, each in [0, 1]

  /// `I − W` as a vector (the weights of the compensation cost).
  [[nodiscard]] JointVector<Scalar> healthy() const noexcept {
    return JointVector<Scalar>::Ones() - w;
  }
  /// True when joint i is fully blocked (w_i = 1).
  [[nodiscard]] bool blocked(int i) const noexcept { return w(i) == Scalar(1); }

  template <typename NewScalar>
  [[nodiscard]] Impairment<NewScalar> cast() const {
    return {w.template cast<NewScalar>()};
  }
};

using Impairmentd = Impairment<double>;

/// Checks that every weight is finite and in [0, 1]; the message names the joint.
template <typename Scalar>
[[nodiscard]] Validation validate(const Impairment<Scalar>& W) {
  for (int i = 0; i < kNumJoints; ++i) {
    using std::isfinite;
    const Scalar v = W.w(i);
    if (!isfinite(v) || v < Scalar(0) || v > Scalar(1)) {
      std::ostringstream os;
      os << "joint " << i + 1 << " (" << joint_name(i) << "): " << v << " is outside [0, 1]";
      return {"impairment.diagonal[" + std::to_string(i) + "]", os.str()};
    }
  }
  return {};
}

/// W from its diagonal. @throws Error naming the joint when a weight is outside [0, 1].
template <typename Scalar>
[[nodiscard]] Impairment<Scalar> make_impairment(const JointVector<Scalar>& diagonal) {
  Impairment<Scalar> W{diagonal};
  validate(W).throw_if_invalid();
  return W;
}

/// Healthy user: W = 0.
template <typename Scalar = double>
[[nodiscard]] Impairment<Scalar> impairment_none() noexcept {
  return {};
}

/// The paper's case, a finger prosthesis braced at the wrist: wrist flexion and deviation
/// blocked, W = diag(0, 0, 0, 0, 0, 0, 1, 1).
template <typename Scalar = double>
[[nodiscard]] Impairment<Scalar> impairment_wrist_blocked() noexcept {
  Impairment<Scalar> W;
  W.w(index(Joint::WristFlexion)) = Scalar(1);
  W.w(index(Joint::WristDeviation)) = Scalar(1);
  return W;
}

/// Transradial/elbow prosthesis: elbow flexion, pronation and both wrist joints blocked,
/// W = diag(0, 0, 0, 0, 1, 1, 1, 1).
template <typename Scalar = double>
[[nodiscard]] Impairment<Scalar> impairment_elbow_blocked() noexcept {
  Impairment<Scalar> W;
  for (Joint j :
       {Joint::ElbowFlexion, Joint::ForearmPronation, Joint::WristFlexion, Joint::WristDeviation})
    W.w(index(j)) = Scalar(1);
  return W;
}

/// W from clinical impairment percentages per joint (W_ii = percent / 100).
/// @param percent per joint, each in [0, 100]
/// @throws Error naming the joint when a percentage is outside [0, 100] or not finite
template <typename Scalar>
[[nodiscard]] Impairment<Scalar> impairment_from_percent(const JointVector<Scalar>& percent) {
  for (int i = 0; i < kNumJoints; ++i) {
    using std::isfinite;
    const Scalar p = percent(i);
    if (!isfinite(p) || p < Scalar(0) || p > Scalar(100)) {
      std::ostringstream os;
      os << "joint " << i + 1 << " (" << joint_name(i) << "): " << p << " % is outside [0, 100] %";
      throw Error("impairment.percent[" + std::to_string(i) + "]", os.str());
    }
  }
  return {percent / Scalar(100)};
}

}  // namespace ergohand
