// SPDX-License-Identifier: BSD-3-Clause
// The Panda's inverse kinematics and reachability check (ik.hpp; docs/panda.md §3), compiled
// once in ergohand_panda_core.
#include "ik.hpp"

#include <Eigen/Cholesky>

#include <algorithm>
#include <iomanip>
#include <limits>
#include <sstream>
#include <string>

namespace ergohand::panda {

namespace detail {
namespace {

/// The damped least-squares step J_aᵀ(J_a·J_aᵀ + λI)⁻¹·e, where J_a is J with the columns of
/// the joints that sit on a bound and are pushed outwards set to zero (≤ 3 passes).
Joints bounded_step(const Jacobian& J, const Vector6& e, const Joints& q, const Joints& lo,
                    const Joints& hi, double lambda) noexcept {
  Joints active = Joints::Ones();
  Joints dq = Joints::Zero();
  for (int pass = 0; pass < 3; ++pass) {
    const Jacobian Ja = J * active.asDiagonal();
    Eigen::Matrix<double, 6, 6> A;
    A.noalias() = Ja * Ja.transpose();
    A.diagonal().array() += lambda;
    dq.noalias() = Ja.transpose() * Eigen::LLT<Eigen::Matrix<double, 6, 6>>(A).solve(e);
    bool changed = false;
    for (int i = 0; i < 7; ++i) {
      if (active(i) != 0.0 && ((q(i) <= lo(i) && dq(i) < 0.0) || (q(i) >= hi(i) && dq(i) > 0.0))) {
        active(i) = 0.0;
        changed = true;
      }
    }
    if (!changed) break;
  }
  return dq;
}

struct LmState {
  Joints q;
  Isometry3d T;
  Jacobian J;
  Vector6 e;
  double cost = 0;
  void evaluate(const Isometry3d& target, const Isometry3d& F_T_G) noexcept {
    tcp_pose_and_jacobian(q, F_T_G, T, J);
    e = pose_error(target, T);
    cost = e.squaredNorm();
  }
  [[nodiscard]] bool converged(const IkOptions& o) const noexcept {
    return e.head<3>().norm() <= o.position_tolerance && e.tail<3>().norm() <= o.rotation_tolerance;
  }
};

/// Levenberg–Marquardt from s.q (inside [lo, hi]) until converged, stalled or out of
/// iterations; returns the iterations used.
int lm_run(LmState& s, const Isometry3d& target, const Isometry3d& F_T_G, const Joints& lo,
           const Joints& hi, const IkOptions& o, int max_iterations) noexcept {
  constexpr int kWindow = 8;
  double lambda = 1e-3, window_cost = s.cost;
  LmState n;
  int it = 0;
  for (; it < max_iterations && !s.converged(o); ++it) {
    Joints step = bounded_step(s.J, s.e, s.q, lo, hi, lambda);
    const double m = step.cwiseAbs().maxCoeff();
    if (m > o.max_step) step *= o.max_step / m;
    n.q = (s.q + step).cwiseMax(lo).cwiseMin(hi);
    n.evaluate(target, F_T_G);
    if (n.cost < s.cost) {
      s = n;
      lambda = std::max(lambda * 0.2, 1e-12);
    } else {
      lambda *= 8.0;
      if (lambda > 1e6) break;  // no descent even with heavy damping
    }
    // A local minimum (typically against a joint bound): |e|² has not fallen to a quarter in
    // kWindow iterations. Another start is cheaper than waiting.
    if ((it + 1) % kWindow == 0) {
      if (s.cost > 0.25 * window_cost) break;
      window_cost = s.cost;
    }
  }
  return it;
}

/// Moves a converged s along the self-motion of the arm toward q_ref: each round takes the
/// exact null-space projection (I − J⁺J) of k·(q_ref − q) (J⁺ = Jᵀ(JJᵀ)⁻¹), clamps it into
/// [lo, hi], restores the pose with a few Gauss–Newton steps and keeps the result only if it
/// converged again and came closer to q_ref. Returns the iterations used.
int null_space_polish(LmState& s, const Isometry3d& target, const Isometry3d& F_T_G,
                      const Joints& lo, const Joints& hi, const IkOptions& o) noexcept {
  int used = 0;
  LmState n;
  for (int round = 0; round < o.null_space_rounds; ++round) {
    const Joints z = o.null_space_gain * (o.q_ref - s.q);
    Eigen::Matrix<double, 6, 6> A;
    A.noalias() = s.J * s.J.transpose();
    A.diagonal().array() += 1e-12;
    const Joints dz =
        z - s.J.transpose() * Eigen::LLT<Eigen::Matrix<double, 6, 6>>(A).solve(s.J * z);
    if (dz.cwiseAbs().maxCoeff() < 1e-6) break;  // at the point of the self-motion nearest q_ref
    n.q = (s.q + dz).cwiseMax(lo).cwiseMin(hi);
    n.evaluate(target, F_T_G);
    used += 1 + lm_run(n, target, F_T_G, lo, hi, o, 4);
    if (!n.converged(o) || (n.q - o.q_ref).squaredNorm() >= (s.q - o.q_ref).squaredNorm()) break;
    s = n;
  }
  return used;
}

}  // namespace
}  // namespace detail

IkResult solve_ik(const Isometry3d& R_T_G, const Isometry3d& F_T_G, const Joints& seed,
                  const IkOptions& o) {
  o.validate();
  IkResult r;
  const Joints lo = o.limits.q_min.array() + o.margin;
  const Joints hi = o.limits.q_max.array() - o.margin;
  if (!detail::is_rigid(R_T_G) || !detail::is_rigid(F_T_G)) {
    r.q = o.q_ref.cwiseMax(lo).cwiseMin(hi);
    r.margins = joint_margins(r.q, o.limits);
    r.position_error_m = r.rotation_error_rad = std::numeric_limits<double>::infinity();
    r.reason = "the target or F_T_G is not a finite rigid transform";
    return r;
  }
  std::uint64_t rng = o.random_seed;
  double best = std::numeric_limits<double>::infinity();
  for (int k = 0; k < o.restarts + 2; ++k) {
    Joints q0;
    if (k == 0) {
      q0 = seed.allFinite() ? seed : o.q_ref;
    } else if (k == 1) {
      if (seed == o.q_ref) continue;  // the same start twice
      q0 = o.q_ref;
    } else {
      for (int i = 0; i < 7; ++i) {
        const double u = static_cast<double>(detail::splitmix64(rng) >> 11) * 0x1.0p-53;
        q0(i) = lo(i) + u * (hi(i) - lo(i));
      }
    }
    q0 = q0.cwiseMax(lo).cwiseMin(hi);
    detail::LmState st;
    st.q = q0;
    st.evaluate(R_T_G, F_T_G);
    r.iterations += detail::lm_run(st, R_T_G, F_T_G, lo, hi, o, o.max_iterations);
    ++r.attempts;
    const bool ok = st.converged(o);
    if (ok) r.iterations += detail::null_space_polish(st, R_T_G, F_T_G, lo, hi, o);
    const double pos = st.e.head<3>().norm(), rot = st.e.tail<3>().norm();
    if (ok || pos + rot < best) {
      best = pos + rot;
      r.q = st.q;
      r.position_error_m = pos;
      r.rotation_error_rad = rot;
    }
    if (ok) {
      r.success = true;
      break;
    }
  }
  r.margins = joint_margins(r.q, o.limits);
  r.reason = r.success ? "converged" : "no solution within the joint limits and margin";
  return r;
}

Reachability check_reachability(const Isometry3d& R_T_G, const Isometry3d& F_T_G,
                                const Joints& seed, const IkOptions& o) {
  o.validate();
  Reachability out;
  // A stream only for the messages with numbers: none is built for a reachable target.
  const auto stream = [] {
    std::ostringstream os;
    os << std::setprecision(4);
    return os;
  };
  if (!detail::is_rigid(R_T_G) || !detail::is_rigid(F_T_G)) {
    out.ik = solve_ik(R_T_G, F_T_G, seed, o);
    out.message = std::string(out.ik.reason);
    return out;
  }
  const Eigen::Vector3d shoulder(0.0, 0.0, kDhTable[0].d);
  const double reach = shoulder_to_flange_reach() + F_T_G.translation().norm();
  const double dist = (R_T_G.translation() - shoulder).norm();
  if (dist > reach) {
    std::ostringstream os = stream();
    os << "position out of workspace: the TCP would be " << dist
       << " m from the shoulder (joint 2 at z = " << kDhTable[0].d << " m), beyond the reach of "
       << reach << " m";
    const Joints lo = o.limits.q_min.array() + o.margin, hi = o.limits.q_max.array() - o.margin;
    out.ik.q = o.q_ref.cwiseMax(lo).cwiseMin(hi);
    out.ik.margins = joint_margins(out.ik.q, o.limits);
    out.ik.position_error_m = dist - reach;
    out.ik.reason = "position out of workspace";
    out.message = os.str();
    return out;
  }
  out.ik = solve_ik(R_T_G, F_T_G, seed, o);
  out.reachable = out.ik.success;
  if (out.reachable) {
    out.message = "reachable";
  } else {
    std::ostringstream os = stream();
    os << "no IK solution within the joint limits with a margin of " << rad_to_deg(o.margin)
       << " deg after " << out.ik.attempts << " attempts; closest: position error "
       << out.ik.position_error_m << " m, rotation error " << rad_to_deg(out.ik.rotation_error_rad)
       << " deg";
    out.message = os.str();
  }
  return out;
}

}  // namespace ergohand::panda
