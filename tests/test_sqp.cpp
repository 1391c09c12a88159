// SPDX-License-Identifier: BSD-3-Clause
// detail/sqp.hpp on problems with known solutions: linear and nonlinear constraints, bounds,
// an inconsistent linearisation (the elastic step), the Hessian kept between solves, Newton
// steps (an indefinite Hessian convexified, the predicted stop), and the early exits from
// starts that cannot reach the constraints.
#include <ergohand/detail/sqp.hpp>

#include <catch2/catch.hpp>

#include <cmath>

namespace {

constexpr int kN = 2;
using Sqp = ergohand::detail::Sqp<kN, 1, 2>;
using Vector = Sqp::Vector;

/// min (y0 − a)² + (y1 − b)² s.t. optional y0 = y1, and y0² + y1² ≤ r² (c = y0² + y1² − r²).
struct Circle {
  double a{2}, b{1}, r{1};
  bool with_equality{false};
  bool outside{false};  ///< the constraint is y0² + y1² ≥ r² instead
  Vector y{Vector::Zero()};
  int evaluations{0};
  mutable int gradients{0};  ///< calls of gradient(): one per QP the SQP builds

  bool evaluate(const Vector& at) {
    y = at;
    ++evaluations;
    return true;
  }
  [[nodiscard]] double value() const { return std::pow(y(0) - a, 2) + std::pow(y(1) - b, 2); }
  [[nodiscard]] Vector gradient() const {
    ++gradients;
    return Vector(2 * (y(0) - a), 2 * (y(1) - b));
  }
  [[nodiscard]] int num_equalities() const { return with_equality ? 1 : 0; }
  [[nodiscard]] int num_inequalities() const { return 1; }
  [[nodiscard]] double equality(int) const { return y(0) - y(1); }
  [[nodiscard]] Vector equality_gradient(int) const { return Vector(1, -1); }
  [[nodiscard]] double inequality(int) const {
    return (outside ? -1.0 : 1.0) * (y.squaredNorm() - r * r);
  }
  [[nodiscard]] Vector inequality_gradient(int) const { return (outside ? -2.0 : 2.0) * y; }
};

/// The same with the Hessian of the Lagrangian f − u_h h + u_c c: (2 + 2 u_c) I, or
/// (2 − 2 u_c) I outside (h is linear), for SqpSettings::newton.
struct CircleWithHessian : Circle {
  template <typename Values>
  void lagrangian_hessian(const Values& u, Sqp::Matrix& H) const {
    const double u_c = u(num_equalities());
    H = (2.0 + (outside ? -2.0 : 2.0) * u_c) * Sqp::Matrix::Identity();
  }
};

/// min (y1 − 1)² − y0² s.t. y0 = 1/2: the Hessian of the Lagrangian diag(−2, 2) is
/// indefinite, its reduced Hessian (along y1, the equality's tangent) is 2 > 0; the minimum
/// is (1/2, 1).
struct Saddle {
  Vector y{Vector::Zero()};
  bool evaluate(const Vector& at) {
    y = at;
    return true;
  }
  [[nodiscard]] double value() const { return std::pow(y(1) - 1.0, 2) - y(0) * y(0); }
  [[nodiscard]] Vector gradient() const { return Vector(-2.0 * y(0), 2.0 * (y(1) - 1.0)); }
  [[nodiscard]] int num_equalities() const { return 1; }
  [[nodiscard]] int num_inequalities() const { return 0; }
  [[nodiscard]] double equality(int) const { return y(0) - 0.5; }
  [[nodiscard]] Vector equality_gradient(int) const { return Vector(1.0, 0.0); }
  [[nodiscard]] double inequality(int) const { return 0.0; }
  [[nodiscard]] Vector inequality_gradient(int) const { return Vector::Zero(); }
  template <typename Values>
  void lagrangian_hessian(const Values&, Sqp::Matrix& H) const {
    H = Vector(-2.0, 2.0).asDiagonal();
  }
};

const Vector kLower(-10, -10), kUpper(10, 10);

/// Stay outside the circle of radius r, as close to (target, target) as possible.
Circle outside_circle(double r, double target) {
  Circle p;
  p.outside = true;
  p.r = r;
  p.a = p.b = target;
  return p;
}

}  // namespace

TEST_CASE("SQP finds the constrained minimum on a circle", "[sqp]") {
  Sqp sqp;
  Circle p;
  Vector y(0.1, -0.3);
  int evaluations = 0;
  REQUIRE(sqp.solve(p, y, kLower, kUpper, {}, evaluations) ==
          ergohand::detail::SqpResult::Converged);
  // The closest point of the unit circle to (2, 1).
  const Vector expected = Vector(2, 1).normalized();
  CHECK((y - expected).norm() <= 1e-8);
  CHECK(evaluations == p.evaluations);
  CHECK(evaluations < 40);
}

TEST_CASE("SQP with an equality and an active bound", "[sqp]") {
  Sqp sqp;
  Circle p;
  p.with_equality = true;
  p.r = 3;
  Vector y(-1, 2);
  int evaluations = 0;
  // Without the bound: y0 = y1 = 1.5 (inside the circle of radius 3).
  REQUIRE(sqp.solve(p, y, kLower, kUpper, {}, evaluations) ==
          ergohand::detail::SqpResult::Converged);
  CHECK((y - Vector(1.5, 1.5)).norm() <= 1e-8);
  // With y1 ≤ 1, the equality forces y0 = y1 = 1.
  y = Vector(-1, 0.5);
  REQUIRE(sqp.solve(p, y, kLower, Vector(10, 1), {}, evaluations) ==
          ergohand::detail::SqpResult::Converged);
  CHECK((y - Vector(1, 1)).norm() <= 1e-8);
}

TEST_CASE("an inconsistent linearisation takes the elastic step and still converges", "[sqp]") {
  // Stay outside the circle of radius 2, as close to (0.5, 0.5) as possible, from y near 0:
  // the linearised constraint 2 yᵀd ≥ r² − ‖y‖² asks for d0 + d1 ≥ 39.9, which the bounds
  // (≤ 10) forbid, so the first QP is infeasible and only the elastic step can move.
  Sqp sqp;
  Circle p = outside_circle(2, 0.5);
  Vector y(0.05, 0.05);
  REQUIRE((p.r * p.r - y.squaredNorm()) / (2 * 0.05) > 2 * 10.0);
  int evaluations = 0;
  const auto r = sqp.solve(p, y, Vector(0, 0), Vector(10, 10), {}, evaluations);
  REQUIRE(r == ergohand::detail::SqpResult::Converged);
  CHECK((y - Vector(std::sqrt(2.0), std::sqrt(2.0))).norm() <= 1e-7);
}

TEST_CASE("the Hessian is kept between solves and makes a nearby re-solve cheaper", "[sqp]") {
  Sqp sqp;
  Circle p;
  Vector y(0.1, -0.3);
  int first = 0, again = 0, fresh = 0;
  REQUIRE(sqp.solve(p, y, kLower, kUpper, {}, first) == ergohand::detail::SqpResult::Converged);
  CHECK_FALSE(sqp.hessian().isApprox(Sqp::Matrix::Identity()));
  p.a = 2.1;  // the target moves a little
  Vector y_warm = y, y_fresh = y;
  REQUIRE(sqp.solve(p, y_warm, kLower, kUpper, {}, again) ==
          ergohand::detail::SqpResult::Converged);
  Sqp cold;
  REQUIRE(cold.solve(p, y_fresh, kLower, kUpper, {}, fresh) ==
          ergohand::detail::SqpResult::Converged);
  CHECK((y_warm - y_fresh).norm() <= 1e-8);
  CHECK(again < fresh);
}

TEST_CASE("the QP's inverse factor follows B through the BFGS updates", "[sqp]") {
  // W is factorised from B once per run and then updated with B in factored form; after a
  // run of several updates, W Wᵀ is still B⁻¹.
  Sqp sqp;
  for (const bool equality : {false, true}) {
    Circle p;
    p.with_equality = equality;
    Vector y(0.1, -0.3);
    int evaluations = 0;
    REQUIRE(sqp.solve(p, y, kLower, kUpper, {}, evaluations) ==
            ergohand::detail::SqpResult::Converged);
    CHECK(evaluations > 3);  // several updates
    const Sqp::Matrix& W = sqp.inverse_factor();
    CAPTURE(equality, evaluations, sqp.hessian(), W);
    CHECK((W * W.transpose() * sqp.hessian() - Sqp::Matrix::Identity()).cwiseAbs().maxCoeff() <=
          1e-10);
  }
}

TEST_CASE("Newton steps with the problem's Hessian: the same minimum in fewer evaluations",
          "[sqp]") {
  ergohand::detail::SqpSettings newton;
  newton.newton = true;
  for (const bool equality : {false, true}) {
    CircleWithHessian p;
    p.with_equality = equality;
    Vector y_bfgs(0.1, -0.3), y_newton = y_bfgs;
    int bfgs = 0, exact = 0;
    Sqp a, b;
    REQUIRE(a.solve(p, y_bfgs, kLower, kUpper, {}, bfgs) == ergohand::detail::SqpResult::Converged);
    REQUIRE(b.solve(p, y_newton, kLower, kUpper, newton, exact) ==
            ergohand::detail::SqpResult::Converged);
    CAPTURE(equality, bfgs, exact);
    CHECK((y_newton - y_bfgs).norm() <= 1e-8);
    // With the equality, the minimum is a vertex (y0 = y1 on the circle): the constraints
    // alone fix the steps there, whatever the Hessian.
    CHECK(exact <= bfgs);
    if (!equality) CHECK(exact < bfgs);
    CHECK(b.hessian().isDiagonal(1e-12));  // B is the exact Hessian at the end
  }
  // Outside a circle, with the target at its centre, the Lagrangian's Hessian 2 − 2λ tends
  // to 0 (λ → 1) and is not positive definite once λ ≥ 1: the BFGS update stands in, and the
  // run still ends on the circle.
  CircleWithHessian p;
  p.outside = true;
  p.r = 2.0;
  p.a = p.b = 0.0;
  Vector y(0.5, 1.9);
  int evaluations = 0;
  Sqp sqp;
  REQUIRE(sqp.solve(p, y, kLower, kUpper, newton, evaluations) ==
          ergohand::detail::SqpResult::Converged);
  CHECK(y.norm() == Approx(2.0).epsilon(1e-8));
}

TEST_CASE("an indefinite Hessian of the Lagrangian is convexified on the active constraints",
          "[sqp]") {
  // H + ρ â âᵀ with the equality's unit normal â = e0: ρ = 1 leaves diag(−1, 2), ρ = 100
  // gives diag(98, 2), and the Newton step along y1 is the exact one.
  ergohand::detail::SqpSettings newton;
  newton.newton = true;
  Saddle p;
  Vector y(0.0, 0.0);
  int evaluations = 0;
  Sqp sqp;
  REQUIRE(sqp.solve(p, y, kLower, kUpper, newton, evaluations) ==
          ergohand::detail::SqpResult::Converged);
  CHECK((y - Vector(0.5, 1.0)).cwiseAbs().maxCoeff() <= 1e-12);
  CHECK(sqp.hessian()(0, 0) == Approx(98.0));
  CHECK(sqp.hessian()(1, 1) == Approx(2.0));
  CHECK(sqp.hessian()(0, 1) == 0.0);
  // B = I, then the two exact steps (y1 overshoots to 2 with B = I, then lands on 1): the
  // third evaluation is the minimum. BFGS needs more.
  CHECK(evaluations == 3);
  Vector y_bfgs(0.0, 0.0);
  int bfgs = 0;
  Sqp quasi_newton;
  REQUIRE(quasi_newton.solve(p, y_bfgs, kLower, kUpper, {}, bfgs) ==
          ergohand::detail::SqpResult::Converged);
  CHECK((y_bfgs - Vector(0.5, 1.0)).norm() <= 1e-8);
  CHECK(evaluations < bfgs);
}

TEST_CASE("a Newton run stops when its quadratic rate puts the next step below xtol_rel", "[sqp]") {
  // The same run with the confirming QP (predicted_stop off) ends at the same point: the
  // rule skips a QP, never an evaluation.
  ergohand::detail::SqpSettings predicted;
  predicted.newton = true;
  ergohand::detail::SqpSettings confirmed = predicted;
  confirmed.predicted_stop = false;
  for (const Vector& start : {Vector(0.1, -0.3), Vector(-0.5, 0.2), Vector(0.9, 0.9)}) {
    CircleWithHessian a, b;
    Vector ya = start, yb = start;
    int ea = 0, eb = 0;
    Sqp sa, sb;
    REQUIRE(sa.solve(a, ya, kLower, kUpper, predicted, ea) ==
            ergohand::detail::SqpResult::Converged);
    REQUIRE(sb.solve(b, yb, kLower, kUpper, confirmed, eb) ==
            ergohand::detail::SqpResult::Converged);
    CAPTURE(start.transpose(), ea, eb, a.gradients, b.gradients);
    CHECK(ea == eb);
    CHECK(a.gradients == b.gradients - 1);
    CHECK(ya == yb);
    CHECK(ya.norm() == Approx(1.0).epsilon(1e-12));
    CHECK(std::abs(ya(0) - 2.0 * ya(1)) <= 1e-12);  // on the ray to the target (2, 1)
  }
}

TEST_CASE("SQP honours its evaluation budget and reports a failed evaluation", "[sqp]") {
  Sqp sqp;
  Circle p;
  Vector y(0.1, -0.3);
  int evaluations = 0;
  ergohand::detail::SqpSettings tight;
  tight.max_evaluations = 3;
  CHECK(sqp.solve(p, y, kLower, kUpper, tight, evaluations) ==
        ergohand::detail::SqpResult::MaxEvaluations);
  CHECK(evaluations <= 3);

  struct Failing : Circle {
    bool evaluate(const Vector&) { return false; }
  } broken;
  CHECK(sqp.solve(broken, y, kLower, kUpper, {}, evaluations) ==
        ergohand::detail::SqpResult::NumericFailure);
}

TEST_CASE("a locally infeasible start is given up at once, not after the whole budget", "[sqp]") {
  // Outside the circle of radius 2, from its centre, with the objective's minimum there too:
  // the constraint's gradient vanishes, no step can reduce the violation (the elastic QP
  // relaxes it fully), and the objective does not move y either.
  Sqp sqp;
  Circle p = outside_circle(2, 0.0);
  Vector y(0, 0);
  int evaluations = 0;
  CHECK(sqp.solve(p, y, kLower, kUpper, {}, evaluations) ==
        ergohand::detail::SqpResult::QpInfeasible);
  CHECK(evaluations <= 4);  // the budget is 100
}

TEST_CASE("an unreachable equality stops as stalled well within the budget", "[sqp]") {
  // h = y0² + y1² + 1 never vanishes: its linearisation can always be met, but every step
  // lands at a violation of at least 1, so the violation stops falling.
  struct Unreachable : Circle {
    [[nodiscard]] int num_equalities() const { return 1; }
    [[nodiscard]] int num_inequalities() const { return 0; }
    [[nodiscard]] double equality(int) const { return y.squaredNorm() + 1.0; }
    [[nodiscard]] Vector equality_gradient(int) const { return 2.0 * y; }
  } p;
  Sqp sqp;
  Vector y(0.7, -0.4);
  int evaluations = 0;
  ergohand::detail::SqpSettings settings;
  settings.max_evaluations = 400;
  const auto r = sqp.solve(p, y, kLower, kUpper, settings, evaluations);
  INFO("result " << static_cast<int>(r) << " after " << evaluations << " evaluations");
  CHECK((r == ergohand::detail::SqpResult::Stalled ||
         r == ergohand::detail::SqpResult::QpInfeasible));
  CHECK(evaluations < 100);
}
