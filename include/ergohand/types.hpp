// SPDX-License-Identifier: BSD-3-Clause
/// @file
/// Vocabulary shared by every ergohand header: joint indices and names, sides, segments,
/// fixed-size Eigen aliases, unit helpers and the setup-time error type.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>
#include <type_traits>

namespace ergohand {

/// Number of joints of the trunk + arm model (docs/model.md §2).
inline constexpr int kNumJoints = 8;

template <typename Scalar>
using JointVector = Eigen::Matrix<Scalar, kNumJoints, 1>;
template <typename Scalar>
using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
template <typename Scalar>
using Matrix3 = Eigen::Matrix<Scalar, 3, 3>;
/// Rigid transform `a_T_b` (rotation + translation).
template <typename Scalar>
using Isometry3 = Eigen::Transform<Scalar, 3, Eigen::Isometry>;
/// Linear (3 × 8) Jacobian of a point with respect to q.
template <typename Scalar>
using PointJacobian = Eigen::Matrix<Scalar, 3, kNumJoints>;
/// 8 × 8 matrix over the joints (a Hessian with respect to q).
template <typename Scalar>
using JointMatrix = Eigen::Matrix<Scalar, kNumJoints, kNumJoints>;
/// Geometric (6 × 8) Jacobian: rows 0–2 linear velocity, rows 3–5 angular velocity, both in B.
template <typename Scalar>
using FrameJacobian = Eigen::Matrix<Scalar, 6, kNumJoints>;

using JointVectord = JointVector<double>;
using Vector3d = Vector3<double>;
using Isometry3d = Isometry3<double>;

/// Joint order of the model, index 0 = q1 (docs/model.md §2). Signs are those of Xsens MVN.
enum class Joint : int {
  TrunkFlexion = 0,              ///< q1, positive = bending forward
  ShoulderAbduction = 1,         ///< q2, positive = arm away from the body sideways
  ShoulderFlexion = 2,           ///< q3, positive = arm forward
  ShoulderInternalRotation = 3,  ///< q4, positive = forearm swings towards the belly
  ElbowFlexion = 4,              ///< q5, positive = forearm towards the upper arm
  ForearmPronation = 5,          ///< q6, positive = palm down (elbow 90°, thumb up at 0)
  WristFlexion = 6,              ///< q7, positive = palmar flexion
  WristDeviation = 7,            ///< q8, positive = radial deviation (towards the thumb)
};

/// snake_case name of joint `i` (0-based), used in messages and files; "unknown" out of range.
[[nodiscard]] constexpr const char* joint_name(int i) noexcept {
  constexpr std::array<const char*, kNumJoints> kNames{
      "trunk_flexion", "shoulder_abduction", "shoulder_flexion", "shoulder_internal_rotation",
      "elbow_flexion", "forearm_pronation",  "wrist_flexion",    "wrist_deviation"};
  return (i >= 0 && i < kNumJoints) ? kNames[static_cast<std::size_t>(i)] : "unknown";
}
[[nodiscard]] constexpr const char* joint_name(Joint j) noexcept {
  return joint_name(static_cast<int>(j));
}
[[nodiscard]] constexpr int index(Joint j) noexcept { return static_cast<int>(j); }

/// Which arm is modelled. The left arm is the mirror image of the right one through B's
/// xz-plane, with the same anatomical meaning of every joint angle (docs/model.md §3).
enum class Side { Right, Left };

[[nodiscard]] constexpr const char* to_string(Side s) noexcept {
  return s == Side::Right ? "right" : "left";
}

/// Rigid bodies of the chain whose frames are exposed. At q = 0 with γ = 0 every segment frame
/// is aligned with B.
enum class Segment : int {
  Trunk = 0,     ///< moves with q1; origin at L5/S1 (segment_pose: proximal joint centre)
  UpperArm = 1,  ///< moves with q1–q4; origin at the shoulder (glenohumeral centre)
  Forearm = 2,   ///< moves with q1–q6; origin at the elbow centre
  Hand = 3,      ///< moves with q1–q8; origin at the wrist centre
};

/// Number of joints that move segment `s` (the first n of q).
[[nodiscard]] constexpr int joints_moving(Segment s) noexcept {
  constexpr std::array<int, 4> kCount{1, 4, 6, 8};
  return kCount[static_cast<std::size_t>(s)];
}

/// Anatomical landmarks (joint centres) that forward kinematics reports.
enum class Landmark : int { L5S1 = 0, Shoulder = 1, Elbow = 2, Wrist = 3 };

/// Cartesian axis of B, used by the task's coordinate equality.
enum class Axis : int { X = 0, Y = 1, Z = 2 };

[[nodiscard]] constexpr const char* to_string(Axis a) noexcept {
  return a == Axis::X ? "x" : (a == Axis::Y ? "y" : "z");
}

/// Setup-time error: bad parameters handed to a factory. `field()` names the offending input
/// (`"impairment.diagonal[6]"`), `reason()` says what is wrong; `what()` is "field: reason".
class Error : public std::invalid_argument {
 public:
  Error(std::string field, std::string reason)
      : std::invalid_argument(field + ": " + reason),
        field_(std::move(field)),
        reason_(std::move(reason)) {}
  [[nodiscard]] const std::string& field() const noexcept { return field_; }
  [[nodiscard]] const std::string& reason() const noexcept { return reason_; }

 private:
  std::string field_;
  std::string reason_;
};

/// Outcome of validating setup-time data without throwing. Empty `field` means valid.
struct Validation {
  std::string field;   ///< offending input, as in Error::field()
  std::string reason;  ///< human-readable reason, naming the joint where relevant
  [[nodiscard]] bool ok() const noexcept { return field.empty(); }
  explicit operator bool() const noexcept { return ok(); }
  [[nodiscard]] std::string message() const { return field + ": " + reason; }
  /// Throws Error when invalid.
  void throw_if_invalid() const {
    if (!ok()) throw Error(field, reason);
  }
};

template <typename Scalar>
inline constexpr Scalar kPi = Scalar(3.14159265358979323846264338327950288L);

/// True for scalar types (anything that is not an Eigen expression).
template <typename T>
inline constexpr bool is_scalar_v = !std::is_base_of_v<Eigen::EigenBase<T>, T>;

template <typename Scalar, std::enable_if_t<is_scalar_v<Scalar>, int> = 0>
[[nodiscard]] constexpr Scalar deg_to_rad(Scalar deg) noexcept {
  return deg * (kPi<Scalar> / Scalar(180));
}
template <typename Scalar, std::enable_if_t<is_scalar_v<Scalar>, int> = 0>
[[nodiscard]] constexpr Scalar rad_to_deg(Scalar rad) noexcept {
  return rad * (Scalar(180) / kPi<Scalar>);
}
/// Element-wise degrees → radians for joint vectors given in degrees (I/O edges only).
template <typename Derived>
[[nodiscard]] auto deg_to_rad(const Eigen::MatrixBase<Derived>& deg) {
  using Scalar = typename Derived::Scalar;
  return (deg * (kPi<Scalar> / Scalar(180))).eval();
}
template <typename Derived>
[[nodiscard]] auto rad_to_deg(const Eigen::MatrixBase<Derived>& rad) {
  using Scalar = typename Derived::Scalar;
  return (rad * (Scalar(180) / kPi<Scalar>)).eval();
}

/// True when every coefficient is finite (no NaN, no ±inf).
template <typename Derived>
[[nodiscard]] bool all_finite(const Eigen::DenseBase<Derived>& m) noexcept {
  for (Eigen::Index j = 0; j < m.cols(); ++j)
    for (Eigen::Index i = 0; i < m.rows(); ++i) {
      using std::isfinite;
      if (!isfinite(m(i, j))) return false;
    }
  return true;
}

/// ‖v‖ of a finite 3-vector without overflow or underflow (a 1e200 m segment has a length),
/// scaled by its largest component: a few operations where stableNorm takes a blocked loop.
template <typename Scalar>
[[nodiscard]] Scalar scaled_norm(const Vector3<Scalar>& v) noexcept {
  using std::abs;
  using std::max;
  const Scalar big = max(max(abs(v.x()), abs(v.y())), abs(v.z()));
  return big > Scalar(0) ? big * (v / big).norm() : Scalar(0);
}

}  // namespace ergohand
