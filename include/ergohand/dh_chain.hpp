// SPDX-License-Identifier: BSD-3-Clause
/// @file
/// Standard (distal) Denavit–Hartenberg rows and the 8-joint trunk + arm table of the paper's
/// Table I, with the library's anatomical joint map or the paper's literal one (docs/model.md §3).
#pragma once

#include <ergohand/anthropometry.hpp>
#include <ergohand/types.hpp>

namespace ergohand {

/// One standard DH row: `T = Rz(θ) · Tz(d) · Tx(a) · Rx(α)` with `θ = sign · q + offset`.
template <typename Scalar>
struct DHRow {
  Scalar a{0};       ///< [m] link length along x_i
  Scalar alpha{0};   ///< [rad] link twist about x_i
  Scalar d{0};       ///< [m] link offset along z_{i−1}
  Scalar sign{1};    ///< ±1: direction of the joint angle q against θ
  Scalar offset{0};  ///< [rad] θ at q = 0

  [[nodiscard]] Scalar theta(Scalar q) const noexcept { return sign * q + offset; }
};

/// Homogeneous transform of a standard DH row, `Rz(θ) Tz(d) Tx(a) Rx(α)`.
/// Real-time: yes.
template <typename Scalar>
[[nodiscard]] Isometry3<Scalar> dh_transform(Scalar a, Scalar alpha, Scalar d,
                                             Scalar theta) noexcept {
  using std::cos;
  using std::sin;
  const Scalar ct = cos(theta), st = sin(theta), ca = cos(alpha), sa = sin(alpha);
  Isometry3<Scalar> T = Isometry3<Scalar>::Identity();
  T.linear() << ct, -st * ca, st * sa,  //
      st, ct * ca, -ct * sa,            //
      Scalar(0), sa, ca;
  T.translation() << a * ct, a * st, d;
  return T;
}

/// How joint angles map to DH angles θ_i.
enum class JointMap {
  /// The library's map (default): positive q follows docs/model.md §2 and o_4 = 0, so that
  /// "elbow 90°, all else 0" points the forearm forward.
  Anatomical,
  /// The paper's Table I exactly as printed: all signs +1 and θ_4 = q_4 − π/2.
  PaperTable,
};

[[nodiscard]] constexpr const char* to_string(JointMap m) noexcept {
  return m == JointMap::Anatomical ? "anatomical" : "paper_table";
}

/// Rotation of the DH base frame in B: columns (z_B, x_B, y_B), i.e. DH x0 up, y0 forward,
/// z0 left, so that the joint-1 axis is lateral.
template <typename Scalar>
[[nodiscard]] Matrix3<Scalar> B_R_dh0() noexcept {
  Matrix3<Scalar> R;
  R << Scalar(0), Scalar(1), Scalar(0),  //
      Scalar(0), Scalar(0), Scalar(1),   //
      Scalar(1), Scalar(0), Scalar(0);
  return R;
}

/// Lengths of the paper's Table I from the natural segment vectors of a RIGHT arm.
/// FK at q = 0 gives shoulder − L5 = (−l_s^x, −l_s^y, l_s^z), elbow − shoulder =
/// (−l_h^x, l_h^y, −l_h^z) and wrist − elbow = (l_r^x, l_r^y, −l_r^z); this inverts that map.
template <typename Scalar>
struct TableLengths {
  Vector3<Scalar> spine, humerus, radius;

  [[nodiscard]] static TableLengths from_right_arm(const Anthropometry<Scalar>& a) noexcept {
    const auto& s = a.shoulder_from_l5;
    const auto& h = a.elbow_from_shoulder;
    const auto& r = a.wrist_from_elbow;
    return {Vector3<Scalar>(-s.x(), -s.y(), s.z()), Vector3<Scalar>(-h.x(), h.y(), -h.z()),
            Vector3<Scalar>(r.x(), r.y(), -r.z())};
  }
};

/// The 8 DH rows of the trunk + right arm (Table I, with γ as the twist of row 5).
/// Row 8 ("hand") carries only the wrist-deviation rotation.
/// @param right_arm segment vectors of a right arm (mirror a left arm first)
template <typename Scalar>
[[nodiscard]] std::array<DHRow<Scalar>, kNumJoints> arm_dh_table(
    const Anthropometry<Scalar>& right_arm, JointMap map = JointMap::Anatomical) noexcept {
  const auto l = TableLengths<Scalar>::from_right_arm(right_arm);
  const Scalar h = kPi<Scalar> / Scalar(2);
  const bool anatomical = map == JointMap::Anatomical;
  const Scalar neg = anatomical ? Scalar(-1) : Scalar(1);
  const Scalar gamma = right_arm.carrying_angle;
  //          a                  alpha      d                  sign         offset
  return {{{l.spine.z(), -h, -l.spine.y(), Scalar(1), Scalar(0)},
           {Scalar(0), h, -l.spine.x(), neg, Scalar(0)},
           {Scalar(0), h, Scalar(0), neg, h},
           {-l.humerus.x(), h, -l.humerus.z(), Scalar(1), anatomical ? Scalar(0) : -h},
           {Scalar(0), h + gamma, -l.humerus.y(), Scalar(1), kPi<Scalar>},
           {-l.radius.y(), h, -l.radius.z(), Scalar(1), h},
           {Scalar(0), h, -l.radius.x(), neg, h},
           {Scalar(0), Scalar(0), Scalar(0), Scalar(1), Scalar(0)}}};
}

}  // namespace ergohand
