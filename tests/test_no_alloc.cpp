// SPDX-License-Identifier: BSD-3-Clause
// The hot paths allocate nothing (part 1 of test_no_alloc; the detectors are described in
// helpers/no_alloc.hpp): forward kinematics, Jacobians, costs, the problem evaluator and,
// after the first solve has registered the problem's structure, the optimiser's own code.
// This file also defines the replaced global allocation functions for the whole executable.
// Parts 2 and 3: test_no_alloc_fit.cpp (posture fit, Xsens), test_no_alloc_motion.cpp
// (filters, metrics, trajectories); one executable, translation units compiled in parallel.
#include "helpers/no_alloc.hpp"
// helpers/no_alloc.hpp must come first: it redirects eigen_assert.
#include <ergohand/arm_model.hpp>
#include <ergohand/costs.hpp>
#include <ergohand/impairment.hpp>
#include <ergohand/optimizer.hpp>
#include <ergohand/problem.hpp>
#include "helpers/counting_new.hpp"  // the counting operator new of this executable
#include "helpers/random_problems.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdlib>
#include <new>
#include <random>

using namespace ergohand;

TEST_CASE("the detectors detect", "[no_alloc]") {
  const auto [eigen, news] = no_alloc::allocations_during([] {
    Eigen::MatrixXd m(20, 20);  // a dynamic Eigen allocation
    m.setZero();
    static int* volatile escape = nullptr;  // keeps the compiler from eliding new/delete
    escape = new int(3);                    // and a C++ one
    delete escape;
  });
  CHECK(eigen >= 1);
  CHECK(news == 1);
}

TEMPLATE_TEST_CASE("kinematics, Jacobians and costs do not allocate", "[no_alloc]", float, double) {
  using S = TestType;
  for (const Side side : {Side::Right, Side::Left}) {
    const ArmModel<S> model = make_arm_model(from_stature(S(1.7), side), side);
    const Impairment<S> W = impairment_wrist_blocked<S>();
    const ObjectiveTerms<S> terms;
    ArmFrames<S> frames;
    PointJacobian<S> J;
    FrameJacobian<S> J6;
    JointVector<S> q = nominal_posture<S>(), grad;
    S sink = S(0);
    const auto [eigen, news] = no_alloc::allocations_during([&] {
      for (int k = 0; k < 10; ++k) {
        q(2) += S(0.01);
        forward_kinematics(model, q, frames);
        const Vector3<S> x =
            segment_point(frames, Segment::Hand, Vector3<S>(S(0), S(0.03), S(-0.08)));
        point_jacobian(frames, Segment::Hand, x, J);
        point_jacobian(frames, Segment::UpperArm, landmark(frames, Landmark::Elbow), J);
        frame_jacobian(frames, Segment::Forearm, x, J6);
        const Isometry3<S> T = hand_pose(frames);
        sink += compensation_cost(W, q, terms.q_nominal, &grad) + objective(W, terms, q, &grad) +
                T.translation().x() + J(0, 0) + J6(5, 3);
      }
    });
    CHECK(eigen == 0);
    CHECK(news == 0);
    CHECK(std::isfinite(static_cast<double>(sink)));
  }
}

TEST_CASE("the problem evaluator does not allocate", "[no_alloc]") {
  std::mt19937 rng(3);
  const test::RandomProblem rp = test::random_feasible_problem(rng, 0);
  ProblemEvaluator<double> ev;
  ConstraintSummary<double> summary;
  JointVectord q = rp.feasible_posture;
  const auto [eigen, news] = no_alloc::allocations_during([&] {
    ev.reset(rp.problem);
    for (int k = 0; k < 10; ++k) {
      q(3) += 0.01;
      ev.evaluate(q);
      ev.summarize(q, summary);
    }
  });
  CHECK(eigen == 0);
  CHECK(news == 0);
  CHECK(summary.count > 0);
}

TEST_CASE("a solve allocates nothing in ergohand's code once the structure is registered",
          "[no_alloc]") {
  std::mt19937 rng(4);
  test::RandomProblem rp = test::random_feasible_problem(rng, 0);
  SolverOptions patient;  // sanitizer builds are ~20x slower than the default budget assumes
  patient.max_time_s = 30.0;
  HandoverOptimizer opt(patient);
  const Solution first = opt.solve(rp.problem);  // registers the constraints (allocates)
  REQUIRE(first.ok());
  Solution warm, cold;
  const auto [eigen, news] = no_alloc::allocations_during([&] {
    rp.problem.terms.q_measured(2) += 0.02;
    warm = opt.solve(rp.problem, first.q);
    cold = opt.solve(rp.problem);
  });
  CHECK(warm.ok());
  CHECK(cold.ok());
  // The warm solve took a step (the start and one accepted point): the Newton path, which
  // evaluates the Lagrangian's Hessian after each accepted step, ran.
  CHECK(warm.evaluations >= 2);
  CHECK(eigen == 0);
  CHECK(news == 0);
}
