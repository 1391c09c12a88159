// SPDX-License-Identifier: BSD-3-Clause
// Tests of costs.hpp: the nominal posture, the compensation cost Ψ and the objective f, with
// their analytic gradients (and f's Hessian) against central finite differences.
#include <ergohand/costs.hpp>
#include "helpers/approx.hpp"
#include "helpers/finite_difference.hpp"
#include "helpers/fixtures.hpp"

#include <catch2/catch.hpp>

#include <random>
#include <type_traits>

using namespace ergohand;
using ergohand::test::IsApprox;
using ergohand::test::max_abs_diff;
using ergohand::test::random_vector;

namespace {

template <typename S>
Impairment<S> random_impairment(std::mt19937& rng) {
  Impairment<S> W{random_vector<S>(rng, 0, 1)};
  // Make some entries exactly 0 or 1.
  std::uniform_int_distribution<int> pick(0, kNumJoints - 1);
  W.w(pick(rng)) = S(0);
  W.w(pick(rng)) = S(1);
  return W;
}

template <typename S>
double rel_tol() {
  return std::is_same<S, float>::value ? 1e-5 : 1e-13;
}

}  // namespace

TEMPLATE_TEST_CASE("nominal_posture is elbow 90 deg, all else 0", "[costs]", float, double) {
  using S = TestType;
  const JointVector<S> qn = nominal_posture<S>();
  for (int i = 0; i < kNumJoints; ++i) {
    CAPTURE(i);
    if (i == index(Joint::ElbowFlexion))
      CHECK(qn(i) == Approx(deg_to_rad(90.0)).epsilon(rel_tol<S>()));
    else
      CHECK(qn(i) == S(0));
  }
  CHECK(nominal_posture()(4) == kPi<double> / 2);
  // The objective's defaults are the paper's.
  const ObjectiveTerms<S> t;
  CHECK_THAT(t.q_nominal, IsApprox(qn, 0.0));
  CHECK_THAT(t.q_measured, IsApprox(JointVector<S>::Zero().eval(), 0.0));
  CHECK(t.alpha == S(0.1));
}

TEMPLATE_TEST_CASE("compensation cost: non-negative, zero at q_n, ignores blocked joints",
                   "[costs]", float, double) {
  using S = TestType;
  const JointVector<S> qn = nominal_posture<S>();
  std::mt19937 rng(3);
  SECTION("non-negative for random W and q") {
    for (int k = 0; k < 200; ++k) {
      const Impairment<S> W = random_impairment<S>(rng);
      const JointVector<S> q = random_vector<S>(rng, -3, 3);
      CHECK(compensation_cost(W, q, qn) >= S(0));
    }
  }
  SECTION("zero at the nominal posture, positive elsewhere, for a healthy user") {
    const Impairment<S> W = impairment_none<S>();
    CHECK(compensation_cost(W, qn, qn) == S(0));
    for (int i = 0; i < kNumJoints; ++i) {
      JointVector<S> q = qn;
      q(i) += S(0.1);
      CHECK(compensation_cost(W, q, qn) == Approx(0.01).epsilon(1e-4));
    }
  }
  SECTION("blocked joints (w = 1) do not count") {
    const Impairment<S> W = impairment_wrist_blocked<S>();
    for (int k = 0; k < 50; ++k) {
      JointVector<S> q = random_vector<S>(rng, -2, 2);
      const S base = compensation_cost(W, q, qn);
      q(6) += S(1.3);
      q(7) -= S(0.7);
      CHECK(compensation_cost(W, q, qn) == base);
      JointVector<S> g;
      (void)compensation_cost(W, q, qn, &g);
      CHECK(g(6) == S(0));
      CHECK(g(7) == S(0));
    }
    JointVector<S> q = qn;
    q(6) = S(1.0);
    q(7) = S(-0.5);
    CHECK(compensation_cost(W, q, qn) == S(0));
    // Only blocked joints away from q_n, and every joint blocked: no cost at all.
    const Impairment<S> all{JointVector<S>::Ones()};
    CHECK(compensation_cost(all, random_vector<S>(rng, -2, 2), qn) == S(0));
  }
}

TEMPLATE_TEST_CASE("compensation cost matches its formula and its gradient", "[costs]", float,
                   double) {
  using S = TestType;
  std::mt19937 rng(11);
  for (int k = 0; k < 100; ++k) {
    const Impairment<S> W = random_impairment<S>(rng);
    const JointVector<S> q = random_vector<S>(rng, -2.5, 2.5);
    const JointVector<S> qn = random_vector<S>(rng, -1, 1);
    // Ψ = ‖(I − W)(q − q_n)‖², with I − W as a full matrix.
    const Eigen::Matrix<S, kNumJoints, kNumJoints> IW =
        Eigen::Matrix<S, kNumJoints, kNumJoints>::Identity() -
        Eigen::Matrix<S, kNumJoints, kNumJoints>(W.w.asDiagonal());
    const S expected = (IW * (q - qn)).squaredNorm();
    JointVector<S> g;
    const S psi = compensation_cost(W, q, qn, &g);
    CHECK(psi == Approx(expected).epsilon(rel_tol<S>()).margin(rel_tol<S>()));
    CHECK(compensation_cost(W, q, qn) == psi);  // the gradient is optional
    const auto f = [&](const JointVector<S>& x) { return compensation_cost(W, x, qn); };
    const JointVector<S> gn = ergohand::test::numeric_gradient(f, q);
    CHECK(max_abs_diff(g, gn) <= ergohand::test::derivative_tolerance<S>() * (1 + gn.norm()));
    // Analytic: 2 (I − W)² (q − q_n).
    CHECK_THAT(g, IsApprox((S(2) * IW * IW * (q - qn)).eval(), 10 * rel_tol<S>()));
  }
}

TEMPLATE_TEST_CASE("objective matches its formula and its gradient", "[costs]", float, double) {
  using S = TestType;
  std::mt19937 rng(12);
  using Mat = Eigen::Matrix<S, kNumJoints, kNumJoints>;
  for (int k = 0; k < 100; ++k) {
    const Impairment<S> W = random_impairment<S>(rng);
    ObjectiveTerms<S> t;
    t.q_measured = random_vector<S>(rng, -1.5, 1.5);
    t.q_nominal = k % 2 ? nominal_posture<S>() : random_vector<S>(rng, -1, 1);
    t.alpha = S(std::uniform_real_distribution<double>(0.01, 2)(rng));
    const JointVector<S> q = random_vector<S>(rng, -2.5, 2.5);
    const Mat Wm = W.w.asDiagonal();
    const Mat IW = Mat::Identity() - Wm;
    const S expected =
        (Wm * (q - t.q_measured)).squaredNorm() + t.alpha * (IW * (q - t.q_nominal)).squaredNorm();
    JointVector<S> g;
    const S fv = objective(W, t, q, &g);
    CHECK(fv == Approx(expected).epsilon(rel_tol<S>()).margin(rel_tol<S>()));
    CHECK(objective(W, t, q) == fv);
    const auto f = [&](const JointVector<S>& x) { return objective(W, t, x); };
    const JointVector<S> gn = ergohand::test::numeric_gradient(f, q);
    CHECK(max_abs_diff(g, gn) <= ergohand::test::derivative_tolerance<S>() * (1 + gn.norm()));
    const JointVector<S> ga =
        S(2) * (Wm * Wm * (q - t.q_measured) + t.alpha * IW * IW * (q - t.q_nominal));
    CHECK_THAT(g, IsApprox(ga, 10 * rel_tol<S>()));
    // The Hessian: the Jacobian of the analytic gradient, diagonal.
    const auto grad = [&](const JointVector<S>& x) {
      JointVector<S> gx;
      (void)objective(W, t, x, &gx);
      return gx;
    };
    const Mat Hn = ergohand::test::numeric_jacobian<kNumJoints>(grad, q);
    const Mat H = objective_hessian_diagonal(W, t).asDiagonal();
    CHECK(max_abs_diff(H, Hn) <= ergohand::test::derivative_tolerance<S>() * (1 + Hn.norm()));
  }
}

TEMPLATE_TEST_CASE("objective limits: healthy user, blocked joints, alpha scaling", "[costs]",
                   float, double) {
  using S = TestType;
  std::mt19937 rng(13);
  const JointVector<S> qn = nominal_posture<S>();
  for (int k = 0; k < 30; ++k) {
    ObjectiveTerms<S> t;
    t.q_measured = random_vector<S>(rng, -1.5, 1.5);
    const JointVector<S> q = random_vector<S>(rng, -2, 2);
    // W = 0: f = α Ψ, independent of the measured posture.
    const Impairment<S> none = impairment_none<S>();
    CHECK(objective(none, t, q) ==
          Approx(t.alpha * compensation_cost(none, q, qn)).epsilon(rel_tol<S>()));
    // W = I: f = ‖q − q_m‖², independent of α and of q_n.
    const Impairment<S> all{JointVector<S>::Ones()};
    CHECK(objective(all, t, q) == Approx((q - t.q_measured).squaredNorm()).epsilon(rel_tol<S>()));
    // Wrist blocked: at q = q_m on the wrist and q_n elsewhere, f = 0 and ∇f = 0.
    const Impairment<S> wrist = impairment_wrist_blocked<S>();
    JointVector<S> q0 = qn;
    q0.template tail<2>() = t.q_measured.template tail<2>();
    JointVector<S> g;
    CHECK(objective(wrist, t, q0, &g) == S(0));
    CHECK(g.isZero(S(0)));
    // General W: the objective is the α-weighted Ψ plus the measured-posture term.
    const Impairment<S> W = random_impairment<S>(rng);
    const S fit = (W.w.cwiseProduct(q - t.q_measured)).squaredNorm();
    CHECK(objective(W, t, q) ==
          Approx(fit + t.alpha * compensation_cost(W, q, t.q_nominal)).epsilon(rel_tol<S>()));
  }
}
