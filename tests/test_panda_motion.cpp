// SPDX-License-Identifier: BSD-3-Clause
// Tests of examples/panda/motion.hpp (docs/panda.md §6), run through the dry backend: the move
// from the libfranka start posture to targets that need large turns of the gripper keeps every
// rule of the 1 kHz stream (docs/panda.md §5) under the gentle and under the Panda's own
// limits, ends at rest at the target, releases and retreats on request; planning failures are
// values, invalid options errors.
#include "dry_backend.hpp"
#include "helpers/errors.hpp"
#include "motion.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <string>
#include <vector>

using namespace ergohand;
using namespace ergohand::panda;
using Catch::Matchers::Contains;
using ergohand::test::error_of;

namespace {

// Debug + sanitizers run a move a few hundred times slower than Release: there, only the
// Panda's own limits (moves of about 4 s instead of 9), two of the four targets, and no second
// whole move for the 170° turn.
#ifdef ERGOHAND_SANITIZED
constexpr bool kSanitized = true;
#else
constexpr bool kSanitized = false;
#endif

Eigen::Matrix3d rot(double deg, const Eigen::Vector3d& axis) {
  return Eigen::AngleAxisd(deg_to_rad(deg), axis.normalized()).toRotationMatrix();
}

Isometry3d pose(const Eigen::Matrix3d& R, const Eigen::Vector3d& p) {
  Isometry3d T = Isometry3d::Identity();
  T.linear() = R;
  T.translation() = p;
  return T;
}

/// Targets of G in R: a 170° turn about the approach axis; the approach axis horizontal,
/// forward (+x) and to the side (+y), as when handing an object to a person.
std::vector<std::pair<std::string, Isometry3d>> targets() {
  const Isometry3d T0 = tcp_pose(libfranka_start_posture(), default_F_T_G());
  const Eigen::Vector3d x = Eigen::Vector3d::UnitX(), y = Eigen::Vector3d::UnitY(),
                        z = Eigen::Vector3d::UnitZ();
  return {
      {"turn 170 deg about the approach axis",
       pose(T0.linear() * rot(170.0, z), T0.translation() + Eigen::Vector3d(0.1, 0.15, -0.05))},
      {"turn -170 deg, lower and to the right",
       pose(T0.linear() * rot(-170.0, z), T0.translation() + Eigen::Vector3d(0.15, -0.2, -0.1))},
      {"approach axis forward (+x), fingers closing vertically",
       pose(rot(90.0, y) * rot(90.0, z), Eigen::Vector3d(0.6, 0.1, 0.45))},
      {"approach axis to the left (+y), tilted",
       pose(rot(-90.0, x) * rot(30.0, y), Eigen::Vector3d(0.3, 0.5, 0.5))},
  };
}

struct CountingLog final : CycleLog {
  long n = 0;
  Phase last_phase = Phase::Transfer;
  void record(const CycleRecord& r) override {
    ++n;
    last_phase = r.phase;
  }
};

}  // namespace

TEST_CASE("moves that need large turns keep every 1 kHz rule and end at rest at the target",
          "[panda][motion]") {
  const int limit_set = kSanitized ? 1 : GENERATE(0, 1);  // 0: comfort (default), 1: Panda's
  const auto all = targets();
  for (std::size_t i = 0; i < all.size(); ++i) {
    if (kSanitized && i % 2 == 1) continue;  // there: the +170° turn and the forward approach
    const auto& [name, target] = all[i];
    INFO(name << (limit_set ? ", the Panda's limits" : ", comfort limits"));
    MoveOptions o;
    if (limit_set == 1) o.limits = CartesianLimits<double>::panda();
    o.hold_s = 0.5;
    MoveSource source(MoveGoal::backed_off(target), o);
    DryBackend dry(libfranka_start_posture());
    CountingLog log;
    const RunSummary s = dry.run(source, &log);
    INFO(s.message);
    REQUIRE(s.status == RunStatus::Reached);
    CHECK(s.limit_violations == 0);
    CHECK(log.n == s.cycles);
    CHECK(log.last_phase == Phase::Hold);
    CHECK(s.final_position_error_m < 1e-6);
    CHECK(s.final_rotation_error_deg < 1e-4);
    CHECK(s.max_tracking_error_m < 1e-6);  // dry: the state follows the command
    const MovePlan& p = source.plan();
    CHECK(s.duration_s == Approx(p.t_end).margin(1.5e-3));
    // The stream is within the planning limits, not only the Panda's.
    const CartesianLimits<double>& l = o.limits;
    CHECK(s.max_commanded.v <= l.velocity);
    CHECK(s.max_commanded.a <= l.acceleration);
    CHECK(s.max_commanded.j <= l.jerk);
    CHECK(s.max_commanded.w <= l.angular_velocity);
    CHECK(s.max_commanded.alpha <= l.angular_acceleration);
    CHECK(s.max_commanded.zeta <= l.angular_jerk);
    // The final pose is the target, and the approach leg was a straight line.
    CHECK(position_error(tcp_pose(p.target_q, o.F_T_G), target) < 1e-6);
    CHECK(p.t_transfer > 0.0);
    CHECK(p.t_approach > p.t_transfer);
  }
}

TEST_CASE("the 170 degree turn is a turn of the gripper and needs no limit", "[panda][motion]") {
  const auto all = targets();
  const Isometry3d& target = all[0].second;
  const Isometry3d T0 = tcp_pose(libfranka_start_posture(), default_F_T_G());
  CHECK(rad_to_deg(rotation_error(T0, target)) == Approx(170.0).margin(1e-6));
  const MovePlan p = plan_move(libfranka_start_posture(), MoveGoal::backed_off(target));
  REQUIRE(p.ok());
  // The comfort limit of 0.5 rad/s (0.45 planned) makes the turn take several seconds, but
  // the double-S profile cruises near it rather than peaking once.
  CHECK(p.t_transfer > deg_to_rad(170.0) / 0.5);
  CHECK(p.t_transfer < deg_to_rad(170.0) / 0.45 + 2.0);
  if (kSanitized) return;
  MoveSource source(MoveGoal::backed_off(target), MoveOptions{});
  DryBackend dry(libfranka_start_posture());
  const RunSummary s = dry.run(source, nullptr);
  REQUIRE(s.status == RunStatus::Reached);
  CHECK(s.max_commanded.w > 0.9 * 0.45);
  CHECK(s.max_commanded.w <= 0.45 + 1e-9);
  CHECK(joint_margins(p.approach_q, JointLimits::panda()).minCoeff() >= deg_to_rad(2.0) - 1e-9);
}

TEST_CASE("release and retreat after the hold", "[panda][motion]") {
  const Isometry3d target = targets()[2].second;
  MoveOptions o;
  o.release = true;
  if (kSanitized) o.limits = CartesianLimits<double>::panda();
  o.hold_s = 0.3;
  MoveSource source(MoveGoal::backed_off(target, 0.10, 0.15), o);
  DryBackend dry(libfranka_start_posture());
  CountingLog log;
  const RunSummary s = dry.run(source, &log);
  INFO(s.message);
  REQUIRE(s.status == RunStatus::Reached);
  CHECK(s.limit_violations == 0);
  CHECK(log.last_phase == Phase::Retreat);
  CHECK_FALSE(dry.gripper().holding());
  CHECK(dry.gripper().last() == GripperCommand::Release);
  // The final error is taken at the end of the hold, at the target, not after the retreat.
  CHECK(s.final_position_error_m < 1e-6);
  const MovePlan& p = source.plan();
  CHECK(p.t_retreat > p.t_release);
  const Isometry3d end(p.retreat_line.sample(p.retreat_line.duration()).pose);
  CHECK(position_error(end, target) == Approx(0.15).margin(1e-9));
}

TEST_CASE("MoveSource flags the end of the hold once and finishes at t_end", "[panda][motion]") {
  MoveOptions o;
  o.hold_s = 0.2;
  if (kSanitized) o.limits = CartesianLimits<double>::panda();
  MoveSource source(MoveGoal::backed_off(targets()[2].second), o);
  RobotState st;
  st.q = libfranka_start_posture();
  REQUIRE(source.begin(st).ok);
  const MovePlan& p = source.plan();
  Command c;
  int holds = 0;
  long k = 0;
  for (;; ++k) {
    st.t_s = static_cast<double>(k) * 1e-3;
    source.next(st, c);
    if (k == 0) CHECK((c.sample.pose - tcp_pose(st.q, o.F_T_G).matrix()).norm() == 0.0);
    if (c.end_of_hold) {
      ++holds;
      CHECK(st.t_s >= p.t_hold - 1e-9);
      CHECK(st.t_s < p.t_hold + 1e-3);
      CHECK(c.phase == Phase::Hold);
    }
    if (c.finished) break;
  }
  CHECK(holds == 1);
  CHECK(st.t_s == Approx(p.t_end).margin(1e-3));
}

TEST_CASE("planning failures are values", "[panda][motion]") {
  const Joints q0 = libfranka_start_posture();
  SECTION("a target out of reach") {
    const MovePlan p = plan_move(q0, MoveGoal::backed_off(pose(rot(0, Eigen::Vector3d::UnitZ()),
                                                               Eigen::Vector3d(1.5, 0.0, 0.5))));
    CHECK(p.status == MoveStatus::Unreachable);
    CHECK_THAT(p.message, Contains("target: position out of workspace"));
    MoveSource source(
        MoveGoal::backed_off(pose(Eigen::Matrix3d::Identity(), Eigen::Vector3d(1.5, 0.0, 0.5))),
        MoveOptions{});
    DryBackend dry(q0);
    const RunSummary s = dry.run(source, nullptr);
    CHECK(s.status == RunStatus::Unreachable);
    CHECK(s.cycles == 0);
    CHECK_THAT(s.message, Contains("out of workspace"));
  }
  SECTION("a start outside the joint limits") {
    Joints q = q0;
    q(3) = 0.1;
    const MovePlan p = plan_move(q, MoveGoal::backed_off(targets()[2].second));
    CHECK(p.status == MoveStatus::StartOutsideLimits);
    CHECK_THAT(p.message, Contains("joint 4"));
  }
  SECTION("a goal that is not a rigid transform") {
    MoveGoal g = MoveGoal::backed_off(targets()[2].second);
    g.target.matrix()(0, 0) = 2.0;
    const MovePlan p = plan_move(q0, g);
    CHECK(p.status == MoveStatus::InvalidGoal);
    CHECK_THAT(p.message, Contains("target: not a finite rigid transform"));
  }
}

TEST_CASE("invalid move options are errors with the field", "[panda][motion]") {
  MoveOptions o;
  o.limits.velocity = 2.0;
  auto e = error_of([&] { o.validate(); });
  REQUIRE(e);
  CHECK(e->field() == "limits.velocity");
  CHECK_THAT(e->reason(), Contains("exceeds the Panda's limit of 1.7"));
  o = MoveOptions{};
  o.limits.angular_jerk = -1.0;
  e = error_of([&] { MoveSource s(MoveGoal{}, o); });
  REQUIRE(e);
  CHECK(e->field() == "limits.angular_jerk");
  o = MoveOptions{};
  o.hold_s = std::nan("");
  e = error_of([&] { o.validate(); });
  REQUIRE(e);
  CHECK(e->field() == "move.hold_s");
  o = MoveOptions{};
  o.joint_fraction = 1.5;
  e = error_of([&] { o.validate(); });
  REQUIRE(e);
  CHECK(e->field() == "move.joint_fraction");
  o = MoveOptions{};
  o.ik.margin = -1.0;
  e = error_of([&] { o.validate(); });
  REQUIRE(e);
  CHECK(e->field() == "ik.margin");
}
