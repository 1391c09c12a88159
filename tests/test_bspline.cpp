// SPDX-License-Identifier: BSD-3-Clause
// Tests of bspline.hpp: interpolation through waypoints with exact end velocity and
// acceleration, continuity at every knot, de Boor derivatives against central finite
// differences, the minimum-jerk quintic's closed forms, and the factories' error messages.
#include <ergohand/bspline.hpp>
#include "helpers/errors.hpp"

#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <random>
#include <type_traits>
#include <vector>

using namespace ergohand;
using ergohand::test::error_of;

namespace {

template <typename S>
double tol() {
  return std::is_same<S, float>::value ? 2e-3 : 1e-9;
}

/// A random interpolation problem: N + 1 waypoints at increasing times.
template <typename Spline>
Spline random_interpolant(std::mt19937& rng, int n_points, std::vector<double>& u,
                          Eigen::Matrix<double, Spline::kDim, Eigen::Dynamic>& pts,
                          std::array<typename Spline::Point, 4>& ends) {
  using S = typename Spline::Point::Scalar;
  std::uniform_real_distribution<double> gap(0.2, 1.0), val(-1.0, 1.0);
  u.assign(static_cast<std::size_t>(n_points), 0.0);
  for (int k = 1; k < n_points; ++k) u[static_cast<std::size_t>(k)] = u[k - 1] + gap(rng);
  pts.resize(Spline::kDim, n_points);
  for (int k = 0; k < n_points; ++k)
    for (int d = 0; d < Spline::kDim; ++d) pts(d, k) = val(rng);
  for (auto& e : ends)
    for (int d = 0; d < Spline::kDim; ++d) e(d) = S(val(rng));
  return Spline::interpolate(u, pts.template cast<S>().eval(), ends[0], ends[1], ends[2], ends[3]);
}

}  // namespace

TEMPLATE_TEST_CASE(
    "interpolation passes through every waypoint with the prescribed end "
    "velocity and acceleration",
    "[bspline]", float, double) {
  using S = TestType;
  std::mt19937 rng(11);
  for (int n_points = 2; n_points <= 8; ++n_points) {
    std::vector<double> u;
    Eigen::Matrix<double, 3, Eigen::Dynamic> pts;
    std::array<Eigen::Matrix<S, 3, 1>, 4> e;
    const auto s = random_interpolant<BSpline<S, 3>>(rng, n_points, u, pts, e);
    CAPTURE(n_points);
    REQUIRE(s.num_control_points() == n_points + 4);
    for (int k = 0; k < n_points; ++k)
      CHECK((s(S(u[static_cast<std::size_t>(k)])).template cast<double>() - pts.col(k))
                .cwiseAbs()
                .maxCoeff() < tol<S>());
    const S u0 = S(u.front()), u1 = S(u.back());
    CHECK((s.derivative(u0, 1) - e[0]).cwiseAbs().maxCoeff() < 10 * tol<S>());
    CHECK((s.derivative(u0, 2) - e[1]).cwiseAbs().maxCoeff() < 10 * tol<S>());
    CHECK((s.derivative(u1, 1) - e[2]).cwiseAbs().maxCoeff() < 10 * tol<S>());
    CHECK((s.derivative(u1, 2) - e[3]).cwiseAbs().maxCoeff() < 10 * tol<S>());
    // Clamped: the curve starts and ends at the first and last control points.
    CHECK((s(u0) - s.control_points().col(0)).cwiseAbs().maxCoeff() < tol<S>());
    CHECK((s(u1) - s.control_points().col(n_points + 3)).cwiseAbs().maxCoeff() < tol<S>());
  }
}

TEST_CASE("other degrees interpolate too (cubic, septic)", "[bspline]") {
  std::mt19937 rng(5);
  std::vector<double> u;
  Eigen::Matrix<double, 2, Eigen::Dynamic> pts;
  std::array<Eigen::Vector2d, 4> e;
  const auto cubic = random_interpolant<BSpline<double, 2, 3>>(rng, 5, u, pts, e);
  const auto check = [&](const auto& s) {
    for (int k = 0; k < 5; ++k)
      CHECK((s(u[static_cast<std::size_t>(k)]) - pts.col(k)).cwiseAbs().maxCoeff() < 1e-9);
    CHECK((s.derivative(u.front(), 1) - e[0]).norm() < 1e-8);
    CHECK((s.derivative(u.front(), 2) - e[1]).norm() < 1e-8);
    CHECK((s.derivative(u.back(), 1) - e[2]).norm() < 1e-8);
    CHECK((s.derivative(u.back(), 2) - e[3]).norm() < 1e-8);
  };
  check(cubic);
  const auto septic = BSpline<double, 2, 7>::interpolate(u, pts, e[0], e[1], e[2], e[3]);
  check(septic);
  // A cubic has a constant third derivative on each span, a septic not.
  CHECK(cubic.derivative(0.5 * (u[0] + cubic.knot(4)), 3).allFinite());
}

TEST_CASE("derivatives are continuous at every knot up to order p - 1 (and 3)", "[bspline]") {
  std::mt19937 rng(3);
  std::vector<double> u;
  Eigen::Matrix<double, 3, Eigen::Dynamic> pts;
  std::array<Eigen::Vector3d, 4> e;
  const auto s = random_interpolant<BSpline<double, 3>>(rng, 8, u, pts, e);
  const double eps = 1e-9;
  for (int i = 6; i < s.num_control_points(); ++i) {  // interior knots of a quintic
    const double k = s.knot(i);
    CAPTURE(i, k);
    std::array<Eigen::Vector3d, 4> left, right;
    s.evaluate(k - eps, 3, left.data());
    s.evaluate(k + eps, 3, right.data());
    for (int d = 0; d <= 3; ++d) {
      const double scale = 1.0 + left[static_cast<std::size_t>(d)].norm();
      CHECK((left[static_cast<std::size_t>(d)] - right[static_cast<std::size_t>(d)]).norm() <
            1e-6 * scale);
    }
  }
}

TEST_CASE("de Boor derivatives match central finite differences", "[bspline]") {
  std::mt19937 rng(7);
  std::vector<double> u;
  Eigen::Matrix<double, 3, Eigen::Dynamic> pts;
  std::array<Eigen::Vector3d, 4> e;
  const auto s = random_interpolant<BSpline<double, 3>>(rng, 6, u, pts, e);
  std::uniform_real_distribution<double> where(u.front() + 0.01, u.back() - 0.01);
  const double h = 1e-5;
  for (int trial = 0; trial < 200; ++trial) {
    const double x = where(rng);
    std::array<Eigen::Vector3d, 4> d, dp, dm;
    s.evaluate(x, 3, d.data());
    s.evaluate(x + h, 3, dp.data());
    s.evaluate(x - h, 3, dm.data());
    for (int k = 1; k <= 3; ++k) {
      const Eigen::Vector3d fd = (dp[k - 1] - dm[k - 1]) / (2 * h);
      CHECK((fd - d[static_cast<std::size_t>(k)]).norm() <
            1e-5 * (1 + d[static_cast<std::size_t>(k)].norm()));
    }
  }
}

TEST_CASE("the two-point quintic is the minimum-jerk profile with its closed forms", "[bspline]") {
  // s(τ) = Δ(10τ³ − 15τ⁴ + 6τ⁵): peak velocity 1.875 Δ/T, peak acceleration (10/√3) Δ/T²,
  // jerk 60 Δ/T³ at the ends, ∫ jerk² dt = 720 Δ²/T⁵: with τ = t/T the jerk is
  // (Δ/T³)(60 − 360τ + 360τ²), and ∫₀¹ (60 − 360τ + 360τ²)² dτ = 720 (docs/trajectory.md §1).
  const double T = 1.7, delta = 0.45;
  const std::array<double, 2> u{0.0, T};
  Eigen::Matrix<double, 1, 2> pts;
  pts << 0.0, delta;
  const Eigen::Matrix<double, 1, 1> z = Eigen::Matrix<double, 1, 1>::Zero();
  const auto s = BSpline<double, 1>::interpolate(u, pts, z, z, z, z);
  REQUIRE(s.num_control_points() == 6);
  for (double tau = 0; tau <= 1.0; tau += 0.05) {
    const double expected = delta * tau * tau * tau * (10 - 15 * tau + 6 * tau * tau);
    CHECK(s(tau * T)(0) == Approx(expected).margin(1e-13));
  }
  CHECK(s.derivative(T / 2, 1)(0) == Approx(1.875 * delta / T).epsilon(1e-12));
  const double tau_a = 0.5 - std::sqrt(3.0) / 6;  // where |acceleration| peaks
  CHECK(s.derivative(tau_a * T, 2)(0) ==
        Approx(10 / std::sqrt(3.0) * delta / (T * T)).epsilon(1e-11));
  CHECK(s.derivative(0, 3)(0) == Approx(60 * delta / (T * T * T)).epsilon(1e-11));
  // jerk² is a quartic: 3-point Gauss–Legendre per panel is exact.
  const int panels = 50;
  const double g = std::sqrt(0.6);
  double integral = 0;
  for (int i = 0; i < panels; ++i) {
    const double a = T * i / panels, b = T * (i + 1) / panels, m = (a + b) / 2, r = (b - a) / 2;
    const double nodes[3] = {m - g * r, m, m + g * r}, weights[3] = {5.0 / 9, 8.0 / 9, 5.0 / 9};
    for (int k = 0; k < 3; ++k)
      integral += r * weights[k] * std::pow(s.derivative(nodes[k], 3)(0), 2);
  }
  CHECK(integral == Approx(720 * delta * delta / std::pow(T, 5)).epsilon(1e-11));
}

TEST_CASE("evaluation clamps the parameter to the spline's range", "[bspline]") {
  const std::array<double, 2> u{1.0, 3.0};
  Eigen::Matrix<double, 2, 2> pts;
  pts << 0, 1, 2, -1;
  const Eigen::Vector2d v(0.3, 0.1), z = Eigen::Vector2d::Zero();
  const auto s = BSpline<double, 2>::interpolate(u, pts, v, z, z, z);
  CHECK(s(-5.0) == s(1.0));
  CHECK(s(7.0) == s(3.0));
  CHECK(s.derivative(0.0, 1) == s.derivative(1.0, 1));
  CHECK(s.u_min() == 1.0);
  CHECK(s.u_max() == 3.0);
}

TEST_CASE("from_control_points keeps a valid clamped knot vector and reproduces lines",
          "[bspline]") {
  // Control points on a line with uniform interior knots: a quintic traces the line with
  // parameter-proportional speed only where the knots are uniform; check the line itself.
  const std::vector<double> knots{0, 0, 0, 0, 0, 0, 0.5, 1, 1, 1, 1, 1, 1};
  Eigen::Matrix<double, 2, 7> ctrl;
  for (int i = 0; i < 7; ++i) ctrl.col(i) = Eigen::Vector2d(i, 2 * i);
  const auto s = BSpline<double, 2>::from_control_points(knots, ctrl);
  for (double x = 0; x <= 1; x += 0.1) {
    const Eigen::Vector2d p = s(x);
    CHECK(p(1) == Approx(2 * p(0)).margin(1e-12));
  }
  CHECK(s(1.0).isApprox(Eigen::Vector2d(6, 12)));
}

TEST_CASE("bad splines are rejected with a message naming the field", "[bspline]") {
  Eigen::Matrix<double, 2, 6> ctrl = Eigen::Matrix<double, 2, 6>::Zero();
  const std::vector<double> good{0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 1, 1};
  auto e = error_of([&] { (void)BSpline<double, 2>::from_control_points(good, ctrl); });
  CHECK_FALSE(e.has_value());
  std::vector<double> bad = good;
  bad[6] = 0.5;  // not clamped at the end
  e = error_of([&] { (void)BSpline<double, 2>::from_control_points(bad, ctrl); });
  REQUIRE(e);
  CHECK(e->field() == "knots");
  bad = good;
  bad.pop_back();
  e = error_of([&] { (void)BSpline<double, 2>::from_control_points(bad, ctrl); });
  REQUIRE(e);
  CHECK(e->field() == "knots");
  CHECK_THAT(e->reason(), Catch::Contains("expected 12 knots"));
  ctrl(0, 2) = std::nan("");
  e = error_of([&] { (void)BSpline<double, 2>::from_control_points(good, ctrl); });
  REQUIRE(e);
  CHECK(e->field() == "control_points");

  Eigen::Matrix<double, 2, 3> pts = Eigen::Matrix<double, 2, 3>::Zero();
  const Eigen::Vector2d z = Eigen::Vector2d::Zero();
  e = error_of([&] {
    (void)BSpline<double, 2>::interpolate(std::vector<double>{0, 1, 1}, pts, z, z, z, z);
  });
  REQUIRE(e);
  CHECK(e->field() == "u[2]");
  CHECK_THAT(e->reason(), Catch::Contains("strictly increasing"));
  e = error_of([&] {
    (void)BSpline<double, 2, 5, 8>::interpolate(std::vector<double>{0, 1, 2, 3, 4},
                                                Eigen::Matrix<double, 2, 5>::Zero(), z, z, z, z);
  });
  REQUIRE(e);
  CHECK(e->field() == "points");
  e = error_of([&] {
    (void)BSpline<double, 2>::interpolate(std::vector<double>{0, 1, 2}, pts,
                                          Eigen::Vector2d(std::nan(""), 0), z, z, z);
  });
  REQUIRE(e);
  CHECK(e->field() == "d0");
}
