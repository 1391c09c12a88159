// SPDX-License-Identifier: BSD-3-Clause
// detail/dense_qp.hpp: the Goldfarb–Idnani solver returns KKT points of random convex QPs and
// reports infeasible ones.
#include <ergohand/detail/dense_qp.hpp>

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <Eigen/QR>
#include <catch2/catch.hpp>

#include <random>

namespace {

constexpr int kN = 8;
constexpr int kMax = 34;
using Qp = ergohand::detail::DenseQp<kN, kMax>;
using Vector = Qp::Vector;
using Matrix = Qp::Matrix;

struct RandomQp {
  Matrix G;
  Vector g;
  Qp::Rows A;
  Qp::Values b;
  int equalities{0};
};

/// A convex QP that is feasible by construction: every constraint holds at a known point x0.
RandomQp random_qp(std::mt19937& rng, int equalities, int inequalities) {
  std::normal_distribution<double> normal(0.0, 1.0);
  RandomQp q;
  Matrix M;
  for (int i = 0; i < kN; ++i)
    for (int j = 0; j < kN; ++j) M(i, j) = normal(rng);
  q.G = M * M.transpose() + 0.1 * Matrix::Identity();
  for (int i = 0; i < kN; ++i) q.g(i) = 3.0 * normal(rng);
  Vector x0;
  for (int i = 0; i < kN; ++i) x0(i) = normal(rng);
  const int m = equalities + inequalities;
  q.A.resize(m, kN);
  q.b.resize(m);
  for (int r = 0; r < m; ++r) {
    for (int j = 0; j < kN; ++j) q.A(r, j) = normal(rng);
    const double slack = r < equalities ? 0.0 : std::abs(normal(rng));
    q.b(r) = q.A.row(r).dot(x0) - slack;
  }
  q.equalities = equalities;
  return q;
}

}  // namespace

TEST_CASE("random feasible QPs: the solution meets the KKT conditions", "[dense_qp]") {
  std::mt19937 rng(17);
  Qp qp;
  int with_active = 0;
  for (int k = 0; k < 2000; ++k) {
    const int me = k % 3, mi = 1 + k % 30;
    const RandomQp q = random_qp(rng, me, mi);
    Vector x;
    Qp::Values u;
    REQUIRE(qp.solve(q.G, q.g, q.A, q.b, q.equalities, x, u) == Qp::Result::Optimal);
    const Qp::Values slack = q.A * x - q.b;
    const double scale = 1.0 + q.g.cwiseAbs().maxCoeff();
    for (int r = 0; r < me; ++r) CHECK(std::abs(slack(r)) <= 1e-9 * scale);
    for (int r = me; r < me + mi; ++r) {
      CHECK(slack(r) >= -1e-9 * scale);                                 // primal feasibility
      CHECK(u(r) >= 0.0);                                               // dual feasibility
      CHECK(std::abs(u(r) * slack(r)) <= 1e-9 * scale * (1.0 + u(r)));  // complementarity
    }
    // Stationarity: G x + g = Aᵀ u.
    CHECK((q.G * x + q.g - q.A.transpose() * u).cwiseAbs().maxCoeff() <= 1e-8 * scale);
    if ((u.array() > 0.0).any()) ++with_active;
  }
  CHECK(with_active > 1000);  // the constraints really bind
}

TEST_CASE("an unconstrained QP returns -G^-1 g; infeasible and non-convex QPs are reported",
          "[dense_qp]") {
  Qp qp;
  const Matrix G = 2.0 * Matrix::Identity();
  const Vector g = Vector::Ones();
  Qp::Rows A(0, kN);
  Qp::Values b(0);
  Vector x;
  Qp::Values u;
  REQUIRE(qp.solve(G, g, A, b, 0, x, u) == Qp::Result::Optimal);
  CHECK((x + 0.5 * Vector::Ones()).norm() <= 1e-15);

  A.resize(2, kN);
  b.resize(2);
  A.setZero();
  A(0, 0) = 1.0;   // x0 ≥ 1
  A(1, 0) = -1.0;  // x0 ≤ −1
  b << 1.0, 1.0;
  CHECK(qp.solve(G, g, A, b, 0, x, u) == Qp::Result::Infeasible);

  Matrix indefinite = Matrix::Identity();
  indefinite(3, 3) = -1.0;
  CHECK(qp.solve(indefinite, g, A, b, 0, x, u) == Qp::Result::NotConvex);
}

TEST_CASE("a bound-constrained QP matches the clamped minimiser", "[dense_qp]") {
  // Separable: min Σ (x_i − t_i)² with l ≤ x ≤ u has the solution clamp(t).
  Qp qp;
  const Matrix G = 2.0 * Matrix::Identity();
  Vector t;
  t << -3, -1, -0.2, 0, 0.4, 1.5, 2, 5;
  const Vector g = -2.0 * t;
  Qp::Rows A(2 * kN, kN);
  Qp::Values b(2 * kN);
  A.setZero();
  for (int j = 0; j < kN; ++j) {
    A(j, j) = 1.0;
    b(j) = -1.0;
    A(kN + j, j) = -1.0;
    b(kN + j) = -1.0;
  }
  Vector x;
  Qp::Values u;
  REQUIRE(qp.solve(G, g, A, b, 0, x, u) == Qp::Result::Optimal);
  CHECK((x - t.cwiseMax(-1.0).cwiseMin(1.0)).cwiseAbs().maxCoeff() <= 1e-14);
}

namespace {

/// The QP q with the box lower ≤ x ≤ upper appended to A as unit rows (the form before
/// simple bounds), for comparison with the simple-bound overload.
RandomQp with_box_rows(const RandomQp& q, const Vector& lower, const Vector& upper) {
  RandomQp r = q;
  const int m = static_cast<int>(q.A.rows());
  r.A.resize(m + 2 * kN, kN);
  r.b.resize(m + 2 * kN);
  r.A.topRows(m) = q.A;
  r.b.head(m) = q.b;
  r.A.bottomRows(2 * kN).setZero();
  for (int j = 0; j < kN; ++j) {
    r.A(m + j, j) = 1.0;
    r.b(m + j) = lower(j);
    r.A(m + kN + j, j) = -1.0;
    r.b(m + kN + j) = -upper(j);
  }
  return r;
}

/// Two solves of q, `a` the reference: the same result and, when optimal, the same minimiser
/// and multipliers (to rounding). Returns whether both were optimal.
bool same_solve(const RandomQp& q, Qp::Result r_a, const Vector& x_a, const Qp::Values& u_a,
                Qp::Result r_b, const Vector& x_b, const Qp::Values& u_b) {
  REQUIRE(r_b == r_a);
  if (r_a != Qp::Result::Optimal) return false;
  const double scale = 1.0 + q.g.cwiseAbs().maxCoeff();
  CHECK((x_b - x_a).cwiseAbs().maxCoeff() <= 1e-10 * scale);
  CHECK((u_b - u_a).cwiseAbs().maxCoeff() <= 1e-8 * scale * (1.0 + u_a.norm()));
  return true;
}

}  // namespace

TEST_CASE("simple bounds give the solution and multipliers of the same bounds as unit rows",
          "[dense_qp]") {
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> width(0.05, 2.0);
  Qp qp, rows_qp;
  int with_active_bound = 0;
  for (int k = 0; k < 2000; ++k) {
    const int me = k % 3, mi = k % 15;  // ≤ 16 rows and the 16 bounds: ≤ kMax
    const RandomQp q = random_qp(rng, me, mi);
    // A box around a point that satisfies the rows (random_qp's x0 is not exposed: take the
    // rows' own least-violated point, the solution without bounds).
    Vector x_free;
    Qp::Values u_free;
    REQUIRE(qp.solve(q.G, q.g, q.A, q.b, q.equalities, x_free, u_free) == Qp::Result::Optimal);
    Vector lower, upper;
    for (int j = 0; j < kN; ++j) {
      // Half of the boxes cut the free solution off on one side.
      const double shift = k % 2 == 0 ? 0.0 : width(rng);
      lower(j) = x_free(j) - width(rng) + shift;
      upper(j) = lower(j) + 3.0;
    }
    const RandomQp box = with_box_rows(q, lower, upper);
    Vector x_rows, x_bounds;
    Qp::Values u_rows, u_bounds;
    const auto r_rows = rows_qp.solve(box.G, box.g, box.A, box.b, box.equalities, x_rows, u_rows);
    const auto r_bounds =
        qp.solve(q.G, q.g, q.A, q.b, q.equalities, lower, upper, x_bounds, u_bounds);
    REQUIRE(r_bounds == r_rows);
    if (r_rows != Qp::Result::Optimal) continue;
    REQUIRE(u_bounds.size() == u_rows.size());
    const double scale = 1.0 + q.g.cwiseAbs().maxCoeff();
    CHECK((x_bounds - x_rows).cwiseAbs().maxCoeff() <= 1e-12 * scale);
    CHECK((u_bounds - u_rows).cwiseAbs().maxCoeff() <= 1e-10 * scale * (1.0 + u_rows.norm()));
    if ((u_bounds.tail(2 * kN).array() > 0.0).any()) ++with_active_bound;
  }
  CHECK(with_active_bound > 500);  // the bounds really bind
}

TEST_CASE("an inverse factor of G gives the solution and multipliers of G", "[dense_qp]") {
  // solve_factored(W, …) with any W, W Wᵀ = G⁻¹: here L⁻ᵀ Q for G = L Lᵀ and a random
  // orthogonal Q, so that W is not the triangular factor solve(G, …) computes.
  std::mt19937 rng(31);
  std::normal_distribution<double> normal(0.0, 1.0);
  Qp with_g, factored;
  int optimal = 0;
  for (int k = 0; k < 1000; ++k) {
    const int me = k % 3, mi = 1 + k % 15;
    const RandomQp q = random_qp(rng, me, mi);
    Matrix random;
    for (int i = 0; i < kN; ++i)
      for (int j = 0; j < kN; ++j) random(i, j) = normal(rng);
    const Matrix Q = Eigen::HouseholderQR<Matrix>(random).householderQ();
    const Matrix L = q.G.llt().matrixL();
    const Matrix W = L.inverse().transpose() * Q;
    const Vector lower = Vector::Constant(-1.5), upper = Vector::Constant(1.5);
    Vector x_g, x_w;
    Qp::Values u_g, u_w;
    const auto r_g = with_g.solve(q.G, q.g, q.A, q.b, q.equalities, lower, upper, x_g, u_g);
    const auto r_w =
        factored.solve_factored(W, q.g, q.A, q.b, q.equalities, lower, upper, x_w, u_w);
    if (same_solve(q, r_g, x_g, u_g, r_w, x_w, u_w)) ++optimal;
  }
  CHECK(optimal > 500);
}

TEST_CASE("a warm-started QP gives the cold solution and multipliers with fewer changes",
          "[dense_qp]") {
  // Pairs of nearby QPs, as consecutive SQP steps are: the second solved cold and warm (after
  // the first), with the same result; the warm start saves added and dropped constraints.
  std::mt19937 rng(29);
  std::normal_distribution<double> normal(0.0, 1.0);
  Qp warm, cold;
  warm.set_warm_start(true);
  long warm_changes = 0, cold_changes = 0;
  int fewer = 0, more = 0, compared = 0;
  for (int k = 0; k < 2000; ++k) {
    const int me = k % 2, mi = 4 + k % 12;
    RandomQp q = random_qp(rng, me, mi);
    const Vector lower = Vector::Constant(-1.5), upper = Vector::Constant(1.5);
    Vector x;
    Qp::Values u;
    const auto first = warm.solve(q.G, q.g, q.A, q.b, q.equalities, lower, upper, x, u);
    if (first != Qp::Result::Optimal) continue;
    for (int i = 0; i < kN; ++i) q.g(i) += 0.05 * normal(rng);
    for (int r = 0; r < me + mi; ++r) q.b(r) += 0.02 * normal(rng);
    Vector x_warm, x_cold;
    Qp::Values u_warm, u_cold;
    const auto r_cold = cold.solve(q.G, q.g, q.A, q.b, q.equalities, lower, upper, x_cold, u_cold);
    const auto r_warm = warm.solve(q.G, q.g, q.A, q.b, q.equalities, lower, upper, x_warm, u_warm);
    if (!same_solve(q, r_cold, x_cold, u_cold, r_warm, x_warm, u_warm)) continue;
    ++compared;
    warm_changes += warm.last_changes();
    cold_changes += cold.last_changes();
    fewer += warm.last_changes() < cold.last_changes() ? 1 : 0;
    more += warm.last_changes() > cold.last_changes() ? 1 : 0;
  }
  CHECK(compared > 1500);
  CHECK(fewer > 100);
  CHECK(warm_changes < cold_changes);
  CAPTURE(warm_changes, cold_changes, fewer, more);
  CHECK(more < fewer);
}
