// SPDX-License-Identifier: BSD-3-Clause
#include <ergohand/posture_fit.hpp>
#include <ergohand/range_of_motion.hpp>
#include "helpers/approx.hpp"
#include "helpers/errors.hpp"
#include "helpers/finite_difference.hpp"
#include "helpers/fixtures.hpp"

#include <catch2/catch.hpp>

#include <limits>
#include <random>

using namespace ergohand;
using ergohand::test::deg;
using ergohand::test::error_of;
using ergohand::test::IsApprox;

namespace {

template <typename S>
ArmModel<S> person(Side side, double gamma_deg = 15.0) {
  return make_arm_model(from_stature(S(1.76), side, static_cast<S>(deg_to_rad(gamma_deg))), side);
}

/// Postures spread over the healthy range, all determined (elbow bent, hand off the forearm axis).
template <typename S>
std::vector<JointVector<S>> known_postures() {
  return {deg<S>(10, 20, 30, 10, 60, -20, 15, 5), deg<S>(-5, 5, 80, -20, 100, 40, -30, -10),
          deg<S>(25, 45, -20, 30, 30, 10, 40, 12), deg<S>(0, 0, 0, 0, 90, 0, 0, 0),
          deg<S>(15, 70, 60, 50, 120, -60, -50, -20)};
}

}  // namespace

TEMPLATE_TEST_CASE("fit_posture recovers known postures from synthetic points, both sides",
                   "[posture_fit]", float, double) {
  using S = TestType;
  const double tol_q = std::is_same<S, float>::value ? 2e-3 : 1e-6;
  const double tol_m = std::is_same<S, float>::value ? 2e-4 : 1e-8;
  for (const Side side : {Side::Right, Side::Left}) {
    const ArmModel<S> model = person<S>(side);
    for (const JointVector<S>& truth : known_postures<S>()) {
      const PostureMeasurement<S> m = posture_points(model, truth);
      // Start 0.2 rad away on every joint; the prior is the true posture, as MVN's own angles
      // are for the Xsens adapter.
      const JointVector<S> start = truth + JointVector<S>::Constant(S(0.2));
      const PostureFit<S> fit = fit_posture(model, m, truth, start, PostureFitOptions<S>{});
      INFO("side " << to_string(side) << ", truth [deg] " << rad_to_deg(truth).transpose());
      CHECK(fit.status == PostureFitStatus::Converged);
      CHECK_THAT(fit.q, IsApprox(truth, tol_q));
      CHECK(static_cast<double>(fit.arm_residual) < tol_m);
      CHECK(static_cast<double>(fit.trunk_residual) < tol_m);
    }
  }
}

TEST_CASE("fit_posture fits the points even when the prior is off", "[posture_fit]") {
  std::mt19937 rng(61);
  std::uniform_real_distribution<double> off(-0.1, 0.1);
  for (const Side side : {Side::Right, Side::Left}) {
    const ArmModeld model = person<double>(side);
    for (const JointVectord& truth : known_postures<double>()) {
      JointVectord prior = truth;
      for (int i = 0; i < kNumJoints; ++i) prior(i) += off(rng);
      const PostureFit<double> fit =
          fit_posture(model, posture_points(model, truth), prior, prior, PostureFitOptionsd{});
      INFO("side " << to_string(side) << ", truth [deg] " << rad_to_deg(truth).transpose());
      CHECK(fit.status == PostureFitStatus::Converged);
      // Three points fix six of the arm's seven angles: the points are met, and the joints up
      // to the elbow (which the elbow and wrist alone determine) are recovered.
      // The prior pulls by w²/|∂p/∂q|²·Δq̄ ≈ 1e-5 · 0.1 rad.
      CHECK(fit.arm_residual < 1e-5);
      CHECK(fit.trunk_residual < 1e-6);
      CHECK_THAT(fit.q.head<5>(), IsApprox(truth.head<5>(), 1e-4));
    }
  }
}

TEST_CASE("fit_posture respects the joint bounds", "[posture_fit]") {
  const ArmModeld model = person<double>(Side::Right);
  const JointVectord truth = deg<double>(40, 20, 30, 10, 130, -20, 15, 5);
  PostureFitOptionsd options;
  options.bounds = rom_aaos<double>();
  options.bounds.upper(index(Joint::TrunkFlexion)) = deg_to_rad(30.0);
  options.bounds.upper(index(Joint::ElbowFlexion)) = deg_to_rad(110.0);
  const PostureFit<double> fit =
      fit_posture(model, posture_points(model, truth), truth, JointVectord::Zero(), options);
  CHECK(fit.status != PostureFitStatus::InvalidInput);
  CHECK((fit.q.array() >= options.bounds.lower.array()).all());
  CHECK((fit.q.array() <= options.bounds.upper.array()).all());
  // The measured trunk flexion and elbow flexion are beyond the bounds: the fit stops on them
  // and reports the miss.
  CHECK(fit.q(index(Joint::TrunkFlexion)) == Approx(deg_to_rad(30.0)).margin(1e-12));
  CHECK(fit.q(index(Joint::ElbowFlexion)) == Approx(deg_to_rad(110.0)).margin(1e-12));
  CHECK(fit.trunk_residual > 0.02);
  CHECK(fit.arm_residual > 0.02);
  // A warm start outside the bounds is projected into them before the first iteration.
  PostureFitOptionsd none = options;
  none.max_iterations = 0;
  const PostureFit<double> projected = fit_posture(model, posture_points(model, truth), truth,
                                                   JointVectord::Constant(deg_to_rad(170.0)), none);
  CHECK((projected.q.array() <= options.bounds.upper.array()).all());
  CHECK(projected.q(index(Joint::ElbowFlexion)) == deg_to_rad(110.0));
}

TEST_CASE("regularisation holds an undetermined DoF at its prior", "[posture_fit]") {
  // Straight arm (q5 = 0), no carrying angle, hand in line with the forearm (q7 = q8 = 0): the
  // humeral rotation q4 and the pronation q6 turn every point about the arm's own axis, so the
  // points say nothing about them and only the prior does.
  for (const Side side : {Side::Right, Side::Left}) {
    const ArmModeld model = person<double>(side, 0.0);
    const JointVectord truth = deg<double>(10, 30, 40, 35, 0, -50, 0, 0);
    JointVectord prior = truth;
    prior(index(Joint::ShoulderInternalRotation)) = deg_to_rad(-10.0);
    prior(index(Joint::ForearmPronation)) = deg_to_rad(20.0);
    const PostureFit<double> fit =
        fit_posture(model, posture_points(model, truth), prior, truth, PostureFitOptionsd{});
    INFO("side " << to_string(side));
    CHECK(fit.arm_residual < 1e-9);
    CHECK(fit.q(index(Joint::ShoulderInternalRotation)) == Approx(deg_to_rad(-10.0)).margin(1e-6));
    CHECK(fit.q(index(Joint::ForearmPronation)) == Approx(deg_to_rad(20.0)).margin(1e-6));
    // Without regularisation these two would keep whatever the warm start said.
    PostureFitOptionsd free;
    free.prior_weight.setZero();
    const PostureFit<double> unregularised =
        fit_posture(model, posture_points(model, truth), prior, truth, free);
    CHECK(unregularised.q(index(Joint::ShoulderInternalRotation)) ==
          Approx(truth(index(Joint::ShoulderInternalRotation))).margin(1e-6));
  }
}

TEST_CASE("fit residuals are the largest arm-point miss and the shoulder miss", "[posture_fit]") {
  for (const Side side : {Side::Right, Side::Left}) {
    const ArmModeld model = person<double>(side);
    const JointVectord q = deg<double>(5, 20, 30, 10, 60, -20, 15, 5);
    PostureMeasurement<double> m = posture_points(model, q);
    m.elbow_from_shoulder += Vector3d(0.01, 0, 0);
    m.wrist_from_shoulder += Vector3d(0, -0.02, 0);
    m.hand_point_from_shoulder += Vector3d(0, 0.018, 0.024);  // 3 cm
    m.shoulder_from_l5 += Vector3d(0, 0.04, 0);               // sideways: no flexion can absorb it
    PostureFitOptionsd none;
    none.max_iterations = 0;
    const PostureFit<double> at_q = fit_posture(model, m, q, q, none);
    CHECK(at_q.q == q);
    CHECK(at_q.arm_residual == Approx(0.03).epsilon(1e-12));
    CHECK(at_q.trunk_residual == Approx(0.04).epsilon(1e-12));
    CHECK(at_q.iterations == 0);
    CHECK(at_q.status == PostureFitStatus::MaxIterations);
    // The fit reduces both, but a lateral shoulder shift stays: the trunk has one joint.
    const PostureFit<double> fit = fit_posture(model, m, q, q, PostureFitOptionsd{});
    CHECK(fit.arm_residual < at_q.arm_residual);
    CHECK(fit.trunk_residual == Approx(0.04).epsilon(1e-3));
  }
}

TEST_CASE("the fit's residual Jacobian matches central differences", "[posture_fit]") {
  std::mt19937 rng(62);
  std::uniform_real_distribution<double> angle(-1.2, 1.2);
  for (const Side side : {Side::Right, Side::Left}) {
    const ArmModeld model = person<double>(side);
    const PostureMeasurement<double> m = posture_points(model, known_postures<double>()[1]);
    for (int trial = 0; trial < 10; ++trial) {
      JointVectord q;
      for (int i = 0; i < kNumJoints; ++i) q(i) = angle(rng);
      const auto residual = [&](const JointVectord& x) {
        ArmFrames<double> f;
        forward_kinematics(model, x, f);
        detail::PostureResidual<double> r;
        detail::posture_residuals(f, m, 0.08, r,
                                  static_cast<detail::PostureJacobian<double>*>(nullptr));
        return r;
      };
      ArmFrames<double> f;
      forward_kinematics(model, q, f);
      detail::PostureResidual<double> r;
      detail::PostureJacobian<double> J;
      detail::posture_residuals(f, m, 0.08, r, &J);
      CHECK_THAT(r, IsApprox(residual(q), 0.0));
      CHECK_THAT(J, IsApprox(test::numeric_jacobian<12>(residual, q),
                             test::derivative_tolerance<double>()));
      // The shoulder moves with q1 only, which the two-stage fit relies on.
      CHECK(J.block<3, 7>(0, 1).cwiseAbs().maxCoeff() < 1e-15);
    }
  }
}

TEST_CASE("bad input to the posture fit is reported, never thrown", "[posture_fit]") {
  const ArmModeld model = person<double>(Side::Right);
  const JointVectord q = deg<double>(5, 20, 30, 10, 60, -20, 15, 5);
  const PostureMeasurement<double> good = posture_points(model, q);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  PostureMeasurement<double> bad = good;
  bad.wrist_from_shoulder.y() = nan;
  PostureFit<double> fit = fit_posture(model, bad, q, q, PostureFitOptionsd{});
  CHECK(fit.status == PostureFitStatus::InvalidInput);
  CHECK(fit.q == q);  // the prior, projected into the bounds
  CHECK(std::string(to_string(fit.status)) == "invalid_input");

  JointVectord bad_start = q;
  bad_start(3) = std::numeric_limits<double>::infinity();
  CHECK(fit_posture(model, good, q, bad_start, PostureFitOptionsd{}).status ==
        PostureFitStatus::InvalidInput);
  JointVectord bad_prior = q;
  bad_prior(0) = nan;
  CHECK(fit_posture(model, good, bad_prior, q, PostureFitOptionsd{}).status ==
        PostureFitStatus::InvalidInput);

  PostureFitOptionsd o;
  o.bounds.lower(4) = 2.0;
  o.bounds.upper(4) = 1.0;
  CHECK(fit_posture(model, good, q, q, o).status == PostureFitStatus::InvalidInput);
  CHECK(validate(o).field == "posture_fit.bounds[4]");
  CHECK(validate(o).reason.find("elbow_flexion") != std::string::npos);

  o = {};
  o.prior_weight(6) = -1.0;
  CHECK(fit_posture(model, good, q, q, o).status == PostureFitStatus::InvalidInput);
  CHECK(validate(o).field == "posture_fit.prior_weight[6]");
  CHECK(validate(o).reason.find("wrist_flexion") != std::string::npos);
  o = {};
  o.hand_point_distance = nan;
  CHECK(validate(o).field == "posture_fit.hand_point_distance");
  o = {};
  o.max_iterations = -1;
  CHECK(validate(o).field == "posture_fit.max_iterations");
  o = {};
  o.initial_damping = 0.0;
  CHECK(validate(o).field == "posture_fit.initial_damping");
  CHECK(fit_posture(model, good, q, q, o).status == PostureFitStatus::InvalidInput);
  o = {};
  o.step_tolerance = -1.0;
  CHECK(validate(o).field == "posture_fit.step_tolerance");
  o = {};
  o.max_step = 0.0;
  CHECK(validate(o).field == "posture_fit.max_step");
  CHECK(fit_posture(model, good, q, q, o).status == PostureFitStatus::InvalidInput);
  CHECK(validate(PostureFitOptionsd{}).ok());
}

TEST_CASE("a warm start from the previous sample converges in few iterations", "[posture_fit]") {
  const ArmModeld model = person<double>(Side::Right);
  JointVectord q = deg<double>(5, 20, 30, 10, 60, -20, 15, 5);
  PostureFit<double> fit = fit_posture(model, posture_points(model, q), q, q, PostureFitOptionsd{});
  int worst = 0;
  for (int k = 0; k < 50; ++k) {  // a slow reach sampled at 240 Hz: ~0.2° per sample
    q += JointVectord::Constant(deg_to_rad(0.2));
    fit = fit_posture(model, posture_points(model, q), q, fit.q, PostureFitOptionsd{});
    REQUIRE(fit.status == PostureFitStatus::Converged);
    worst = std::max(worst, fit.iterations);
  }
  CHECK(fit.arm_residual < 1e-9);
  CHECK(worst <= 12);
}

TEST_CASE("the posture fit names each bad input with a message", "[posture_fit]") {
  const ArmModeld model = person<double>(Side::Right);
  const JointVectord q = deg<double>(5, 20, 30, 10, 60, -20, 15, 5);
  const PostureMeasurement<double> good = posture_points(model, q);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const auto message = [&](const PostureMeasurement<double>& m, const JointVectord& prior,
                           const JointVectord& start, const PostureFitOptionsd& o) {
    const PostureFit<double> fit = fit_posture(model, m, prior, start, o);
    if (fit.status != PostureFitStatus::InvalidInput) {
      CHECK(fit.error.ok());
      return std::string("valid");
    }
    // The fit reports exactly what validate(options) says about the options.
    if (!validate(o)) CHECK(validate(o).message() == fit.error.message());
    return fit.error.message();
  };
  const PostureFitOptionsd defaults;
  CHECK(message(good, q, q, defaults) == "valid");
  PostureMeasurement<double> m = good;
  m.elbow_from_shoulder.x() = nan;
  CHECK(message(m, q, q, defaults) == "measured.elbow_from_shoulder: must be finite");
  m = good;
  m.wrist_from_shoulder.y() = inf;
  CHECK(message(m, q, q, defaults) == "measured.wrist_from_shoulder: must be finite");
  m = good;
  m.hand_point_from_shoulder.z() = -inf;
  CHECK(message(m, q, q, defaults) == "measured.hand_point_from_shoulder: must be finite");
  m = good;
  m.shoulder_from_l5.z() = nan;
  CHECK(message(m, q, q, defaults) == "measured.shoulder_from_l5: must be finite");
  JointVectord bad = q;
  bad(0) = nan;
  CHECK(message(good, bad, q, defaults) == "prior[0]: joint 1 (trunk_flexion): must be finite");
  bad = q;
  bad(3) = inf;
  CHECK(message(good, q, bad, defaults) ==
        "warm_start[3]: joint 4 (shoulder_internal_rotation): must be finite");
  PostureFitOptionsd o;
  o.bounds.upper(2) = nan;
  CHECK(message(good, q, q, o) ==
        "posture_fit.bounds[2]: joint 3 (shoulder_flexion): bounds must be finite");
  o = {};
  o.bounds.lower(4) = 2.0;
  o.bounds.upper(4) = 1.0;
  CHECK_THAT(message(good, q, q, o),
             Catch::StartsWith("posture_fit.bounds[4]: joint 5 (elbow_flexion): lower bound 2"));
  o = {};
  o.prior_weight(6) = -1.0;
  CHECK(message(good, q, q, o) ==
        "posture_fit.prior_weight[6]: joint 7 (wrist_flexion): -1 "
        "m/rad must be finite and non-negative");
  o = {};
  o.hand_point_distance = -0.1;
  CHECK(message(good, q, q, o) ==
        "posture_fit.hand_point_distance: must be finite and "
        "non-negative");
  o = {};
  o.max_iterations = -1;
  CHECK(message(good, q, q, o) == "posture_fit.max_iterations: must be non-negative");
  o = {};
  o.initial_damping = nan;
  CHECK(message(good, q, q, o) == "posture_fit.initial_damping: must be finite and positive");
  o = {};
  o.step_tolerance = -1e-3;
  CHECK(message(good, q, q, o) == "posture_fit.step_tolerance: must be finite and non-negative");
  o = {};
  o.max_step = inf;
  CHECK(message(good, q, q, o) == "posture_fit.max_step: must be finite and positive");
  // The options are checked first: with bad options and bad points, the options are named.
  m = good;
  m.elbow_from_shoulder.x() = nan;
  CHECK_THAT(message(m, q, q, o), Catch::StartsWith("posture_fit.max_step"));
}
