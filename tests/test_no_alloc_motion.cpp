// SPDX-License-Identifier: BSD-3-Clause
// The hot paths allocate nothing, part 3 of test_no_alloc (see test_no_alloc.cpp and
// helpers/no_alloc.hpp): filters, metrics and smoothness primitives, trajectory sampling and
// B-spline evaluation, refused plans without a message.
#include "helpers/no_alloc.hpp"
// helpers/no_alloc.hpp must come first: it redirects eigen_assert.
#include <ergohand/bspline.hpp>
#include <ergohand/filters.hpp>
#include <ergohand/impairment.hpp>
#include <ergohand/metrics.hpp>
#include <ergohand/smoothness.hpp>
#include <ergohand/trajectory.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

using namespace ergohand;

TEST_CASE("filters, metrics and smoothness primitives do not allocate", "[no_alloc]") {
  // Scratch and outputs are sized up front; the calls below must not allocate, and the inputs
  // (columns of the n × 8 joint matrices) must bind to Eigen::Ref without temporaries.
  const Eigen::Index n = 300;
  const double dt = 0.01;
  const SampleVector<double> t = SampleVector<double>::LinSpaced(n, 0.0, dt * double(n - 1));
  JointSamplesd q(n, kNumJoints), qd(n, kNumJoints), jerk(n, kNumJoints);
  for (Eigen::Index k = 0; k < n; ++k)
    for (int i = 0; i < kNumJoints; ++i) {
      const double u = std::clamp((t(k) - 0.5) / 2.0, 0.0, 1.0);
      q(k, i) = 0.1 * (i + 1) * u * u * u * (10 - 15 * u + 6 * u * u);
      qd(k, i) = 0.1 * (i + 1) * 15 * u * u * (1 - u) * (1 - u);
    }
  const ZeroPhaseButterworth<double> bw = make_zero_phase_butterworth(6.0, 1.0 / dt);
  const SavitzkyGolay<double> sg(21, 4, 1);
  SampleVector<double> y(n), speed(n), psi(n), scratch(n), bw_scratch(bw.scratch_size(n));
  SpectrumVector<double> spectrum(sparc_fft_size(n, 4));
  const Impairmentd W = impairment_wrist_blocked();
  const JointVectord qn = nominal_posture();
  const SparcOptions<double> sparc_options;
  const OnsetOptions<double> onset_options;
  double sink = 0;
  const auto [eigen, news] = no_alloc::allocations_during([&] {
    apply(bw, q.col(0), y, bw_scratch);
    apply(bw, y, y, bw_scratch);  // in place
    sg.apply(q.col(1), dt, y);
    for (int i = 0; i < kNumJoints; ++i) differentiate<double>(t, qd.col(i), 2, jerk.col(i));
    compensation_cost_series<double>(W, q, qn, psi);
    const CostSummary<double> c = summarize_compensation_cost<double>(W, q, qn, 10, n - 1);
    joint_speed<double>(qd, speed);
    const Onset<double> o = detect_onset<double>(speed, n - 1, onset_options, scratch);
    const JerkIntegral<double> J = jerk_integral<double>(t, jerk, o.index, n - 1);
    const Eigen::Index len = n - o.index;
    sink = c.mean + J.total + blocked_joint_excursion<double>(W, q, o.index, n - 1) +
           sparc<double>(speed.segment(o.index, len), 1.0 / dt, sparc_options, spectrum) +
           log_dimensionless_jerk<double>(speed.segment(o.index, len), 1.0 / dt);
  });
  CHECK(eigen == 0);
  CHECK(news == 0);
  CHECK(std::isfinite(sink));
}

TEST_CASE("trajectory sampling, state and B-spline evaluation do not allocate", "[no_alloc]") {
  CartesianStated start;
  start.position << 0.3, 0.0, 0.5;
  start.velocity << 0.2, -0.1, 0.0;
  start.angular_velocity << 0.0, 0.3, 0.1;
  const CartesianPosed target{Eigen::Vector3d(0.5, 0.2, 0.3),
                              Eigen::Quaterniond(Eigen::AngleAxisd(1.0, Eigen::Vector3d::UnitZ()))};
  const auto tr = PoseTrajectoryd::plan(start, target);
  const std::array<double, 3> u{0.0, 0.5, 1.0};
  Eigen::Matrix<double, 3, 3> pts;
  pts << 0, 1, 2, 0, 1, 0, 0, 0, 1;
  const Eigen::Vector3d z = Eigen::Vector3d::Zero();
  const auto spline = BSpline<double, 3>::interpolate(u, pts, z, z, z, z);
  TrajectorySample<double> s;
  CartesianStated state;
  std::array<Eigen::Vector3d, 4> d;
  double sum = 0;
  const auto [eigen, news] = no_alloc::allocations_during([&] {
    for (int k = 0; k <= 1000; ++k) {
      const double t = tr.duration() * k / 1000.0;
      tr.sample(t, s);
      state = tr.state(t);
      spline.evaluate(k / 1000.0, 3, d.data());
      sum += s.pose(0, 3) + state.position.x() + d[3].x();
    }
  });
  CHECK(eigen == 0);
  CHECK(news == 0);
  CHECK(std::isfinite(sum));
}

TEST_CASE("trajectory plan and replan into a caller-owned trajectory do not allocate",
          "[no_alloc]") {
  CartesianStated start;
  start.position << 0.3, 0.0, 0.5;
  const CartesianPosed target{Eigen::Vector3d(0.5, 0.2, 0.3),
                              Eigen::Quaterniond(Eigen::AngleAxisd(1.0, Eigen::Vector3d::UnitZ()))};
  const std::vector<CartesianPosed> via{
      CartesianPosed{Eigen::Vector3d(0.4, 0.1, 0.5), Eigen::Quaterniond::Identity()}};
  static PoseTrajectoryd a, b;  // large: kept off the stack
  bool ok = true;
  const auto [eigen, news] = no_alloc::allocations_during([&] {
    ok = ok && PoseTrajectoryd::plan(a, start, target, CartesianLimitsd{}, via).ok();
    ok = ok && a.replan(b, 0.3 * a.duration(), target).ok();
    ok = ok && b.replan(b, 0.1, target, via).ok();
  });
  CHECK(ok);
  CHECK(eigen == 0);
  CHECK(news == 0);
}

TEST_CASE("a refused plan or replan with PlanDiagnostics::StatusOnly does not allocate",
          "[no_alloc]") {
  CartesianStated start;
  start.position << 0.3, 0.0, 0.5;
  const CartesianPosed target{Eigen::Vector3d(0.5, 0.2, 0.3), Eigen::Quaterniond::Identity()};
  CartesianLimitsd slow;  // the moving state below is beyond these
  slow.velocity = 0.01;
  static PoseTrajectoryd a, b;
  REQUIRE(PoseTrajectoryd::plan(a, start, target).ok());
  // Within the limits, but accelerating too hard to stop accelerating before 1 m/s:
  // 0.9 m/s + (1 m/s²)² / (2 · 1 m/s³) = 1.4 m/s.
  CartesianLimitsd unit;
  unit.velocity = 1.0;
  unit.acceleration = 1.0;
  unit.jerk = 1.0;
  CartesianStated fast = start;
  fast.velocity << 0.9, 0, 0;
  fast.acceleration << 1.0, 0, 0;
  CartesianPosed far = target;
  far.position.x() = 1e9;  // beyond the planner's bound
  PlanResult beyond, unstoppable, invalid;
  const auto [eigen, news] = no_alloc::allocations_during([&] {
    beyond = a.replan(b, 0.5 * a.duration(), target, slow, PlanDiagnostics::StatusOnly);
    unstoppable = PoseTrajectoryd::plan(b, fast, target, unit, PlanDiagnostics::StatusOnly);
    invalid = PoseTrajectoryd::plan(b, start, far, CartesianLimitsd{}, PlanDiagnostics::StatusOnly);
  });
  CHECK(eigen == 0);
  CHECK(news == 0);
  CHECK(beyond.status == PlanStatus::StartBeyondLimits);
  CHECK(unstoppable.status == PlanStatus::StartUnstoppable);
  CHECK(unstoppable.error.field.empty());
  CHECK(invalid.status == PlanStatus::InvalidInput);
  CHECK(beyond.error.field.empty());
  CHECK(beyond.error.reason.empty());
  CHECK(invalid.error.field.empty());
  // The same calls with the default diagnostics describe the failure.
  const PlanResult described = a.replan(b, 0.5 * a.duration(), target, slow);
  CHECK(described.status == PlanStatus::StartBeyondLimits);
  CHECK(described.error.field == "start.velocity");
  CHECK(PoseTrajectoryd::plan(b, start, far).error.field == "target.position");
  CHECK(PoseTrajectoryd::plan(b, fast, target, unit).error.field == "start.acceleration");
}
