// SPDX-License-Identifier: BSD-3-Clause
// Tests of examples/panda/command_check.hpp and dry_backend.hpp (docs/panda.md §5): every rule
// with a 1 kHz command stream built to break it and a twin just inside the limit that passes;
// the streams are built from a jerk sequence integrated the way backward Euler differentiates
// (a_k = a_{k−1} + j_k·Δt, v_k = v_{k−1} + a_k·Δt, x_k = x_{k−1} + v_k·Δt), so the checker must
// find exactly those values.
#include "command_check.hpp"
#include "dry_backend.hpp"
#include "helpers/errors.hpp"
#include "kinematics.hpp"

#include <catch2/catch.hpp>

#include <chrono>
#include <cmath>
#include <limits>
#include <string>
#include <thread>
#include <vector>

using namespace ergohand;
using namespace ergohand::panda;
using Catch::Matchers::Contains;
using ergohand::test::error_of;

namespace {

constexpr double dt = 1e-3;

/// Accelerate with jerk ±j for n1 cycles, cruise at that acceleration for n2, back to zero
/// acceleration, coast n3, and the mirror image: ends at rest.
std::vector<double> bang(double j, int n1, int n2, int n3) {
  std::vector<double> s;
  const auto add = [&s](double v, int n) { s.insert(s.end(), static_cast<std::size_t>(n), v); };
  add(j, n1);
  add(0, n2);
  add(-j, n1);
  add(0, n3);
  add(-j, n1);
  add(0, n2);
  add(j, n1);
  add(0, 5);
  return s;
}

struct Profile {
  std::vector<double> x;  // x_0 = 0 (the start), then one per jerk entry
  double v_max = 0, a_max = 0, j_max = 0;
};

Profile integrate(const std::vector<double>& jerk) {
  Profile p;
  double x = 0, v = 0, a = 0;
  p.x.push_back(0.0);
  for (double j : jerk) {
    a += j * dt;
    v += a * dt;
    x += v * dt;
    p.x.push_back(x);
    p.v_max = std::max(p.v_max, std::abs(v));
    p.a_max = std::max(p.a_max, std::abs(a));
    p.j_max = std::max(p.j_max, std::abs(j));
  }
  return p;
}

Isometry3d start_pose() { return tcp_pose(libfranka_start_posture(), default_F_T_G()); }

/// Poses of the profile: a translation along `axis` or a rotation about it (in R).
std::vector<Eigen::Matrix4d> cartesian(const Profile& p, const Eigen::Vector3d& axis, bool rotate) {
  std::vector<Eigen::Matrix4d> out;
  const Isometry3d T0 = start_pose();
  for (double x : p.x) {
    Isometry3d T = T0;
    if (rotate)
      T.linear() = Eigen::AngleAxisd(x, axis).toRotationMatrix() * T0.linear();
    else
      T.translation() += x * axis;
    out.push_back(T.matrix());
  }
  return out;
}

/// Runs the checker over the poses; finish() at the end.
CommandChecker check(const std::vector<Eigen::Matrix4d>& poses) {
  CommandChecker c(start_pose(), libfranka_start_posture());
  for (const auto& T : poses) c.command(T);
  c.finish();
  return c;
}

/// True when every recorded violation is of rule r (and there is one).
bool only(const CommandChecker& c, Rule r) {
  if (c.violation_count() == 0) return false;
  for (int i = 0; i < c.recorded(); ++i)
    if (c.violations()[static_cast<std::size_t>(i)].rule != r) return false;
  return true;
}

/// Streams prepared poses (and planned joints), one per cycle; finished on the last.
class Scripted final : public CommandSource {
 public:
  std::vector<Eigen::Matrix4d> poses;
  std::vector<Joints> qs;
  bool never_finish = false;
  StartResult begin(const RobotState&) override { return {}; }
  void next(const RobotState& s, Command& out) noexcept override {
    const auto k = static_cast<std::size_t>(std::lround(s.t_s / dt));
    const std::size_t i = std::min(k, poses.size() - 1);
    out.sample.pose = poses[i];
    out.has_q_d = !qs.empty();
    if (out.has_q_d) out.q_d = qs[i];
    out.finished = !never_finish && k + 1 >= poses.size();
    out.end_of_hold = out.finished;
  }
};

/// Joint `joint` (0-based) follows the profile from `q0`; poses are the FK.
Scripted joint_stream(const Joints& q0, int joint, const Profile& p, bool with_q = true) {
  Scripted s;
  for (double x : p.x) {
    Joints q = q0;
    q(joint) += x;
    s.poses.push_back(tcp_pose(q, default_F_T_G()).matrix());
    if (with_q) s.qs.push_back(q);
  }
  return s;
}

struct Log final : CycleLog {
  long n = 0;
  bool any_tau = false;
  void record(const CycleRecord& r) override {
    ++n;
    any_tau = any_tau || r.has_tau;
  }
};

}  // namespace

TEST_CASE("translational velocity, acceleration and jerk by backward Euler", "[panda][dry]") {
  const Eigen::Vector3d axis = Eigen::Vector3d(1, 1, 0).normalized();
  SECTION("velocity") {
    const Profile bad = integrate(bang(6000, 2, 150, 20)), ok = integrate(bang(6000, 2, 125, 20));
    REQUIRE(bad.v_max > 1.7);
    REQUIRE(ok.v_max < 1.7);
    const auto c = check(cartesian(bad, axis, false));
    CHECK(only(c, Rule::Velocity));
    CHECK(c.max_commanded().v == Approx(bad.v_max).epsilon(1e-9));
    CHECK(c.max_commanded().a == Approx(bad.a_max).epsilon(1e-6));
    CHECK(c.violations()[0].limit == 1.7);
    CHECK(check(cartesian(ok, axis, false)).violation_count() == 0);
  }
  SECTION("acceleration") {
    const Profile bad = integrate(bang(6000, 3, 5, 5)), ok = integrate(bang(6000, 2, 5, 5));
    const auto c = check(cartesian(bad, axis, false));
    CHECK(only(c, Rule::Acceleration));
    CHECK(c.max_commanded().a == Approx(18.0).epsilon(1e-6));
    CHECK(check(cartesian(ok, axis, false)).violation_count() == 0);
  }
  SECTION("jerk") {
    const auto c = check(cartesian(integrate(bang(7000, 1, 5, 5)), axis, false));
    CHECK(only(c, Rule::Jerk));
    CHECK(c.max_commanded().j == Approx(7000.0).epsilon(1e-5));
    CHECK(check(cartesian(integrate(bang(6400, 1, 5, 5)), axis, false)).violation_count() == 0);
  }
}

TEST_CASE("rotational velocity, acceleration (alpha) and jerk (zeta)", "[panda][dry]") {
  const Eigen::Vector3d axis = Eigen::Vector3d(0.3, -0.2, 1.0).normalized();
  SECTION("angular velocity") {
    const Profile bad = integrate(bang(12000, 2, 120, 5)), ok = integrate(bang(12000, 2, 95, 5));
    REQUIRE(bad.v_max > 2.5);
    REQUIRE(ok.v_max < 2.5);
    const auto c = check(cartesian(bad, axis, true));
    CHECK(only(c, Rule::AngularVelocity));
    CHECK(c.max_commanded().w == Approx(bad.v_max).epsilon(1e-6));
    CHECK(c.max_commanded().v < 1e-9);
    CHECK(check(cartesian(ok, axis, true)).violation_count() == 0);
  }
  SECTION("alpha") {
    const auto c = check(cartesian(integrate(bang(12000, 3, 5, 5)), axis, true));
    CHECK(only(c, Rule::AngularAcceleration));
    CHECK(c.max_commanded().alpha == Approx(36.0).epsilon(1e-5));
    CHECK(check(cartesian(integrate(bang(12000, 2, 5, 5)), axis, true)).violation_count() == 0);
  }
  SECTION("zeta") {
    const auto c = check(cartesian(integrate(bang(13000, 1, 5, 5)), axis, true));
    CHECK(only(c, Rule::AngularJerk));
    CHECK(c.max_commanded().zeta == Approx(13000.0).epsilon(1e-4));
    CHECK(check(cartesian(integrate(bang(12400, 1, 5, 5)), axis, true)).violation_count() == 0);
  }
}

TEST_CASE("the first command must be the start pose", "[panda][dry]") {
  std::vector<Eigen::Matrix4d> poses(20, start_pose().matrix());
  auto off = poses;
  for (auto& T : off) T(2, 3) += 2e-6;
  const auto c = check(off);
  REQUIRE(c.violation_count() >= 1);
  CHECK(c.violations()[0].rule == Rule::StartPose);
  CHECK(c.violations()[0].cycle == 0);
  CHECK(c.violations()[0].value == Approx(2e-6).epsilon(1e-6));
  CHECK_THAT(c.report(), Contains("cycle 0: start_pose 2e-06 > 1e-06"));
  for (auto& T : poses) T(2, 3) += 5e-7;  // within the tolerance, and within a and j
  CHECK(check(poses).violation_count() == 0);
}

TEST_CASE("every command must be a proper homogeneous transform", "[panda][dry]") {
  const Eigen::Matrix4d T0 = start_pose().matrix();
  const auto with = [&](Eigen::Matrix4d bad) {
    std::vector<Eigen::Matrix4d> poses(10, T0);
    poses[5] = bad;
    return check(poses);
  };
  Eigen::Matrix4d T = T0;
  T.block<1, 3>(0, 0) *= 1.0 + 2e-5;  // a row norm off by 2e-5 > libfranka's 1e-5
  auto c = with(T);
  CHECK(only(c, Rule::InvalidFrame));
  CHECK(c.violations()[0].cycle == 5);
  CHECK(c.violations()[0].value == Approx(2e-5).epsilon(1e-3));
  T = T0;
  T.block<1, 3>(0, 0) *= 1.0 + 5e-6;  // within libfranka's tolerance
  CHECK_FALSE(with(T).has(Rule::InvalidFrame));
  T = T0;
  T(3, 2) = 1e-12;  // the bottom row must be exactly 0 0 0 1
  CHECK(only(with(T), Rule::InvalidFrame));
  T = T0;
  T(1, 3) = std::numeric_limits<double>::quiet_NaN();
  CHECK(only(with(T), Rule::InvalidFrame));
  T = T0;
  T.col(0) = -T.col(0);  // a reflection: unit norms, det −1
  CHECK(only(with(T), Rule::InvalidFrame));
  CHECK_FALSE(is_proper_transform(T));
  CHECK(is_proper_transform(T0));
}

TEST_CASE("the motion must end at rest", "[panda][dry]") {
  const Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  auto jerk = bang(1000, 2, 50, 20);
  const auto full = cartesian(integrate(jerk), axis, false);
  CHECK(check(full).violation_count() == 0);
  const std::vector<Eigen::Matrix4d> cut(full.begin(), full.begin() + 40);  // still accelerating
  const auto c = check(cut);
  CHECK(only(c, Rule::NotAtRest));
  CHECK(c.violations()[0].cycle == 39);
}

TEST_CASE("the dry backend checks the joints after IK", "[panda][dry]") {
  const Joints q0 = libfranka_start_posture();
  SECTION("joint position") {
    Joints q = q0;
    q(0) = 2.8;
    Profile p;
    for (int k = 0; k <= 1000; ++k) {  // 0.15 rad in 1 s, a quintic
      const double s = k / 1000.0;
      p.x.push_back(0.15 * s * s * s * (10 - 15 * s + 6 * s * s));
    }
    Scripted src = joint_stream(q, 0, p);
    DryBackend dry(q);
    const RunSummary r = dry.run(src, nullptr);
    CHECK(r.status == RunStatus::Rejected);
    CHECK(only(dry.checker(), Rule::JointPosition));
    CHECK(dry.checker().violations()[0].joint == 1);
    CHECK(dry.checker().violations()[0].limit == 2.8973);
    CHECK_THAT(r.message, Contains("joint_position of joint 1"));
  }
  SECTION("joint velocity, acceleration and jerk") {
    struct Case {
      std::vector<double> jerk;
      Rule rule;
    };
    const Case cases[] = {{bang(5000, 2, 230, 20), Rule::JointVelocity},
                          {bang(5000, 4, 5, 5), Rule::JointAcceleration},
                          {bang(8000, 1, 5, 5), Rule::JointJerk}};
    for (const auto& cs : cases) {
      INFO(to_string(cs.rule));
      Scripted src = joint_stream(q0, 0, integrate(cs.jerk));
      DryBackend dry(q0);
      const RunSummary r = dry.run(src, nullptr);
      CHECK(r.status == RunStatus::Rejected);
      CHECK(only(dry.checker(), cs.rule));
      CHECK(dry.checker().violations()[0].joint == 1);
      CHECK(r.limit_violations == dry.checker().violation_count());
    }
  }
  SECTION("a command the IK cannot reach") {
    Scripted src = joint_stream(q0, 0, integrate(bang(1000, 2, 5, 5)));
    src.poses[10](0, 3) += 2.0;
    DryBackend dry(q0);
    const RunSummary r = dry.run(src, nullptr);
    CHECK(r.status == RunStatus::Rejected);
    CHECK(dry.checker().has(Rule::IkFailed));
  }
}

TEST_CASE("a clean stream passes, with and without planned joints", "[panda][dry]") {
  const Joints q0 = libfranka_start_posture();
  const bool with_q = GENERATE(true, false);
  INFO("planned joints given: " << with_q);
  Scripted src = joint_stream(q0, 0, integrate(bang(3000, 2, 100, 50)), with_q);
  DryBackend dry(q0);
  Log log;
  const RunSummary r = dry.run(src, &log);
  INFO(r.message);
  CHECK(r.status == RunStatus::Reached);
  CHECK(r.limit_violations == 0);
  CHECK(r.cycles == static_cast<long>(src.poses.size()));
  CHECK(log.n == r.cycles);
  CHECK_FALSE(log.any_tau);
  CHECK(r.final_position_error_m < 1e-8);
  CHECK(r.max_tracking_error_m < 1e-8);
  CHECK(r.overruns == 0);
  CHECK(r.max_commanded.w > 0.5);
  CHECK(r.duration_s == Approx((src.poses.size() - 1) * dt));
}

TEST_CASE("dry backend on the wall clock: a slow cycle is an overrun, the next one says how late",
          "[panda][dry]") {
  const Joints q0 = libfranka_start_posture();
  // Holds the start pose for 20 cycles; cycle 5 takes 3 ms.
  struct Slow final : CommandSource {
    Eigen::Matrix4d pose;
    std::vector<double> late_s;
    StartResult begin(const RobotState&) override { return {}; }
    void next(const RobotState& s, Command& out) noexcept override {
      late_s.push_back(s.late_s);
      if (late_s.size() == 6) std::this_thread::sleep_for(std::chrono::milliseconds(3));
      out.sample.pose = pose;
      out.finished = late_s.size() >= 20;
      out.end_of_hold = out.finished;
    }
  } src;
  src.pose = tcp_pose(q0, default_F_T_G()).matrix();
  DryOptions o;
  o.realtime = true;
  DryBackend dry(q0, o);
  const RunSummary r = dry.run(src, nullptr);
  INFO(r.message);
  CHECK(r.status == RunStatus::Reached);
  REQUIRE(src.late_s.size() == 20);
  CHECK(r.overruns >= 1);
  // Cycle 6 began about 2 ms after its millisecond (more on a preempted machine); the cycles
  // before the slow one were on time, and every late one was counted.
  CHECK(src.late_s[6] > 1.5e-3);
  CHECK(src.late_s[6] < 0.5);
  long late = 0;
  for (std::size_t k = 0; k < src.late_s.size(); ++k) {
    CHECK(src.late_s[k] >= 0.0);
    late += src.late_s[k] > 0.0;
  }
  CHECK(src.late_s[0] == 0.0);
  CHECK(late == r.overruns);
}

TEST_CASE("dry backend: bad start, a source that never ends, a refused start", "[panda][dry]") {
  Joints q = libfranka_start_posture();
  q(5) = -0.1;
  auto e = error_of([&] { DryBackend d(q); });
  REQUIRE(e);
  CHECK(e->field() == "start_q");
  CHECK_THAT(e->reason(), Contains("joint 6 = -0.1 rad is outside"));
  Scripted src;
  src.poses.assign(3, start_pose().matrix());
  src.never_finish = true;
  DryOptions o;
  o.max_duration_s = 0.05;
  DryBackend dry(libfranka_start_posture(), o);
  RunSummary r = dry.run(src, nullptr);
  CHECK(r.status == RunStatus::Aborted);
  CHECK_THAT(r.message, Contains("did not finish within"));
  struct Refuse final : CommandSource {
    StartResult begin(const RobotState&) override { return {false, "no way"}; }
    void next(const RobotState&, Command&) noexcept override {}
  } refuse;
  r = dry.run(refuse, nullptr);
  CHECK(r.status == RunStatus::Unreachable);
  CHECK(r.message == "no way");
  CHECK(r.cycles == 0);
  CHECK(std::isnan(r.final_position_error_m));
  CHECK(std::string(to_string(RunStatus::Rejected)) == "rejected");
  CHECK(std::string(to_string(Rule::AngularJerk)) == "angular_jerk");
}
