// SPDX-License-Identifier: BSD-3-Clause
// motion_metrics.hpp: the whole pipeline on synthetic recordings — onset, phase, Ψ̄, J against
// the analytic value, SPARC/LDLJ of the phase, the excursion, every filter, the reported filter
// string, and every rejection.
#include <ergohand/motion_metrics.hpp>
#include "helpers/errors.hpp"
#include "helpers/motion_samples.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <random>

using namespace ergohand;
using ergohand::test::error_of;
using ergohand::test::min_jerk_integral;
using ergohand::test::min_jerk_recording;
using ergohand::test::Recording;

namespace {

JointVectord deltas() {
  JointVectord d;
  d << 0.2, 0.3, -0.6, 0.15, -0.5, 0.3, 0.05, -0.08;
  return d;
}

JointSamplesd none() { return JointSamplesd(0, kNumJoints); }

}  // namespace

TEST_CASE("pipeline on a clean minimum-jerk recording", "[motion_metrics]") {
  const double fs = 100.0, T = 1.0;
  const Recording r = min_jerk_recording(nominal_posture(), deltas(), T, fs, 0.5, 0.5);
  MotionMetricsOptions<double> o;
  o.end_time = 1.5;  // the end of the movement
  for (bool from_velocity : {true, false}) {
    INFO("from velocity " << from_velocity);
    const MotionMetrics<double> m =
        compute_motion_metrics<double>(r.t, r.q, from_velocity ? r.qdot : none(), o);
    CHECK(m.samples == r.t.size());
    CHECK(m.jerk_from_velocity == from_velocity);
    CHECK(m.filter == "none");
    // From positions the central difference at the onset sample already sees the movement.
    CHECK(m.onset_index == r.true_onset - (from_velocity ? 0 : 1));
    CHECK(m.end_index == 150);
    CHECK(m.onset_time == Approx(from_velocity ? 0.5 : 0.49));
    CHECK(m.task_duration == Approx(from_velocity ? T : T + 0.01));
    CHECK(m.sample_period == Approx(0.01));
    // The stencils at the phase ends straddle the minimum-jerk jerk step (60 Δ/T³ → 0), so
    // the end samples see about half of it: J is low by ≈ 3.75 Δt/T (3.75 % at 100 Hz, see
    // the 1 kHz case below); a movement that starts smoothly has no such step.
    CHECK(m.jerk.total == Approx(0.9625 * min_jerk_integral(deltas(), T).sum()).epsilon(0.01));
    // Ψ̄ and the excursion from the library's own primitives over the same phase.
    const CostSummary<double> psi = summarize_compensation_cost<double>(
        o.impairment, r.q, o.q_nominal, m.onset_index, m.end_index);
    CHECK(m.psi_mean == Approx(psi.mean));
    CHECK(m.psi_max == Approx(psi.max));
    CHECK(m.blocked_excursion_max == Approx(std::hypot(0.05, 0.08)).epsilon(1e-6));
    // SPARC/LDLJ of the phase's speed: a single minimum-jerk bell (docs/metrics.md §7: −1.406,
    // −5.302).
    CHECK(m.sparc == Approx(-1.406).margin(5e-3));
    CHECK(m.ldlj == Approx(-5.302).margin(0.05));
  }
  // At 1 kHz the step costs 0.4 %: within 1 % of the analytic value.
  const Recording fine = min_jerk_recording(nominal_posture(), deltas(), T, 1000.0, 0.5, 0.5);
  o.end_time = 1.5;
  const MotionMetrics<double> mf = compute_motion_metrics<double>(fine.t, fine.q, fine.qdot, o);
  CHECK(mf.jerk.total == Approx(min_jerk_integral(deltas(), T).sum()).epsilon(0.01));
  CHECK(mf.onset_index == fine.true_onset);
  // Default end event: the last sample.
  o.end_time.reset();
  const MotionMetrics<double> m = compute_motion_metrics<double>(r.t, r.q, r.qdot, o);
  CHECK(m.end_index == r.t.size() - 1);
  CHECK(m.task_duration == Approx(1.5));
}

TEST_CASE("pipeline with every filter reports it and stays close to the analytic values",
          "[motion_metrics]") {
  const double fs = 200.0, T = 1.0;
  const Recording r = min_jerk_recording(nominal_posture(), deltas(), T, fs, 0.4, 0.4);
  const double J0 = min_jerk_integral(deltas(), T).sum();
  Recording noisy = r;
  test::add_velocity_noise(noisy, 0.002, 17);
  std::mt19937 rng(18);
  std::normal_distribution<double> position_noise(0.0, 1e-5);
  for (Eigen::Index k = 0; k < noisy.q.rows(); ++k)
    for (int i = 0; i < kNumJoints; ++i) noisy.q(k, i) += position_noise(rng);
  struct Case {
    FilterSpec<double> spec;
    const char* name;
    double j_tolerance;
    Eigen::Index onset_tolerance;  ///< zero-phase smoothing spreads a sharp onset earlier
  };
  FilterSpec<double> bw{FilterKind::Butterworth, 12.0, 2, 0, 0};
  FilterSpec<double> bw4{FilterKind::Butterworth, 12.0, 4, 0, 0};
  FilterSpec<double> sg{FilterKind::SavitzkyGolay, 0, 2, 21, 5};
  for (const Case& c : {Case{bw, "butterworth:12", 0.15, 3}, Case{bw4, "butterworth:12:4", 0.15, 3},
                        Case{sg, "savgol:21:5", 0.1, 10}})
    for (bool from_velocity : {true, false}) {
      MotionMetricsOptions<double> o;
      o.filter = c.spec;
      o.end_time = 1.4;
      const MotionMetrics<double> m =
          compute_motion_metrics<double>(r.t, r.q, from_velocity ? r.qdot : none(), o);
      INFO(c.name << " from velocity " << from_velocity);
      CHECK(m.filter == c.name);
      CHECK(m.jerk.total == Approx(J0).epsilon(c.j_tolerance));
      CHECK(m.sparc == Approx(-1.40).margin(0.02));
      // Onset on noisy velocities: noise-free data would let the filter's (acausal) tails
      // before the onset count as movement.
      const MotionMetrics<double> mn =
          compute_motion_metrics<double>(noisy.t, noisy.q, from_velocity ? noisy.qdot : none(), o);
      CHECK(mn.filter == c.name);
      CHECK(std::abs(mn.onset_index - r.true_onset) <= c.onset_tolerance);
    }
}

TEST_CASE("pipeline: float instantiation", "[motion_metrics]") {
  const Recording r = min_jerk_recording(nominal_posture(), deltas(), 1.0, 100.0, 0.5, 0.5);
  MotionMetricsOptions<float> o;
  o.end_time = 1.5f;
  const SampleVector<float> t = r.t.cast<float>();
  const JointSamples<float> q = r.q.cast<float>(), qd = r.qdot.cast<float>();
  const MotionMetrics<float> m = compute_motion_metrics<float>(t, q, qd, o);
  CHECK(m.onset_index == r.true_onset);
  CHECK(m.jerk.total == Approx(0.9625 * min_jerk_integral(deltas(), 1.0).sum()).epsilon(0.01));
}

TEST_CASE("pipeline rejects bad input naming the field", "[motion_metrics]") {
  const Recording r = min_jerk_recording(nominal_posture(), deltas(), 1.0, 100.0, 0.5, 0.5);
  MotionMetricsOptions<double> o;
  auto run = [&](const SampleVector<double>& t, const JointSamplesd& q, const JointSamplesd& qd) {
    return error_of([&] { (void)compute_motion_metrics<double>(t, q, qd, o); });
  };
  auto e = run(r.t.head(3), r.q.topRows(3), none());
  REQUIRE(e);
  CHECK(e->field() == "t");
  CHECK_THAT(e->reason(), Catch::Contains("at least 5 needed"));

  e = run(r.t, r.q, r.qdot.topRows(10));
  REQUIRE(e);
  CHECK(e->field() == "qdot");
  CHECK_THAT(e->reason(), Catch::Contains("has 10 samples"));

  JointSamplesd q = r.q;
  q(3, 4) = std::nan("");
  e = run(r.t, q, none());
  REQUIRE(e);
  CHECK(e->field() == "q");
  CHECK_THAT(e->reason(), Catch::Contains("joint 5 (elbow_flexion)"));

  SampleVector<double> t = r.t;
  std::swap(t(10), t(11));
  e = run(t, r.q, none());
  REQUIRE(e);
  CHECK(e->field() == "t");
  CHECK_THAT(e->reason(), Catch::Contains("not strictly increasing"));

  t = r.t;
  t.tail(100).array() += 0.01;  // a dropped frame
  e = run(t, r.q, none());
  REQUIRE(e);
  CHECK(e->field() == "t");
  CHECK_THAT(e->reason(), Catch::Contains("non-uniform sampling"));

  o.end_time = 5.0;
  e = run(r.t, r.q, none());
  REQUIRE(e);
  CHECK(e->field() == "end_time");
  CHECK_THAT(e->reason(), Catch::Contains("outside the recording"));
  o.end_time = 0.3;  // before the onset
  e = run(r.t, r.q, none());
  REQUIRE(e);
  CHECK(e->field() == "end_time");
  o.end_time.reset();

  const JointSamplesd still = JointSamplesd::Zero(r.t.size(), kNumJoints);
  e = run(r.t, still, none());
  REQUIRE(e);
  CHECK(e->field() == "q");
  CHECK_THAT(e->reason(), Catch::Contains("no movement"));

  o.filter = {FilterKind::Butterworth, 60.0, 2, 0, 0};  // above Nyquist (50 Hz)
  e = run(r.t, r.q, none());
  REQUIRE(e);
  CHECK(e->field() == "filter");
  CHECK_THAT(e->reason(), Catch::Contains("Nyquist"));
  o.filter = {FilterKind::SavitzkyGolay, 0, 2, 21, 3};  // order 3 cannot give q⃛ from q
  e = run(r.t, r.q, none());
  REQUIRE(e);
  CHECK(e->field() == "filter");
  CHECK_THAT(e->reason(), Catch::Contains("at least 4"));
  CHECK_FALSE(run(r.t, r.q, r.qdot));  // from velocities order 3 is enough
  o.filter = {FilterKind::SavitzkyGolay, 0, 2, 20, 3};
  e = run(r.t, r.q, r.qdot);
  REQUIRE(e);
  CHECK(e->field() == "filter");
  o.filter = {FilterKind::SavitzkyGolay, 0, 2, 301, 4};  // longer than the recording
  e = run(r.t, r.q, none());
  REQUIRE(e);
  CHECK(e->field() == "t");
  CHECK_THAT(e->reason(), Catch::Contains("at least 301 needed"));
  o.filter = {};
  o.impairment.w(2) = 2.0;
  e = run(r.t, r.q, none());
  REQUIRE(e);
  CHECK(e->field() == "impairment.diagonal[2]");
}
