// SPDX-License-Identifier: BSD-3-Clause
/// @file
/// Definitions for pose.hpp: MVN's joint-angle recipe (docs/xsens.md, "MVN's joint angles,
/// recomputed"), the body frame B, segment vectors, and the `euler` and `fit` mappings to the
/// model's q (docs/model.md §2; docs/xsens.md, "The mappings").
#pragma once

#include <ergohand/anthropometry.hpp>
#include <ergohand/arm_model.hpp>
#include <ergohand/posture_fit.hpp>
#include <ergohand/types.hpp>
#include "pose.hpp"
#include "segments.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace ergohand::xsens {

namespace detail {

inline bool is_right_arm(SegmentId s) noexcept {
  return s == SegmentId::RightShoulder || s == SegmentId::RightUpperArm ||
         s == SegmentId::RightForeArm || s == SegmentId::RightHand;
}
inline bool is_left_arm(SegmentId s) noexcept {
  return s == SegmentId::LeftShoulder || s == SegmentId::LeftUpperArm ||
         s == SegmentId::LeftForeArm || s == SegmentId::LeftHand;
}

/// The matrix whose columns are `x`, `y`, `z`.
inline Matrix3<double> columns(const Vector3d& x, const Vector3d& y, const Vector3d& z) noexcept {
  Matrix3<double> M;
  M << x, y, z;
  return M;
}
/// Rx(+90°), exactly: columns +x, +z, −y.
inline Matrix3<double> rot_x90() noexcept {
  return columns(Vector3d::UnitX(), Vector3d::UnitZ(), -Vector3d::UnitY());
}
/// Ry(±90°), exactly: columns ∓z, +y, ±x.
inline Matrix3<double> rot_y90(double sign) noexcept {
  return columns(-sign * Vector3d::UnitZ(), Vector3d::UnitY(), sign * Vector3d::UnitX());
}

/// K_s: columns are the anatomical X, Y, Z axes in segment s's own MVN axes (docs/xsens.md,
/// "Frames").
inline Matrix3<double> anatomical_constant(SegmentId s, FrameConvention c) noexcept {
  if (c == FrameConvention::V3) return rot_x90();  // v3: every segment (left arm unverified)
  const Vector3d x = Vector3d::UnitX(), y = Vector3d::UnitY(), z = Vector3d::UnitZ();
  switch (s) {
    case SegmentId::RightUpperArm:
      return Matrix3<double>::Identity();
    case SegmentId::RightForeArm:
    case SegmentId::RightHand:
      return rot_y90(1.0);  // [−z, +y, +x]
    case SegmentId::LeftUpperArm:
      return columns(x, -y, -z);  // Rx(180°)
    case SegmentId::LeftForeArm:
    case SegmentId::LeftHand:
      return columns(-z, -y, -x);
    default:
      return rot_x90();
  }
}

/// MVN's sign of each reported component for the joint whose distal segment is `child`
/// (docs/xsens.md, "MVN's joint angles, recomputed"): trunk (+, +, −), right arm (−, +, +), left
/// arm (+, −, +).
inline Vector3d reported_signs(SegmentId child) noexcept {
  if (is_right_arm(child)) return {-1, 1, 1};
  if (is_left_arm(child)) return {1, -1, 1};
  return {1, 1, -1};
}

/// R = Rz(γ)·Rx(α)·Ry(β) → (α, β, γ) [rad].
inline Vector3d euler_zxy(const Matrix3<double>& R) noexcept {
  using std::asin;
  using std::atan2;
  return {asin(std::clamp(R(2, 1), -1.0, 1.0)), atan2(-R(2, 0), R(2, 2)), atan2(-R(0, 1), R(1, 1))};
}
/// R = Rx(α)·Rz(γ)·Ry(β) → (α, β, γ) [rad].
inline Vector3d euler_xzy(const Matrix3<double>& R) noexcept {
  using std::asin;
  using std::atan2;
  return {atan2(R(2, 1), R(1, 1)), atan2(R(0, 2), R(0, 0)), asin(std::clamp(-R(0, 1), -1.0, 1.0))};
}

/// MVN-convention angles (x, y, z) [rad] of `child` relative to `parent`.
inline Vector3d relative_angles(const MvnPose& pose, SegmentId parent, SegmentId child,
                                EulerOrder order, FrameConvention c) noexcept {
  const Matrix3<double> R =
      anatomical_frame(pose, parent, c).transpose() * anatomical_frame(pose, child, c);
  const Vector3d e = order == EulerOrder::ZXY ? euler_zxy(R) : euler_xzy(R);
  return e.cwiseProduct(reported_signs(child));
}

/// Anatomical axes (forward, up, right) of a segment in zero pose, written in B: Rx(+90°).
inline Matrix3<double> anatomical_in_b() noexcept { return rot_x90(); }

}  // namespace detail

inline Matrix3<double> anatomical_frame(const MvnPose& pose, SegmentId s,
                                        FrameConvention convention) noexcept {
  return pose.q(s).toRotationMatrix() * detail::anatomical_constant(s, convention);
}

inline Vector3d joint_angles_deg(const MvnPose& pose, JointId joint, EulerOrder order,
                                 FrameConvention convention) noexcept {
  const JointSegments js = joint_segments(joint);
  return rad_to_deg(detail::relative_angles(pose, js.parent, js.child, order, convention));
}

inline Isometry3d body_frame(const MvnPose& pose, FrameConvention convention) noexcept {
  const Vector3d forward = anatomical_frame(pose, SegmentId::Pelvis, convention).col(0);
  Vector3d x(forward.x(), forward.y(), 0.0);
  const double n = x.norm();
  x = n > 1e-9 ? Vector3d(x / n) : Vector3d::UnitX();  // pelvis pointing straight up or down
  Isometry3d G_T_B = Isometry3d::Identity();
  G_T_B.linear().col(0) = x;
  G_T_B.linear().col(1) = Vector3d::UnitZ().cross(x);
  G_T_B.linear().col(2) = Vector3d::UnitZ();
  G_T_B.translation() = pose.p(SegmentId::L5);
  return G_T_B;
}

inline Anthropometryd segment_vectors(const std::array<Vector3d, kSegmentCount>& tpose_origin,
                                      double hand_length, Side side, double carrying_angle) {
  const ArmSegments arm = arm_segments(side);
  const auto o = [&](SegmentId s) -> const Vector3d& { return tpose_origin[segment_index(s)]; };
  const FrameConvention v4 = FrameConvention::V4;
  const Matrix3<double> C = detail::anatomical_in_b();
  // In the identity pose every segment frame is G; a vector's anatomical coordinates are
  // Kᵀ·v. At the model's zero (MVN zero, elbow pronated +90° to palms-to-thighs) the upper arm's
  // anatomical frame is C in B and the forearm's is C·Ry(±90°).
  const double pronation_sign = detail::reported_signs(arm.forearm).y();
  Anthropometryd a;
  a.shoulder_from_l5 = o(arm.upper_arm) - o(SegmentId::L5);
  a.elbow_from_shoulder = C * detail::anatomical_constant(arm.upper_arm, v4).transpose() *
                          (o(arm.forearm) - o(arm.upper_arm));
  a.wrist_from_elbow = C * detail::rot_y90(pronation_sign) *
                       detail::anatomical_constant(arm.forearm, v4).transpose() *
                       (o(arm.hand) - o(arm.forearm));
  a.hand_length = hand_length;
  a.carrying_angle = carrying_angle;
  validate(a, side).throw_if_invalid();
  return a;
}

/// Parent frame of the shoulder angles in the euler mapping.
enum class ShoulderParent {
  /// T8's anatomical frame with only its flexion against B kept (the model's trunk frame at q1);
  /// equal to T8 whenever T8 neither bends sideways nor twists against the pelvis heading.
  TrunkFlexion,
  T8,  ///< T8's anatomical frame itself
};

/// The euler mapping of one frame (docs/model.md §2; docs/xsens.md, "The mappings"):
/// q1 = flexion of T8 relative to B (ZXY z, trunk sign); q2, q3, q4 = shoulder XZY x, z, y of
/// the upper arm relative to T8 (see ShoulderParent); q5 = elbow ZXY z, q6 = elbow y − 90°;
/// q7 = wrist ZXY z, q8 = wrist x. MVN's signs (docs/xsens.md, eq. 2) are the model's signs.
/// @param[out] elbow_valgus optional: the elbow's ZXY x [rad], the frame's estimate of γ
/// Real-time: yes.
[[nodiscard]] inline JointVectord euler_mapping(
    const MvnPose& pose, Side side, FrameConvention c, double* elbow_valgus = nullptr,
    ShoulderParent shoulder_parent = ShoulderParent::TrunkFlexion) noexcept {
  const ArmSegments arm = arm_segments(side);
  JointVectord q;
  // Trunk: T8's anatomical frame relative to B's (gravity and pelvis heading), trunk signs.
  const Matrix3<double> A_B = body_frame(pose, c).linear() * detail::anatomical_in_b();
  const Matrix3<double> R_trunk = A_B.transpose() * anatomical_frame(pose, SegmentId::T8, c);
  q(0) = -detail::euler_zxy(R_trunk).z();
  // Shoulder relative to T8 reduced to its flexion: the model's one-joint trunk cannot bend
  // sideways or twist, so T8's lateral bend and axial rotation against B go into the shoulder
  // angles (with T8 itself as the parent the arm would inherit them as a position error).
  const Matrix3<double> A_trunk =
      shoulder_parent == ShoulderParent::T8
          ? anatomical_frame(pose, SegmentId::T8, c)
          : Matrix3<double>(A_B * Eigen::AngleAxisd(-q(0), Vector3d::UnitZ()).toRotationMatrix());
  const Vector3d sh =
      detail::euler_xzy(A_trunk.transpose() * anatomical_frame(pose, arm.upper_arm, c))
          .cwiseProduct(detail::reported_signs(arm.upper_arm));
  q(1) = sh.x();
  q(2) = sh.z();
  q(3) = sh.y();
  const Vector3d el = detail::relative_angles(pose, arm.upper_arm, arm.forearm, EulerOrder::ZXY, c);
  q(4) = el.z();
  q(5) = el.y() - kPi<double> / 2;
  const Vector3d wr = detail::relative_angles(pose, arm.forearm, arm.hand, EulerOrder::ZXY, c);
  q(6) = wr.z();
  q(7) = wr.x();
  if (elbow_valgus) *elbow_valgus = el.x();
  return q;
}

/// The measured arm points relative to the shoulder and the shoulder relative to L5/S1, in B.
/// The hand point lies `hand_point_distance` distal of the wrist along the hand's long axis
/// (its anatomical −Y). Real-time: yes.
[[nodiscard]] inline PostureMeasurement<double> measured_points(
    const MvnPose& pose, Side side, FrameConvention c,
    double hand_point_distance = kHandPointDistance) noexcept {
  const ArmSegments arm = arm_segments(side);
  const Isometry3d G_T_B = body_frame(pose, c);
  const Matrix3<double> B_R_G = G_T_B.linear().transpose();
  const Vector3d& shoulder = pose.p(arm.upper_arm);
  const Vector3d hand_point =
      pose.p(arm.hand) - hand_point_distance * anatomical_frame(pose, arm.hand, c).col(1);
  PostureMeasurement<double> m;
  m.elbow_from_shoulder = B_R_G * (pose.p(arm.forearm) - shoulder);
  m.wrist_from_shoulder = B_R_G * (pose.p(arm.hand) - shoulder);
  m.hand_point_from_shoulder = B_R_G * (hand_point - shoulder);
  m.shoulder_from_l5 = B_R_G * (shoulder - pose.p(SegmentId::L5));
  return m;
}

/// Median of per-frame carrying-angle estimates [rad]; 0 for none. Setup-time (sorts a copy).
[[nodiscard]] inline double median(std::vector<double> values) {
  if (values.empty()) return 0.0;
  const std::size_t mid = values.size() / 2;
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(mid), values.end());
  const double upper = values[mid];
  if (values.size() % 2 == 1) return upper;
  const double lower =
      *std::max_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(mid));
  return 0.5 * (lower + upper);
}

/// Regularisation of q1 in the fit mapping [m/rad] (see PoseMapper::map).
inline constexpr double kTrunkPriorWeight = 0.5;

inline PoseMapper::PoseMapper(const MvnCalibration& calibration, Mapping mapping)
    : calibration_(calibration),
      mapping_(mapping),
      model_(make_arm_model(calibration.anthropometry, calibration.side)) {}

inline MappedPose PoseMapper::map(const MvnPose& pose) noexcept {
  const Side side = calibration_.side;
  const FrameConvention c = calibration_.convention;
  MappedPose out;
  out.q_euler = euler_mapping(pose, side, c, &out.elbow_valgus);
  const PostureMeasurement<double> m = measured_points(pose, side, c);
  PostureFitOptionsd options;
  // T8's flexion is measured directly; the shoulder's position relative to L5 also carries
  // spine and shoulder-girdle motion that the one-joint trunk cannot follow. So the trunk is
  // held firmly to the euler flexion (1 rad costs as much as a 0.5 m shoulder miss).
  options.prior_weight(0) = kTrunkPriorWeight;
  JointVectord start = out.q_euler;
  if (mapping_ == Mapping::Euler) {
    options.max_iterations = 0;  // residuals at the euler angles only
  } else if (has_previous_) {
    // Carry the previous frame's correction over: a better start than the euler angles alone.
    start = out.q_euler + (previous_q_ - previous_q_euler_);
  }
  const PostureFit<double> fit = fit_posture(model_, m, out.q_euler, start, options);
  if (fit.status == PostureFitStatus::InvalidInput) {
    out.q = out.q_euler;
    out.arm_residual = out.trunk_residual = std::numeric_limits<double>::quiet_NaN();
    has_previous_ = false;
    return out;
  }
  out.q = fit.q;
  out.arm_residual = fit.arm_residual;
  out.trunk_residual = fit.trunk_residual;
  const PostureMeasurement<double> model_points = posture_points(model_, out.q, kHandPointDistance);
  out.measured = {m.elbow_from_shoulder, m.wrist_from_shoulder, m.hand_point_from_shoulder};
  out.modelled = {model_points.elbow_from_shoulder, model_points.wrist_from_shoulder,
                  model_points.hand_point_from_shoulder};
  out.measured_shoulder_from_l5 = m.shoulder_from_l5;
  out.modelled_shoulder_from_l5 = model_points.shoulder_from_l5;
  previous_q_ = out.q;
  previous_q_euler_ = out.q_euler;
  has_previous_ = true;
  return out;
}

}  // namespace ergohand::xsens
