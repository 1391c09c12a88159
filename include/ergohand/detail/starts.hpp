// SPDX-License-Identifier: BSD-3-Clause
/// @file
/// The starting postures of the multi-start strategy (optimizer.hpp; docs/optimisation.md §2).
/// Eigen only.
#pragma once

#include <ergohand/costs.hpp>
#include <ergohand/problem.hpp>
#include <ergohand/range_of_motion.hpp>
#include <ergohand/types.hpp>

#include <cmath>

namespace ergohand::detail {

/// The nominal posture with the measured impaired joints, trunk upright and the shoulder's
/// abduction, flexion and internal rotation set to the given angles [deg].
[[nodiscard]] inline JointVectord shoulder_variant(const HandoverProblemd& p, double abduction_deg,
                                                   double flexion_deg,
                                                   double rotation_deg) noexcept {
  JointVectord q =
      p.terms.q_nominal + p.impairment.w.cwiseProduct(p.terms.q_measured - p.terms.q_nominal);
  q(index(Joint::ShoulderAbduction)) = deg_to_rad(abduction_deg);
  q(index(Joint::ShoulderFlexion)) = deg_to_rad(flexion_deg);
  q(index(Joint::ShoulderInternalRotation)) = deg_to_rad(rotation_deg);
  return q;
}

/// q with trunk flexion, shoulder abduction and shoulder flexion reflected about the nominal
/// posture: the same reach from the other shoulder branch.
[[nodiscard]] inline JointVectord mirror_branch(const HandoverProblemd& p,
                                                const JointVectord& q) noexcept {
  JointVectord out = q;
  for (const Joint j : {Joint::TrunkFlexion, Joint::ShoulderAbduction, Joint::ShoulderFlexion})
    out(index(j)) = 2.0 * p.terms.q_nominal(index(j)) - q(index(j));
  return out;
}

/// Deterministic fallback start r ≥ 0: a point of a Kronecker (additive irrational) sequence
/// in the central 60 % of each interval of `bounds`.
[[nodiscard]] inline JointVectord restart_point(const RangeOfMotiond& bounds, int r) noexcept {
  JointVectord u;
  for (int i = 0; i < kNumJoints; ++i) {
    const double step = std::sqrt(static_cast<double>(2 + 3 * i));
    u(i) = 0.2 + 0.6 * std::fmod(0.5 + (r + 1) * step, 1.0);
  }
  return bounds.lower + u.cwiseProduct(bounds.upper - bounds.lower);
}

/// Start i ≥ 0 of a solve: 0 the warm start (when given) or the measured posture, 1 the
/// nominal posture, 2 their midpoint, 3–6 shoulder-branch seeds, then restart_point(i − 7).
/// @param bounds the impaired bounds (the restart points lie inside them)
[[nodiscard]] inline JointVectord start_point(const HandoverProblemd& p, const JointVectord* warm,
                                              const RangeOfMotiond& bounds, int i) noexcept {
  switch (i) {
    case 0:
      return warm ? *warm : p.terms.q_measured;
    case 1:
      return p.terms.q_nominal;
    case 2:
      return (p.terms.q_nominal + p.terms.q_measured) / 2.0;
    case 3:
      return shoulder_variant(p, -40.0, 0.0, 0.0);
    case 4:
      return shoulder_variant(p, 0.0, -40.0, 0.0);
    case 5:
      return shoulder_variant(p, -40.0, 40.0, 70.0);
    case 6:
      return shoulder_variant(p, -40.0, -40.0, 0.0);
    default:
      return restart_point(bounds, i - 7);
  }
}

}  // namespace ergohand::detail
