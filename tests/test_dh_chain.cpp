// SPDX-License-Identifier: BSD-3-Clause
// Tests of dh_chain.hpp: the DH row transform, the base rotation, both joint maps (the
// anatomical one of docs/model.md §3.2 and the paper's printed Table I) and the segment-length map.
#include <ergohand/dh_chain.hpp>
#include "helpers/approx.hpp"
#include "helpers/fixtures.hpp"

#include <catch2/catch.hpp>

#include <random>
#include <string>
#include <type_traits>

using namespace ergohand;
using ergohand::test::IsApprox;
using ergohand::test::measured_right_arm;
using ergohand::test::tol;

namespace {

/// Rz(θ)·Tz(d)·Tx(a)·Rx(α) from Eigen primitives, independent of dh_transform.
template <typename S>
Isometry3<S> reference_dh(S a, S alpha, S d, S theta) {
  Isometry3<S> T = Isometry3<S>::Identity();
  T = Eigen::AngleAxis<S>(theta, Vector3<S>::UnitZ()) *
      Eigen::Translation<S, 3>(Vector3<S>(S(0), S(0), d)) *
      Eigen::Translation<S, 3>(Vector3<S>(a, S(0), S(0))) *
      Eigen::AngleAxis<S>(alpha, Vector3<S>::UnitX());
  return T;
}

/// Frame origins 0…8 in B of the chain, composed from dh_transform and B_R_dh0.
template <typename S>
std::array<Vector3<S>, kNumJoints + 1> chain_origins(const std::array<DHRow<S>, kNumJoints>& t,
                                                     const JointVector<S>& q) {
  Isometry3<S> T = Isometry3<S>::Identity();
  T.linear() = B_R_dh0<S>();
  std::array<Vector3<S>, kNumJoints + 1> o{};
  o[0] = T.translation();
  for (int i = 0; i < kNumJoints; ++i) {
    const auto& r = t[static_cast<std::size_t>(i)];
    T = T * dh_transform(r.a, r.alpha, r.d, r.theta(q(i)));
    o[static_cast<std::size_t>(i) + 1] = T.translation();
  }
  return o;
}

}  // namespace

TEMPLATE_TEST_CASE("dh_transform equals Rz(theta) Tz(d) Tx(a) Rx(alpha)", "[dh_chain]", float,
                   double) {
  using S = TestType;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> ang(-4.0, 4.0), len(-0.5, 0.5);
  for (int k = 0; k < 200; ++k) {
    const S a = S(len(rng)), d = S(len(rng)), alpha = S(ang(rng)), theta = S(ang(rng));
    const Isometry3<S> T = dh_transform(a, alpha, d, theta);
    const Isometry3<S> R = reference_dh(a, alpha, d, theta);
    CHECK_THAT(T.matrix(), IsApprox(R.matrix(), 4 * tol<S>()));
    // A proper rigid transform.
    CHECK_THAT((T.linear() * T.linear().transpose()).eval(),
               IsApprox(Matrix3<S>::Identity(), 4 * tol<S>()));
    CHECK(T.linear().determinant() == Approx(1.0).margin(4 * tol<S>()));
    CHECK_THAT(T.matrix().row(3), IsApprox(Eigen::Matrix<S, 1, 4>(S(0), S(0), S(0), S(1)), 0.0));
  }
  // Single factors.
  const S h = kPi<S> / S(2);
  CHECK_THAT(dh_transform(S(0), S(0), S(0.3), S(0)).translation(),
             IsApprox(Vector3<S>(S(0), S(0), S(0.3)), 0.0));
  CHECK_THAT(dh_transform(S(0.2), S(0), S(0), h).translation(),
             IsApprox(Vector3<S>(S(0), S(0.2), S(0)), tol<S>()));  // a along the rotated x
  CHECK_THAT(dh_transform(S(0), h, S(0), S(0)).linear() * Vector3<S>::UnitY(),
             IsApprox(Vector3<S>::UnitZ(), tol<S>()));
}

TEMPLATE_TEST_CASE("DHRow::theta is sign * q + offset", "[dh_chain]", float, double) {
  using S = TestType;
  DHRow<S> r;
  CHECK(r.theta(S(0.7)) == S(0.7));
  r.sign = S(-1);
  r.offset = S(0.5);
  CHECK(r.theta(S(0.7)) == Approx(-0.2).margin(tol<S>()));
}

TEMPLATE_TEST_CASE("B_R_dh0 has columns (z_B, x_B, y_B)", "[dh_chain]", float, double) {
  using S = TestType;
  const Matrix3<S> R = B_R_dh0<S>();
  CHECK_THAT(R.col(0), IsApprox(Vector3<S>::UnitZ(), 0.0));  // DH x0 up
  CHECK_THAT(R.col(1), IsApprox(Vector3<S>::UnitX(), 0.0));  // DH y0 forward
  CHECK_THAT(R.col(2), IsApprox(Vector3<S>::UnitY(), 0.0));  // DH z0 left: joint 1 is lateral
  CHECK(R.determinant() == S(1));
}

TEMPLATE_TEST_CASE("TableLengths inverts the FK map of the segment vectors", "[dh_chain]", float,
                   double) {
  using S = TestType;
  const Anthropometry<S> a = measured_right_arm<S>();
  const auto l = TableLengths<S>::from_right_arm(a);
  const auto& s = a.shoulder_from_l5;
  const auto& h = a.elbow_from_shoulder;
  const auto& r = a.wrist_from_elbow;
  CHECK_THAT(l.spine, IsApprox(Vector3<S>(-s.x(), -s.y(), s.z()), 0.0));
  CHECK_THAT(l.humerus, IsApprox(Vector3<S>(-h.x(), h.y(), -h.z()), 0.0));
  CHECK_THAT(l.radius, IsApprox(Vector3<S>(r.x(), r.y(), -r.z()), 0.0));
  // For an upright right arm the printed lengths are positive.
  const auto p = TableLengths<S>::from_right_arm(from_stature(S(1.83)));
  CHECK(p.spine.y() > S(0));
  CHECK(p.spine.z() > S(0));
  CHECK(p.humerus.z() > S(0));
  CHECK(p.radius.z() > S(0));
}

TEMPLATE_TEST_CASE("anatomical map: (s_i, o_i) and a_i, alpha_i, d_i as in docs/model.md §3.2",
                   "[dh_chain]", float, double) {
  using S = TestType;
  const S h = kPi<S> / S(2), pi = kPi<S>;
  const S gamma = S(0.21);
  const Anthropometry<S> arm = measured_right_arm<S>(gamma);
  const auto t = arm_dh_table(arm);  // default map is the anatomical one
  const auto l = TableLengths<S>::from_right_arm(arm);
  const S sign[kNumJoints] = {1, -1, -1, 1, 1, 1, -1, 1};
  const S offset[kNumJoints] = {0, 0, h, 0, pi, h, h, 0};
  const S a[kNumJoints] = {l.spine.z(), 0, 0, -l.humerus.x(), 0, -l.radius.y(), 0, 0};
  const S alpha[kNumJoints] = {-h, h, h, h, h + gamma, h, h, 0};
  const S d[kNumJoints] = {-l.spine.y(),  -l.spine.x(),  0, -l.humerus.z(), -l.humerus.y(),
                           -l.radius.z(), -l.radius.x(), 0};
  for (int i = 0; i < kNumJoints; ++i) {
    CAPTURE(i);
    const auto& r = t[static_cast<std::size_t>(i)];
    CHECK(r.sign == sign[i]);
    CHECK(r.offset == offset[i]);
    CHECK(r.a == a[i]);
    CHECK(r.alpha == alpha[i]);
    CHECK(r.d == d[i]);
  }
  CHECK(std::string(to_string(JointMap::Anatomical)) == "anatomical");
  CHECK(std::string(to_string(JointMap::PaperTable)) == "paper_table");
}

TEMPLATE_TEST_CASE("PaperTable map reproduces the rows of the paper's printed Table I",
                   "[dh_chain]", float, double) {
  using S = TestType;
  const S h = kPi<S> / S(2), pi = kPi<S>;
  const S gamma = S(0.17);
  const Anthropometry<S> arm = measured_right_arm<S>(gamma);
  const auto t = arm_dh_table(arm, JointMap::PaperTable);
  const auto l = TableLengths<S>::from_right_arm(arm);
  // Table I: i, a_i, alpha_i, d_i (gamma is this library's addition to alpha_5).
  const S a[kNumJoints] = {l.spine.z(), 0, 0, -l.humerus.x(), 0, -l.radius.y(), 0, 0};
  const S alpha[kNumJoints] = {-h, h, h, h, h + gamma, h, h, 0};
  const S d[kNumJoints] = {-l.spine.y(),  -l.spine.x(),  0, -l.humerus.z(), -l.humerus.y(),
                           -l.radius.z(), -l.radius.x(), 0};
  for (int i = 0; i < kNumJoints; ++i) {
    CAPTURE(i);
    const auto& r = t[static_cast<std::size_t>(i)];
    CHECK(r.a == a[i]);
    CHECK(r.alpha == alpha[i]);
    CHECK(r.d == d[i]);
  }
  // θ_i(q) = q1, q2, q3 + π/2, q4 − π/2, q5 + π, q6 + π/2, q7 + π/2, q8.
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  for (int k = 0; k < 50; ++k) {
    JointVector<S> q;
    for (int i = 0; i < kNumJoints; ++i) q(i) = S(u(rng));
    const S printed[kNumJoints] = {q(0),      q(1),     q(2) + h, q(3) - h,
                                   q(4) + pi, q(5) + h, q(6) + h, q(7)};
    for (int i = 0; i < kNumJoints; ++i) {
      CAPTURE(k, i);
      CHECK(t[static_cast<std::size_t>(i)].theta(q(i)) == Approx(printed[i]).margin(tol<S>()));
    }
  }
  // γ = 0 is exactly the printed table.
  const auto t0 = arm_dh_table(measured_right_arm<S>(), JointMap::PaperTable);
  CHECK(t0[4].alpha == h);
}

TEMPLATE_TEST_CASE("the maps differ only in signs of q2, q3, q7 and the offset of q4", "[dh_chain]",
                   float, double) {
  using S = TestType;
  const auto an = arm_dh_table(measured_right_arm<S>(S(0.1)), JointMap::Anatomical);
  const auto pt = arm_dh_table(measured_right_arm<S>(S(0.1)), JointMap::PaperTable);
  for (int i = 0; i < kNumJoints; ++i) {
    CAPTURE(i);
    const auto k = static_cast<std::size_t>(i);
    CHECK(an[k].a == pt[k].a);
    CHECK(an[k].alpha == pt[k].alpha);
    CHECK(an[k].d == pt[k].d);
    const bool flipped = i == 1 || i == 2 || i == 6;
    CHECK(an[k].sign == (flipped ? -pt[k].sign : pt[k].sign));
    CHECK(pt[k].sign == S(1));
    CHECK(an[k].offset == (i == 3 ? pt[k].offset + kPi<S> / S(2) : pt[k].offset));
  }
}

TEMPLATE_TEST_CASE("chain at q = 0 reproduces the segment vectors (anatomical map, gamma = 0)",
                   "[dh_chain]", float, double) {
  using S = TestType;
  const double t = 4 * tol<S>();
  SECTION("measured vectors with every component non-zero") {
    const Anthropometry<S> arm = measured_right_arm<S>();
    const auto o = chain_origins(arm_dh_table(arm), JointVector<S>::Zero().eval());
    CHECK_THAT(o[0], IsApprox(Vector3<S>::Zero(), 0.0));
    CHECK_THAT((o[2] - o[0]).eval(), IsApprox(arm.shoulder_from_l5, t));
    CHECK_THAT((o[5] - o[2]).eval(), IsApprox(arm.elbow_from_shoulder, t));
    CHECK_THAT((o[7] - o[5]).eval(), IsApprox(arm.wrist_from_elbow, t));
    CHECK_THAT(o[8], IsApprox(o[7], t));  // the hand row has no length
    CHECK_THAT(o[3], IsApprox(o[2], t));  // the shoulder is a ball joint
  }
  SECTION("random vectors") {
    std::mt19937 rng(99);
    std::uniform_real_distribution<double> u(-0.1, 0.1), len(0.15, 0.45);
    for (int k = 0; k < 50; ++k) {
      Anthropometry<S> arm;
      arm.shoulder_from_l5 = Vector3<S>(S(u(rng)), S(-len(rng) / 2), S(len(rng)));
      arm.elbow_from_shoulder = Vector3<S>(S(u(rng)), S(u(rng)), S(-len(rng)));
      arm.wrist_from_elbow = Vector3<S>(S(u(rng)), S(u(rng)), S(-len(rng)));
      const auto o = chain_origins(arm_dh_table(arm), JointVector<S>::Zero().eval());
      CHECK_THAT((o[2] - o[0]).eval(), IsApprox(arm.shoulder_from_l5, t));
      CHECK_THAT((o[5] - o[2]).eval(), IsApprox(arm.elbow_from_shoulder, t));
      CHECK_THAT((o[7] - o[5]).eval(), IsApprox(arm.wrist_from_elbow, t));
    }
  }
  SECTION("the carrying angle moves only the wrist") {
    const Anthropometry<S> arm = measured_right_arm<S>(S(0.3));
    const auto o = chain_origins(arm_dh_table(arm), JointVector<S>::Zero().eval());
    CHECK_THAT((o[2] - o[0]).eval(), IsApprox(arm.shoulder_from_l5, t));
    CHECK_THAT((o[5] - o[2]).eval(), IsApprox(arm.elbow_from_shoulder, t));
    CHECK((o[7] - o[5]).norm() == Approx(arm.wrist_from_elbow.norm()).margin(t));
    CHECK((o[7] - o[5] - arm.wrist_from_elbow).norm() > 0.01);
  }
  SECTION("the paper's map puts the shoulder in the same place") {
    const Anthropometry<S> arm = measured_right_arm<S>();
    const auto o =
        chain_origins(arm_dh_table(arm, JointMap::PaperTable), JointVector<S>::Zero().eval());
    CHECK_THAT((o[2] - o[0]).eval(), IsApprox(arm.shoulder_from_l5, t));
    CHECK((o[5] - o[2]).norm() == Approx(arm.elbow_from_shoulder.norm()).margin(t));
    CHECK((o[7] - o[5]).norm() == Approx(arm.wrist_from_elbow.norm()).margin(t));
  }
}
