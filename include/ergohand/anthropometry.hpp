// SPDX-License-Identifier: BSD-3-Clause
/// @file
/// Body dimensions of one person's trunk and arm: segment vectors in B (N-pose) and the elbow
/// carrying angle, from measurements or from stature (docs/model.md §3 and §7).
#pragma once

#include <ergohand/types.hpp>

#include <sstream>

namespace ergohand {

/// Segment vectors of one arm, in B with the body in N-pose (standing, arms hanging, palms
/// facing the thighs), for the arm's own side: a right shoulder has y < 0, a left one y > 0.
/// Forward kinematics at q = 0 with γ = 0 reproduces these vectors exactly.
template <typename Scalar>
struct Anthropometry {
  Vector3<Scalar> shoulder_from_l5{Vector3<Scalar>::Zero()};  ///< [m] glenohumeral centre − L5/S1
  Vector3<Scalar> elbow_from_shoulder{Vector3<Scalar>::Zero()};  ///< [m] elbow centre − shoulder
  Vector3<Scalar> wrist_from_elbow{Vector3<Scalar>::Zero()};     ///< [m] wrist centre − elbow
  Scalar hand_length{0};     ///< [m] wrist to fingertip; informative (the chain has no hand length)
  Scalar carrying_angle{0};  ///< γ [rad], elbow valgus; 0 is exactly the paper's model

  /// The same person's other arm: every vector mirrored through B's xz-plane (y → −y).
  [[nodiscard]] Anthropometry mirrored() const {
    Anthropometry m = *this;
    m.shoulder_from_l5.y() = -m.shoulder_from_l5.y();
    m.elbow_from_shoulder.y() = -m.elbow_from_shoulder.y();
    m.wrist_from_elbow.y() = -m.wrist_from_elbow.y();
    return m;
  }

  template <typename NewScalar>
  [[nodiscard]] Anthropometry<NewScalar> cast() const {
    Anthropometry<NewScalar> out;
    out.shoulder_from_l5 = shoulder_from_l5.template cast<NewScalar>();
    out.elbow_from_shoulder = elbow_from_shoulder.template cast<NewScalar>();
    out.wrist_from_elbow = wrist_from_elbow.template cast<NewScalar>();
    out.hand_length = static_cast<NewScalar>(hand_length);
    out.carrying_angle = static_cast<NewScalar>(carrying_angle);
    return out;
  }
};

using Anthropometryd = Anthropometry<double>;

/// Segment-length ratios to stature (Drillis & Contini 1966, as reproduced in Winter 2009,
/// Fig. 4.1). The L5/S1 → shoulder height is an estimate: the figure has no L5/S1 landmark.
struct StatureRatios {
  static constexpr double kUpperArm = 0.186;
  static constexpr double kForearm = 0.146;
  static constexpr double kHand = 0.108;
  static constexpr double kBiacromialWidth = 0.259;    ///< shoulder half-width = 0.1295 H
  static constexpr double kL5ToShoulderHeight = 0.26;  ///< estimate, see docs/model.md
};

/// Plausibility ranges of a human body (docs/model.md §7): inputs outside them are refused,
/// because they are unit or sign errors, not people. Bounds are inclusive.
struct AnthropometryLimits {
  static constexpr double kMinStature = 0.5;  ///< [m]
  static constexpr double kMaxStature = 2.5;  ///< [m]
  /// [m] longest segment vector; from_stature(kMaxStature) gives at most 0.73 m
  static constexpr double kMaxSegmentLength = 1.0;
  static constexpr double kMaxHandLength = 0.5;         ///< [m]
  static constexpr double kMaxCarryingAngleDeg = 30.0;  ///< [deg] largest |γ|
};

/// Checks finiteness, segment lengths in (0, 1] m, the side of the shoulder, a hand length
/// in [0, 0.5] m and |γ| ≤ 30° (AnthropometryLimits). Fields are the member names.
/// @param side which arm the vectors describe (the sign of shoulder_from_l5.y must match)
template <typename Scalar>
[[nodiscard]] Validation validate(const Anthropometry<Scalar>& a, Side side) {
  using L = AnthropometryLimits;
  const auto vec = [](const char* name, const Vector3<Scalar>& v) -> Validation {
    if (!all_finite(v)) return {name, "must be finite"};
    const Scalar n = scaled_norm(v);  // no overflow for the 1e200 m arm
    if (!(n > Scalar(0))) return {name, "length must be positive"};
    if (n > Scalar(L::kMaxSegmentLength)) {
      std::ostringstream os;
      os << "length " << n << " m exceeds the plausible " << L::kMaxSegmentLength << " m";
      return {name, os.str()};
    }
    return {};
  };
  // The usual case first: a squared norm in (0, 0.99 L²) is a finite, positive length
  // within the limit (its rounding is far below 1 %), without the overflow-safe norm, whose
  // divisions were most of a warm re-solve's validation.
  const auto plainly_plausible = [](const Vector3<Scalar>& v) {
    const Scalar n2 = v.squaredNorm();
    return n2 > Scalar(0) && n2 < Scalar(0.99 * L::kMaxSegmentLength * L::kMaxSegmentLength);
  };
  if (!(plainly_plausible(a.shoulder_from_l5) && plainly_plausible(a.elbow_from_shoulder) &&
        plainly_plausible(a.wrist_from_elbow))) {
    if (Validation v = vec("shoulder_from_l5", a.shoulder_from_l5); !v) return v;
    if (Validation v = vec("elbow_from_shoulder", a.elbow_from_shoulder); !v) return v;
    if (Validation v = vec("wrist_from_elbow", a.wrist_from_elbow); !v) return v;
  }
  const Scalar y = a.shoulder_from_l5.y();
  if ((side == Side::Right && !(y < Scalar(0))) || (side == Side::Left && !(y > Scalar(0)))) {
    std::ostringstream os;
    os << "y = " << y << " m puts the shoulder on the wrong side for a " << to_string(side)
       << " arm (right: y < 0, left: y > 0; B's y points to the person's left)";
    return {"shoulder_from_l5", os.str()};
  }
  using std::isfinite;
  if (!isfinite(a.hand_length) || a.hand_length < Scalar(0))
    return {"hand_length", "must be finite and non-negative"};
  if (a.hand_length > Scalar(L::kMaxHandLength)) {
    std::ostringstream os;
    os << a.hand_length << " m is outside the plausible range [0, " << L::kMaxHandLength << "] m";
    return {"hand_length", os.str()};
  }
  using std::abs;
  const Scalar max_gamma = deg_to_rad(Scalar(L::kMaxCarryingAngleDeg));
  if (!isfinite(a.carrying_angle) || !(abs(a.carrying_angle) <= max_gamma)) {
    std::ostringstream os;
    os << a.carrying_angle << " rad is outside the plausible range [" << -max_gamma << ", "
       << max_gamma << "] rad (|carrying_angle| <= " << L::kMaxCarryingAngleDeg << " deg)";
    return {"carrying_angle", os.str()};
  }
  return {};
}

/// Segment vectors from stature alone, with the ratios of StatureRatios.
/// @param stature [m] standing height, in [0.5, 2.5] (AnthropometryLimits)
/// @param side arm to describe
/// @param carrying_angle γ [rad], |γ| ≤ 30°
/// @throws Error("stature", …) for a non-finite or implausible stature; Error from validate()
template <typename Scalar = double>
[[nodiscard]] Anthropometry<Scalar> from_stature(Scalar stature, Side side = Side::Right,
                                                 Scalar carrying_angle = Scalar(0)) {
  using L = AnthropometryLimits;
  using std::isfinite;
  if (!isfinite(stature) ||
      !(stature >= Scalar(L::kMinStature) && stature <= Scalar(L::kMaxStature))) {
    std::ostringstream os;
    os << stature << " m is outside the plausible range [" << L::kMinStature << ", "
       << L::kMaxStature << "] m";
    throw Error("stature", os.str());
  }
  using R = StatureRatios;
  Anthropometry<Scalar> a;
  a.shoulder_from_l5 = {Scalar(0), -Scalar(R::kBiacromialWidth / 2) * stature,
                        Scalar(R::kL5ToShoulderHeight) * stature};
  a.elbow_from_shoulder = {Scalar(0), Scalar(0), -Scalar(R::kUpperArm) * stature};
  a.wrist_from_elbow = {Scalar(0), Scalar(0), -Scalar(R::kForearm) * stature};
  a.hand_length = Scalar(R::kHand) * stature;
  a.carrying_angle = carrying_angle;
  if (side == Side::Left) a = a.mirrored();
  validate(a, side).throw_if_invalid();
  return a;
}

/// The paper's taller subject (male, 1.83 m), scaled from stature.
template <typename Scalar = double>
[[nodiscard]] Anthropometry<Scalar> paper_subject_183(Side side = Side::Right) {
  return from_stature(Scalar(1.83), side);
}
/// The paper's shorter subject (female, 1.58 m), scaled from stature.
template <typename Scalar = double>
[[nodiscard]] Anthropometry<Scalar> paper_subject_158(Side side = Side::Right) {
  return from_stature(Scalar(1.58), side);
}

}  // namespace ergohand
