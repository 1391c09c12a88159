// SPDX-License-Identifier: BSD-3-Clause
// The Cartesian impedance law (controller.hpp; docs/panda.md §4), compiled once in
// ergohand_panda_core.
#include "controller.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

namespace ergohand::panda {

Eigen::Vector3d orientation_error(const Eigen::Matrix3d& R,
                                  const Eigen::Quaterniond& q_d) noexcept {
  Eigen::Quaterniond q(R);
  if (q_d.coeffs().dot(q.coeffs()) < 0.0) q.coeffs() = -q.coeffs();
  const Eigen::Quaterniond e = q.inverse() * q_d;
  return -(R * e.vec());
}

Eigen::Matrix<double, 6, 6> damping_from_inertia(const Vector6& stiffness,
                                                 const Eigen::Matrix<double, 6, 6>& Lambda,
                                                 double zeta) noexcept {
  using Matrix6 = Eigen::Matrix<double, 6, 6>;
  const Eigen::GeneralizedSelfAdjointEigenSolver<Matrix6> modes(
      Matrix6(stiffness.asDiagonal()), Lambda, Eigen::ComputeEigenvectors | Eigen::Ax_lBx);
  const Vector6 omega = modes.eigenvalues().cwiseMax(0.0).cwiseSqrt();
  const Matrix6 LV = Lambda * modes.eigenvectors();
  return LV * (2.0 * zeta * omega).asDiagonal() * LV.transpose();
}

void impedance_step(const ImpedanceGains& g, const Isometry3d& R_T_G, const Jacobian& J,
                    const Joints& q, const Joints& dq, const TrajectorySample<double>& d,
                    const Joints& q_n, const Joints& coriolis, const Matrix7* mass,
                    ImpedanceOutput& out) noexcept {
  out.error.head<3>() = R_T_G.translation() - d.pose.topRightCorner<3, 1>();
  Eigen::Quaterniond q_d(Eigen::Matrix3d(d.pose.topLeftCorner<3, 3>()));
  out.error.tail<3>() = orientation_error(R_T_G.linear(), q_d);
  Vector6 xdot_d;
  xdot_d << d.velocity, d.angular_velocity;
  const Vector6 twist_error = J * dq - xdot_d;
  Vector6 stiffness;
  stiffness << Eigen::Vector3d::Constant(g.translational_stiffness),
      Eigen::Vector3d::Constant(g.rotational_stiffness);
  out.wrench = -stiffness.cwiseProduct(out.error);
  bool designed_damping = false;
  if (mass != nullptr) {
    Vector6 a_d;
    a_d << d.acceleration, d.angular_acceleration;
    const Eigen::Matrix<double, 7, 6> MinvJt = mass->llt().solve(J.transpose());
    Eigen::Matrix<double, 6, 6> Linv = J * MinvJt;
    Linv.diagonal().array() += g.regularisation;
    const Eigen::LDLT<Eigen::Matrix<double, 6, 6>> Linv_ldlt(Linv);
    out.wrench += Linv_ldlt.solve(a_d);
    if (g.damping_ratio > 0.0) {
      const Eigen::Matrix<double, 6, 6> Lambda =
          Linv_ldlt.solve(Eigen::Matrix<double, 6, 6>::Identity());
      out.wrench -= damping_from_inertia(stiffness, Lambda, g.damping_ratio) * twist_error;
      designed_damping = true;
    }
  }
  if (!designed_damping) {
    out.wrench.head<3>() -= g.translational_damping * twist_error.head<3>();
    out.wrench.tail<3>() -= g.rotational_damping * twist_error.tail<3>();
  }
  out.tau_task = J.transpose() * out.wrench;
  Eigen::Matrix<double, 6, 6> JJt = J * J.transpose();
  JJt.diagonal().array() += g.regularisation;
  const Joints tau0 = g.nullspace_stiffness * (q_n - q) - g.nullspace_damping * dq;
  const Vector6 y = JJt.ldlt().solve(J * tau0);
  out.tau_nullspace = tau0 - J.transpose() * y;
  out.tau = out.tau_task + out.tau_nullspace + coriolis;
}

}  // namespace ergohand::panda
