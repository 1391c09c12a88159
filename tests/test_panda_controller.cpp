// SPDX-License-Identifier: BSD-3-Clause
// Tests of examples/panda/controller.hpp (docs/panda.md §4): the law against a case worked
// out by hand, zero error gives the Coriolis torques only, the null-space term makes no
// Cartesian force, the acceleration feed-forward produces the desired acceleration, torque
// saturation, the gains' validation, and one step (with the command checker and the move's
// next()) allocates nothing. EIGEN_RUNTIME_NO_MALLOC is defined here, before any Eigen header
// (this executable shares no precompiled header); helpers/counting_new.hpp replaces the global
// operator new.
#define EIGEN_RUNTIME_NO_MALLOC
#include "helpers/no_alloc.hpp"
// helpers/no_alloc.hpp must come first: it redirects eigen_assert.
#include "command_check.hpp"
#include "controller.hpp"
#include "helpers/counting_new.hpp"  // the counting operator new of this executable
#include "helpers/errors.hpp"
#include "kinematics.hpp"
#include "motion.hpp"

#include <Eigen/Eigenvalues>
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdlib>
#include <new>

using namespace ergohand;
using namespace ergohand::panda;
using Catch::Matchers::Contains;
using ergohand::test::error_of;

namespace {

TrajectorySample<double> sample_at(const Isometry3d& T) {
  TrajectorySample<double> s;
  s.pose = T.matrix();
  s.position = T.translation();
  s.orientation = Eigen::Quaterniond(T.linear());
  return s;
}

Joints test_posture() {
  Joints q;
  q << 0.3, -0.5, 0.2, -2.0, 0.4, 1.8, -0.6;
  return q;
}

/// A symmetric positive definite stand-in for the Panda's mass matrix [kg·m²].
Matrix7 test_mass() {
  Matrix7 A;
  for (int i = 0; i < 7; ++i)
    for (int j = 0; j < 7; ++j) A(i, j) = 0.05 * std::cos(1.0 + i + 2.0 * j);
  Matrix7 M = A * A.transpose();
  M.diagonal() += Joints(2.0, 2.5, 1.2, 1.0, 0.3, 0.2, 0.1);
  return M;
}

}  // namespace

TEST_CASE("impedance law against a case worked out by hand", "[panda][controller]") {
  // J = [I₆ 0]: τ = (F; 0) + c. Measured TCP at (0.1, 0, 0), identity orientation; desired
  // at the origin, turned by 0.4 rad about z, moving at v_d = (0, 0.2, 0), ω_d = 0.
  ImpedanceGains g;
  g.translational_stiffness = 200.0;
  g.rotational_stiffness = 20.0;
  g.translational_damping = 30.0;
  g.rotational_damping = 4.0;
  g.nullspace_stiffness = 0.0;
  g.nullspace_damping = 0.0;
  Jacobian J = Jacobian::Zero();
  J.leftCols<6>().setIdentity();
  Isometry3d measured = Isometry3d::Identity();
  measured.translation() << 0.1, 0.0, 0.0;
  Isometry3d desired = Isometry3d::Identity();
  desired.linear() = Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  TrajectorySample<double> d = sample_at(desired);
  d.velocity << 0.0, 0.2, 0.0;
  Joints dq = Joints::Zero();
  dq(0) = 0.5;   // J·q̇ = (0.5, 0, 0, 0, 0, 0)
  dq(5) = -1.0;  // ω_z = −1 rad/s
  Joints c;
  c << 1, 2, 3, 4, 5, 6, 7;
  ImpedanceOutput out;
  impedance_step(g, measured, J, Joints::Zero(), dq, d, Joints::Zero(), c, nullptr, out);
  // e = (0.1, 0, 0; −(0, 0, sin 0.2)); twist error = (0.5, −0.2, 0; 0, 0, −1).
  const double s = std::sin(0.2);
  CHECK(out.error(0) == Approx(0.1));
  CHECK(out.error(5) == Approx(-s));
  Joints expected;
  expected << -200.0 * 0.1 - 30.0 * 0.5, 30.0 * 0.2, 0.0, 0.0, 0.0, 20.0 * s + 4.0 * 1.0, 0.0;
  expected += c;
  for (int i = 0; i < 7; ++i) CHECK(out.tau(i) == Approx(expected(i)).margin(1e-12));
}

TEST_CASE("zero error and zero velocity give the Coriolis torques only", "[panda][controller]") {
  ImpedanceController ctl;
  const Joints q = test_posture();
  const auto d = sample_at(tcp_pose(q, default_F_T_G()));
  Joints c;
  c << 0.1, -0.2, 0.3, -0.4, 0.05, -0.06, 0.07;
  ImpedanceOutput out;
  const Matrix7 M = test_mass();
  ctl.step(q, Joints::Zero(), d, q, c, &M, out);
  CHECK((out.tau - c).norm() < 1e-9);
  CHECK(out.error.norm() < 1e-12);
  // A position error alone: the force pulls back along it.
  auto d2 = d;
  d2.pose(2, 3) += 0.01;
  ctl.step(q, Joints::Zero(), d2, q, Joints::Zero(), nullptr, out);
  CHECK(out.wrench(2) == Approx(1000.0 * 0.01));
  CHECK(out.tau.norm() > 1.0);
}

TEST_CASE("the null-space term makes no Cartesian force", "[panda][controller]") {
  ImpedanceController ctl;
  const Joints q = test_posture();
  const Isometry3d T = tcp_pose(q, default_F_T_G());
  Isometry3d Td = T;
  Td.translation() += Eigen::Vector3d(0.01, -0.02, 0.005);
  const auto d = sample_at(Td);
  Joints q_n = q;
  q_n(2) += 0.5;
  q_n(6) -= 0.4;
  Joints dq;
  dq << 0.1, 0.0, -0.2, 0.1, 0.3, 0.0, 0.2;
  ImpedanceOutput with, without;
  ctl.step(q, dq, d, q_n, Joints::Zero(), nullptr, with);
  ctl.step(q, dq, d, q, Joints::Zero(), nullptr, without);
  const Jacobian& J = ctl.jacobian();
  // The term is there and is large ...
  CHECK(with.tau_nullspace.norm() > 1.0);
  // ... yet (Jᵀ)⁺·τ_n = (J·Jᵀ)⁻¹·J·τ_n vanishes (λ = 1e-6 leaves ~1e-6 of it).
  const Eigen::Matrix<double, 6, 6> JJt = J * J.transpose();
  const Vector6 force = JJt.ldlt().solve(J * with.tau_nullspace);
  CHECK(force.norm() < 1e-4 * with.tau_nullspace.norm());
  // Without projection the same torque would push the TCP.
  const Joints tau0 = 10.0 * (q_n - q) - ctl.gains().nullspace_damping * dq;
  CHECK(JJt.ldlt().solve(J * tau0).norm() > 0.1 * tau0.norm());
  // The task part is the same with and without the null-space reference.
  CHECK((with.tau_task - without.tau_task).norm() < 1e-12);
}

TEST_CASE("the acceleration feed-forward makes J·M⁻¹·τ the desired acceleration",
          "[panda][controller]") {
  ImpedanceGains g;
  g.nullspace_stiffness = 0.0;
  g.nullspace_damping = 0.0;
  g.regularisation = 1e-12;
  ImpedanceController ctl(g);
  const Joints q = test_posture();
  auto d = sample_at(tcp_pose(q, default_F_T_G()));
  d.acceleration << 0.5, -0.3, 0.2;
  d.angular_acceleration << 0.1, 0.4, -0.2;
  const Matrix7 M = test_mass();
  ImpedanceOutput out;
  ctl.step(q, Joints::Zero(), d, q, Joints::Zero(), &M, out);
  Vector6 a_d;
  a_d << d.acceleration, d.angular_acceleration;
  const Vector6 a = ctl.jacobian() * M.llt().solve(out.tau);
  CHECK((a - a_d).norm() < 1e-6);
  // Without M there is no feed-forward: zero error, zero torque.
  ctl.step(q, Joints::Zero(), d, q, Joints::Zero(), nullptr, out);
  CHECK(out.tau.norm() < 1e-9);
}

/// The closed loop Λ·ë + D·ė + K·e = 0 as ż = A·z, z = (e; ė): its eigenvalues. Test-only
/// (EigenSolver allocates).
Eigen::VectorXcd closed_loop_poles(const Vector6& stiffness,
                                   const Eigen::Matrix<double, 6, 6>& Lambda,
                                   const Eigen::Matrix<double, 6, 6>& D) {
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(12, 12);
  A.topRightCorner<6, 6>().setIdentity();
  const Eigen::Matrix<double, 6, 6> K = stiffness.asDiagonal();
  A.bottomLeftCorner<6, 6>() = -Lambda.llt().solve(K);
  A.bottomRightCorner<6, 6>() = -Lambda.llt().solve(D);
  return Eigen::EigenSolver<Eigen::MatrixXd>(A, false).eigenvalues();
}

TEST_CASE("the damping designed from the inertia gives every mode the damping ratio",
          "[panda][controller]") {
  Vector6 stiffness;
  stiffness << 1000.0, 1000.0, 1000.0, 50.0, 50.0, 50.0;
  SECTION("a point mass: D = 2ζ·√(K·m) on every axis") {
    const Eigen::Matrix<double, 6, 6> Lambda = 4.0 * Eigen::Matrix<double, 6, 6>::Identity();
    const Eigen::Matrix<double, 6, 6> D = damping_from_inertia(stiffness, Lambda, 0.7);
    const Vector6 expected = 2.0 * 0.7 * (4.0 * stiffness).cwiseSqrt();
    CHECK((D - Eigen::Matrix<double, 6, 6>(expected.asDiagonal())).norm() < 1e-9 * D.norm());
  }
  SECTION("a coupled inertia (the Panda's at a test posture)") {
    Isometry3d T;
    Jacobian J;
    tcp_pose_and_jacobian(test_posture(), default_F_T_G(), T, J);
    const Matrix7 M = test_mass();
    const Eigen::Matrix<double, 6, 6> Lambda = (J * M.llt().solve(J.transpose())).inverse();
    REQUIRE(Lambda.diagonal().maxCoeff() / Lambda.diagonal().minCoeff() > 10.0);  // coupled
    for (const double zeta : {0.3, 0.7, 1.0}) {
      INFO("zeta " << zeta);
      const Eigen::Matrix<double, 6, 6> D = damping_from_inertia(stiffness, Lambda, zeta);
      CHECK((D - D.transpose()).norm() < 1e-9 * D.norm());
      const Eigen::VectorXcd poles = closed_loop_poles(stiffness, Lambda, D);
      for (int i = 0; i < poles.size(); ++i) {
        // ζ of a pole pair: −Re/|λ| (a double real pole of ζ = 1 splits by ~√ε).
        CHECK(poles(i).real() < 0.0);
        CHECK(-poles(i).real() / std::abs(poles(i)) ==
              Approx(zeta).margin(zeta == 1.0 ? 1e-4 : 1e-9));
      }
    }
    // The diagonal dampings 2·√K, designed for a unit mass, leave some mode underdamped.
    const Vector6 unit = 2.0 * stiffness.cwiseSqrt();
    const Eigen::VectorXcd fixed =
        closed_loop_poles(stiffness, Lambda, Eigen::Matrix<double, 6, 6>(unit.asDiagonal()));
    double least = 1.0;
    for (int i = 0; i < fixed.size(); ++i)
      least = std::min(least, -fixed(i).real() / std::abs(fixed(i)));
    CHECK(least < 0.5);
  }
}

TEST_CASE("the law uses the designed damping only with M and a damping ratio",
          "[panda][controller]") {
  // At rest on the desired pose, moving with J·q̇ ≠ ẋ_d: F = −D·(J·q̇ − ẋ_d) (+ Λ·a_d = 0).
  ImpedanceGains g;
  g.nullspace_stiffness = 0.0;
  g.nullspace_damping = 0.0;
  g.regularisation = 1e-12;
  g.damping_ratio = 0.8;
  ImpedanceController ctl(g);
  const Joints q = test_posture();
  const auto d = sample_at(tcp_pose(q, default_F_T_G()));
  const Joints dq = Joints(0.1, -0.2, 0.05, 0.3, -0.1, 0.2, 0.4);
  const Matrix7 M = test_mass();
  ImpedanceOutput out;
  ctl.step(q, dq, d, q, Joints::Zero(), &M, out);
  const Jacobian& J = ctl.jacobian();
  const Eigen::Matrix<double, 6, 6> Lambda = (J * M.llt().solve(J.transpose())).inverse();
  Vector6 stiffness;
  stiffness << Eigen::Vector3d::Constant(g.translational_stiffness),
      Eigen::Vector3d::Constant(g.rotational_stiffness);
  const Vector6 expected = -damping_from_inertia(stiffness, Lambda, 0.8) * (J * dq);
  CHECK((out.wrench - expected).norm() < 1e-6 * expected.norm());
  // Without M: the diagonal dampings.
  ctl.step(q, dq, d, q, Joints::Zero(), nullptr, out);
  Vector6 diagonal;
  diagonal << Eigen::Vector3d::Constant(g.translational_damping),
      Eigen::Vector3d::Constant(g.rotational_damping);
  CHECK((out.wrench + diagonal.cwiseProduct(J * dq)).norm() < 1e-9);
}

TEST_CASE("torques are clipped to the Panda's limits", "[panda][controller]") {
  ImpedanceController ctl;
  const Joints q = test_posture();
  Isometry3d far = tcp_pose(q, default_F_T_G());
  far.translation() += Eigen::Vector3d(0.5, 0.5, 0.5);
  ImpedanceOutput out;
  ctl.step(q, Joints::Zero(), sample_at(far), q, Joints::Zero(), nullptr, out);
  CHECK(ctl.saturated());
  const Joints tau_max = JointLimits::panda().tau_max;
  CHECK((out.tau.cwiseAbs() - tau_max).maxCoeff() <= 0.0);
  CHECK((out.tau.cwiseAbs() - tau_max).maxCoeff() == Approx(0.0).margin(1e-12));
  ImpedanceController raw(ImpedanceGains{}, default_F_T_G(), JointLimits::panda(), false);
  raw.step(q, Joints::Zero(), sample_at(far), q, Joints::Zero(), nullptr, out);
  CHECK_FALSE(raw.saturated());
  CHECK((out.tau.cwiseAbs() - tau_max).maxCoeff() > 0.0);
}

TEST_CASE("invalid gains are refused with the field", "[panda][controller]") {
  ImpedanceGains g;
  g.rotational_damping = -1.0;
  auto e = error_of([&] { ImpedanceController c(g); });
  REQUIRE(e);
  CHECK(e->field() == "gains.rotational_damping");
  CHECK_THAT(e->reason(), Contains("finite number >= 0"));
  g = ImpedanceGains{};
  g.translational_stiffness = std::nan("");
  e = error_of([&] { validate(g); });
  REQUIRE(e);
  CHECK(e->field() == "gains.translational_stiffness");
  g = ImpedanceGains{};
  g.regularisation = 0.0;
  e = error_of([&] { validate(g); });
  REQUIRE(e);
  CHECK(e->field() == "gains.regularisation");
  Isometry3d bad = default_F_T_G();
  bad.translation()(0) = std::nan("");
  e = error_of([&] { ImpedanceController c(ImpedanceGains{}, bad); });
  REQUIRE(e);
  CHECK(e->field() == "F_T_G");
  g = ImpedanceGains{};
  g.damping_ratio = -0.5;
  e = error_of([&] { validate(g); });
  REQUIRE(e);
  CHECK(e->field() == "gains.damping_ratio");
  CHECK_THAT(e->reason(), Contains("finite number >= 0"));
  CHECK_NOTHROW(validate(ImpedanceGains::libfranka_example()));
}

TEST_CASE("one control step and one checked command allocate nothing", "[panda][no_alloc]") {
  ImpedanceController ctl;
  ImpedanceGains designed;
  designed.damping_ratio = 1.0;
  ImpedanceController ctl_designed(designed);
  const Joints q = test_posture();
  const Isometry3d T = tcp_pose(q, default_F_T_G());
  auto d = sample_at(T);
  d.pose(0, 3) += 0.001;
  d.acceleration << 0.1, 0.0, 0.0;
  const Matrix7 M = test_mass();
  Joints dq = Joints::Constant(0.1), c = Joints::Constant(0.01);
  ImpedanceOutput out;
  CommandChecker check(T, q);
  const auto [eigen, news] = no_alloc::allocations_during([&] {
    for (int k = 0; k < 10; ++k) {
      ctl.step(q, dq, d, q, c, &M, out);
      ctl.step(q, dq, d, q, c, nullptr, out);
      ctl_designed.step(q, dq, d, q, c, &M, out);
      check.command(d.pose);
      check.joints(q);
    }
    check.finish();
  });
  CHECK(eigen == 0);
  CHECK(news == 0);
  CHECK(check.violation_count() > 0);  // the 1 mm jump of the first command, so the path ran
}

TEST_CASE("the move's next() allocates nothing over a whole move", "[panda][no_alloc]") {
  Isometry3d target = tcp_pose(libfranka_start_posture(), default_F_T_G());
  target.linear() = target.linear() * Eigen::AngleAxisd(2.0, Eigen::Vector3d::UnitZ());
  target.translation() += Eigen::Vector3d(0.1, 0.1, -0.05);
  MoveOptions o;
  o.limits = CartesianLimits<double>::panda();
  o.release = true;
  MoveSource source(MoveGoal::backed_off(target), o);
  RobotState state;
  state.q = libfranka_start_posture();
  REQUIRE(source.begin(state).ok);
  Command cmd;
  long cycles = 0;
  bool finished = false;
  const auto [eigen, news] = no_alloc::allocations_during([&] {
    for (long k = 0; k < 200000 && !finished; ++k) {
      state.t_s = static_cast<double>(k) * kControlPeriod;
      source.next(state, cmd);
      finished = cmd.finished;
      ++cycles;
    }
  });
  CHECK(finished);
  CHECK(cycles > 1000);
  CHECK(eigen == 0);
  CHECK(news == 0);
}
