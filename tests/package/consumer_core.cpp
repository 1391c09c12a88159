// SPDX-License-Identifier: BSD-3-Clause
// A downstream program that uses only ergohand::ergohand (Eigen, no NLopt): forward
// kinematics, the objective and the problem's validation of the paper's example posture.
#include <ergohand/core.hpp>

#ifdef NLOPT_H
#error "ergohand/core.hpp must not include <nlopt.h>"
#endif

#include <cmath>
#include <cstdio>

int main() {
  using namespace ergohand;
  HandoverProblemd p;
  p.arm = make_arm_model(from_stature(1.83));
  p.impairment = impairment_wrist_blocked();
  p.terms.q_measured = deg_to_rad(JointVectord(25, 40, 35, 15, 55, 35, -10, 5));
  p.task.region = box_region<double>({0.1, -0.5, -0.2}, {0.6, 0.5, 0.35});
  if (const Validation v = validate(p); !v) {
    std::printf("invalid: %s\n", v.message().c_str());
    return 1;
  }
  ProblemEvaluator<double> evaluator;
  evaluator.reset(p);
  evaluator.evaluate(p.terms.q_measured);
  const Vector3d x = evaluator.object_position();
  // A Solution is a plain value without the optimiser: the CLI can read and write one.
  Solution s;
  s.validation = validate(SolverOptions{});
  const bool ok = s.validation.ok() && all_finite(x) && std::isfinite(evaluator.objective_value());
  std::printf("ergohand %s core: object at %.3f %.3f %.3f, f = %.4f, %s\n", kVersion, x.x(), x.y(),
              x.z(), evaluator.objective_value(), ok ? "ok" : "FAILED");
  return ok ? 0 : 1;
}
