// SPDX-License-Identifier: BSD-3-Clause
/// @file
/// Where the robot's gripper must be to hand the object over (docs/handover.md): the
/// robot-agnostic composition
///
///     R_T_G = R_T_B · B_T_H(q*) · H_T_obj · obj_T_G                               (1)
///
/// plus an approach and a retreat pose backed off along the gripper's approach axis (+z of G,
/// pointing from the gripper towards the object): `R_T_G · TransZ(−d)`. Every result is a
/// proper rigid transform (rotation re-orthonormalised, bottom row exactly 0 0 0 1).
#pragma once

#include <ergohand/task.hpp>
#include <ergohand/types.hpp>

#include <Eigen/Geometry>
#include <Eigen/SVD>

#include <cmath>
#include <sstream>
#include <string>

namespace ergohand {

/// Plausibility ranges of a handover scene (docs/handover.md §3). Bounds are inclusive.
struct HandoverLimits {
  /// Largest deviation of a rotation block from orthonormality, max |RᵀR − I|, and of the
  /// bottom row from 0 0 0 1. Anything within it is re-orthonormalised.
  static constexpr double kRotationTolerance = 1e-3;
  static constexpr double kMaxRobotToBody = 10.0;  ///< [m] largest ‖R_p_B‖: robot and person
  static constexpr double kMaxHandInBody = 3.0;    ///< [m] largest ‖B_p_H‖ (reach is about 1 m)
  static constexpr double kMaxObjectInHand = TaskLimits::kMaxObjectInHand;  ///< [m] ‖H_p_obj‖
  static constexpr double kMaxGripperInObject = 0.5;  ///< [m] largest ‖obj_p_G‖
  static constexpr double kMaxBackOff = 0.5;          ///< [m] largest approach / retreat distance
};

/// The fixed transforms of a handover and the back-off distances (docs/handover.md §2).
template <typename Scalar>
struct HandoverScene {
  /// Pose of the body frame B in the robot base frame R, from calibration (docs/model.md §1).
  Isometry3<Scalar> R_T_B{Isometry3<Scalar>::Identity()};
  /// Pose of the object frame obj in the hand frame H (see object_pose_in_hand()).
  Isometry3<Scalar> H_T_obj{Isometry3<Scalar>::Identity()};
  /// Pose of the gripper TCP G (pad centre) in obj: where the gripper holds the object.
  Isometry3<Scalar> obj_T_G{Isometry3<Scalar>::Identity()};
  Scalar approach_distance{Scalar(0.10)};  ///< [m] back-off of the approach pose along −z_G
  Scalar retreat_distance{Scalar(0.10)};   ///< [m] back-off of the retreat pose along −z_G
};

/// The gripper poses of one handover, all `R_T_G` (G in R).
template <typename Scalar>
struct HandoverTarget {
  Isometry3<Scalar> grasp{Isometry3<Scalar>::Identity()};     ///< Eq. (1): where G hands over
  Isometry3<Scalar> approach{Isometry3<Scalar>::Identity()};  ///< grasp · TransZ(−approach)
  Isometry3<Scalar> retreat{Isometry3<Scalar>::Identity()};   ///< grasp · TransZ(−retreat)
  Isometry3<Scalar> R_T_obj{Isometry3<Scalar>::Identity()};   ///< the object's pose in R
};

using HandoverScened = HandoverScene<double>;
using HandoverTargetd = HandoverTarget<double>;

/// Checks that `T` is a finite rigid transform: rotation block within
/// HandoverLimits::kRotationTolerance of orthonormal with determinant > 0, bottom row 0 0 0 1
/// within the same tolerance, and ‖translation‖ ≤ `max_translation` [m].
/// @param field names `T` in the message (`scene.R_T_B`)
template <typename Scalar>
[[nodiscard]] Validation validate_rigid_transform(const Isometry3<Scalar>& T,
                                                  const std::string& field,
                                                  double max_translation) {
  using std::abs;
  const Eigen::Matrix<Scalar, 4, 4>& M = T.matrix();
  if (!all_finite(M)) return {field, "must be finite"};
  const auto tol = Scalar(HandoverLimits::kRotationTolerance);
  const Matrix3<Scalar> R = M.template topLeftCorner<3, 3>();
  const Scalar deviation = (R.transpose() * R - Matrix3<Scalar>::Identity()).cwiseAbs().maxCoeff();
  const auto fmt = [](auto v) {
    std::ostringstream os;
    os << v;
    return os.str();
  };
  if (!(deviation <= tol))
    return {field + ".rotation",
            "not a rotation: max |RᵀR − I| is " + fmt(deviation) + " (tolerance " + fmt(tol) + ")"};
  if (!(R.determinant() > Scalar(0)))
    return {field + ".rotation", "not a proper rotation: its determinant is negative"};
  const Eigen::Matrix<Scalar, 1, 4> bottom(Scalar(0), Scalar(0), Scalar(0), Scalar(1));
  if (!((M.row(3) - bottom).cwiseAbs().maxCoeff() <= tol))
    return {field, "the bottom row of the homogeneous matrix is not 0 0 0 1"};
  const Scalar d = M.template topRightCorner<3, 1>().stableNorm();
  if (!(d <= Scalar(max_translation)))
    return {field + ".position", "distance " + fmt(d) + " m is outside the plausible range [0, " +
                                     fmt(max_translation) + "] m"};
  return {};
}

/// The proper rigid transform nearest to `T`: its rotation block replaced by the nearest
/// rotation in the Frobenius norm (polar decomposition U·Vᵀ of the SVD), its translation kept,
/// its bottom row set to exactly 0 0 0 1. @pre the rotation block has a positive determinant
template <typename Scalar>
[[nodiscard]] Isometry3<Scalar> orthonormalised(const Isometry3<Scalar>& T) {
  const Matrix3<Scalar> M = T.matrix().template topLeftCorner<3, 3>();
  const Eigen::JacobiSVD<Matrix3<Scalar>> svd(M, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Isometry3<Scalar> out = Isometry3<Scalar>::Identity();
  out.linear() = svd.matrixU() * svd.matrixV().transpose();
  out.translation() = T.matrix().template topRightCorner<3, 1>();
  return out;
}

/// `T · TransZ(−d)`: the pose backed off by `d` [m] along its own −z axis (for a gripper pose,
/// away from the object it approaches), same orientation.
template <typename Scalar>
[[nodiscard]] Isometry3<Scalar> backed_off(const Isometry3<Scalar>& T, Scalar d) {
  Isometry3<Scalar> out = T;
  out.translation() = T.translation() - d * T.linear().col(2);
  return out;
}

/// Checks a scene: every transform a rigid one (validate_rigid_transform) with ‖R_p_B‖ ≤ 10 m,
/// ‖H_p_obj‖ ≤ 1 m, ‖obj_p_G‖ ≤ 0.5 m; the approach and retreat distances finite and in
/// [0, 0.5] m (HandoverLimits). Fields are `scene.<member>`.
template <typename Scalar>
[[nodiscard]] Validation validate(const HandoverScene<Scalar>& s) {
  using L = HandoverLimits;
  if (Validation v = validate_rigid_transform(s.R_T_B, "scene.R_T_B", L::kMaxRobotToBody); !v)
    return v;
  if (Validation v = validate_rigid_transform(s.H_T_obj, "scene.H_T_obj", L::kMaxObjectInHand); !v)
    return v;
  if (Validation v = validate_rigid_transform(s.obj_T_G, "scene.obj_T_G", L::kMaxGripperInObject);
      !v)
    return v;
  const std::pair<const char*, Scalar> distances[] = {
      {"scene.approach_distance", s.approach_distance},
      {"scene.retreat_distance", s.retreat_distance}};
  for (const auto& [name, d] : distances) {
    using std::isfinite;
    if (!isfinite(d)) return {name, "must be finite"};
    if (!(d >= Scalar(0) && d <= Scalar(L::kMaxBackOff))) {
      std::ostringstream os;
      os << d << " m is outside the plausible range [0, " << L::kMaxBackOff << "] m";
      return {name, os.str()};
    }
  }
  return {};
}

/// The object's pose in the hand frame, `H_T_obj`, from the task: translation
/// `task.object_in_hand`, rotation `task.object_orientation_in_hand` (normalised).
/// @pre validate(task) passed (finite, unit quaternion within TaskLimits::kQuaternionTolerance)
template <typename Scalar>
[[nodiscard]] Isometry3<Scalar> object_pose_in_hand(const Task<Scalar>& task) {
  Isometry3<Scalar> T = Isometry3<Scalar>::Identity();
  T.linear() = task.object_orientation_in_hand.normalized().toRotationMatrix();
  T.translation() = task.object_in_hand;
  return T;
}

/// Eq. (1) and the back-off poses for one scene and many hand poses (an online session's
/// every sample): the scene is validated and its fixed transforms orthonormalised once, so a
/// call does half the work of handover_target() and gives the same result to the last bit.
template <typename Scalar>
class HandoverTargeter {
 public:
  /// @throws Error naming the field (`scene.R_T_B.rotation`, ...) when validate(scene) fails
  explicit HandoverTargeter(const HandoverScene<Scalar>& scene)
      : R_T_B_(orthonormalised(checked(scene).R_T_B)),  // validated before anything else
        H_T_obj_(orthonormalised(scene.H_T_obj)),
        obj_T_G_(orthonormalised(scene.obj_T_G)),
        approach_distance_(scene.approach_distance),
        retreat_distance_(scene.retreat_distance) {}

  /// The target for the hand pose `B_T_H` (Solution::hand_pose).
  /// Real-time: no (throws; validation builds strings on failure only, but is not bounded).
  /// @throws Error naming `hand_pose` (`hand_pose.position`, ...) when `B_T_H` fails
  ///         validate_rigid_transform (‖B_p_H‖ ≤ 3 m)
  [[nodiscard]] HandoverTarget<Scalar> operator()(const Isometry3<Scalar>& B_T_H) const {
    validate_rigid_transform(B_T_H, "hand_pose", HandoverLimits::kMaxHandInBody).throw_if_invalid();
    HandoverTarget<Scalar> t;
    t.R_T_obj = orthonormalised(Isometry3<Scalar>(R_T_B_ * orthonormalised(B_T_H) * H_T_obj_));
    t.grasp = orthonormalised(Isometry3<Scalar>(t.R_T_obj * obj_T_G_));
    t.approach = backed_off(t.grasp, approach_distance_);
    t.retreat = backed_off(t.grasp, retreat_distance_);
    return t;
  }

 private:
  static const HandoverScene<Scalar>& checked(const HandoverScene<Scalar>& scene) {
    validate(scene).throw_if_invalid();
    return scene;
  }

  // The scene's transforms, orthonormalised.
  Isometry3<Scalar> R_T_B_;    // NOLINT(readability-identifier-naming): frames
  Isometry3<Scalar> H_T_obj_;  // NOLINT(readability-identifier-naming): frames
  Isometry3<Scalar> obj_T_G_;  // NOLINT(readability-identifier-naming): frames
  Scalar approach_distance_, retreat_distance_;
};

/// Eq. (1) and the back-off poses for the hand pose `B_T_H` (Solution::hand_pose); for many
/// hand poses of one scene, HandoverTargeter does the scene's part once.
/// Real-time: no (throws; validation builds strings on failure only, but is not bounded).
/// @throws Error naming the field (`scene.R_T_B.rotation`, `hand_pose.position`, ...) when the
///         scene or `B_T_H` fails validate() / validate_rigid_transform (‖B_p_H‖ ≤ 3 m)
template <typename Scalar>
[[nodiscard]] HandoverTarget<Scalar> handover_target(const HandoverScene<Scalar>& scene,
                                                     const Isometry3<Scalar>& B_T_H) {
  return HandoverTargeter<Scalar>(scene)(B_T_H);
}

}  // namespace ergohand
