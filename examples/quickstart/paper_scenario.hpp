// SPDX-License-Identifier: BSD-3-Clause
/// @file
/// The handover scenario of Lagomarsino et al. ("Mitigating Compensatory Movements in
/// Prosthesis Users via Adaptive Collaborative Robotics"), shared by the quickstart and the
/// solver benchmarks: the scene, the paper's parameters and one problem per (subject, y_task).
#pragma once

#include <ergohand/ergohand.hpp>

#include <array>

namespace ergohand::paper {

// --- The scene ------------------------------------------------------------------------------
// The robot (a Panda) stands on a 0.75 m table, facing the user, its base 0.90 m in front of
// the user's pelvis. R_T_B (pose of the body frame B in the robot base frame R) would come
// from calibration; here it follows from that layout: B's x (the user's forward) is R's −x.
inline constexpr double kTableHeight = 0.75;  ///< [m] robot base above the floor
inline constexpr double kUserDistance =
    0.90;  ///< [m] user's L5/S1 from the robot base, along R's x
/// L5/S1 height above the floor, estimated as 0.55 × stature (not a Drillis–Contini ratio).
inline constexpr double kL5HeightRatio = 0.55;

inline Isometry3d robot_T_body(double stature) {
  Isometry3d R_T_B = Isometry3d::Identity();
  R_T_B.linear() = Eigen::AngleAxisd(kPi<double>, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  R_T_B.translation() = Vector3d(kUserDistance, 0.0, kL5HeightRatio * stature - kTableHeight);
  return R_T_B;
}

/// Table-top task region, in the robot frame: where the Panda can comfortably present an
/// object above the table, from 0.30 m to 0.80 m in front of its base (towards the user),
/// 0.50 m to either side, from 5 cm to 60 cm above the table.
inline TaskRegiond table_top_region(const Isometry3d& R_T_B) {
  return box_region_in_robot_frame<double>(R_T_B, Vector3d(0.30, -0.50, 0.05),
                                           Vector3d(0.80, 0.50, 0.60));
}

/// The faces in the order box_region_in_robot_frame creates them (+x, −x, +y, −y, +z, −z of R).
inline constexpr std::array<const char*, 6> kRegionFaceNames{
    "region: <= 0.80 m from robot", "region: >= 0.30 m from robot", "region: robot's left edge",
    "region: robot's right edge",   "region: 0.60 m above table",   "region: 5 cm above table"};

// --- The paper's parameters -----------------------------------------------------------------
inline constexpr double kAlpha = 0.10;
inline constexpr double kZetaDeg = 5.0;
inline constexpr double kDSafe = 0.20;                               ///< [m]
inline constexpr double kDElbow = 0.25;                              ///< [m]
inline constexpr std::array<double, 2> kStatures{1.83, 1.58};        ///< [m] the two subjects
inline constexpr std::array<double, 3> kYTasks{0.05, -0.20, -0.45};  ///< [m] object's y in B
/// The object sits in the hand 8 cm beyond the wrist, 3 cm towards the palm (hand frame).
inline const Vector3d kObjectInHand(0.0, 0.03, -0.08);

/// The robot's grip on the object (docs/handover.md §1): the gripper comes at the object from
/// the robot's side, its approach axis z_G = (cos 30°, 0, −sin 30°) in R (towards the person,
/// who sits at +x, tilted 30° down), its fingers closing along R's y (sideways); G sits at the
/// object's origin. The tilt matters: straight horizontal (0°), one of the six targets (the
/// 1.58 m subject at y_task = +0.05 m, 0.29 m above the base) has no IK solution inside the
/// Panda's limits; from 30° down all six are reached with ≥ 17° to spare at every joint. The
/// object's orientation in R depends on the hand pose, so obj_T_G = R_T_objᵀ·R_R_G is computed
/// per handover from `R_T_obj` (handover_target(...).R_T_obj, with any grip).
inline constexpr double kGripTiltDeg = 30.0;
inline Isometry3d grip_from_robot_side(const Isometry3d& R_T_obj) {
  Eigen::Matrix3d R_R_G;  // horizontal: x_G = −z_R, y_G = y_R, z_G = x_R; then tilted about y_R
  R_R_G.col(0) = -Vector3d::UnitZ();
  R_R_G.col(1) = Vector3d::UnitY();
  R_R_G.col(2) = Vector3d::UnitX();
  R_R_G = Eigen::AngleAxisd(deg_to_rad(kGripTiltDeg), Vector3d::UnitY()).toRotationMatrix() * R_R_G;
  Isometry3d obj_T_G = Isometry3d::Identity();
  obj_T_G.linear() = R_T_obj.linear().transpose() * R_R_G;
  return obj_T_G;
}

/// What the motion-capture suit reports while the user reaches with compensation [rad]:
/// trunk bent 25° forward, arm abducted 40° (elbow lifted sideways), little elbow flexion,
/// wrist held by the prosthesis in 10° extension.
inline JointVectord measured_posture() {
  JointVectord q_deg;
  q_deg << 25, 40, 35, 15, 55, 35, -10, 5;
  return deg_to_rad(q_deg);
}

/// The paper's problem for one subject (right arm, wrist blocked) and one lateral object
/// position, with the measured posture q_measured [rad].
inline HandoverProblemd problem(double stature, double y_task,
                                const JointVectord& q_measured = measured_posture()) {
  HandoverProblemd p;
  p.arm = make_arm_model(from_stature(stature));
  p.impairment = impairment_wrist_blocked();
  p.range_of_motion = rom_nasa_std_3000();
  p.terms.q_measured = q_measured;
  p.terms.alpha = kAlpha;
  p.zeta = deg_to_rad(kZetaDeg);
  p.task.region = table_top_region(robot_T_body(stature));
  p.task.equality = CoordinateEquality<double>{Axis::Y, y_task};
  p.task.d_safe = kDSafe;
  p.task.d_elbow = kDElbow;
  p.task.object_in_hand = kObjectInHand;
  return p;
}

}  // namespace ergohand::paper
