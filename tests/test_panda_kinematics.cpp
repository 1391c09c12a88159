// SPDX-License-Identifier: BSD-3-Clause
// examples/panda/kinematics.hpp (docs/panda.md §2): FK against Franka's published table and
// numbers, the Jacobian against finite differences, the limits table, and allocation freedom.
#define EIGEN_RUNTIME_NO_MALLOC
#include "helpers/no_alloc.hpp"
// helpers/no_alloc.hpp must come first: it redirects eigen_assert.
#include <ergohand/dh_chain.hpp>
#include "helpers/approx.hpp"
#include "helpers/counting_new.hpp"  // the counting operator new of this executable
#include "helpers/errors.hpp"
#include "helpers/finite_difference.hpp"
#include "kinematics.hpp"

#include <catch2/catch.hpp>

#include <cstdlib>
#include <new>
#include <random>

using namespace ergohand;
using namespace ergohand::panda;
using ergohand::test::IsApprox;

namespace {

/// The table read literally: Π RotX(α)·TransX(a)·RotZ(θ)·TransZ(d) with generic 4 × 4 products.
Eigen::Matrix4d literal_flange(const Joints& q) {
  Eigen::Matrix4d M = Eigen::Matrix4d::Identity();
  for (std::size_t i = 0; i < 8; ++i) {
    const DhRow& r = kDhTable[i];
    const double theta = i < 7 ? q(static_cast<int>(i)) : 0.0;
    Eigen::Matrix4d X = Eigen::Matrix4d::Identity(), Z = Eigen::Matrix4d::Identity();
    X.topLeftCorner<3, 3>() = Eigen::AngleAxisd(r.alpha, Eigen::Vector3d::UnitX()).matrix();
    X(0, 3) = r.a;
    Z.topLeftCorner<3, 3>() = Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitZ()).matrix();
    Z(2, 3) = r.d;
    M = M * X * Z;
  }
  return M;
}

Isometry3d some_F_T_G() {
  Isometry3d T = Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 2, 3).normalized()).matrix();
  T.translation() << 0.01, -0.02, 0.17;
  return T;
}

}  // namespace

TEST_CASE("FK: libfranka's start posture with the Franka Hand puts the EE at (0.3069, 0, 0.4869)",
          "[panda][kinematics]") {
  // FCI documentation: F_T_EE of the Franka Hand is RotZ(−π/4), z = 0.1034 m; the libfranka
  // examples' start posture gives this EE position (and the EE's z pointing straight down).
  const Isometry3d EE = tcp_pose(libfranka_start_posture(), franka_hand_F_T_EE());
  CHECK_THAT(EE.translation(), IsApprox(Eigen::Vector3d(0.3069, 0.0, 0.4869), 5e-5));
  CHECK_THAT(EE.linear(), IsApprox(Eigen::Vector3d(1, -1, -1).asDiagonal().toDenseMatrix(), 1e-12));
  // The flange is 0.1034 m above it.
  CHECK_THAT(flange_pose(libfranka_start_posture()).translation(),
             IsApprox(Eigen::Vector3d(0.3069, 0.0, 0.4869 + 0.1034), 5e-5));
}

TEST_CASE("FK: at q = 0 the flange is at (a7, 0, d1 + d3 + d5 − d_F) pointing down",
          "[panda][kinematics]") {
  // Hand-computed from the table: x = 0.0825 − 0.0825 + 0.088, z = 0.333 + 0.316 + 0.384 − 0.107.
  const Isometry3d F = flange_pose(Joints::Zero());
  CHECK_THAT(F.translation(), IsApprox(Eigen::Vector3d(0.088, 0.0, 0.926), 1e-15));
  CHECK_THAT(F.linear(), IsApprox(Eigen::Vector3d(1, -1, -1).asDiagonal().toDenseMatrix(), 1e-15));
}

TEST_CASE("FK: the FCI documentation's example state (Franka Hand) is reproduced within 1 cm",
          "[panda][kinematics]") {
  // "Getting started": q ≈ (0.017, −0.76, −0.02, −2.34, −0.03, 1.54, 0.75) rad (printed to
  // two decimals) and O_T_EE's translation ≈ (0.305, −0.008, 0.483) m.
  Joints q;
  q << 0.017, -0.76, -0.02, -2.34, -0.03, 1.54, 0.75;
  CHECK_THAT(tcp_pose(q, franka_hand_F_T_EE()).translation(),
             IsApprox(Eigen::Vector3d(0.305, -0.008, 0.483), 0.01));
}

TEST_CASE("FK: the unrolled chain equals the literal table product and the dh_transform chain",
          "[panda][kinematics]") {
  std::mt19937 rng(7);
  for (int k = 0; k < 200; ++k) {
    const Joints q = random_posture(rng);
    const Isometry3d F = flange_pose(q);
    REQUIRE_THAT(F.matrix(), IsApprox(literal_flange(q), 1e-14));
    // Modified DH regrouped as standard DH rows (θ_i, d_i, a_{i+1}, α_{i+1}), then TransZ(d_F).
    Isometry3d S = Isometry3d::Identity();
    for (std::size_t i = 0; i < 7; ++i)
      S = S * dh_transform(kDhTable[i + 1].a, kDhTable[i + 1].alpha, kDhTable[i].d,
                           q(static_cast<int>(i)));
    S.translate(Eigen::Vector3d(0, 0, kDhTable[7].d));
    REQUIRE_THAT(F.matrix(), IsApprox(S.matrix(), 1e-14));
    // The rotation stays orthonormal, and tcp_pose = flange_pose · F_T_G.
    REQUIRE((F.linear().transpose() * F.linear() - Eigen::Matrix3d::Identity()).norm() < 1e-14);
    REQUIRE_THAT(tcp_pose(q, some_F_T_G()).matrix(), IsApprox((F * some_F_T_G()).matrix(), 1e-14));
  }
}

TEST_CASE("Jacobian: linear and angular rows match central differences of the TCP pose",
          "[panda][kinematics]") {
  std::mt19937 rng(11);
  const Isometry3d FG = some_F_T_G();
  for (int k = 0; k < 50; ++k) {
    const Joints q = random_posture(rng);
    Isometry3d T;
    Jacobian J;
    tcp_pose_and_jacobian(q, FG, T, J);
    REQUIRE_THAT(T.matrix(), IsApprox(tcp_pose(q, FG).matrix(), 1e-15));
    const auto position = [&](const Joints& x) -> Eigen::Vector3d {
      return tcp_pose(x, FG).translation();
    };
    const Eigen::Matrix<double, 3, 7> Jv = test::numeric_jacobian<3>(position, q);
    const Eigen::Matrix<double, 3, 7> Jlin = J.topRows<3>();
    REQUIRE_THAT(Jlin, IsApprox(Jv, 1e-8));
    // ω_j from R(q + h e_j)·R(q − h e_j)ᵀ = exp(2h·[ω_j]×) in R.
    const double h = 1e-6;
    for (int j = 0; j < 7; ++j) {
      Joints qp = q, qm = q;
      qp(j) += h;
      qm(j) -= h;
      const Eigen::AngleAxisd d(
          Eigen::Matrix3d(tcp_pose(qp, FG).linear() * tcp_pose(qm, FG).linear().transpose()));
      const Eigen::Vector3d w = d.angle() * d.axis() / (2 * h);
      REQUIRE_THAT(Eigen::Vector3d(J.block<3, 1>(3, j)), IsApprox(w, 1e-8));
    }
  }
}

TEST_CASE("limits: the Panda table of Franka's FCI documentation, pinned", "[panda][kinematics]") {
  const JointLimits l = JointLimits::panda();
  Joints e;
  e << 2.8973, 1.7628, 2.8973, -0.0698, 2.8973, 3.7525, 2.8973;
  CHECK(l.q_max == e);
  e << -2.8973, -1.7628, -2.8973, -3.0718, -2.8973, -0.0175, -2.8973;
  CHECK(l.q_min == e);
  e << 2.175, 2.175, 2.175, 2.175, 2.61, 2.61, 2.61;
  CHECK(l.dq_max == e);
  e << 15, 7.5, 10, 12.5, 15, 20, 20;
  CHECK(l.ddq_max == e);
  e << 7500, 3750, 5000, 6250, 7500, 10000, 10000;
  CHECK(l.dddq_max == e);
  e << 87, 87, 87, 87, 12, 12, 12;
  CHECK(l.tau_max == e);
  CHECK(l.dtau_max == Joints::Constant(1000));
  // The start posture and the default TCP (2F-85 pads closed, 0.1544 m, no yaw).
  Joints start;
  start << 0, -kPi<double> / 4, 0, -3 * kPi<double> / 4, 0, kPi<double> / 2, kPi<double> / 4;
  CHECK(libfranka_start_posture() == start);
  CHECK(default_F_T_G().matrix() == Isometry3d(Eigen::Translation3d(0, 0, 0.1544)).matrix());
}

TEST_CASE("limits: joint_margins and require_within_limits", "[panda][kinematics]") {
  const JointLimits l = JointLimits::panda();
  const Joints q = libfranka_start_posture();
  const Joints m = joint_margins(q, l);
  CHECK(m(0) == Approx(2.8973));
  CHECK(m(3) == Approx(3.0718 - 3 * kPi<double> / 4));  // nearer to q_min
  CHECK(m(5) == Approx(kPi<double> / 2 + 0.0175));
  CHECK_NOTHROW(require_within_limits(q, l, "start_q_deg"));
  Joints bad = q;
  bad(3) = 0.1;  // joint 4 above its maximum of −0.0698 rad
  CHECK(joint_margins(bad, l)(3) == Approx(-0.1698));
  auto e = test::error_of([&] { require_within_limits(bad, l, "start_q_deg"); });
  REQUIRE(e);
  CHECK(e->field() == "start_q_deg");
  CHECK_THAT(e->reason(), Catch::Contains("joint 4 = 0.1 rad is outside [-3.0718, -0.0698] rad"));
  bad = q;
  bad(6) = 2.88;  // inside the limit, but not with a 2° margin
  e = test::error_of([&] { require_within_limits(bad, l, "q", deg_to_rad(2.0)); });
  REQUIRE(e);
  CHECK_THAT(e->reason(), Catch::Contains("joint 7 = 2.88 rad") && Catch::Contains("margin"));
  bad(6) = std::nan("");
  e = test::error_of([&] { require_within_limits(bad, l, "q"); });
  REQUIRE(e);
  CHECK_THAT(e->reason(), Catch::Contains("joint 7 = nan"));
}

TEST_CASE("FK and Jacobian allocate nothing", "[panda][kinematics][no_alloc]") {
  const Joints q = libfranka_start_posture();
  const Isometry3d FG = default_F_T_G();
  Isometry3d T;
  Jacobian J;
  double sink = 0;
  const auto [eigen, news] = no_alloc::allocations_during([&] {
    sink += flange_pose(q).translation().x();
    sink += tcp_pose(q, FG).translation().y();
    tcp_pose_and_jacobian(q, FG, T, J);
    sink += J(0, 0) + joint_margins(q, JointLimits::panda())(0);
  });
  CHECK(eigen == 0);
  CHECK(news == 0);
  CHECK(std::isfinite(sink));
}
