// SPDX-License-Identifier: BSD-3-Clause
/// @file
/// `ergohand_panda target` (docs/panda.md §9): where the gripper must be for a handover
/// (handover_target.hpp, Eq. 1 of docs/handover.md) and whether the Panda reaches it (IK within
/// the joint limits with the 2° margin, redundancy toward q_ref).
#pragma once

#include "../ik.hpp"
#include "../json.hpp"

#include <string>

namespace ergohand::panda::app {

/// A parsed `target` request.
struct TargetRequest {
  Scene scene;
  Isometry3d B_T_H{Isometry3d::Identity()};  ///< the hand pose in B
  Joints q_ref{libfranka_start_posture()};   ///< IK's reference posture and seed [rad]
};

/// The hand pose: `hand_pose` (a pose in B) or `solution` (an `ergohand solve` answer whose
/// status is "optimal"; its `hand_pose` is taken), exactly one of them.
[[nodiscard]] inline Isometry3d read_hand_pose(const json& request) {
  const json* hand = find_member(request, "hand_pose");
  const json* solution = find_member(request, "solution");
  if ((hand != nullptr) == (solution != nullptr))
    throw Failure("hand_pose",
                  "give either hand_pose (a pose in B) or solution (an ergohand "
                  "solve answer), exactly one");
  std::string field = "hand_pose";
  if (solution) {
    expect_object(*solution, "solution");
    if (const json* status = find_member(*solution, "status")) {
      const std::string s = cli::read_string(*status, "solution.status");
      if (s != "optimal")
        throw Failure("solution.status",
                      "is " + cli::quote(s) + ": only an optimal solution's hand pose is a target");
    }
    hand = &require_member(*solution, "solution", "hand_pose");
    field = "solution.hand_pose";
  }
  const Isometry3d T = read_pose(*hand, field);
  if (const Validation v = validate_rigid_transform(T, field, HandoverLimits::kMaxHandInBody); !v)
    throw Failure(v.field, v.reason);
  return T;
}

[[nodiscard]] inline TargetRequest read_target_request(const json& request) {
  TargetRequest r;
  r.scene = read_scene(request, true);
  r.B_T_H = read_hand_pose(request);
  if (const json* q = find_member(request, "q_ref_deg")) r.q_ref = read_joints_deg(*q, "q_ref_deg");
  return r;
}

/// The answer: R_T_G, approach, retreat (poses of G in R), reachable, q_deg (null when not
/// reachable), joint_margins_deg, position_error_m, rotation_error_deg (of the IK at the
/// target), and message ("reachable" or why not). `reachable` needs both the target and the
/// approach pose within the limits (the move goes through both).
[[nodiscard]] inline json run_target(const json& request) {
  const TargetRequest r = read_target_request(request);
  const HandoverTargetd t = handover_target(r.scene.handover, r.B_T_H);
  IkOptions ik;
  ik.q_ref = r.q_ref;
  const Reachability at = check_reachability(t.grasp, r.scene.F_T_G, r.q_ref, ik);
  bool reachable = at.reachable;
  std::string message = at.reachable ? "reachable" : "target: " + at.message;
  if (reachable) {
    IkOptions near = ik;
    near.q_ref = at.ik.q;
    const Reachability ap = check_reachability(t.approach, r.scene.F_T_G, at.ik.q, near);
    if (!ap.reachable) {
      reachable = false;
      message = "approach: " + ap.message;
    }
  }
  json answer = {{"R_T_G", cli::pose_to_json(t.grasp)},
                 {"approach", cli::pose_to_json(t.approach)},
                 {"retreat", cli::pose_to_json(t.retreat)},
                 {"reachable", reachable}};
  answer["q_deg"] = reachable ? joints_deg_json(at.ik.q) : json(nullptr);
  answer["joint_margins_deg"] = joints_deg_json(at.ik.margins);
  answer["position_error_m"] = at.ik.position_error_m;
  answer["rotation_error_deg"] = rad_to_deg(at.ik.rotation_error_rad);
  answer["message"] = message;
  return answer;
}

}  // namespace ergohand::panda::app
