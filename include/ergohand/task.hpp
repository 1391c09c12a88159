// SPDX-License-Identifier: BSD-3-Clause
/// @file
/// The handover task (docs/optimisation.md §1): where the robot may present the object (a convex
/// polytope), an optional equality on one object coordinate, and the safety distances.
#pragma once

#include <ergohand/detail/assert.hpp>
#include <ergohand/types.hpp>

#include <optional>
#include <sstream>
#include <string_view>

namespace ergohand {

/// Convex polytope `{x : A·x ≤ b}` in B with at most kMaxFaces faces, stored inline (no
/// allocation). Rows are normalised on insertion, so `b − a·x` is a distance in metres.
template <typename Scalar>
class TaskRegion {
 public:
  static constexpr int kMaxFaces = 16;

  /// Adds the halfspace `normal · x ≤ offset`.
  /// @throws Error when the region is full or the normal is zero or not finite
  void add_halfspace(const Vector3<Scalar>& normal, Scalar offset) {
    const std::string field = "task.region.halfspaces[" + std::to_string(count_) + "]";
    if (count_ >= kMaxFaces)
      throw Error(field, "a region holds at most " + std::to_string(kMaxFaces) + " halfspaces");
    using std::isfinite;
    if (!all_finite(normal) || !isfinite(offset)) throw Error(field, "must be finite");
    const Scalar n = normal.norm();
    if (!(n > Scalar(1e-12))) throw Error(field, "normal vector is zero");
    A_.row(count_) = normal.transpose() / n;
    b_(count_) = offset / n + Scalar(0);  // + 0 turns −0 into +0 for printing
    ++count_;
  }

  [[nodiscard]] int size() const noexcept { return count_; }
  [[nodiscard]] bool empty() const noexcept { return count_ == 0; }
  /// Unit outward normal of face i (in B). @pre 0 ≤ i < size() (ERGOHAND_ASSERT)
  [[nodiscard]] Vector3<Scalar> normal(int i) const noexcept {
    ERGOHAND_ASSERT(i >= 0 && i < count_, "TaskRegion::normal: face index out of range");
    return A_.row(i).transpose();
  }
  /// Offset of face i [m]: the face is `normal(i) · x = offset(i)`. @pre 0 ≤ i < size()
  [[nodiscard]] Scalar offset(int i) const noexcept {
    ERGOHAND_ASSERT(i >= 0 && i < count_, "TaskRegion::offset: face index out of range");
    return b_(i);
  }
  /// Signed distance margin of face i at x [m]: positive inside. @pre 0 ≤ i < size()
  [[nodiscard]] Scalar margin(int i, const Vector3<Scalar>& x) const noexcept {
    ERGOHAND_ASSERT(i >= 0 && i < count_, "TaskRegion::margin: face index out of range");
    return b_(i) - A_.row(i).dot(x);
  }
  [[nodiscard]] bool contains(const Vector3<Scalar>& x, Scalar tol = Scalar(0)) const noexcept {
    for (int i = 0; i < count_; ++i)
      if (margin(i, x) < -tol) return false;
    return true;
  }

 private:
  Eigen::Matrix<Scalar, kMaxFaces, 3> A_{Eigen::Matrix<Scalar, kMaxFaces, 3>::Zero()};
  Eigen::Matrix<Scalar, kMaxFaces, 1> b_{Eigen::Matrix<Scalar, kMaxFaces, 1>::Zero()};
  int count_{0};
};

using TaskRegiond = TaskRegion<double>;

/// Axis-aligned box `[lo, hi]` in B as six halfspaces.
/// @throws Error naming the axis when lo > hi or a value is not finite
template <typename Scalar>
[[nodiscard]] TaskRegion<Scalar> box_region(const Vector3<Scalar>& lo, const Vector3<Scalar>& hi) {
  if (!all_finite(lo)) throw Error("task.region.box_min", "must be finite");
  if (!all_finite(hi)) throw Error("task.region.box_max", "must be finite");
  for (int k = 0; k < 3; ++k)
    if (lo(k) > hi(k)) {
      std::ostringstream os;
      os << "the region is empty: " << to_string(static_cast<Axis>(k)) << " min " << lo(k)
         << " m exceeds max " << hi(k) << " m";
      throw Error("task.region.box_min[" + std::to_string(k) + "]", os.str());
    }
  TaskRegion<Scalar> r;
  for (int k = 0; k < 3; ++k) {
    const Vector3<Scalar> e = Vector3<Scalar>::Unit(k);
    r.add_halfspace(e, hi(k));
    r.add_halfspace(-e, -lo(k));
  }
  return r;
}

/// Box `[lo, hi]` given in the robot base frame R, expressed in B through the calibrated
/// transform `R_T_B` (pose of B in R): `lo ≤ R_T_B · x_B ≤ hi`.
template <typename Scalar>
[[nodiscard]] TaskRegion<Scalar> box_region_in_robot_frame(const Isometry3<Scalar>& R_T_B,
                                                           const Vector3<Scalar>& R_lo,
                                                           const Vector3<Scalar>& R_hi) {
  if (!all_finite(R_T_B.matrix())) throw Error("task.region.R_T_B", "must be finite");
  const TaskRegion<Scalar> in_r = box_region(R_lo, R_hi);
  const Matrix3<Scalar> R = R_T_B.linear();
  const Vector3<Scalar> t = R_T_B.translation();
  TaskRegion<Scalar> r;
  // n_R · (R x_B + t) ≤ b  ⇔  (Rᵀ n_R) · x_B ≤ b − n_R · t
  for (int i = 0; i < in_r.size(); ++i)
    r.add_halfspace(R.transpose() * in_r.normal(i), in_r.offset(i) - in_r.normal(i).dot(t));
  return r;
}

/// Optional task equality `x_obj[axis] = value` (the paper: y_obj = y_task).
template <typename Scalar>
struct CoordinateEquality {
  Axis axis{Axis::Y};
  Scalar value{0};  ///< [m] in B
};

/// Parses "x", "y" or "z". @throws Error("task.equality.axis", …) otherwise.
[[nodiscard]] inline Axis parse_axis(std::string_view s,
                                     const std::string& field = "task.equality.axis") {
  if (s == "x") return Axis::X;
  if (s == "y") return Axis::Y;
  if (s == "z") return Axis::Z;
  throw Error(field, "unknown axis '" + std::string(s) + "' (expected x, y or z)");
}

/// Everything the posture must achieve, in B (docs/optimisation.md §1, Eq. 8–11).
template <typename Scalar>
struct Task {
  TaskRegion<Scalar> region{};  ///< where the object may be presented; at least one face
  std::optional<CoordinateEquality<Scalar>> equality{};
  /// [m] minimum horizontal distance of the object from the L5/S1 axis (paper: 0.20)
  Scalar d_safe{Scalar(0.20)};
  /// [m] minimum horizontal distance of the elbow from the L5/S1 axis (paper: 0.25)
  Scalar d_elbow{Scalar(0.25)};
  /// H_p_obj [m]: the grasped object's centre in the hand frame (origin at the wrist centre,
  /// aligned with B in N-pose; right hand: +y towards the palm, −z towards the fingers). The
  /// optimiser uses only this position.
  Vector3<Scalar> object_in_hand{Vector3<Scalar>::Zero()};
  /// H_R_obj: the object frame's orientation in the hand frame, a unit quaternion (within
  /// TaskLimits::kQuaternionTolerance). With object_in_hand it makes the object's full pose
  /// H_T_obj (object_pose_in_hand() in handover_target.hpp; docs/handover.md §1). Default:
  /// the object frame is aligned with H.
  Eigen::Quaternion<Scalar> object_orientation_in_hand{Eigen::Quaternion<Scalar>::Identity()};
};

using Taskd = Task<double>;

/// Plausibility ranges of a handover task (docs/optimisation.md §1): a person's reach is
/// about 1 m, so anything far larger is a unit error. Bounds are inclusive.
struct TaskLimits {
  static constexpr double kMaxDistance = 2.0;      ///< [m] largest d_safe and d_elbow
  static constexpr double kMaxExtent = 10.0;       ///< [m] largest |offset| of a face, |equality|
  static constexpr double kMaxObjectInHand = 1.0;  ///< [m] largest ‖object_in_hand‖
  /// Largest | ‖q‖ − 1 | of object_orientation_in_hand (the trajectory planner's tolerance).
  static constexpr double kQuaternionTolerance = 1e-3;
};

/// Checks that the task is usable: a non-empty region whose faces lie within 10 m of B,
/// finite values, d_safe and d_elbow in [0, 2] m, ‖object_in_hand‖ ≤ 1 m, a unit
/// object_orientation_in_hand (within 1e-3) and an equality value within 10 m (TaskLimits).
template <typename Scalar>
[[nodiscard]] Validation validate(const Task<Scalar>& t) {
  using L = TaskLimits;
  using std::abs;
  using std::isfinite;
  const auto out_of_range = [](const char* what, Scalar v, const char* range) {
    std::ostringstream os;
    os << what << v << " m is outside the plausible range " << range << " m";
    return os.str();
  };
  if (t.region.empty()) return {"task.region", "the region is empty (no halfspace given)"};
  for (int i = 0; i < t.region.size(); ++i)
    if (!(abs(t.region.offset(i)) <= Scalar(L::kMaxExtent)))
      return {"task.region.halfspaces[" + std::to_string(i) + "]",
              out_of_range("offset ", t.region.offset(i), "[-10, 10]")};
  if (!isfinite(t.d_safe) || t.d_safe < Scalar(0))
    return {"task.d_safe", "must be finite and non-negative"};
  if (t.d_safe > Scalar(L::kMaxDistance))
    return {"task.d_safe", out_of_range("", t.d_safe, "[0, 2]")};
  if (!isfinite(t.d_elbow) || t.d_elbow < Scalar(0))
    return {"task.d_elbow", "must be finite and non-negative"};
  if (t.d_elbow > Scalar(L::kMaxDistance))
    return {"task.d_elbow", out_of_range("", t.d_elbow, "[0, 2]")};
  // A squared norm below 0.99 L² is finite and within the limit: the overflow-safe norm only
  // for the rest (as in validate(Anthropometry)).
  if (!(t.object_in_hand.squaredNorm() <
        Scalar(0.99 * L::kMaxObjectInHand * L::kMaxObjectInHand))) {
    if (!all_finite(t.object_in_hand)) return {"task.object_in_hand", "must be finite"};
    if (scaled_norm(t.object_in_hand) > Scalar(L::kMaxObjectInHand))
      return {"task.object_in_hand",
              out_of_range("length ", scaled_norm(t.object_in_hand), "[0, 1]")};
  }
  if (!all_finite(t.object_orientation_in_hand.coeffs()))
    return {"task.object_in_hand.orientation", "must be finite"};
  if (!(abs(t.object_orientation_in_hand.norm() - Scalar(1)) <= Scalar(L::kQuaternionTolerance))) {
    std::ostringstream os;
    os << "not a unit quaternion (norm " << t.object_orientation_in_hand.norm() << ", tolerance "
       << L::kQuaternionTolerance << ")";
    return {"task.object_in_hand.orientation", os.str()};
  }
  if (t.equality && !isfinite(t.equality->value)) return {"task.equality.value", "must be finite"};
  if (t.equality && abs(t.equality->value) > Scalar(L::kMaxExtent))
    return {"task.equality.value", out_of_range("", t.equality->value, "[-10, 10]")};
  return {};
}

}  // namespace ergohand
