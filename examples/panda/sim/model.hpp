// SPDX-License-Identifier: BSD-3-Clause
/// @file
/// The Panda MJCF of the sim backend (docs/panda.md §7), written from Franka's modified-DH
/// table (kinematics.hpp, kDhTable) with primitive geometry and no meshes, a 2F-85-like
/// gripper at the flange and the held object. Header-only; does not need MuJoCo.
///
/// Bodies `link1` … `link7` are the DH frames 1 … 7: body i sits at pos = (a, −sin α·d,
/// cos α·d) and quat = RotX(α) in body i−1, with a hinge about its local z, so the model's
/// forward kinematics is the DH chain. `flange` is F (TransZ(0.107) in link7), site `tcp` is
/// G (F_T_G in the flange), body `held_object` is fixed in the flange at F_T_G·G_T_obj and
/// carries the object's mass while the gripper holds it; body `object` (mocap) shows where
/// the object is. Every geom has contype = conaffinity = 0: no contacts.
#pragma once

#include <ergohand/types.hpp>
#include "../kinematics.hpp"

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <cmath>
#include <cstdio>
#include <string>

namespace ergohand::panda::sim {

/// Inertial parameters of one Panda link in its DH frame: mass [kg], centre of mass [m] and
/// the inertia tensor about the centre of mass, (Ixx, Iyy, Izz, Ixy, Ixz, Iyz) [kg·m²].
struct LinkInertial {
  double mass;
  std::array<double, 3> com;
  std::array<double, 6> inertia;
};

/// Links 1 … 7. Source: the identified parameters of franka_ros (franka_description,
/// inertial.yaml) as carried by the MuJoCo Menagerie model franka_emika_panda (Apache-2.0):
/// not Franka's own dynamic model, which is not published (docs/panda.md §7).
inline constexpr std::array<LinkInertial, 7> kLinkInertials{{
    {4.970684,
     {0.003875, 0.002081, -0.04762},
     {0.70337, 0.70661, 0.0091170, -0.00013900, 0.0067720, 0.019169}},
    {0.646926,
     {-0.003141, -0.02872, 0.003495},
     {0.0079620, 2.8110e-2, 2.5995e-2, -3.925e-3, 1.0254e-2, 7.04e-4}},
    {3.228604,
     {2.7518e-2, 3.9252e-2, -6.6502e-2},
     {3.7242e-2, 3.6155e-2, 1.083e-2, -4.761e-3, -1.1396e-2, -1.2805e-2}},
    {3.587895,
     {-5.317e-2, 1.04419e-1, 2.7454e-2},
     {2.5853e-2, 1.9552e-2, 2.8323e-2, 7.796e-3, -1.332e-3, 8.641e-3}},
    {1.225946,
     {-1.1953e-2, 4.1065e-2, -3.8437e-2},
     {3.5549e-2, 2.9474e-2, 8.627e-3, -2.117e-3, -4.037e-3, 2.29e-4}},
    {1.666555,
     {6.0149e-2, -1.4117e-2, -1.0517e-2},
     {1.964e-3, 4.354e-3, 5.433e-3, 1.09e-4, -1.158e-3, 3.41e-4}},
    {0.735522,
     {1.0517e-2, -4.252e-3, 6.1597e-2},
     {1.2516e-2, 1.0027e-2, 4.815e-3, -4.28e-4, -1.196e-3, -7.41e-4}},
}};

/// What the generated model depends on. Setup-time data; validate() checks it.
struct ModelOptions {
  /// Flange-to-TCP transform (a rigid transform; G's z is the approach axis).
  Isometry3d F_T_G = default_F_T_G();
  /// Gripper (2F-85 plus adapter) mass [kg] and centre of mass in F [m]. Default: 0.9 kg,
  /// the sum of the 2F-85 inertials of the MuJoCo Menagerie model robotiq_2f85.
  double gripper_mass_kg = 0.9;
  Eigen::Vector3d gripper_com_F{0.0, 0.0, 0.06};
  /// Held object: mass [kg] (0: no object), pose in G, box half-sizes [m].
  double object_mass_kg = 0.2;
  Isometry3d G_T_obj = Isometry3d::Identity();
  Eigen::Vector3d object_half_size_m{0.03, 0.03, 0.05};
  /// Joint armature [kg·m²] (reflected rotor inertia, the MuJoCo Menagerie Panda's 0.1) and
  /// viscous damping [N·m·s/rad], the same on every joint. Damping 0 by default: the Panda
  /// compensates its joint friction itself (FCI: torque commands are gravity- and
  /// friction-compensated); a positive value models friction it leaves uncompensated.
  double armature = 0.1;
  double damping = 0.0;
  double timestep_s = 1e-3;  ///< integrator step [s]; the backends run at kControlPeriod
};

namespace detail {

inline bool is_rigid(const Isometry3d& T) noexcept {
  if (!T.matrix().allFinite()) return false;
  const Eigen::Matrix3d R = T.linear();
  return (R.transpose() * R - Eigen::Matrix3d::Identity()).norm() < 1e-9 && R.determinant() > 0;
}

inline bool finite_nonneg(double x) noexcept { return std::isfinite(x) && x >= 0.0; }

}  // namespace detail

/// Checks every field; the field name is `sim.<name>`.
[[nodiscard]] inline Validation validate(const ModelOptions& o) {
  if (!detail::is_rigid(o.F_T_G))
    return {"sim.F_T_G", "must be a rigid transform (finite, orthonormal rotation, det +1)"};
  if (!std::isfinite(o.gripper_mass_kg) || !(o.gripper_mass_kg > 0.0) || o.gripper_mass_kg > 5.0)
    return {"sim.gripper_mass_kg",
            "must be in (0, 5] kg, got " + std::to_string(o.gripper_mass_kg)};
  if (!o.gripper_com_F.allFinite() || o.gripper_com_F.norm() > 0.5)
    return {"sim.gripper_com_F", "must be finite and within 0.5 m of the flange"};
  if (!detail::finite_nonneg(o.object_mass_kg) || o.object_mass_kg > 3.0)
    return {"sim.object_mass_kg",
            "must be in [0, 3] kg (the Panda's payload), got " + std::to_string(o.object_mass_kg)};
  if (!detail::is_rigid(o.G_T_obj))
    return {"sim.G_T_obj", "must be a rigid transform (finite, orthonormal rotation, det +1)"};
  if (!o.object_half_size_m.allFinite() || !(o.object_half_size_m.minCoeff() > 0.0) ||
      o.object_half_size_m.maxCoeff() > 0.5)
    return {"sim.object_half_size_m", "every half-size must be in (0, 0.5] m"};
  if (!detail::finite_nonneg(o.armature) || !detail::finite_nonneg(o.damping))
    return {"sim.armature", "armature and damping must be finite and non-negative"};
  if (!std::isfinite(o.timestep_s) || !(o.timestep_s > 0.0) || o.timestep_s > 1e-2)
    return {"sim.timestep_s", "must be in (0, 0.01] s, got " + std::to_string(o.timestep_s)};
  return {};
}

namespace detail {

/// "x y z" with 17 significant digits (round-trip exact).
inline std::string vec(double x, double y, double z) {
  char b[96];
  std::snprintf(b, sizeof b, "%.17g %.17g %.17g", x, y, z);
  return b;
}

inline std::string vec(const Eigen::Vector3d& v) { return vec(v.x(), v.y(), v.z()); }

/// `pos="…" quat="w x y z"` of a pose.
inline std::string pose_attrs(const Isometry3d& T) {
  const Eigen::Quaterniond q(T.linear());
  char b[128];
  std::snprintf(b, sizeof b, " quat=\"%.17g %.17g %.17g %.17g\"", q.w(), q.x(), q.y(), q.z());
  return " pos=\"" + vec(T.translation()) + "\"" + b;
}

inline std::string num(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%.17g", x);
  return b;
}

/// Inertia of a solid box with half-sizes h and mass m about its centre: (Ixx, Iyy, Izz).
inline Eigen::Vector3d box_inertia(double m, const Eigen::Vector3d& h) {
  const Eigen::Vector3d s = (2.0 * h).cwiseAbs2();
  return m / 12.0 * Eigen::Vector3d(s.y() + s.z(), s.x() + s.z(), s.x() + s.y());
}

}  // namespace detail

/// The MJCF text of the model. Joint ranges and motor ctrlranges are JointLimits::panda()
/// (q_min … q_max; ±tau_max); `integrator="implicit"` (MuJoCo 2.2.2 has no implicitfast),
/// `<compiler autolimits="true"/>`. Throws Error (validate()) on bad options.
[[nodiscard]] inline std::string panda_mjcf(const ModelOptions& o = {}) {
  validate(o).throw_if_invalid();
  using detail::num;
  using detail::vec;
  const JointLimits lim = JointLimits::panda();
  std::string x;
  x.reserve(8192);
  x += "<mujoco model=\"ergohand_panda\">\n";
  x += "  <compiler angle=\"radian\" autolimits=\"true\"/>\n";
  x += "  <option timestep=\"" + num(o.timestep_s) +
       "\" integrator=\"implicit\" gravity=\"0 0 -9.81\"/>\n";
  x += "  <default><geom contype=\"0\" conaffinity=\"0\" rgba=\"0.9 0.9 0.9 1\"/></default>\n";
  x += "  <worldbody>\n";
  x += "    <body name=\"link0\"><geom type=\"cylinder\" size=\"0.06 0.05\" pos=\"0 0 0.05\"/>\n";
  std::string indent = "    ";
  for (std::size_t i = 0; i < 7; ++i) {
    const DhRow& r = kDhTable[i];
    const LinkInertial& in = kLinkInertials[i];
    indent += "  ";
    const double ha = 0.5 * r.alpha;
    x += indent + "<body name=\"link" + std::to_string(i + 1) + "\" pos=\"" +
         vec(r.a, -std::sin(r.alpha) * r.d, std::cos(r.alpha) * r.d) + "\" quat=\"" +
         num(std::cos(ha)) + " " + num(std::sin(ha)) + " 0 0\">\n";
    x += indent + "  <joint name=\"joint" + std::to_string(i + 1) + "\" axis=\"0 0 1\" range=\"" +
         num(lim.q_min(static_cast<int>(i))) + " " + num(lim.q_max(static_cast<int>(i))) +
         "\" armature=\"" + num(o.armature) + "\" damping=\"" + num(o.damping) + "\"/>\n";
    x += indent + "  <inertial mass=\"" + num(in.mass) + "\" pos=\"" +
         vec(in.com[0], in.com[1], in.com[2]) + "\" fullinertia=\"" + num(in.inertia[0]) + " " +
         num(in.inertia[1]) + " " + num(in.inertia[2]) + " " + num(in.inertia[3]) + " " +
         num(in.inertia[4]) + " " + num(in.inertia[5]) + "\"/>\n";
    // Primitive geometry: a capsule from the link origin to its centre of mass.
    x += indent + "  <geom type=\"capsule\" size=\"0.05\" fromto=\"0 0 0 " +
         vec(in.com[0], in.com[1], in.com[2]) + "\"/>\n";
  }
  // The flange F (θ = 0 row) with the gripper, the TCP site and the held object.
  indent += "  ";
  const Eigen::Vector3d g_in = detail::box_inertia(o.gripper_mass_kg, {0.04, 0.04, 0.05});
  x += indent + "<body name=\"flange\" pos=\"0 0 " + num(kDhTable[7].d) + "\">\n";
  x += indent + "  <inertial mass=\"" + num(o.gripper_mass_kg) + "\" pos=\"" +
       vec(o.gripper_com_F) + "\" diaginertia=\"" + vec(g_in) + "\"/>\n";
  x += indent + "  <geom type=\"cylinder\" size=\"0.04 0.05\" pos=\"" + vec(o.gripper_com_F) +
       "\" rgba=\"0.2 0.2 0.2 1\"/>\n";
  x += indent + "  <site name=\"tcp\"" + detail::pose_attrs(o.F_T_G) + " size=\"0.005\"/>\n";
  if (o.object_mass_kg > 0.0) {
    const Eigen::Vector3d ob = detail::box_inertia(o.object_mass_kg, o.object_half_size_m);
    x += indent + "  <body name=\"held_object\"" + detail::pose_attrs(o.F_T_G * o.G_T_obj) +
         "><inertial mass=\"" + num(o.object_mass_kg) + "\" pos=\"0 0 0\" diaginertia=\"" +
         vec(ob) + "\"/></body>\n";
  }
  x += indent + "</body>\n";
  for (std::size_t i = 7; i-- > 0;) {
    x += indent.substr(0, indent.size() - 2 * (7 - i)) + "</body>\n";
  }
  x += "    </body>\n";
  if (o.object_mass_kg > 0.0)
    x += "    <body name=\"object\" mocap=\"true\"><geom type=\"box\" size=\"" +
         vec(o.object_half_size_m) + "\" rgba=\"0.9 0.5 0.1 1\"/></body>\n";
  x += "  </worldbody>\n  <actuator>\n";
  for (int i = 0; i < 7; ++i)
    x += "    <motor name=\"motor" + std::to_string(i + 1) + "\" joint=\"joint" +
         std::to_string(i + 1) + "\" gear=\"1\" ctrlrange=\"" + num(-lim.tau_max(i)) + " " +
         num(lim.tau_max(i)) + "\"/>\n";
  x += "  </actuator>\n</mujoco>\n";
  return x;
}

}  // namespace ergohand::panda::sim
