// SPDX-License-Identifier: BSD-3-Clause
/// @file
/// Inverse kinematics of the Panda's TCP and the reachability check that runs before anything
/// moves (docs/panda.md §3). The solver is Levenberg–Marquardt on the 6-D pose error
/// e = (p* − p; log(R*·Rᵀ)) in R, with the analytic geometric Jacobian (kinematics.hpp), the
/// joints clamped to [q_min + margin, q_max − margin] (a joint that sits on its bound and is
/// pushed outwards drops out of the step); once the pose is reached, null-space steps move the
/// redundant seventh degree of freedom toward a reference posture q_ref. Attempts start from
/// the seed, then from q_ref, then from deterministic pseudo-random postures inside the limits (a
/// fixed random_seed gives the same answer every time).
#pragma once

#include "kinematics.hpp"

#include <Eigen/Cholesky>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iomanip>
#include <limits>
#include <sstream>
#include <string>
#include <string_view>

namespace ergohand::panda {

/// Options of solve_ik. validate() names the offending field.
struct IkOptions {
  Joints q_ref = libfranka_start_posture();  ///< reference posture for the redundancy [rad]
  JointLimits limits = JointLimits::panda();
  double margin = deg_to_rad(2.0);   ///< solutions keep this distance to every limit [rad]
  int max_iterations = 60;           ///< per attempt
  int restarts = 40;                 ///< attempts after the seed and q_ref
  double position_tolerance = 1e-7;  ///< [m]
  double rotation_tolerance = 1e-7;  ///< [rad]
  double null_space_gain = 0.5;      ///< fraction of (q_ref − q) projected per polish round
  int null_space_rounds = 4;         ///< polish rounds toward q_ref after convergence (0: none)
  double max_step = 0.5;             ///< largest joint change per iteration [rad]
  std::uint64_t random_seed = 0x5eed5eedULL;  ///< seeds of the restarts

  /// Throws Error("ik.<field>", reason) for a value the solver cannot work with.
  void validate() const {
    const auto fail = [](const char* f, const char* r) { throw Error(std::string("ik.") + f, r); };
    if (!q_ref.allFinite()) fail("q_ref", "must be finite");
    if (!(limits.q_min.allFinite() && limits.q_max.allFinite() &&
          (limits.q_min.array() < limits.q_max.array()).all()))
      fail("limits", "q_min must be finite and below q_max for every joint");
    if (!(margin >= 0.0)) fail("margin", "must be >= 0 rad");
    if (!((limits.q_max - limits.q_min).array() > 2.0 * margin).all())
      fail("margin", "leaves no room between the joint limits");
    if (max_iterations < 1) fail("max_iterations", "must be >= 1");
    if (restarts < 0) fail("restarts", "must be >= 0");
    if (!(position_tolerance > 0.0)) fail("position_tolerance", "must be > 0 m");
    if (!(rotation_tolerance > 0.0)) fail("rotation_tolerance", "must be > 0 rad");
    if (!(null_space_gain >= 0.0 && null_space_gain <= 1.0))
      fail("null_space_gain", "must be in [0, 1]");
    if (!(max_step > 0.0)) fail("max_step", "must be > 0 rad");
    if (null_space_rounds < 0) fail("null_space_rounds", "must be >= 0");
  }
};

/// Outcome of solve_ik. On failure q is the best posture found (smallest pose error).
struct IkResult {
  bool success = false;
  Joints q = Joints::Zero();        ///< [rad], within the limits with the margin
  double position_error_m = 0.0;    ///< |p* − p(q)|
  double rotation_error_rad = 0.0;  ///< angle of R*·R(q)ᵀ
  Joints margins = Joints::Zero();  ///< joint_margins(q) [rad]
  int iterations = 0;               ///< over all attempts
  int attempts = 0;                 ///< 1 = the seed sufficed
  std::string_view reason;          ///< "converged" or why not (static text)
};

namespace detail {

/// (p* − p; log(R*·Rᵀ)), in R.
inline Vector6 pose_error(const Isometry3d& target, const Isometry3d& T) noexcept {
  Vector6 e;
  e.head<3>() = target.translation() - T.translation();
  const Eigen::AngleAxisd aa(Eigen::Matrix3d(target.linear() * T.linear().transpose()));
  e.tail<3>() = aa.angle() * aa.axis();
  return e;
}

/// splitmix64: small, deterministic, the same on every platform.
inline std::uint64_t splitmix64(std::uint64_t& s) noexcept {
  std::uint64_t z = (s += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

inline bool is_rigid(const Isometry3d& T) noexcept {
  if (!T.matrix().allFinite()) return false;
  const Eigen::Matrix3d R = T.linear();
  return (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() < 1e-6 &&
         R.determinant() > 0.0;
}

/// The damped least-squares step J_aᵀ(J_a·J_aᵀ + λI)⁻¹·e, where J_a is J with the columns of
/// the joints that sit on a bound and are pushed outwards set to zero (≤ 3 passes).
inline Joints bounded_step(const Jacobian& J, const Vector6& e, const Joints& q, const Joints& lo,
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
inline int lm_run(LmState& s, const Isometry3d& target, const Isometry3d& F_T_G, const Joints& lo,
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
inline int null_space_polish(LmState& s, const Isometry3d& target, const Isometry3d& F_T_G,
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

}  // namespace detail

/// IK for the TCP pose R_T_G (G in R) with the flange-to-TCP transform F_T_G, starting from
/// `seed` [rad]. Success means pose error ≤ the tolerances with every joint inside
/// [q_min + margin, q_max − margin]. Throws Error("ik.<field>", …) for invalid options; an
/// unreachable or invalid target is a value (success = false, reason). Allocation-free, but
/// not bounded in time: Real-time: no.
[[nodiscard]] inline IkResult solve_ik(const Isometry3d& R_T_G, const Isometry3d& F_T_G,
                                       const Joints& seed, const IkOptions& o = {}) {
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

/// Outcome of check_reachability: reachable, the IK answer, and a message that says why not.
struct Reachability {
  bool reachable = false;
  IkResult ik;
  std::string message;  ///< "reachable" or the reason, with numbers
};

/// Upper bound of the distance from joint 2's axis point (0, 0, 0.333) m to the flange origin
/// over all postures: the sum of the three link offsets of the table [m].
[[nodiscard]] inline double shoulder_to_flange_reach() noexcept {
  const auto len = [](double a, double d) { return std::sqrt(a * a + d * d); };
  return len(kDhTable[3].a, kDhTable[2].d) + len(kDhTable[4].a, kDhTable[4].d) +
         len(kDhTable[6].a, kDhTable[7].d);
}

/// The check that runs before anything moves: refuses a target that is not a rigid transform,
/// a TCP position beyond the arm's reach (a necessary condition, checked first), or a pose
/// with no IK solution inside the limits with o.margin. Seeds: `seed`, then o.q_ref, then
/// the restarts. Throws Error only for invalid options. Real-time: no.
[[nodiscard]] inline Reachability check_reachability(const Isometry3d& R_T_G,
                                                     const Isometry3d& F_T_G, const Joints& seed,
                                                     const IkOptions& o = {}) {
  o.validate();
  Reachability out;
  std::ostringstream os;
  os << std::setprecision(4);
  if (!detail::is_rigid(R_T_G) || !detail::is_rigid(F_T_G)) {
    out.ik = solve_ik(R_T_G, F_T_G, seed, o);
    out.message = std::string(out.ik.reason);
    return out;
  }
  const Eigen::Vector3d shoulder(0.0, 0.0, kDhTable[0].d);
  const double reach = shoulder_to_flange_reach() + F_T_G.translation().norm();
  const double dist = (R_T_G.translation() - shoulder).norm();
  if (dist > reach) {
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
    os << "no IK solution within the joint limits with a margin of " << rad_to_deg(o.margin)
       << " deg after " << out.ik.attempts << " attempts; closest: position error "
       << out.ik.position_error_m << " m, rotation error " << rad_to_deg(out.ik.rotation_error_rad)
       << " deg";
    out.message = os.str();
  }
  return out;
}

}  // namespace ergohand::panda
