// SPDX-License-Identifier: BSD-3-Clause
// Tests of optimizer.hpp: solutions of random feasible problems are feasible, keep blocked
// joints within ±ζ and are as good as a multi-start reference; infeasible and invalid
// problems are reported as such; budgets are honoured; warm starts work.
#include <ergohand/detail/local_run.hpp>
#include <ergohand/optimizer.hpp>
#include "../examples/quickstart/paper_scenario.hpp"
#include "helpers/random_problems.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <chrono>
#include <limits>
#include <memory>
#include <random>
#include <type_traits>
#include <utility>
#include <vector>

// test_optimizer links ergohand::optimizer_compiled: HandoverOptimizer's members come from
// src/optimizer.cpp, and this unit sees their declarations only, without NLopt's header.
#if !defined(ERGOHAND_SEPARATE_COMPILATION) || defined(NLOPT_H)
#error "test_optimizer must see the declarations of the separately compiled optimiser only"
#endif

using namespace ergohand;

namespace {

/// Largest violation of every constraint at q, recomputed from the model (not from the
/// Solution's own report): bounds [rad], region, equality and distances [m].
double independent_violation(const HandoverProblemd& p, const JointVectord& q) {
  const RangeOfMotiond b =
      impaired_bounds(p.range_of_motion, p.impairment, p.terms.q_measured, p.zeta);
  double v = 0.0;
  for (int i = 0; i < kNumJoints; ++i) v = std::max({v, b.lower(i) - q(i), q(i) - b.upper(i)});
  ArmFrames<double> frames;
  forward_kinematics(p.arm, q, frames);
  const Vector3d x = segment_point(frames, Segment::Hand, p.task.object_in_hand);
  const Vector3d e = landmark(frames, Landmark::Elbow);
  for (int i = 0; i < p.task.region.size(); ++i) v = std::max(v, -p.task.region.margin(i, x));
  if (p.task.equality)
    v = std::max(v, std::abs(x(static_cast<int>(p.task.equality->axis)) - p.task.equality->value));
  v = std::max(v, p.task.d_safe - x.head<2>().norm());
  v = std::max(v, p.task.d_elbow - e.head<2>().norm());
  return v;
}

/// Default options with a generous time budget: these tests are about what is found, and
/// they also run in Debug under the sanitizers, some 20 times slower than Release. The
/// budgets themselves are tested below.
SolverOptions patient() {
  SolverOptions o;
  o.max_time_s = 30.0;
  return o;
}

/// Problems per random-problem test. Sanitizer builds (Debug, ~20× slower) look for memory
/// errors, not statistics: fewer runs.
#ifdef ERGOHAND_SANITIZED
constexpr int kRandomProblems = 50;
#else
constexpr int kRandomProblems = 1000;
#endif

HandoverProblemd reachable_problem() {
  std::mt19937 rng(99);
  return test::random_feasible_problem(rng, 0).problem;
}

}  // namespace

TEST_CASE("optimiser contract: non-copyable, movable, noexcept solve", "[optimizer]") {
  STATIC_REQUIRE_FALSE(std::is_copy_constructible<HandoverOptimizer>::value);
  STATIC_REQUIRE_FALSE(std::is_copy_assignable<HandoverOptimizer>::value);
  STATIC_REQUIRE(std::is_nothrow_move_constructible<HandoverOptimizer>::value);
  STATIC_REQUIRE(std::is_nothrow_move_assignable<HandoverOptimizer>::value);
  HandoverOptimizer opt;
  const HandoverProblemd p;
  STATIC_REQUIRE(noexcept(opt.solve(p)));
  const JointVectord q0 = JointVectord::Zero();
  STATIC_REQUIRE(noexcept(opt.solve(p, q0)));
  CHECK(std::string(to_string(Status::Optimal)) == "optimal");
  CHECK(std::string(to_string(Status::InvalidInput)) == "invalid_input");
  CHECK(std::string(to_string(Status::Infeasible)) == "infeasible");
  CHECK(std::string(to_string(Status::MaxTime)) == "max_time");
  CHECK(std::string(to_string(Status::SolverFailure)) == "solver_failure");
}

TEST_CASE("a moved optimiser solves as the original would; a moved-from one is reusable",
          "[optimizer][move]") {
  const HandoverProblemd p = reachable_problem();
  HandoverOptimizer reference(patient());
  const Solution expected = reference.solve(p);
  REQUIRE(expected.ok());
  const auto same = [&](const Solution& s) {
    CHECK(s.status == expected.status);
    CHECK(s.path == expected.path);
    CHECK(s.q == expected.q);  // same arithmetic, bit for bit
    CHECK(s.evaluations == expected.evaluations);
  };

  SECTION("move construction, after a solve (NLopt's callbacks registered)") {
    HandoverOptimizer a(patient());
    (void)a.solve(p);
    HandoverOptimizer b(std::move(a));
    same(b.solve(p));
    // The NLopt fallback runs through the callbacks: they must reach b's state.
    SolverOptions slsqp_only = patient();
    slsqp_only.own_sqp = false;
    b.set_options(slsqp_only);
    HandoverOptimizer c(slsqp_only);
    const Solution from_c = c.solve(p);
    const Solution from_b = b.solve(p);
    CHECK((from_b.path == SolvePath::Slsqp || from_b.path == SolvePath::SlsqpRestart));
    CHECK(from_b.path == from_c.path);
    CHECK(from_b.q == from_c.q);
    CHECK(from_b.evaluations == from_c.evaluations);
  }
  SECTION("move assignment") {
    HandoverOptimizer a(patient());
    HandoverOptimizer b(patient());
    (void)b.solve(p);
    b = std::move(a);
    same(b.solve(p));
    // The moved-from optimiser can be assigned to and used again.
    a = HandoverOptimizer(patient());
    same(a.solve(p));
  }
  SECTION("a moved-from optimiser is destructible and still solves") {
    auto a = std::make_unique<HandoverOptimizer>(patient());
    HandoverOptimizer b(std::move(*a));
    same(a->solve(p));  // rebuilds its state
    a.reset();
    same(b.solve(p));
  }
}

TEST_CASE("1000 random feasible problems: feasible, wrist kept, no worse than multi-start",
          "[optimizer][random]") {
  constexpr int kProblems = kRandomProblems;
  constexpr int kReferenceStarts = 16;
  std::mt19937 rng(424242);
  HandoverOptimizer opt(patient());
  SolverOptions plain_slsqp = patient();  // the reference: SLSQP alone from each start
  plain_slsqp.fallbacks = false;
  HandoverOptimizer reference(plain_slsqp);
  int optimal = 0, no_worse = 0, left = 0, right = 0;
  double worst_relative_gap = 0.0;
  for (int k = 0; k < kProblems; ++k) {
    const test::RandomProblem rp = test::random_feasible_problem(rng, k);
    const HandoverProblemd& p = rp.problem;
    (p.arm.side == Side::Left ? left : right)++;
    REQUIRE(independent_violation(p, rp.feasible_posture) <= 1e-9);  // the generator's promise

    const Solution s = opt.solve(p);
    INFO("problem " << k << ": status " << to_string(s.status) << ", violation "
                    << s.max_violation);
    REQUIRE(s.status == Status::Optimal);
    ++optimal;
    // Every constraint within 1e-6, checked independently of the solver's own report.
    CHECK(independent_violation(p, s.q) <= 1e-6);
    CHECK(s.max_violation <= 1e-6);
    // Blocked joints stay within ±ζ of their measured value.
    for (const Joint j : {Joint::WristFlexion, Joint::WristDeviation})
      CHECK(std::abs(s.q(index(j)) - p.terms.q_measured(index(j))) <= p.zeta + 1e-9);
    CHECK(s.objective == Approx(objective(p.impairment, p.terms, s.q)).epsilon(1e-12));
    CHECK(s.psi == Approx(compensation_cost(p.impairment, s.q, p.terms.q_nominal)));

    // Multi-start reference: SLSQP from random starts inside the bounds, plus the known
    // feasible posture; keep the best feasible optimum.
    const RangeOfMotiond bounds =
        impaired_bounds(p.range_of_motion, p.impairment, p.terms.q_measured, p.zeta);
    double best = std::numeric_limits<double>::infinity();
    for (int r = 0; r <= kReferenceStarts; ++r) {
      const JointVectord start =
          r == 0 ? rp.feasible_posture : test::random_posture_in_bounds(rng, bounds);
      const Solution ref = reference.solve(p, start);
      if (ref.ok() && independent_violation(p, ref.q) <= 1e-6) best = std::min(best, ref.objective);
    }
    REQUIRE(best < std::numeric_limits<double>::infinity());
    const double gap = s.objective - best;
    if (gap <= 1e-6 * (1.0 + best)) ++no_worse;
    worst_relative_gap = std::max(worst_relative_gap, gap / best);
  }
  CHECK(optimal == kProblems);
  CHECK(left == kProblems / 2);
  CHECK(right == kProblems / 2);
  // The problem is non-convex (kinematic branches), so no local method is guaranteed to find
  // the global optimum; the cold solve's starts and its AUGLAG attempt must match a 17-start
  // reference on (nearly) every problem. Measured: 1000 / 1000 for this seed; on other
  // seeds 997–1000 (docs/optimisation.md).
  WARN("no worse than the multi-start reference on "
       << no_worse << " / " << kProblems << "; worst relative gap " << worst_relative_gap);
  CHECK(no_worse >= kProblems * 997 / 1000);
}

TEST_CASE("the mirror-branch start finds better optima that the other starts miss",
          "[optimizer][mirror]") {
  // The mirror start only adds a candidate, so it can never make a solve worse; the test is
  // that it does find better basins (about 3 in 1000 random problems, docs/optimisation.md).
  // Sanitizer builds run fewer problems (kRandomProblems), too few to expect a find.
  constexpr int kProblems = kRandomProblems;
  std::mt19937 rng(424242);
  SolverOptions without = patient();
  without.mirror_start = false;
  HandoverOptimizer with_mirror(patient()), no_mirror(without);
  int better = 0, worse = 0, from_mirror = 0;
  for (int k = 0; k < kProblems; ++k) {
    const HandoverProblemd p = test::random_feasible_problem(rng, k).problem;
    const Solution a = with_mirror.solve(p);
    const Solution b = no_mirror.solve(p);
    REQUIRE(a.ok());
    REQUIRE(b.ok());
    if (a.objective < b.objective - 1e-6 * (1.0 + b.objective)) ++better;
    if (a.objective > b.objective + 1e-9) ++worse;
    if (a.path == SolvePath::SqpRestart && a.objective < b.objective - 1e-9) ++from_mirror;
  }
  WARN("mirror start better on " << better << " / " << kProblems);
#ifndef ERGOHAND_SANITIZED
  CHECK(better >= 1);
#endif
  CHECK(from_mirror == better);
  CHECK(worse == 0);
}

TEST_CASE("SolverOptions::thorough adds the AUGLAG attempt and is never worse",
          "[optimizer][thorough]") {
  CHECK_FALSE(SolverOptions{}.cold_auglag);
  CHECK(SolverOptions::thorough().cold_auglag);
  SolverOptions thorough = SolverOptions::thorough();
  thorough.max_time_s = patient().max_time_s;
  HandoverOptimizer slow(thorough), fast(patient());
  std::mt19937 rng(5);
  int auglag_added = 0;
  for (int k = 0; k < 40; ++k) {
    const HandoverProblemd p = test::random_feasible_problem(rng, k).problem;
    const Solution a = slow.solve(p);
    const Solution b = fast.solve(p);
    REQUIRE(a.ok());
    CHECK(a.objective <= b.objective + 1e-9);
    // The AUGLAG attempt ran: it added evaluations, unless the default options took the
    // fallback route (stage 4 runs the same AUGLAG attempt when the SQP found nothing
    // feasible), which makes the two solves identical.
    if (a.evaluations == b.evaluations) {
      CHECK(a.attempts == b.attempts);
      CHECK(a.objective == b.objective);
    } else {
      CHECK(a.evaluations > b.evaluations);
      ++auglag_added;
    }
  }
  CHECK(auglag_added >= 30);  // the fallback route is the exception
}

TEST_CASE("many cold starts (more than 32) are accepted", "[optimizer]") {
  SolverOptions many = patient();
  many.cold_starts = 40;
  HandoverOptimizer opt(many);
  const Solution s = opt.solve(reachable_problem());
  CHECK(s.ok());
  CHECK(s.attempts >= 2);
}

TEST_CASE("warm starts track a moving user", "[optimizer][warm]") {
  std::mt19937 rng(7);
  HandoverOptimizer opt(patient());
  for (int k = 0; k < 40; ++k) {
    test::RandomProblem rp = test::random_feasible_problem(rng, k);
    HandoverProblemd& p = rp.problem;
    const Solution cold = opt.solve(p);
    REQUIRE(cold.ok());
    // The user moves a few degrees (the blocked wrist too, so its band moves).
    std::normal_distribution<double> move(0.0, deg_to_rad(2.0));
    for (int i = 0; i < kNumJoints; ++i) p.terms.q_measured(i) += move(rng);
    const Solution warm = opt.solve(p, cold.q);
    const Solution recold = opt.solve(p);
    INFO("problem " << k);
    REQUIRE(warm.ok());
    CHECK(independent_violation(p, warm.q) <= 1e-6);
    CHECK(warm.path == SolvePath::Sqp);
    CHECK(warm.attempts == 1);
    CHECK(warm.evaluations < recold.evaluations);
    // Same local optimum as a fresh solve in nearly all cases; never far from it.
    CHECK(warm.objective <= recold.objective * 1.05 + 1e-9);
    // The report (kept from the run's last scoring) is the one a fresh evaluator gives.
    ProblemEvaluator<double> fresh;
    fresh.reset(p);
    ConstraintSummary<double> summary;
    fresh.summarize(warm.q, summary);
    REQUIRE(warm.constraints.count == summary.count);
    CHECK(warm.constraints.max_violation == summary.max_violation);
    CHECK(warm.objective == fresh.objective_value());
    for (int i = 0; i < summary.count; ++i) {
      const auto& a = warm.constraints.reports[static_cast<std::size_t>(i)];
      const auto& b = summary.reports[static_cast<std::size_t>(i)];
      CHECK((a.kind == b.kind && a.index == b.index && a.value == b.value && a.limit == b.limit &&
             a.margin == b.margin));
    }
  }
}

TEST_CASE("a warm start outside the bounds is clamped, not rejected", "[optimizer][warm]") {
  const HandoverProblemd p = reachable_problem();
  HandoverOptimizer opt(patient());
  JointVectord wild = JointVectord::Constant(10.0);  // far outside every bound
  const Solution s = opt.solve(p, wild);
  CHECK(s.ok());
  CHECK(independent_violation(p, s.q) <= 1e-6);
}

TEST_CASE("infeasible tasks return Infeasible with the least-violating posture",
          "[optimizer][infeasible]") {
  HandoverProblemd p = reachable_problem();
  HandoverOptimizer opt(patient());
  std::mt19937 rng(5);

  const auto check_least_violating = [&](const HandoverProblemd& prob, const Solution& s) {
    REQUIRE(s.status == Status::Infeasible);
    CHECK(s.max_violation > 1e-3);
    CHECK(s.max_violation == Approx(independent_violation(prob, s.q)).margin(1e-12));
    CHECK(s.constraints.count > 0);
    // No random posture inside the bounds, nor the measured one, violates less.
    const RangeOfMotiond b =
        impaired_bounds(prob.range_of_motion, prob.impairment, prob.terms.q_measured, prob.zeta);
    CHECK(s.max_violation <= independent_violation(prob, prob.terms.q_measured) + 1e-9);
    for (int r = 0; r < 500; ++r)
      CHECK(s.max_violation <=
            independent_violation(prob, test::random_posture_in_bounds(rng, b)) + 1e-9);
  };

  SECTION("a region out of reach") {
    p.task.region = box_region<double>({2.0, -0.2, 0.0}, {2.2, 0.2, 0.2});
    p.task.equality.reset();
    const Solution s = opt.solve(p);
    check_least_violating(p, s);
    // The best the arm can do is reach forward as far as it goes: the violation is the gap
    // between the reach and the box, so the object ends up well forward.
    CHECK(s.object_position.x() > 0.6);
  }
  SECTION("d_safe longer than the arm") {
    p.task.region = box_region<double>({-3.0, -3.0, -3.0}, {3.0, 3.0, 3.0});
    p.task.equality.reset();
    p.task.d_safe = 2.0;  // the largest plausible d_safe
    const Solution s = opt.solve(p);
    check_least_violating(p, s);
    const auto& a = p.arm.anthropometry;
    const double reach = a.shoulder_from_l5.norm() + a.elbow_from_shoulder.norm() +
                         a.wrist_from_elbow.norm() + p.task.object_in_hand.norm();
    CHECK(s.max_violation >= 2.0 - reach - 1e-9);
  }
}

TEST_CASE("invalid problems give InvalidInput naming the field", "[optimizer][validation]") {
  const HandoverProblemd good = reachable_problem();
  HandoverOptimizer opt(patient());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const auto expect = [&](const HandoverProblemd& p, const std::string& message_part) {
    const Solution s = opt.solve(p);
    CHECK(s.status == Status::InvalidInput);
    CHECK_FALSE(s.validation.ok());
    CHECK_THAT(s.validation.message(), Catch::Contains(message_part));
    CHECK(s.path == SolvePath::None);
    CHECK(s.evaluations == 0);
  };
  HandoverProblemd p = good;
  p.terms.q_measured(0) = nan;
  expect(p, "q_measured[0]: joint 1 (trunk_flexion): must be finite");
  p = good;
  p.impairment.w(7) = 2.0;
  expect(p, "impairment.diagonal[7]: joint 8 (wrist_deviation): 2 is outside [0, 1]");
  p = good;
  std::swap(p.range_of_motion.lower(2), p.range_of_motion.upper(2));
  expect(p, "range_of_motion[2]: joint 3 (shoulder_flexion): lower bound");
  p = good;
  p.arm.anthropometry.wrist_from_elbow.setZero();
  expect(p, "wrist_from_elbow: length must be positive");
  p = good;
  p.terms.alpha = 1e300;
  expect(p, "alpha: 1e+300 is outside the plausible range (0, 1000]");
  p = good;
  p.task.region = TaskRegiond{};
  expect(p, "task.region: the region is empty");
  p = good;
  p.task.d_elbow = nan;
  expect(p, "task.d_elbow");

  const Solution s = opt.solve(good, JointVectord::Constant(nan));
  CHECK(s.status == Status::InvalidInput);
  CHECK(s.validation.field == "warm_start");
  CHECK(s.validation.reason == "must be finite");
  // The optimiser is still usable afterwards.
  CHECK(opt.solve(good).ok());
}

TEST_CASE("validate(SolverOptions) names every bad field; solve() refuses them",
          "[optimizer][validation]") {
  REQUIRE(validate(SolverOptions{}).ok());
  REQUIRE(validate(SolverOptions::thorough()).ok());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  struct Case {
    const char* field;
    const char* reason;
    void (*spoil)(SolverOptions&, double);
    std::vector<double> bad;
  };
  const std::vector<Case> cases{
      {"options.feasibility_tolerance",
       "must be finite and positive",
       [](SolverOptions& o, double v) { o.feasibility_tolerance = v; },
       {0.0, -1e-6, nan, inf}},
      {"options.constraint_tolerance",
       "must be finite and positive",
       [](SolverOptions& o, double v) { o.constraint_tolerance = v; },
       {0.0, -1.0, nan, inf}},
      {"options.xtol_rel",
       "must be finite and non-negative",
       [](SolverOptions& o, double v) { o.xtol_rel = v; },
       {-1e-9, nan, inf}},
      {"options.ftol_abs",
       "must be finite and non-negative",
       [](SolverOptions& o, double v) { o.ftol_abs = v; },
       {-1.0, nan, -inf}},
      {"options.max_evaluations",
       "must be at least 1",
       [](SolverOptions& o, double v) { o.max_evaluations = static_cast<int>(v); },
       {0, -5}},
      {"options.max_evaluations_per_attempt",
       "must be at least 1",
       [](SolverOptions& o, double v) { o.max_evaluations_per_attempt = static_cast<int>(v); },
       {0, -1}},
      {"options.max_evaluations_per_restart",
       "must be at least 1",
       [](SolverOptions& o, double v) { o.max_evaluations_per_restart = static_cast<int>(v); },
       {0}},
      {"options.max_time_s",
       "must be finite and in (0, 1e6] s",
       [](SolverOptions& o, double v) { o.max_time_s = v; },
       {0.0, -0.05, nan, inf, 2e6}},
      {"options.cold_starts",
       "must be at least 1",
       [](SolverOptions& o, double v) { o.cold_starts = static_cast<int>(v); },
       {0, -3}},
      {"options.restarts",
       "must be non-negative",
       [](SolverOptions& o, double v) { o.restarts = static_cast<int>(v); },
       {-1}},
  };
  const HandoverProblemd p = reachable_problem();
  HandoverOptimizer opt(patient());
  for (const Case& c : cases)
    for (double bad : c.bad) {
      SolverOptions o = patient();
      c.spoil(o, bad);
      CAPTURE(c.field, bad);
      const Validation v = validate(o);
      CHECK(v.field == c.field);
      CHECK(v.reason == c.reason);
      opt.set_options(o);
      const Solution s = opt.solve(p);
      CHECK(s.status == Status::InvalidInput);
      CHECK(s.validation.field == c.field);
      CHECK(s.evaluations == 0);
    }
  // Edge values that are valid.
  SolverOptions edge = patient();
  edge.xtol_rel = 0.0;
  edge.ftol_abs = 0.0;
  edge.restarts = 0;
  edge.max_time_s = SolverOptions::kMaxTimeS;
  CHECK(validate(edge).ok());
  opt.set_options(patient());
  CHECK(opt.solve(p).ok());
}

TEST_CASE("alpha at its plausible maximum keeps the paper problems optimal; 1e300 is refused",
          "[optimizer][validation]") {
  HandoverOptimizer opt(patient());
  for (const double stature : paper::kStatures)
    for (const double y_task : paper::kYTasks) {
      HandoverProblemd p = paper::problem(stature, y_task);
      CAPTURE(stature, y_task);
      REQUIRE(opt.solve(p).ok());
      p.terms.alpha = ProblemLimits::kMaxAlpha;
      const Solution s = opt.solve(p);
      CHECK(s.ok());
      CHECK(independent_violation(p, s.q) <= 1e-6);
      p.terms.alpha = 1e300;
      const Solution refused = opt.solve(p);
      CHECK(refused.status == Status::InvalidInput);
      CHECK(refused.validation.field == "alpha");
    }
}

TEST_CASE("evaluation and time budgets are honoured", "[optimizer][budget]") {
  const HandoverProblemd p = reachable_problem();
  SECTION("evaluations") {
    SolverOptions o;
    o.max_evaluations = 3;
    o.fallbacks = false;
    HandoverOptimizer opt(o);
    const Solution s = opt.solve(p);
    CHECK(s.status == Status::MaxEvaluations);
    CHECK(s.evaluations <= 3 + 1);
  }
  SECTION("time") {
    SolverOptions o;
    o.max_time_s = 1e-9;
    HandoverOptimizer opt(o);
    const Solution s = opt.solve(p);
    CHECK(s.status == Status::MaxTime);
    CHECK(s.evaluations == 1);  // the first evaluation runs; the clock is read before the second
    CHECK(s.solve_time_us < 5e3);
    CHECK(all_finite(s.q));  // the best posture so far is still returned
  }
  SECTION("time, with NLopt from the start: its own limit is never unset") {
    // NLopt reads a time limit ≤ 0 as none: a run must not start once the budget is spent,
    // whatever the budget check's schedule last read.
    SolverOptions o;
    o.own_sqp = false;
    o.max_time_s = 1e-9;
    HandoverOptimizer opt(o);
    const Solution s = opt.solve(p);
    CHECK(s.status == Status::MaxTime);
    CHECK(s.evaluations == 0);
    CHECK(s.attempts == 0);
    CHECK(all_finite(s.q));
  }
}

TEST_CASE("the time budget reads the clock on a schedule that closes in on the deadline",
          "[optimizer][budget]") {
  using Clock = detail::SolveContext::Clock;
  using std::chrono::seconds;
  detail::SolveContext c;
  SECTION("half the budget spent: the next read where half of what is left would be") {
    c.start_budget(Clock::now() - seconds(10), 20.0);
    c.evaluations = 0;
    CHECK_FALSE(c.out_of_time());  // no read before the first evaluation
    CHECK(c.next_clock_read() == 1);
    c.evaluations = 100;
    CHECK_FALSE(c.out_of_time());
    // 100 evaluations in 10 s, 10 s left: 50 more spend half of it.
    CHECK(c.next_clock_read() >= 149);
    CHECK(c.next_clock_read() <= 150);
    c.evaluations = 149;  // before the scheduled count: no read, the schedule stays
    CHECK_FALSE(c.out_of_time());
    CHECK(c.next_clock_read() >= 149);
  }
  SECTION("near the deadline: a read before every evaluation") {
    c.start_budget(Clock::now() - std::chrono::milliseconds(19900), 20.0);
    c.evaluations = 100;
    CHECK_FALSE(c.out_of_time());
    CHECK(c.next_clock_read() == 101);
  }
  SECTION("a spent budget stays spent") {
    c.start_budget(Clock::now() - seconds(2), 1.0);
    c.evaluations = 0;
    CHECK_FALSE(c.out_of_time());  // the first evaluation always runs
    c.evaluations = 1;
    CHECK(c.out_of_time());
    c.evaluations = 0;
    CHECK(c.out_of_time());
    c.start_budget(Clock::now(), 1.0);  // a new solve starts afresh
    CHECK_FALSE(c.out_of_time());
  }
  SECTION("a budget beyond int's count of evaluations is not read again") {
    c.start_budget(Clock::now() - std::chrono::microseconds(1), SolverOptions::kMaxTimeS);
    c.evaluations = 1;
    CHECK_FALSE(c.out_of_time());
    CHECK(c.next_clock_read() == std::numeric_limits<int>::max());
  }
}

TEST_CASE("the optimiser handles structure changes between solves", "[optimizer]") {
  HandoverProblemd p = reachable_problem();
  HandoverOptimizer opt(patient());
  REQUIRE(opt.solve(p).ok());
  // Drop the equality, then use a region with more faces (a box cut by a diagonal plane).
  p.task.equality.reset();
  Solution s = opt.solve(p);
  REQUIRE(s.ok());
  const Vector3d x = s.object_position;
  p.task.region.add_halfspace(Vector3d(1.0, 1.0, 0.0), x.x() + x.y() + 0.01);
  s = opt.solve(p);
  REQUIRE(s.ok());
  CHECK(independent_violation(p, s.q) <= 1e-6);
  CHECK(s.constraints.count == 2 * kNumJoints + 7 + 2);
}

TEST_CASE("the elbow prosthesis preset keeps four joints near the measurement", "[optimizer]") {
  std::mt19937 rng(11);
  HandoverOptimizer opt(patient());
  int solved = 0;
  for (int k = 0; k < 40; ++k) {
    test::RandomProblem rp = test::random_feasible_problem(rng, k);
    HandoverProblemd& p = rp.problem;
    p.impairment = impairment_elbow_blocked();
    // Make q_f admissible for the new band: the measured forearm is q_f's forearm.
    for (const Joint j : {Joint::ElbowFlexion, Joint::ForearmPronation})
      p.terms.q_measured(index(j)) = rp.feasible_posture(index(j));
    const Solution s = opt.solve(p);
    INFO("problem " << k << ": " << to_string(s.status));
    REQUIRE(s.ok());
    ++solved;
    for (const Joint j :
         {Joint::ElbowFlexion, Joint::ForearmPronation, Joint::WristFlexion, Joint::WristDeviation})
      CHECK(std::abs(s.q(index(j)) - p.terms.q_measured(index(j))) <= p.zeta + 1e-9);
  }
  CHECK(solved == 40);
}

TEST_CASE("NLopt alone (own_sqp = false) solves the same problems, warm starts included",
          "[optimizer][random]") {
  SolverOptions nlopt_only = patient();
  nlopt_only.own_sqp = false;
  HandoverOptimizer opt(nlopt_only);
  HandoverOptimizer reference(patient());
  std::mt19937 rng(99);
#ifdef ERGOHAND_SANITIZED
  constexpr int kProblems = 20;
#else
  constexpr int kProblems = 200;
#endif
  int same_optimum = 0;
  for (int k = 0; k < kProblems; ++k) {
    const test::RandomProblem rp = test::random_feasible_problem(rng, k);
    const Solution s = opt.solve(rp.problem);
    INFO("problem " << k);
    REQUIRE(s.ok());
    CHECK(independent_violation(rp.problem, s.q) <= 1e-6);
    CHECK((s.path != SolvePath::Sqp && s.path != SolvePath::SqpRestart));
    const Solution own = reference.solve(rp.problem);
    if (std::abs(s.objective - own.objective) <= 1e-6 * (1.0 + own.objective)) ++same_optimum;
    const Solution warm = opt.solve(rp.problem, s.q);
    REQUIRE(warm.ok());
    CHECK(warm.path == SolvePath::Slsqp);
  }
  // Both are local methods on a non-convex problem; they agree on nearly every optimum.
  CHECK(same_optimum >= kProblems * 95 / 100);
}
