// SPDX-License-Identifier: BSD-3-Clause
// 02: one handover solve and its constraint report.
//
// A 1.83 m user whose wrist is blocked reaches with a compensating posture q_m. The optimiser
// finds the posture q* that takes the object with the least compensation inside the task
// region, and says for every constraint how much margin is left (docs/optimisation.md §1).
#include <ergohand/optimizer.hpp>

#include <cstdio>
#include <string>

using namespace ergohand;

int main() {
  HandoverProblemd p;
  p.arm = make_arm_model(from_stature(1.83));  // right arm, SI units
  p.impairment = impairment_wrist_blocked();   // W = diag(0,0,0,0,0,0,1,1)
  p.terms.q_measured = deg_to_rad(JointVectord(25, 40, 35, 15, 55, 35, -10, 5));
  p.task.region = box_region<double>({0.1, -0.5, -0.2}, {0.6, 0.5, 0.35});  // in B [m]
  p.task.equality = CoordinateEquality<double>{Axis::Y, -0.20};             // y_obj = -0.2 m
  p.task.object_in_hand = {0.0, 0.03, -0.08};                               // H_p_obj [m]

  HandoverOptimizer optimizer;  // build once, reuse; solve() is noexcept
  const Solution s = optimizer.solve(p);
  std::printf("status %s via %s, %d local runs, %.0f us\n", to_string(s.status), to_string(s.path),
              s.attempts, s.solve_time_us);
  if (s.status == Status::InvalidInput) {  // the problem names the offending field
    std::printf("invalid input: %s: %s\n", s.validation.field.c_str(), s.validation.reason.c_str());
    return 1;
  }
  std::printf("compensation cost %.3f -> %.3f rad^2\n", s.psi_measured, s.psi);
  std::printf("object at % .3f % .3f % .3f m in B\n", s.object_position.x(), s.object_position.y(),
              s.object_position.z());

  // Every constraint at q*: margin >= 0 holds (joint bounds in rad, the rest in m).
  for (int i = 0; i < s.constraints.count; ++i) {
    const ConstraintReport<double>& c = s.constraints.reports[static_cast<std::size_t>(i)];
    std::string name = to_string(c.kind);
    if (c.kind == ConstraintKind::LowerBound || c.kind == ConstraintKind::UpperBound)
      name += std::string(" ") + joint_name(c.index);
    else if (c.kind == ConstraintKind::RegionFace)
      name += " " + std::to_string(c.index);
    std::printf("  %-36s margin %+.4f%s\n", name.c_str(), c.margin,
                c.margin < -1e-6 ? "  VIOLATED" : "");
  }
  std::printf("largest violation %.1e\n", s.max_violation);
  return s.ok() ? 0 : 1;
}
