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

#include <cmath>
#include <cstdint>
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

}  // namespace detail

/// IK for the TCP pose R_T_G (G in R) with the flange-to-TCP transform F_T_G, starting from
/// `seed` [rad]. Success means pose error ≤ the tolerances with every joint inside
/// [q_min + margin, q_max − margin]. Throws Error("ik.<field>", …) for invalid options; an
/// unreachable or invalid target is a value (success = false, reason). Allocation-free, but
/// not bounded in time: Real-time: no.
[[nodiscard]] IkResult solve_ik(const Isometry3d& R_T_G, const Isometry3d& F_T_G,
                                const Joints& seed, const IkOptions& o = {});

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
[[nodiscard]] Reachability check_reachability(const Isometry3d& R_T_G, const Isometry3d& F_T_G,
                                              const Joints& seed, const IkOptions& o = {});

}  // namespace ergohand::panda
