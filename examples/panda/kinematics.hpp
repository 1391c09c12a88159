// SPDX-License-Identifier: BSD-3-Clause
/// @file
/// Franka Emika Panda kinematics (docs/panda.md §2): forward kinematics of the flange F and
/// of the gripper TCP G in the robot base frame R (= libfranka's O), the geometric Jacobian
/// of G, and the joint limits. The kinematic table is Franka's modified (Craig) DH table and
/// the limits are Franka's Panda table, both from the FCI documentation "Robot and interface
/// specifications" (frankaemika.github.io/docs/control_parameters.html).
#pragma once

#include <ergohand/detail/sincos.hpp>
#include <ergohand/types.hpp>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <cmath>
#include <random>
#include <sstream>
#include <string>
#include <type_traits>
#include <utility>

namespace ergohand::panda {

/// Joint positions (or velocities, torques, …) of the seven Panda joints, joint 1 first.
using Joints = Eigen::Matrix<double, 7, 1>;
/// (linear; angular) 6-vector, in R unless stated.
using Vector6 = Eigen::Matrix<double, 6, 1>;
/// Geometric Jacobian of a frame: rows 0–2 map q̇ to its origin's linear velocity, rows 3–5
/// to its angular velocity, both in R.
using Jacobian = Eigen::Matrix<double, 6, 7>;

/// One row of the modified DH table: T_{i−1,i} = RotX(α)·TransX(a)·RotZ(θ_i)·TransZ(d).
struct DhRow {
  double a;      ///< [m]
  double d;      ///< [m]
  double alpha;  ///< [rad], one of 0, ±π/2
};

/// Franka's table, joints 1–7, then the flange (θ = 0). Source: FCI documentation "Robot and
/// interface specifications", section "Denavit–Hartenberg parameters".
inline constexpr std::array<DhRow, 8> kDhTable{{{0.0, 0.333, 0.0},
                                                {0.0, 0.0, -kPi<double> / 2},
                                                {0.0, 0.316, kPi<double> / 2},
                                                {0.0825, 0.0, kPi<double> / 2},
                                                {-0.0825, 0.384, -kPi<double> / 2},
                                                {0.0, 0.0, kPi<double> / 2},
                                                {0.088, 0.0, kPi<double> / 2},
                                                {0.0, 0.107, 0.0}}};

/// Joint limits of the Panda (FCI documentation "Robot and interface specifications", table
/// "Limits for Panda", joint space). Units: rad, rad/s, rad/s², rad/s³, Nm, Nm/s.
struct JointLimits {
  Joints q_min, q_max;  ///< position [rad]
  Joints dq_max;        ///< |velocity| [rad/s]
  Joints ddq_max;       ///< |acceleration| [rad/s²]
  Joints dddq_max;      ///< |jerk| [rad/s³]
  Joints tau_max;       ///< |torque| [Nm]
  Joints dtau_max;      ///< |torque rate| [Nm/s]

  /// The published Panda values.
  [[nodiscard]] static JointLimits panda() {
    JointLimits l;
    l.q_max << 2.8973, 1.7628, 2.8973, -0.0698, 2.8973, 3.7525, 2.8973;
    l.q_min << -2.8973, -1.7628, -2.8973, -3.0718, -2.8973, -0.0175, -2.8973;
    l.dq_max << 2.1750, 2.1750, 2.1750, 2.1750, 2.6100, 2.6100, 2.6100;
    l.ddq_max << 15, 7.5, 10, 12.5, 15, 20, 20;
    l.dddq_max << 7500, 3750, 5000, 6250, 7500, 10000, 10000;
    l.tau_max << 87, 87, 87, 87, 12, 12, 12;
    l.dtau_max.setConstant(1000);
    return l;
  }
};

/// The start posture of libfranka's examples (examples_common / "move to start"):
/// (0, −π/4, 0, −3π/4, 0, π/2, π/4) rad.
[[nodiscard]] inline Joints libfranka_start_posture() {
  constexpr double p = kPi<double>;
  Joints q;
  q << 0, -p / 4, 0, -3 * p / 4, 0, p / 2, p / 4;
  return q;
}

/// Default flange-to-TCP transform F_T_G for a Robotiq 2F-85 mounted straight on the flange
/// (no adapter plate, no yaw): TransZ(0.1544 m), the centre of the pad faces with the fingers
/// closed, measured from the coupling face in the 2F-85 model of the MuJoCo Menagerie
/// (robotiq_2f85/2f85.xml; 0.1418 m fully open). G's z is the approach axis, the fingers close
/// along G's y. A real mounting adds the adapter plate's thickness and yaw: pass your own.
[[nodiscard]] inline Isometry3d default_F_T_G() {
  Isometry3d T = Isometry3d::Identity();
  T.translation() << 0, 0, 0.1544;
  return T;
}

/// The Franka Hand's F_T_EE (FCI documentation, "Getting started" example robot state):
/// RotZ(−π/4) and z = 0.1034 m. For comparison with Franka's published numbers.
[[nodiscard]] inline Isometry3d franka_hand_F_T_EE() {
  Isometry3d T = Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(-kPi<double> / 4, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() << 0, 0, 0.1034;
  return T;
}

namespace detail {

/// Frames along the chain: after step(i), (R, p) is frame i in R; z_i = R.col(2) is joint i's
/// axis and p a point on it.
struct ChainState {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
};

/// Applies row I of the table with sin/cos of θ_I: p += R·(a, −sin α·d, cos α·d),
/// R ← R·RotX(α)·RotZ(θ), written out per α ∈ {0, −π/2, +π/2} at compile time (no generic
/// 4 × 4 product).
template <std::size_t I>
inline void step(ChainState& f, double s, double c) noexcept {
  constexpr DhRow r = kDhTable[I];
  const Eigen::Vector3d r0 = f.R.col(0), r1 = f.R.col(1), r2 = f.R.col(2);
  if constexpr (r.alpha == 0.0) {
    if constexpr (r.a != 0.0) f.p += r.a * r0;
    if constexpr (r.d != 0.0) f.p += r.d * r2;
    f.R.col(0) = c * r0 + s * r1;
    f.R.col(1) = c * r1 - s * r0;
  } else if constexpr (r.alpha < 0.0) {  // −π/2: RotX·RotZ = columns (c,0,−s), (−s,0,−c), (0,1,0)
    if constexpr (r.a != 0.0) f.p += r.a * r0;
    if constexpr (r.d != 0.0) f.p += r.d * r1;
    f.R.col(0) = c * r0 - s * r2;
    f.R.col(1) = -s * r0 - c * r2;
    f.R.col(2) = r1;
  } else {  // +π/2: columns (c,0,s), (−s,0,c), (0,−1,0)
    if constexpr (r.a != 0.0) f.p += r.a * r0;
    if constexpr (r.d != 0.0) f.p -= r.d * r1;
    f.R.col(0) = c * r0 + s * r2;
    f.R.col(1) = c * r2 - s * r0;
    f.R.col(2) = -r1;
  }
}

inline void joint_sincos(const Joints& q, std::array<double, 7>& s,
                         std::array<double, 7>& c) noexcept {
  std::array<double, 7> th{};
  for (int i = 0; i < 7; ++i) th[static_cast<std::size_t>(i)] = q(i);
  ergohand::detail::sincos(th, s, c);
}

template <bool kAxes, std::size_t... I>
inline void flange_impl(const Joints& q, ChainState& f, Eigen::Matrix<double, 3, 7>* z,
                        Eigen::Matrix<double, 3, 7>* o, std::index_sequence<I...>) noexcept {
  std::array<double, 7> s{}, c{};
  joint_sincos(q, s, c);
  f = ChainState{};
  const auto one = [&](auto i) {
    constexpr std::size_t k = decltype(i)::value;
    step<k>(f, s[k], c[k]);
    if constexpr (kAxes) {
      z->col(static_cast<int>(k)) = f.R.col(2);
      o->col(static_cast<int>(k)) = f.p;
    }
  };
  (one(std::integral_constant<std::size_t, I>{}), ...);
  f.p += kDhTable[7].d * f.R.col(2);  // flange: TransZ(0.107), θ = 0, α = 0
}

/// Flange frame; optionally the joint axes z_i and origins o_i (columns 0–6) on the way.
inline void flange(const Joints& q, ChainState& f, Eigen::Matrix<double, 3, 7>* z,
                   Eigen::Matrix<double, 3, 7>* o) noexcept {
  if (z != nullptr && o != nullptr) {
    flange_impl<true>(q, f, z, o, std::make_index_sequence<7>{});
  } else {
    flange_impl<false>(q, f, z, o, std::make_index_sequence<7>{});
  }
}

inline Isometry3d to_isometry(const ChainState& f) noexcept {
  Isometry3d T = Isometry3d::Identity();
  T.linear() = f.R;
  T.translation() = f.p;
  return T;
}

}  // namespace detail

/// R_T_F: the flange in the base frame. Real-time: yes (no allocation).
[[nodiscard]] inline Isometry3d flange_pose(const Joints& q) noexcept {
  detail::ChainState f;
  detail::flange(q, f, nullptr, nullptr);
  return detail::to_isometry(f);
}

/// R_T_G = R_T_F · F_T_G: the TCP in the base frame. Real-time: yes.
[[nodiscard]] inline Isometry3d tcp_pose(const Joints& q, const Isometry3d& F_T_G) noexcept {
  detail::ChainState f;
  detail::flange(q, f, nullptr, nullptr);
  Isometry3d T = Isometry3d::Identity();
  T.linear() = f.R * F_T_G.linear();
  T.translation() = f.p + f.R * F_T_G.translation();
  return T;
}

/// R_T_G and the geometric Jacobian J of G (columns: [z_i × (p_G − o_i); z_i], in R).
/// Real-time: yes.
inline void tcp_pose_and_jacobian(const Joints& q, const Isometry3d& F_T_G, Isometry3d& R_T_G,
                                  Jacobian& J) noexcept {
  detail::ChainState f;
  Eigen::Matrix<double, 3, 7> z, o;
  detail::flange(q, f, &z, &o);
  R_T_G.setIdentity();
  R_T_G.linear() = f.R * F_T_G.linear();
  R_T_G.translation() = f.p + f.R * F_T_G.translation();
  const Eigen::Vector3d pG = R_T_G.translation();
  for (int i = 0; i < 7; ++i) {
    J.block<3, 1>(0, i) = z.col(i).cross(pG - o.col(i));
    J.block<3, 1>(3, i) = z.col(i);
  }
}

/// Distance of each joint to its nearer position limit, min(q − q_min, q_max − q) [rad];
/// negative outside the limits. Real-time: yes.
[[nodiscard]] inline Joints joint_margins(const Joints& q, const JointLimits& l) noexcept {
  return (q - l.q_min).cwiseMin(l.q_max - q);
}

/// A posture drawn uniformly per joint from [q_min + margin, q_max − margin] (joint 1 first),
/// with a standard uniform random bit generator: random reachable TCP poses are its FK.
template <typename Rng>
[[nodiscard]] Joints random_posture(Rng& rng, double margin = 0.0,
                                    const JointLimits& l = JointLimits::panda()) {
  Joints q;
  for (int i = 0; i < 7; ++i)
    q(i) = std::uniform_real_distribution<double>(l.q_min(i) + margin, l.q_max(i) - margin)(rng);
  return q;
}

/// Throws Error(field, "joint i = … rad is outside [q_min + margin, q_max − margin]") when a
/// joint is not finite or lies closer than `margin` [rad] to a position limit. Setup time.
inline void require_within_limits(const Joints& q, const JointLimits& l, const std::string& field,
                                  double margin = 0.0) {
  const Joints m = joint_margins(q, l);
  for (int i = 0; i < 7; ++i) {
    if (std::isfinite(q(i)) && m(i) >= margin) continue;
    std::ostringstream os;
    os << "joint " << (i + 1) << " = " << q(i) << " rad is outside [" << l.q_min(i) + margin << ", "
       << l.q_max(i) - margin << "] rad";
    if (margin > 0.0) os << " (the limits with a margin of " << margin << " rad)";
    throw Error(field, os.str());
  }
}

}  // namespace ergohand::panda
