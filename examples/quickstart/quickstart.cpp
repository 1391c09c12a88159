// SPDX-License-Identifier: BSD-3-Clause
// Quickstart: the handover scenario of Lagomarsino et al. ("Mitigating Compensatory Movements
// in Prosthesis Users via Adaptive Collaborative Robotics").
//
// Two users, 1.83 m and 1.58 m tall, wear a finger prosthesis braced at the wrist, so wrist
// flexion and deviation are blocked. Each reaches for an object with visible compensation
// (trunk bent forward, elbow lifted sideways). For three lateral object positions the
// optimiser finds the posture that takes the object with the least compensation, and the
// program prints where the robot must present the object, how the hand will be oriented, the
// pose of the Panda's gripper that hands it over (Eq. (1) of the paper, with the grip of
// paper_scenario.hpp: the gripper comes at the object from the robot's side, 30° down) and
// whether the Panda reaches that pose within its joint limits.
#include "ik.hpp"  // examples/panda: the Panda's kinematics and reachability check
#include "paper_scenario.hpp"

#include <cstdio>
#include <string>

using namespace ergohand;
using namespace ergohand::paper;

namespace {

void print_joint_table(const JointVectord& q_m, const JointVectord& q_opt,
                       const RangeOfMotiond& bounds, const Impairmentd& W) {
  std::printf("    %-28s %9s %9s %9s   %s\n", "joint", "q_m", "q*", "change", "impaired bounds");
  for (int i = 0; i < kNumJoints; ++i) {
    std::printf("    q%d %-25s %8.1f° %8.1f° %+8.1f°   [%6.1f°, %6.1f°]%s\n", i + 1, joint_name(i),
                rad_to_deg(q_m(i)), rad_to_deg(q_opt(i)), rad_to_deg(q_opt(i) - q_m(i)),
                rad_to_deg(bounds.lower(i)), rad_to_deg(bounds.upper(i)),
                W.blocked(i) ? "  blocked" : "");
  }
}

std::string direction(const Vector3d& v) {
  // Names the dominant directions of a unit vector in B, e.g. "forward-down".
  const char* names[3][2] = {{"back", "forward"}, {"right", "left"}, {"down", "up"}};
  std::string out;
  for (int k = 0; k < 3; ++k) {
    if (std::abs(v(k)) < 0.35) continue;
    if (!out.empty()) out += "-";
    out += names[k][v(k) > 0 ? 1 : 0];
  }
  return out.empty() ? "oblique" : out;
}

void print_constraints(const Solution& s) {
  // Joint bounds with more than 20° to spare are left out; everything else is listed.
  std::printf("    constraint margins (>= 0 means satisfied):");
  int column = 0;
  for (int i = 0; i < s.constraints.count; ++i) {
    const auto& c = s.constraints.reports[static_cast<std::size_t>(i)];
    const bool angle = c.kind == ConstraintKind::LowerBound || c.kind == ConstraintKind::UpperBound;
    if (angle && c.margin > deg_to_rad(20.0)) continue;
    std::string name = angle ? std::string(c.kind == ConstraintKind::LowerBound ? "min " : "max ") +
                                   joint_name(c.index)
                             : std::string(to_string(c.kind));
    if (c.kind == ConstraintKind::RegionFace)
      name = kRegionFaceNames[static_cast<std::size_t>(c.index)];
    if (column++ % 2 == 0) std::printf("\n     ");
    if (angle)
      std::printf(" %-29s %+7.2f°   ", name.c_str(), rad_to_deg(c.margin));
    else
      std::printf(" %-29s %+7.3f m  ", name.c_str(), c.margin);
  }
  std::printf("\n    largest violation %.1e (bounds in rad, the rest in m)\n", s.max_violation);
}

/// The gripper pose R_T_G and the Panda's reachability check (IK from libfranka's start
/// posture, 2° from every joint limit; docs/panda.md §3); true when reachable.
bool print_panda(const HandoverTargetd& target, const Isometry3d& F_T_G) {
  const Vector3d p = target.grasp.translation();
  const Eigen::Quaterniond q(target.grasp.linear());
  std::printf(
      "    Panda gripper (TCP) in R: (%.3f, %.3f, %.3f) m, quaternion (w %.3f, x %.3f, "
      "y %.3f, z %.3f)\n",
      p.x(), p.y(), p.z(), q.w(), q.x(), q.y(), q.z());
  const panda::Reachability r =
      panda::check_reachability(target.grasp, F_T_G, panda::libfranka_start_posture());
  if (!r.reachable) {
    std::printf("    Panda: NOT reachable: %s\n", r.message.c_str());
    return false;
  }
  std::printf("    Panda: reachable, q =");
  for (int i = 0; i < 7; ++i) std::printf(" %.1f°", rad_to_deg(r.ik.q(i)));
  std::printf(" (smallest joint margin %.1f°)\n", rad_to_deg(r.ik.margins.minCoeff()));
  return true;
}

}  // namespace

int main() {
  // --- 1. The paper's scene and parameters: paper_scenario.hpp -----------------------------
  const double zeta = deg_to_rad(kZetaDeg);
  std::printf("ergohand %s quickstart: handovers to a user whose wrist is blocked\n", kVersion);
  std::printf("alpha = %.2f, zeta = %.0f°, d_safe = %.2f m, d_elbow = %.2f m, right arm\n\n",
              kAlpha, kZetaDeg, kDSafe, kDElbow);

  HandoverOptimizer optimizer;
  bool all_ok = true;
  for (const double stature : kStatures) {
    const Isometry3d R_T_B = robot_T_body(stature);
    for (const double y_task : kYTasks) {
      // --- 2. Solve: the object must be presented at lateral distance y_task -------------
      const HandoverProblemd problem = paper::problem(stature, y_task);
      const Solution s = optimizer.solve(problem);
      ProblemEvaluator<double> evaluator;
      evaluator.reset(problem);

      std::printf("=== subject %.2f m, y_task = %+.2f m: %s (%s, %d evaluations, %.0f µs) ===\n",
                  stature, y_task, to_string(s.status), to_string(s.path), s.evaluations,
                  s.solve_time_us);
      if (s.status != Status::Optimal) all_ok = false;
      print_joint_table(problem.terms.q_measured, s.q, evaluator.bounds(), problem.impairment);
      std::printf("    compensation Ψ(q_m) = %.4f rad² → Ψ(q*) = %.4f rad² (%.0f %% less)\n",
                  s.psi_measured, s.psi, 100.0 * (1.0 - s.psi / s.psi_measured));
      for (const Joint j : {Joint::WristFlexion, Joint::WristDeviation}) {
        const int i = index(j);
        const double change = rad_to_deg(s.q(i) - problem.terms.q_measured(i));
        std::printf("    blocked %-16s kept at %+.1f° of its measured value (limit ±%.0f°)\n",
                    joint_name(i), change, rad_to_deg(zeta));
      }
      // --- 3. What the robot does -------------------------------------------------------
      const Vector3d R_p_obj = R_T_B * s.object_position;
      const Eigen::Quaterniond q_hand(s.hand_pose.linear());
      const Vector3d palm = s.hand_pose.linear().col(1);      // right hand: +y is the palm
      const Vector3d fingers = -s.hand_pose.linear().col(2);  // −z points to the fingers
      std::printf("    robot presents the object at (%.3f, %.3f, %.3f) m in its base frame\n",
                  R_p_obj.x(), R_p_obj.y(), R_p_obj.z());
      std::printf("      = (%.3f, %+.3f, %+.3f) m from the user's pelvis (B)\n",
                  s.object_position.x(), s.object_position.y(), s.object_position.z());
      std::printf(
          "    hand orientation in B: quaternion (w %.3f, x %.3f, y %.3f, z %.3f); "
          "palm faces %s, fingers point %s\n",
          q_hand.w(), q_hand.x(), q_hand.y(), q_hand.z(), direction(palm).c_str(),
          direction(fingers).c_str());
      print_constraints(s);
      // --- 4. Where the Panda's gripper goes, and whether it gets there (Eq. (1)) ---------
      HandoverScened scene;
      scene.R_T_B = R_T_B;
      scene.H_T_obj = object_pose_in_hand(problem.task);
      scene.obj_T_G = grip_from_robot_side(handover_target(scene, s.hand_pose).R_T_obj);
      const HandoverTargetd target = handover_target(scene, s.hand_pose);
      if (!print_panda(target, panda::default_F_T_G())) all_ok = false;
      std::printf("\n");
    }
  }
  std::printf(all_ok ? "All six handovers solved to optimality and reachable by the Panda.\n"
                     : "Some handovers were not solved to optimality or not reachable (see "
                       "above).\n");
  return all_ok ? 0 : 1;
}
