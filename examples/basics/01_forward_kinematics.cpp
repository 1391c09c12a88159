// SPDX-License-Identifier: BSD-3-Clause
// 01: forward kinematics of one posture.
//
// A right arm scaled from a stature of 1.75 m, in a reaching posture. Forward kinematics gives
// every joint centre and segment frame in the body frame B (x forward, y left, z up, origin at
// L5/S1; docs/model.md §1), and a point Jacobian tells how the hand moves per joint.
#include <ergohand/arm_model.hpp>
#include <ergohand/types.hpp>

#include <cstdio>

using namespace ergohand;

int main() {
  // The model is built once (setup time: may throw ergohand::Error on bad anthropometry).
  const ArmModeld model = make_arm_model(from_stature(1.75));

  // q in the order of docs/model.md §2, degrees converted to radians.
  const JointVectord q = deg_to_rad(JointVectord(10, 20, 60, 10, 70, 30, 0, 0));

  // Per posture: no allocation, no exception (Real-time: yes).
  ArmFrames<double> frames;
  forward_kinematics(model, q, frames);

  const char* names[] = {"L5/S1", "shoulder", "elbow", "wrist"};
  const Landmark landmarks[] = {Landmark::L5S1, Landmark::Shoulder, Landmark::Elbow,
                                Landmark::Wrist};
  std::printf("joint centres in B [m]:\n");
  for (int i = 0; i < 4; ++i) {
    const Vector3d& p = landmark(frames, landmarks[i]);
    std::printf("  %-9s % .3f % .3f % .3f\n", names[i], p.x(), p.y(), p.z());
  }

  // An object held 3 cm in front of the palm and 8 cm beyond the wrist, in the hand frame H.
  const Vector3d H_p_obj(0.0, 0.03, -0.08);
  const Vector3d B_p_obj = segment_point(frames, Segment::Hand, H_p_obj);
  std::printf("object in B [m]:  % .3f % .3f % .3f\n", B_p_obj.x(), B_p_obj.y(), B_p_obj.z());

  // d(B_p_obj)/dq: column i is the object's velocity per rad/s of joint i.
  PointJacobian<double> J;
  point_jacobian(frames, Segment::Hand, B_p_obj, J);
  for (int i = 0; i < kNumJoints; ++i)
    std::printf("  q%d %-27s |dp/dq| = %.3f m/rad\n", i + 1, joint_name(i), J.col(i).norm());

  const Isometry3d B_T_H = hand_pose(frames);
  std::printf("hand z axis in B: % .3f % .3f % .3f\n", B_T_H.linear()(0, 2), B_T_H.linear()(1, 2),
              B_T_H.linear()(2, 2));
  return 0;
}
