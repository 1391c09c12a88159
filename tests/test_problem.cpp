// SPDX-License-Identifier: BSD-3-Clause
// Tests of problem.hpp: the evaluator's values and gradients, the constraint summary, and the
// validation of whole problems.
#include <ergohand/detail/sqp_view.hpp>
#include <ergohand/problem.hpp>
#include "helpers/approx.hpp"
#include "helpers/finite_difference.hpp"

#include <catch2/catch.hpp>

#include <chrono>
#include <limits>
#include <random>

using namespace ergohand;

namespace {

template <typename Scalar>
HandoverProblem<Scalar> paper_like_problem(Side side = Side::Right) {
  HandoverProblem<Scalar> p;
  p.arm = make_arm_model(from_stature(Scalar(1.83), side), side);
  p.impairment = impairment_wrist_blocked<Scalar>();
  p.terms.q_measured << Scalar(0.4), Scalar(0.6), Scalar(0.6), Scalar(0.3), Scalar(1.0),
      Scalar(0.5), Scalar(-0.2), Scalar(0.1);
  p.task.region = box_region<Scalar>(Vector3<Scalar>(Scalar(0.1), Scalar(-0.5), Scalar(-0.2)),
                                     Vector3<Scalar>(Scalar(0.6), Scalar(0.5), Scalar(0.35)));
  p.task.equality = CoordinateEquality<Scalar>{Axis::Y, Scalar(-0.2)};
  p.task.object_in_hand = Vector3<Scalar>(Scalar(0), Scalar(0.03), Scalar(-0.08));
  return p;
}

}  // namespace

TEMPLATE_TEST_CASE("evaluator gradients match central differences", "[problem]", float, double) {
  using S = TestType;
  std::mt19937 rng(20261212);
  std::uniform_real_distribution<double> angle(-1.2, 1.2);
  for (const Side side : {Side::Right, Side::Left}) {
    const HandoverProblem<S> p = paper_like_problem<S>(side);
    ProblemEvaluator<S> ev;
    ev.reset(p);
    const int m = ev.num_inequalities();
    for (int trial = 0; trial < 20; ++trial) {
      JointVector<S> q;
      for (int i = 0; i < kNumJoints; ++i) q(i) = static_cast<S>(angle(rng));
      ev.evaluate(q);
      const JointVector<S> grad = ev.objective_gradient();
      const auto ineq_jac = ev.inequality_jacobian();
      const JointVector<S> eq_grad = ev.equality_gradient();

      ProblemEvaluator<S> probe;
      probe.reset(p);
      const S h = std::is_same<S, float>::value ? S(2e-3) : test::central_step<S>();
      const auto f = [&](const JointVector<S>& x) {
        probe.evaluate(x);
        return probe.objective_value();
      };
      const auto c = [&](const JointVector<S>& x) {
        probe.evaluate(x);
        return Eigen::Matrix<S, ProblemEvaluator<S>::kMaxInequalities, 1>(probe.inequalities());
      };
      const auto e = [&](const JointVector<S>& x) {
        probe.evaluate(x);
        return probe.equality();
      };
      const S tol = std::is_same<S, float>::value ? S(2e-2) : S(1e-7);
      CHECK(test::max_abs_diff(grad, test::numeric_gradient(f, q, h)) < tol);
      const auto num_jac = test::numeric_jacobian<ProblemEvaluator<S>::kMaxInequalities>(c, q, h);
      CHECK(test::max_abs_diff(ineq_jac.topRows(m), num_jac.topRows(m)) < tol);
      CHECK(test::max_abs_diff(eq_grad, test::numeric_gradient(e, q, h)) < tol);
    }
  }
}

TEST_CASE("the Lagrangian's Hessian matches central differences of its gradient", "[problem]") {
  // ∇²(f + λ_h h + Σ λ_i c_i) against the central differences of the analytic gradient
  // ∇f + λ_h ∇h + Σ λ_i ∇c_i, with random multipliers on every constraint (faces, equality and
  // both distances, the distances made active in some postures by a large d).
  std::mt19937 rng(20261222);
  std::uniform_real_distribution<double> angle(-1.2, 1.2), multiplier(-2.0, 2.0);
  for (const Side side : {Side::Right, Side::Left}) {
    HandoverProblemd p = paper_like_problem<double>(side);
    p.task.d_safe = 0.3;
    p.task.d_elbow = 0.2;
    ProblemEvaluator<double> ev, probe;
    ev.reset(p);
    probe.reset(p);
    const int m = ev.num_inequalities();
    for (int trial = 0; trial < 20; ++trial) {
      JointVectord q;
      for (int i = 0; i < kNumJoints; ++i) q(i) = angle(rng);
      Eigen::Matrix<double, ProblemEvaluator<double>::kMaxInequalities, 1> lambda =
          Eigen::Matrix<double, ProblemEvaluator<double>::kMaxInequalities, 1>::Zero();
      for (int i = 0; i < m; ++i) lambda(i) = trial % 4 == 0 && i < m - 2 ? 0.0 : multiplier(rng);
      const double lambda_h = multiplier(rng);
      const auto gradient = [&](const JointVectord& x) -> JointVectord {
        probe.evaluate(x);
        return probe.objective_gradient() + lambda_h * probe.equality_gradient() +
               probe.inequality_jacobian().topRows(m).transpose() * lambda.head(m);
      };
      ev.evaluate(q);
      JointMatrix<double> H;
      ev.lagrangian_hessian(lambda_h, lambda, H);
      const JointMatrix<double> Hn = test::numeric_jacobian<kNumJoints>(gradient, q);
      CAPTURE(to_string(side), trial);
      CHECK((H - Hn).cwiseAbs().maxCoeff() <= 1e-6 * (1.0 + Hn.cwiseAbs().maxCoeff()));
      CHECK(H.isApprox(H.transpose()));
    }
  }
}

TEST_CASE("the SQP's Hessian in the scaled variable matches central differences, its signs too",
          "[problem]") {
  // detail::SqpView gives the SQP ∇²_y(f − u_h h + Σ u_i c_i), y = s ⊙ q, with the QP's
  // multipliers u = [equality; inequalities]: against central differences in y of the
  // gradient the SQP forms from the view's own gradients.
  std::mt19937 rng(20261223);
  std::uniform_real_distribution<double> angle(-1.0, 1.0), multiplier(-2.0, 2.0), scale(0.3, 3.0);
  HandoverProblemd p = paper_like_problem<double>();
  p.task.d_safe = 0.3;
  p.task.d_elbow = 0.2;
  detail::SolveContext c;
  c.eval.reset(p);
  c.start_budget(detail::SolveContext::Clock::now(), 3600.0);
  for (int i = 0; i < kNumJoints; ++i) c.scale(i) = scale(rng);
  detail::SqpView view{c};
  const int me = view.num_equalities(), mi = view.num_inequalities();
  REQUIRE(me == 1);
  for (int trial = 0; trial < 10; ++trial) {
    JointVectord y;
    for (int i = 0; i < kNumJoints; ++i) y(i) = angle(rng) * c.scale(i);
    Eigen::VectorXd u(me + mi);
    for (int i = 0; i < me + mi; ++i) u(i) = multiplier(rng);
    const auto gradient = [&](const JointVectord& at) -> JointVectord {
      REQUIRE(view.evaluate(at));
      JointVectord g = view.gradient() - u(0) * view.equality_gradient(0);
      for (int i = 0; i < mi; ++i) g += u(me + i) * view.inequality_gradient(i);
      return g;
    };
    const JointMatrix<double> Hn = test::numeric_jacobian<kNumJoints>(gradient, y);
    REQUIRE(view.evaluate(y));
    JointMatrix<double> H;
    view.lagrangian_hessian(u, H);
    CAPTURE(trial);
    CHECK((H - Hn).cwiseAbs().maxCoeff() <= 1e-6 * (1.0 + Hn.cwiseAbs().maxCoeff()));
  }
}

TEST_CASE("evaluator values are the documented constraint forms", "[problem]") {
  const HandoverProblemd p = paper_like_problem<double>();
  ProblemEvaluator<double> ev;
  ev.reset(p);
  const JointVectord q = nominal_posture();
  ev.evaluate(q);

  const auto model = make_arm_model(from_stature(1.83));
  ArmFrames<double> frames;
  forward_kinematics(model, q, frames);
  const Vector3d x = segment_point(frames, Segment::Hand, p.task.object_in_hand);
  const Vector3d elbow = landmark(frames, Landmark::Elbow);
  CHECK_THAT(ev.object_position(), test::IsApprox(x, 1e-15));
  CHECK_THAT(ev.elbow_position(), test::IsApprox(elbow, 1e-15));

  // Faces: −margin, in metres; box face 0 is x ≤ 0.6.
  CHECK(ev.inequalities()(0) == Approx(x.x() - 0.6).margin(1e-15));
  // Distances: (d² − r²) / (2d), negative when satisfied.
  const double r = x.head<2>().norm();
  CHECK(ev.inequalities()(6) == Approx((0.04 - r * r) / 0.4).margin(1e-15));
  const double re = elbow.head<2>().norm();
  CHECK(ev.inequalities()(7) == Approx((0.0625 - re * re) / 0.5).margin(1e-15));
  CHECK(ev.equality() == Approx(x.y() + 0.2).margin(1e-15));
  CHECK(ev.objective_value() == Approx(objective(p.impairment, p.terms, q)).margin(1e-15));
  CHECK(ev.num_inequalities() == 8);
  CHECK(ev.has_equality());
}

TEST_CASE("impaired bounds and the constraint summary", "[problem]") {
  HandoverProblemd p = paper_like_problem<double>();
  ProblemEvaluator<double> ev;
  ev.reset(p);
  const auto& b = ev.bounds();
  for (const Joint j : {Joint::WristFlexion, Joint::WristDeviation}) {
    CHECK(b.lower(index(j)) == Approx(p.terms.q_measured(index(j)) - p.zeta));
    CHECK(b.upper(index(j)) == Approx(p.terms.q_measured(index(j)) + p.zeta));
  }
  CHECK(b.lower(index(Joint::ElbowFlexion)) == p.range_of_motion.lower(index(Joint::ElbowFlexion)));

  SECTION("a posture inside everything has zero violation and positive margins") {
    // The nominal posture with the measured wrist puts the object in front of the belly.
    JointVectord q = nominal_posture();
    q.tail<2>() = p.terms.q_measured.tail<2>();
    ev.evaluate(q);
    p.task.equality->value = ev.object_position().y();
    p.task.d_elbow = 0.0;
    ev.reset(p);
    ConstraintSummary<double> s;
    ev.summarize(q, s);
    CHECK(s.count == 2 * kNumJoints + 6 + 1 + 2);
    CHECK(s.max_violation == Approx(0.0).margin(1e-15));
    for (int i = 0; i < s.count; ++i) {
      INFO("constraint " << to_string(s.reports[static_cast<std::size_t>(i)].kind) << " "
                         << s.reports[static_cast<std::size_t>(i)].index);
      CHECK(s.reports[static_cast<std::size_t>(i)].margin >= -1e-15);
    }
  }
  SECTION("violations are reported in natural units") {
    JointVectord q = nominal_posture();  // wrist at 0: outside its ±ζ band around q_m
    ConstraintSummary<double> s;
    ev.summarize(q, s);
    const double wrist_gap = (p.terms.q_measured(6) + p.zeta) - 0.0;  // q_m,7 = −0.2 rad
    CHECK(wrist_gap < 0.0);
    CHECK(s.max_violation >= -wrist_gap - 1e-15);
    const auto& upper7 = s.reports[2 * 6 + 1];
    CHECK(upper7.kind == ConstraintKind::UpperBound);
    CHECK(upper7.index == 6);
    CHECK(upper7.margin == Approx(wrist_gap));
    // assign_used copies the entries that count, the count and the largest violation.
    ConstraintSummary<double> copy;
    copy.assign_used(s);
    CHECK(copy.count == s.count);
    CHECK(copy.max_violation == s.max_violation);
    for (int i = 0; i < s.count; ++i) {
      const auto k = static_cast<std::size_t>(i);
      CHECK(copy.reports[k].kind == s.reports[k].kind);
      CHECK(copy.reports[k].index == s.reports[k].index);
      CHECK(copy.reports[k].value == s.reports[k].value);
      CHECK(copy.reports[k].limit == s.reports[k].limit);
      CHECK(copy.reports[k].margin == s.reports[k].margin);
    }
    // The distance constraint reports the horizontal distance itself.
    const auto& d = s.reports[static_cast<std::size_t>(s.count - 2)];
    CHECK(d.kind == ConstraintKind::ObjectDistance);
    CHECK(d.value == Approx(ev.object_position().head<2>().norm()));
    CHECK(d.margin == Approx(d.value - 0.20));
  }
  SECTION("a non-finite posture is maximally violating") {
    JointVectord q = nominal_posture();
    q(2) = std::numeric_limits<double>::quiet_NaN();
    ConstraintSummary<double> s;
    ev.summarize(q, s);
    CHECK(!(s.max_violation <= 1.0));
  }
}

TEST_CASE("problem validation names the offending field", "[problem][validation]") {
  const HandoverProblemd good = paper_like_problem<double>();
  CHECK(validate(good).ok());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();

  const auto expect = [](const HandoverProblemd& p, const std::string& field,
                         const std::string& reason_part) {
    const Validation v = validate(p);
    REQUIRE_FALSE(v.ok());
    CHECK(v.field == field);
    CHECK_THAT(v.reason, Catch::Contains(reason_part));
  };
  HandoverProblemd p = good;
  p.terms.q_measured(3) = nan;
  expect(p, "q_measured[3]", "joint 4 (shoulder_internal_rotation): must be finite");
  p = good;
  p.terms.q_nominal(0) = inf;
  expect(p, "q_nominal[0]", "joint 1 (trunk_flexion)");
  p = good;
  p.impairment.w(6) = 1.5;
  expect(p, "impairment.diagonal[6]", "joint 7 (wrist_flexion): 1.5 is outside [0, 1]");
  p = good;
  p.impairment.w(2) = -0.1;
  expect(p, "impairment.diagonal[2]", "outside [0, 1]");
  p = good;
  p.range_of_motion.lower(4) = 2.1;
  p.range_of_motion.upper(4) = 1.9;
  expect(p, "range_of_motion[4]", "joint 5 (elbow_flexion): lower bound 2.1 rad exceeds upper");
  p = good;
  p.range_of_motion.upper(1) = nan;
  expect(p, "range_of_motion[1]", "must be finite");
  p = good;
  p.arm.anthropometry.elbow_from_shoulder.setZero();
  expect(p, "elbow_from_shoulder", "length must be positive");
  p = good;
  p.arm.anthropometry.elbow_from_shoulder = {0.0, 0.0, -1e6};  // a 1000 km arm
  expect(p, "elbow_from_shoulder", "length 1e+06 m exceeds the plausible 1 m");
  p = good;
  p.terms.alpha = 0.0;
  expect(p, "alpha", "positive");
  p = good;
  p.terms.alpha = 1e300;
  expect(p, "alpha", "1e+300 is outside the plausible range (0, 1000]");
  p = good;
  p.terms.alpha = 1e3;  // the largest plausible weight
  CHECK(validate(p).ok());
  p = good;
  p.zeta = -0.1;
  expect(p, "zeta", "non-negative");
  p = good;
  p.zeta = 4.0;
  expect(p, "zeta", "4 rad is outside the plausible range [0, pi] rad");
  p = good;
  p.task.region = TaskRegiond{};
  expect(p, "task.region", "empty");
  p = good;
  p.task.d_safe = -1.0;
  expect(p, "task.d_safe", "non-negative");
  p = good;
  p.task.d_elbow = 1e9;
  expect(p, "task.d_elbow", "1e+09 m is outside the plausible range [0, 2] m");
  p = good;
  p.task.object_in_hand(1) = nan;
  expect(p, "task.object_in_hand", "finite");
  p = good;
  p.task.equality->value = inf;
  expect(p, "task.equality.value", "finite");
}
