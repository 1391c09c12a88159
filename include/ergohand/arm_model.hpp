// SPDX-License-Identifier: BSD-3-Clause
/// @file
/// The personalised 8-DoF trunk + arm model: forward kinematics of every joint centre and
/// segment frame, and geometric Jacobians of points fixed to a segment (docs/model.md §3–§6).
///
/// The model (ArmModel, built once) is separate from the per-posture results (ArmFrames,
/// written by forward_kinematics), as in pinocchio's Model/Data split. Only the right arm has
/// a DH table; a left arm is its mirror image through B's xz-plane, applied to the results.
#pragma once

#include <ergohand/anthropometry.hpp>
#include <ergohand/detail/assert.hpp>
#include <ergohand/detail/sincos.hpp>
#include <ergohand/detail/type_traits.hpp>
#include <ergohand/dh_chain.hpp>
#include <ergohand/types.hpp>

namespace ergohand {

/// DH frame index whose rotation defines each segment frame, and the DH frame origin that is
/// the segment's proximal joint centre.
namespace detail {
inline constexpr std::array<int, 4> kSegmentDhFrame{1, 4, 6, 8};
inline constexpr std::array<int, 4> kSegmentOrigin{0, 2, 5, 7};
inline constexpr std::array<int, 4> kLandmarkOrigin{0, 2, 5, 7};

template <typename Scalar>
inline void mirror_point(Vector3<Scalar>& p) noexcept {
  p.y() = -p.y();
}
/// Axial vectors (rotation axes) flip the other way under a reflection: ω → −M·ω.
template <typename Scalar>
inline void mirror_axis(Vector3<Scalar>& w) noexcept {
  w.x() = -w.x();
  w.z() = -w.z();
}
/// R → M·R·M with M = diag(1, −1, 1).
template <typename Scalar>
inline void mirror_rotation(Matrix3<Scalar>& R) noexcept {
  R(0, 1) = -R(0, 1);
  R(1, 0) = -R(1, 0);
  R(1, 2) = -R(1, 2);
  R(2, 1) = -R(2, 1);
}
struct ArmModelBuilder;
}  // namespace detail

/// A person's trunk + arm chain. Build it with make_arm_model(). The chain derived from the
/// inputs (DH table, its sines and cosines, segment corrections) is private and read through
/// const accessors, so it always matches what make_arm_model() built.
template <typename Scalar>
struct ArmModel {
  /// Inputs the model was built from. Treat them as read-only: writing them does not rebuild
  /// the chain (make_arm_model() does); validate(HandoverProblem) checks them.
  Side side{Side::Right};
  JointMap map{JointMap::Anatomical};
  /// The measurements the model was built from, for `side` (left arm: y > 0).
  Anthropometry<Scalar> anthropometry{};

  /// DH table of the right arm (the left arm mirrors its results).
  [[nodiscard]] const std::array<DHRow<Scalar>, kNumJoints>& dh() const noexcept { return dh_; }
  /// cos αᵢ and sin αᵢ of the DH table's twists.
  [[nodiscard]] const std::array<Scalar, kNumJoints>& cos_alpha() const noexcept {
    return cos_alpha_;
  }
  [[nodiscard]] const std::array<Scalar, kNumJoints>& sin_alpha() const noexcept {
    return sin_alpha_;
  }
  /// Constant rotation from the DH frame to each segment frame (right arm), chosen so that at
  /// q = 0 and γ = 0 every segment frame is aligned with B.
  [[nodiscard]] const std::array<Matrix3<Scalar>, 4>& segment_correction() const noexcept {
    return segment_correction_;
  }
  /// The same corrections as signed column picks, when every one is a signed permutation
  /// (true for both joint maps, whose angles are multiples of π/2 at q = 0): column j of
  /// `R · C` is `sign · R.col(|pick| − 1)` with pick = ±(1 + source column).
  [[nodiscard]] const std::array<std::array<int, 3>, 4>& correction_pick() const noexcept {
    return correction_pick_;
  }
  /// True when correction_pick() holds (forward kinematics then picks columns instead of
  /// multiplying by segment_correction()).
  [[nodiscard]] bool corrections_are_permutations() const noexcept {
    return corrections_are_permutations_;
  }

  template <typename NewScalar>
  [[nodiscard]] ArmModel<NewScalar> cast() const;

 private:
  friend struct detail::ArmModelBuilder;
  std::array<DHRow<Scalar>, kNumJoints> dh_{};
  std::array<Scalar, kNumJoints> cos_alpha_{}, sin_alpha_{};
  std::array<Matrix3<Scalar>, 4> segment_correction_{};
  std::array<std::array<int, 3>, 4> correction_pick_{};
  bool corrections_are_permutations_{false};
};

using ArmModeld = ArmModel<double>;

/// Results of forward kinematics for one posture, all in B. Caller-owned; reuse it.
template <typename Scalar>
struct ArmFrames {
  /// Origins of DH frames 0…8: 0 = L5/S1, 2 = shoulder, 5 = elbow, 7 = 8 = wrist centre.
  std::array<Vector3<Scalar>, kNumJoints + 1> origin{};
  /// Unit axis of each joint, oriented so that increasing q_i rotates positively about it.
  /// Joint i's axis passes through origin[i].
  std::array<Vector3<Scalar>, kNumJoints> axis{};
  /// Rotation `B_R_s` of each Segment frame.
  std::array<Matrix3<Scalar>, 4> segment_rotation{};
};

namespace detail {
/// Forward pass of the right-arm chain. Real-time: yes.
template <typename Scalar, typename Derived>
void right_arm_forward(const ArmModel<Scalar>& model, const Eigen::MatrixBase<Derived>& q,
                       ArmFrames<Scalar>& out, bool apply_correction = true) noexcept {
  // The sines and cosines first: they do not depend on the chain, so they pipeline.
  std::array<Scalar, kNumJoints> thetas{}, sines{}, cosines{};
  for (int i = 0; i < kNumJoints; ++i) {
    const auto k = static_cast<std::size_t>(i);
    thetas[k] = model.dh()[k].theta(Scalar(q(i)));
  }
  sincos(thetas, sines, cosines);
  Matrix3<Scalar> R = B_R_dh0<Scalar>();
  Vector3<Scalar> o = Vector3<Scalar>::Zero();
  out.origin[0] = o;
  int seg = 0;
  for (int i = 0; i < kNumJoints; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const DHRow<Scalar>& row = model.dh()[k];
    const Vector3<Scalar> x = R.col(0), y = R.col(1), z = R.col(2);
    out.axis[k] = row.sign * z;
    const Scalar st = sines[k], ct = cosines[k];
    const Vector3<Scalar> x_new = ct * x + st * y;
    const Vector3<Scalar> y_rot = ct * y - st * x;
    o += row.d * z + row.a * x_new;
    R.col(0) = x_new;
    R.col(1) = model.cos_alpha()[k] * y_rot + model.sin_alpha()[k] * z;
    R.col(2) = model.cos_alpha()[k] * z - model.sin_alpha()[k] * y_rot;
    out.origin[k + 1] = o;
    if (seg < 4 && i + 1 == kSegmentDhFrame[static_cast<std::size_t>(seg)]) {
      const auto s = static_cast<std::size_t>(seg);
      Matrix3<Scalar>& S = out.segment_rotation[s];
      if (!apply_correction) {
        S = R;
      } else if (model.corrections_are_permutations()) {
        for (int j = 0; j < 3; ++j) {
          const int pick = model.correction_pick()[s][static_cast<std::size_t>(j)];
          S.col(j) = pick > 0 ? R.col(pick - 1) : (-R.col(-pick - 1)).eval();
        }
      } else {
        S = R * model.segment_correction()[s];
      }
      ++seg;
    }
  }
}
}  // namespace detail

namespace detail {
/// Builds ArmModel's derived chain (the one place that writes it).
struct ArmModelBuilder {
  /// The DH rows and their cos/sin of α.
  template <typename Scalar>
  static void set_chain(ArmModel<Scalar>& m,
                        const std::array<DHRow<Scalar>, kNumJoints>& table) noexcept {
    using std::cos;
    using std::sin;
    m.dh_ = table;
    for (std::size_t i = 0; i < m.dh_.size(); ++i) {
      m.cos_alpha_[i] = cos(m.dh_[i].alpha);
      m.sin_alpha_[i] = sin(m.dh_[i].alpha);
    }
  }

  template <typename Scalar>
  static ArmModel<Scalar> build(const Anthropometry<Scalar>& anthropometry, Side side,
                                JointMap map) {
    validate(anthropometry, side).throw_if_invalid();
    ArmModel<Scalar> m;
    m.side = side;
    m.map = map;
    m.anthropometry = anthropometry;
    const Anthropometry<Scalar> right =
        side == Side::Right ? anthropometry : anthropometry.mirrored();
    set_chain(m, arm_dh_table(right, map));
    // Segment corrections come from the chain at q = 0 without the carrying angle, so that γ
    // shows as a real tilt of the forearm and hand frames.
    ArmModel<Scalar> straight = m;
    Anthropometry<Scalar> no_gamma = right;
    no_gamma.carrying_angle = Scalar(0);
    set_chain(straight, arm_dh_table(no_gamma, map));
    ArmFrames<Scalar> zero;
    detail::right_arm_forward(straight, JointVector<Scalar>::Zero(), zero, false);
    m.corrections_are_permutations_ = true;
    for (std::size_t s = 0; s < 4; ++s) {
      Matrix3<Scalar>& C = m.segment_correction_[s];
      C = zero.segment_rotation[s].transpose();
      // A signed permutation up to rounding (cos(π/2) ≈ 6e-17): remember which column of R
      // each column of R · C is, and make C exact.
      Matrix3<Scalar> exact = Matrix3<Scalar>::Zero();
      for (int j = 0; j < 3; ++j) {
        int pick = 0;
        for (int i = 0; i < 3; ++i) {
          using std::abs;
          if (abs(abs(C(i, j)) - Scalar(1)) < Scalar(1e-9)) {
            pick = C(i, j) > Scalar(0) ? i + 1 : -(i + 1);
            exact(i, j) = C(i, j) > Scalar(0) ? Scalar(1) : Scalar(-1);
          }
        }
        if (pick == 0) m.corrections_are_permutations_ = false;
        m.correction_pick_[s][static_cast<std::size_t>(j)] = pick;
      }
      if ((C - exact).cwiseAbs().maxCoeff() > Scalar(1e-9)) m.corrections_are_permutations_ = false;
    }
    if (m.corrections_are_permutations_)
      for (std::size_t s = 0; s < 4; ++s)
        for (int j = 0; j < 3; ++j) {
          const int pick = m.correction_pick_[s][static_cast<std::size_t>(j)];
          m.segment_correction_[s].col(j).setZero();
          m.segment_correction_[s](std::abs(pick) - 1, j) = pick > 0 ? Scalar(1) : Scalar(-1);
        }
    return m;
  }

  /// A copy of `m` whose forward kinematics multiplies by segment_correction() instead of
  /// picking columns (the same result; for tests of the general path).
  template <typename Scalar>
  static ArmModel<Scalar> with_general_corrections(ArmModel<Scalar> m) noexcept {
    m.corrections_are_permutations_ = false;
    return m;
  }
};
}  // namespace detail

/// Builds the model of one arm.
/// @param anthropometry segment vectors for `side` (see Anthropometry)
/// @param side arm to model
/// @param map joint map; JointMap::PaperTable reproduces the paper's printed Table I
/// @throws Error naming the field when the anthropometry is invalid
template <typename Scalar>
[[nodiscard]] ArmModel<Scalar> make_arm_model(const Anthropometry<Scalar>& anthropometry,
                                              Side side = Side::Right,
                                              JointMap map = JointMap::Anatomical) {
  return detail::ArmModelBuilder::build(anthropometry, side, map);
}

template <typename Scalar>
template <typename NewScalar>
ArmModel<NewScalar> ArmModel<Scalar>::cast() const {
  return make_arm_model(anthropometry.template cast<NewScalar>(), side, map);
}

/// Forward kinematics of every joint centre, joint axis and segment frame.
/// @param q joint angles [rad], any 8-vector expression
/// @param[out] frames results in B
/// Real-time: yes (no allocation, no exceptions).
template <typename Scalar, typename Derived>
void forward_kinematics(const ArmModel<Scalar>& model, const Eigen::MatrixBase<Derived>& q,
                        ArmFrames<Scalar>& frames) noexcept {
  static_assert(
      Derived::SizeAtCompileTime == kNumJoints || Derived::SizeAtCompileTime == Eigen::Dynamic,
      "q must have 8 entries");
  ERGOHAND_ASSERT(q.size() == kNumJoints, "forward_kinematics: q must have 8 entries");
  detail::right_arm_forward(model, q, frames);
  if (model.side == Side::Left) {
    for (auto& p : frames.origin) detail::mirror_point(p);
    for (auto& w : frames.axis) detail::mirror_axis(w);
    for (auto& R : frames.segment_rotation) detail::mirror_rotation(R);
  }
}

/// Position of a joint centre in B [m].
template <typename Scalar>
[[nodiscard]] const Vector3<Scalar>& landmark(const ArmFrames<Scalar>& frames,
                                              Landmark l) noexcept {
  return frames
      .origin[static_cast<std::size_t>(detail::kLandmarkOrigin[static_cast<std::size_t>(l)])];
}

/// Pose `B_T_s` of a segment frame; its origin is the segment's proximal joint centre
/// (trunk: L5/S1, upper arm: shoulder, forearm: elbow, hand: wrist).
template <typename Scalar>
[[nodiscard]] Isometry3<Scalar> segment_pose(const ArmFrames<Scalar>& frames, Segment s) noexcept {
  const auto k = static_cast<std::size_t>(s);
  Isometry3<Scalar> T = Isometry3<Scalar>::Identity();
  T.linear() = frames.segment_rotation[k];
  T.translation() = frames.origin[static_cast<std::size_t>(detail::kSegmentOrigin[k])];
  return T;
}

/// Hand pose `B_T_H`: origin at the wrist centre, aligned with B at q = 0 (γ = 0).
template <typename Scalar>
[[nodiscard]] Isometry3<Scalar> hand_pose(const ArmFrames<Scalar>& frames) noexcept {
  return segment_pose(frames, Segment::Hand);
}

/// A point fixed to a segment, given in the segment frame, expressed in B.
template <typename Scalar>
[[nodiscard]] Vector3<Scalar> segment_point(
    const ArmFrames<Scalar>& frames, Segment s,
    const detail::NonDeduced_t<Vector3<Scalar>>& s_p) noexcept {
  const auto k = static_cast<std::size_t>(s);
  return frames.origin[static_cast<std::size_t>(detail::kSegmentOrigin[k])] +
         frames.segment_rotation[k] * s_p;
}

/// Linear Jacobian `∂ B_p / ∂q` of a point rigidly attached to segment `s`.
/// @param B_p current position of the point in B (e.g. from segment_point)
/// @param[out] J 3 × 8; columns of joints that do not move `s` are zero
/// Real-time: yes.
template <typename Scalar>
void point_jacobian(const ArmFrames<Scalar>& frames, Segment s,
                    const detail::NonDeduced_t<Vector3<Scalar>>& B_p,
                    PointJacobian<Scalar>& J) noexcept {
  const int n = joints_moving(s);
  for (int j = 0; j < kNumJoints; ++j) {
    const auto k = static_cast<std::size_t>(j);
    // ω_j × (p − o_j) written out, with a select rather than a branch for the joints that do
    // not move s (docs/model.md §6).
    const Vector3<Scalar>& w = frames.axis[k];
    const Vector3<Scalar> r = B_p - frames.origin[k];
    const bool moves = j < n;
    const Scalar jx = w.y() * r.z() - w.z() * r.y();
    const Scalar jy = w.z() * r.x() - w.x() * r.z();
    const Scalar jz = w.x() * r.y() - w.y() * r.x();
    J(0, j) = moves ? jx : Scalar(0);
    J(1, j) = moves ? jy : Scalar(0);
    J(2, j) = moves ? jz : Scalar(0);
  }
}

namespace detail {
/// H += point_hessian(frames, s, J, w) without a temporary: the Lagrangian's Hessian
/// (ProblemEvaluator::lagrangian_hessian) sums two of them.
template <typename Scalar>
void add_point_hessian(const ArmFrames<Scalar>& frames, Segment s, const PointJacobian<Scalar>& J,
                       const Vector3<Scalar>& w, JointMatrix<Scalar>& H) noexcept {
  const int n = joints_moving(s);
  for (int a = 0; a < n; ++a) {
    const Vector3<Scalar> v = w.cross(frames.axis[static_cast<std::size_t>(a)]);
    H(a, a) += J.col(a).dot(v);
    for (int b = a + 1; b < n; ++b) {
      const Scalar h = J.col(b).dot(v);
      H(a, b) += h;
      H(b, a) += h;
    }
  }
}
}  // namespace detail

/// Second derivative of wᵀ p(q) for the point p = `B_p` fixed to segment `s`, from its
/// Jacobian `J` (point_jacobian at the same frames and point). For revolute joints
/// ∂²p/∂q_i∂q_j = ω_a × J_b with a = min(i, j), b = max(i, j), so
/// H(i, j) = J_b · (w × ω_a) for the joints that move s, 0 for the others (docs/model.md §6).
/// Real-time: yes.
template <typename Scalar>
void point_hessian(const ArmFrames<Scalar>& frames, Segment s, const PointJacobian<Scalar>& J,
                   const detail::NonDeduced_t<Vector3<Scalar>>& w,
                   JointMatrix<Scalar>& H) noexcept {
  H.setZero();
  detail::add_point_hessian(frames, s, J, w, H);
}

/// Geometric Jacobian of a segment frame: rows 0–2 the velocity of the point `B_p` fixed to
/// the segment, rows 3–5 the segment's angular velocity, both in B.
/// Real-time: yes.
template <typename Scalar>
void frame_jacobian(const ArmFrames<Scalar>& frames, Segment s,
                    const detail::NonDeduced_t<Vector3<Scalar>>& B_p,
                    FrameJacobian<Scalar>& J) noexcept {
  const int n = joints_moving(s);
  for (int j = 0; j < kNumJoints; ++j) {
    const auto k = static_cast<std::size_t>(j);
    if (j < n) {
      J.template block<3, 1>(0, j) = frames.axis[k].cross(B_p - frames.origin[k]);
      J.template block<3, 1>(3, j) = frames.axis[k];
    } else {
      J.col(j).setZero();
    }
  }
}

}  // namespace ergohand
