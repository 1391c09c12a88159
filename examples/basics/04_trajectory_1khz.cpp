// SPDX-License-Identifier: BSD-3-Clause
// 04: a jerk-limited pose trajectory sampled at 1 kHz, re-planned when the target moves.
//
// The robot's hand starts moving at (0.3, 0, 0.5) m in its base frame R and must bring the
// object to the handover pose. Half a second in, the person moves and the target with them:
// the trajectory is re-planned from its current state, without a jump (docs/trajectory.md).
// plan() and replan() return a PlanResult; in a control loop they never throw.
#include <ergohand/trajectory.hpp>

#include <algorithm>
#include <cstdio>

using namespace ergohand;

int main() {
  CartesianStated start;  // position, velocity, acceleration, ... in R
  start.position << 0.3, 0.0, 0.5;
  start.velocity << 0.1, 0.0, 0.0;
  const CartesianPosed target{Vector3d(0.6, 0.2, 0.35),
                              Eigen::Quaterniond(Eigen::AngleAxisd(0.8, Vector3d::UnitZ()))};
  const CartesianPosed moved{Vector3d(0.6, 0.3, 0.4), target.orientation};

  // Gentle limits for motion near people (CartesianLimits::panda() are the robot's own).
  PoseTrajectoryd trajectory;
  PlanResult r = PoseTrajectoryd::plan(trajectory, start, target, CartesianLimitsd::comfort());
  if (!r) {
    std::printf("cannot plan: %s (%s: %s)\n", to_string(r.status), r.error.field.c_str(),
                r.error.reason.c_str());
    return 1;
  }
  std::printf("planned: %.3f s\n", trajectory.duration());

  // The 1 kHz loop: sample() is noexcept and allocation-free (Real-time: yes).
  const double dt = 0.001;
  TrajectorySample<double> s;
  double t = 0, peak_speed = 0;
  bool replanned = false;
  for (int tick = 0; t <= trajectory.duration(); ++tick, t += dt) {
    if (!replanned && tick == 500) {
      r = trajectory.replan(trajectory, t, moved);  // time 0 of the new plan is now
      if (!r) {
        std::printf("replan refused: %s\n", to_string(r.status));  // keep the old plan
      } else {
        std::printf("t = 0.500 s: target moved, %.3f s to go\n", trajectory.duration());
        t = 0;
      }
      replanned = true;
    }
    trajectory.sample(t, s);
    peak_speed = std::max(peak_speed, s.velocity.norm());
    if (tick % 250 == 0)
      std::printf("  tick %5d  p = % .3f % .3f % .3f m  |v| = %.3f m/s\n", tick, s.position.x(),
                  s.position.y(), s.position.z(), s.velocity.norm());
  }
  trajectory.sample(trajectory.duration(), s);
  std::printf("arrived at % .3f % .3f % .3f m, peak speed %.3f m/s (limit %.2f)\n", s.position.x(),
              s.position.y(), s.position.z(), peak_speed, CartesianLimitsd::comfort().velocity);
  return (s.position - moved.position).norm() < 1e-9 ? 0 : 1;
}
