// SPDX-License-Identifier: BSD-3-Clause
// examples/panda/ik.hpp (docs/panda.md §3): round trips, the success rate on random reachable
// poses, the margins, the pull toward q_ref, unreachable targets refused with the reason, and
// the options' errors.
#include "helpers/approx.hpp"
#include "helpers/errors.hpp"
#include "ik.hpp"

#include <catch2/catch.hpp>

#include <random>

using namespace ergohand;
using namespace ergohand::panda;

namespace {

#ifdef ERGOHAND_SANITIZED
constexpr int kSanitizedDivisor = 4;  // Debug + sanitizers: IK is ~100× slower than Release
#else
constexpr int kSanitizedDivisor = 1;
#endif

/// Pose error of q against the target, recomputed by FK (not the solver's own numbers).
std::pair<double, double> fk_error(const Joints& q, const Isometry3d& target,
                                   const Isometry3d& F_T_G) {
  const Isometry3d T = tcp_pose(q, F_T_G);
  const double rot =
      Eigen::AngleAxisd(Eigen::Matrix3d(target.linear() * T.linear().transpose())).angle();
  return {(target.translation() - T.translation()).norm(), rot};
}

}  // namespace

TEST_CASE("IK: round trips from the start posture, errors recomputed by FK", "[panda][ik]") {
  std::mt19937_64 rng(3);
  const Isometry3d FG = default_F_T_G();
  const IkOptions o;
  for (int k = 0; k < 100 / kSanitizedDivisor; ++k) {
    const Joints q = random_posture(rng, deg_to_rad(5.0));
    const Isometry3d target = tcp_pose(q, FG);
    const IkResult r = solve_ik(target, FG, libfranka_start_posture(), o);
    REQUIRE(r.success);
    CHECK(r.reason == "converged");
    const auto [pos, rot] = fk_error(r.q, target, FG);
    REQUIRE(pos <= 1e-6);
    REQUIRE(rot <= 1e-6);
    CHECK(r.position_error_m == Approx(pos).margin(1e-9));
    CHECK(r.rotation_error_rad == Approx(rot).margin(1e-9));
    REQUIRE(r.margins.minCoeff() >= o.margin - 1e-12);
    CHECK(r.margins == joint_margins(r.q, o.limits));
    CHECK(r.iterations >= 1);
    CHECK(r.attempts >= 1);
  }
}

TEST_CASE("IK: >= 99.5 % success on random reachable poses (5 deg inside the limits)",
          "[panda][ik]") {
#ifdef ERGOHAND_SANITIZED
  constexpr int kPoses = 200;  // the sanitizer build (Debug) is ~100× slower; Release: 10,000
#else
  constexpr int kPoses = 10000;
#endif
  std::mt19937_64 rng(20260512);
  const Isometry3d FG = default_F_T_G();
  const IkOptions o;
  int ok = 0;
  double worst_pos = 0, worst_rot = 0, worst_margin = 1;
  for (int k = 0; k < kPoses; ++k) {
    const Joints q = random_posture(rng, deg_to_rad(5.0));
    const Isometry3d target = tcp_pose(q, FG);
    const IkResult r = solve_ik(target, FG, libfranka_start_posture(), o);
    worst_margin = std::min(worst_margin, r.margins.minCoeff());
    if (!r.success) continue;
    const auto [pos, rot] = fk_error(r.q, target, FG);
    worst_pos = std::max(worst_pos, pos);
    worst_rot = std::max(worst_rot, rot);
    ++ok;
  }
  INFO("success " << ok << " of " << kPoses);
  CHECK(ok >= static_cast<int>(0.995 * kPoses));
  CHECK(worst_pos <= 1e-6);
  CHECK(worst_rot <= 1e-6);
  CHECK(worst_margin >= o.margin - 1e-12);  // failures too stay inside the margin
}

TEST_CASE("IK: a seed outside the limits is clamped, a non-finite one replaced by q_ref",
          "[panda][ik]") {
  const Isometry3d FG = default_F_T_G();
  Joints q = libfranka_start_posture();
  q(0) = 0.4;
  const Isometry3d target = tcp_pose(q, FG);
  Joints seed = q;
  seed(3) = 1.0;  // joint 4 far above its maximum of −0.0698 rad
  IkResult r = solve_ik(target, FG, seed);
  CHECK(r.success);
  CHECK(r.margins.minCoeff() >= IkOptions{}.margin - 1e-12);
  seed(3) = std::nan("");
  r = solve_ik(target, FG, seed);
  CHECK(r.success);
}

TEST_CASE("IK: deterministic for a fixed random_seed", "[panda][ik]") {
  std::mt19937_64 rng(5);
  const Isometry3d FG = default_F_T_G();
  for (int k = 0; k < 20 / kSanitizedDivisor; ++k) {
    const Isometry3d target = tcp_pose(random_posture(rng, 0.1), FG);
    const IkResult a = solve_ik(target, FG, Joints::Zero());
    const IkResult b = solve_ik(target, FG, Joints::Zero());
    REQUIRE(a.q == b.q);
    REQUIRE(a.iterations == b.iterations);
  }
}

TEST_CASE("IK: the margin is kept even when the target's own posture is closer to a limit",
          "[panda][ik]") {
  const Isometry3d FG = default_F_T_G();
  const JointLimits l = JointLimits::panda();
  IkOptions o;
  o.margin = deg_to_rad(10.0);
  Joints q = libfranka_start_posture();
  q(0) = l.q_max(0) - deg_to_rad(1.0);  // joint 1 one degree from its maximum
  const IkResult r = solve_ik(tcp_pose(q, FG), FG, q, o);
  // Joint 1 cannot stay where it was: either another posture with 10° everywhere, or failure.
  CHECK(r.margins.minCoeff() >= o.margin - 1e-12);
  if (r.success) {
    const auto [pos, rot] = fk_error(r.q, tcp_pose(q, FG), FG);
    CHECK(pos <= 1e-6);
    CHECK(rot <= 1e-6);
  }
}

TEST_CASE("IK: the redundancy is resolved toward q_ref (null-space polish)", "[panda][ik]") {
  const Isometry3d FG = default_F_T_G();
  std::mt19937_64 rng(9);
  int closer = 0, n = 0;
  for (int k = 0; k < 30; ++k) {
    const Joints q = random_posture(rng, deg_to_rad(15.0));
    const Isometry3d target = tcp_pose(q, FG);
    IkOptions o;
    o.q_ref = q;  // a posture that reaches the target exactly
    Joints seed = q;
    seed(2) += 0.3;  // start off the reference, on joint 3 (mostly self-motion)
    IkOptions no_polish = o;
    no_polish.null_space_rounds = 0;
    const IkResult plain = solve_ik(target, FG, seed, no_polish);
    const IkResult pulled = solve_ik(target, FG, seed, o);
    if (!plain.success || !pulled.success || plain.attempts > 1 || pulled.attempts > 1) continue;
    ++n;
    const double d0 = (plain.q - q).norm(), d1 = (pulled.q - q).norm();
    if (d1 < 0.5 * d0) ++closer;
    CHECK(d1 <= d0 + 1e-9);
  }
  REQUIRE(n >= 20);
  CHECK(closer >= n - 2);
}

TEST_CASE("reachability: a reachable target", "[panda][ik]") {
  const Isometry3d FG = default_F_T_G();
  Joints q = libfranka_start_posture();
  q(0) = 0.5;
  const Reachability r = check_reachability(tcp_pose(q, FG), FG, libfranka_start_posture());
  CHECK(r.reachable);
  CHECK(r.message == "reachable");
  CHECK(r.ik.success);
}

TEST_CASE("reachability: a position beyond the arm's reach is refused before IK runs",
          "[panda][ik]") {
  const Isometry3d FG = default_F_T_G();
  Isometry3d target = Isometry3d::Identity();
  target.translation() << 1.2, 0.0, 0.4;
  const Reachability r = check_reachability(target, FG, libfranka_start_posture());
  CHECK_FALSE(r.reachable);
  CHECK(r.ik.iterations == 0);
  CHECK(r.ik.reason == "position out of workspace");
  CHECK_THAT(r.message, Catch::StartsWith("position out of workspace: the TCP would be 1.2") &&
                            Catch::Contains("beyond the reach of 1.012 m"));
  // The bound is the sum of the three link offsets of the table, plus |F_T_G's translation|.
  CHECK(shoulder_to_flange_reach() == Approx(0.3266 + 0.3928 + 0.1385).margin(2e-4));
}

TEST_CASE("reachability: within reach but no posture inside the limits", "[panda][ik]") {
  // Straight above the shoulder at 0.98 of the reach: the arm would have to be stretched
  // (joint 4 near 0), beyond joint 4's maximum of −0.0698 rad.
  const Isometry3d FG = default_F_T_G();
  Isometry3d target = Isometry3d::Identity();
  const double reach = shoulder_to_flange_reach() + FG.translation().norm();
  target.translation() << 0.0, 0.0, 0.333 + 0.98 * reach;
  const Reachability r = check_reachability(target, FG, libfranka_start_posture());
  CHECK_FALSE(r.reachable);
  CHECK_FALSE(r.ik.success);
  CHECK(r.ik.reason == "no solution within the joint limits and margin");
  CHECK_THAT(r.message, Catch::StartsWith("no IK solution within the joint limits with a margin "
                                          "of 2 deg after 41 attempts; closest: position error "));
  CHECK(r.ik.margins.minCoeff() >= IkOptions{}.margin - 1e-12);
}

TEST_CASE("reachability: a target that is not a rigid transform", "[panda][ik]") {
  const Isometry3d FG = default_F_T_G();
  Isometry3d target = tcp_pose(libfranka_start_posture(), FG);
  target.translation().x() = std::nan("");
  Reachability r = check_reachability(target, FG, libfranka_start_posture());
  CHECK_FALSE(r.reachable);
  CHECK(r.message == "the target or F_T_G is not a finite rigid transform");
  target = tcp_pose(libfranka_start_posture(), FG);
  target.linear() *= 1.01;  // not orthonormal
  r = check_reachability(target, FG, libfranka_start_posture());
  CHECK_FALSE(r.reachable);
  CHECK(r.message == "the target or F_T_G is not a finite rigid transform");
}

TEST_CASE("IK options: invalid values name the field", "[panda][ik]") {
  const Isometry3d FG = default_F_T_G();
  const Isometry3d target = tcp_pose(libfranka_start_posture(), FG);
  const auto reason_for = [&](auto change) {
    IkOptions o;
    change(o);
    const auto e = test::error_of([&] { (void)solve_ik(target, FG, o.q_ref, o); });
    REQUIRE(e);
    return e->field() + ": " + e->reason();
  };
  CHECK(reason_for([](IkOptions& o) { o.margin = -0.1; }) == "ik.margin: must be >= 0 rad");
  CHECK(reason_for([](IkOptions& o) { o.margin = 1.6; }) ==
        "ik.margin: leaves no room between the joint limits");
  CHECK(reason_for([](IkOptions& o) { o.max_iterations = 0; }) ==
        "ik.max_iterations: must be >= 1");
  CHECK(reason_for([](IkOptions& o) { o.restarts = -1; }) == "ik.restarts: must be >= 0");
  CHECK(reason_for([](IkOptions& o) { o.position_tolerance = 0; }) ==
        "ik.position_tolerance: must be > 0 m");
  CHECK(reason_for([](IkOptions& o) { o.rotation_tolerance = std::nan(""); }) ==
        "ik.rotation_tolerance: must be > 0 rad");
  CHECK(reason_for([](IkOptions& o) { o.null_space_gain = 2; }) ==
        "ik.null_space_gain: must be in [0, 1]");
  CHECK(reason_for([](IkOptions& o) { o.null_space_rounds = -1; }) ==
        "ik.null_space_rounds: must be >= 0");
  CHECK(reason_for([](IkOptions& o) { o.max_step = 0; }) == "ik.max_step: must be > 0 rad");
  CHECK(reason_for([](IkOptions& o) { o.q_ref(2) = std::nan(""); }) == "ik.q_ref: must be finite");
  CHECK(reason_for([](IkOptions& o) { std::swap(o.limits.q_min(1), o.limits.q_max(1)); }) ==
        "ik.limits: q_min must be finite and below q_max for every joint");
  // check_reachability validates too.
  IkOptions o;
  o.restarts = -2;
  CHECK_THROWS_AS(check_reachability(target, FG, o.q_ref, o), Error);
}
