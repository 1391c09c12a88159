// SPDX-License-Identifier: BSD-3-Clause
// 03: online re-solving with warm starts.
//
// While the person reaches, the measured posture q_m changes from frame to frame and the
// handover must follow. The first solve is cold (several starts); every later one starts from
// the previous optimum, which is what makes re-solving fast (docs/optimisation.md §1). Solve
// in a planning thread: NLopt may allocate, so solve() is not for the 1 kHz loop itself.
#include <ergohand/optimizer.hpp>

#include <cstdio>

using namespace ergohand;

int main() {
  HandoverProblemd p;
  p.arm = make_arm_model(from_stature(1.58));
  p.impairment = impairment_wrist_blocked();
  p.task.region = box_region<double>({0.1, -0.5, -0.2}, {0.6, 0.5, 0.35});  // in B [m]
  p.task.equality = CoordinateEquality<double>{Axis::Y, -0.10};             // y_obj [m]
  p.task.object_in_hand = {0.0, 0.03, -0.08};                               // H_p_obj [m]
  const JointVectord q_start = deg_to_rad(JointVectord(5, 10, 20, 5, 40, 10, 0, 0));
  const JointVectord q_end = deg_to_rad(JointVectord(25, 40, 35, 15, 55, 35, -10, 5));

  HandoverOptimizer optimizer;
  Solution previous;
  int failures = 0;
  double warm_us = 0;
  const int frames = 20;  // e.g. 20 frames of a 60 Hz motion capture stream
  for (int k = 0; k < frames; ++k) {
    const double u = double(k) / (frames - 1);
    p.terms.q_measured = q_start + u * (q_end - q_start);  // the person's current posture
    // Cold for the first frame, warm from the last optimum afterwards.
    const Solution s =
        k == 0 || !previous.ok() ? optimizer.solve(p) : optimizer.solve(p, previous.q);
    if (k > 0) warm_us += s.solve_time_us;
    if (!s.ok()) ++failures;
    std::printf("frame %2d  %-10s %-8s psi %.3f -> %.3f  object % .3f % .3f % .3f m  %5.0f us\n", k,
                to_string(s.status), to_string(s.path), s.psi_measured, s.psi,
                s.object_position.x(), s.object_position.y(), s.object_position.z(),
                s.solve_time_us);
    previous = s;
  }
  std::printf("mean warm solve %.0f us, %d frames without an optimum\n", warm_us / (frames - 1),
              failures);
  return failures == 0 ? 0 : 1;
}
