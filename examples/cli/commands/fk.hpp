// SPDX-License-Identifier: BSD-3-Clause
/// @file
/// `ergohand fk`: forward kinematics of one posture (docs/cli.md, "ergohand fk").
#pragma once

#include "../help.hpp"
#include "../json/model.hpp"
#include "../json/write.hpp"
#include "requests.hpp"

namespace ergohand::cli {

/// A forward-kinematics request.
struct FkRequest {
  ArmModeld arm;
  JointVectord q{JointVectord::Zero()};  ///< [rad]
  ObjectInHand object_in_hand;           ///< H_T_obj: H_p_obj [m] and H_R_obj
};

[[nodiscard]] inline FkRequest read_fk_request(const json& request) {
  FkRequest r{read_arm(request), JointVectord::Zero(), ObjectInHand{}};
  r.q = read_joints_deg(request, "q_deg");
  r.object_in_hand = read_object_in_hand(request, "");
  return r;
}

/// Joint centres, hand pose, object position and object pose (B_T_H · H_T_obj) in B.
[[nodiscard]] inline json run_fk(const json& request) {
  const FkRequest r = read_fk_request(request);
  ArmFrames<double> frames;
  forward_kinematics(r.arm, r.q, frames);
  Isometry3d H_T_obj = Isometry3d::Identity();
  H_T_obj.linear() = r.object_in_hand.orientation.toRotationMatrix();
  H_T_obj.translation() = r.object_in_hand.position;
  return {
      {"shoulder", to_json(landmark(frames, Landmark::Shoulder))},
      {"elbow", to_json(landmark(frames, Landmark::Elbow))},
      {"wrist", to_json(landmark(frames, Landmark::Wrist))},
      {"hand_pose", pose_to_json(hand_pose(frames))},
      {"object_position", to_json(segment_point(frames, Segment::Hand, r.object_in_hand.position))},
      {"object_pose", pose_to_json(hand_pose(frames) * H_T_obj)}};
}

/// Registers `ergohand fk`.
inline void register_fk(CLI::App& app, Runner& runner) {
  add_request_command(
      app, "fk", fk_help, [](const RequestOptions& o) { return run_requests(run_fk, o); }, runner);
}

}  // namespace ergohand::cli
