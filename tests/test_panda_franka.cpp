// SPDX-License-Identifier: BSD-3-Clause
// The franka backend (examples/panda/franka, docs/panda.md §8), without a robot: every bad
// option is refused with its field; a run against 127.0.0.1 (no robot there) ends cleanly in
// well under 5 s with status aborted and a message naming the connection, and nothing moves;
// the 1 kHz callback, driven with made-up libfranka states, keeps libfranka 0.9.2's rules.
// (`ergohand_panda move --backend franka --host 127.0.0.1` is checked in test_cli_panda.cpp.)
#include "franka/franka_backend.hpp"
#include "franka/franka_cycle.hpp"
#include "helpers/franka_stand_in.hpp"

#include <catch2/catch.hpp>
#include <pthread.h>
#include <sched.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace {

using ergohand::Error;
using ergohand::Isometry3d;
using namespace ergohand::panda;
using ergohand::test::FakeCommandServer;
using ergohand::test::FakeRobot;

/// Holds the start pose for `n` cycles; counts the calls.
class HoldSource final : public CommandSource {
 public:
  StartResult begin(const RobotState& start) override {
    ++begun;
    pose = start.R_T_G;
    return {};
  }
  void next(const RobotState& state, Command& out) noexcept override {
    ++calls;
    out.sample.pose = pose.matrix();
    out.finished = state.t_s >= 0.01;
  }
  int begun{0};
  long calls{0};
  Isometry3d pose{Isometry3d::Identity()};
};

class CountingLog final : public CycleLog {
 public:
  void record(const CycleRecord&) override { ++records; }
  long records{0};
};

/// Runs a HoldSource on `host`; the summary and the wall time [s].
RunSummary run_against(const std::string& host, double* elapsed, HoldSource* source) {
  FrankaOptions o;
  o.host = host;
  FrankaBackend backend(o);
  const auto t0 = std::chrono::steady_clock::now();
  RunSummary s = backend.run(*source, nullptr);
  *elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return s;
}

FrankaOptions valid() {
  FrankaOptions o;
  o.host = "127.0.0.1";
  return o;
}

/// The Error's field and message for options `o`.
std::string refusal(const FrankaOptions& o, std::string* field) {
  try {
    validate(o);
  } catch (const Error& e) {
    *field = e.field();
    return e.what();
  }
  return "(accepted)";
}

}  // namespace

TEST_CASE("franka options: the defaults with a host are valid, and the backend keeps them") {
  REQUIRE_NOTHROW(validate(valid()));
  const FrankaBackend backend(valid());
  CHECK(backend.options().host == "127.0.0.1");
  CHECK(backend.options().limit_rate);
  CHECK(backend.options().cutoff_frequency_hz == 100.0);
  CHECK_FALSE(backend.options().automatic_error_recovery);
  CHECK(backend.options().enforce_realtime);
}

TEST_CASE("franka options: every bad option is refused with its field") {
  FrankaOptions o = valid();
  std::string expected_field, expected_text;
  SECTION("no host") {
    o.host.clear();
    expected_field = "host";
    expected_text = "host: is empty: give the robot's IP address or host name (--host ADDR)";
  }
  SECTION("a host with white space") {
    o.host = "172.16.0.2 ";
    expected_field = "host";
    expected_text = "contains white space";
  }
  SECTION("F_T_G not a rigid transform") {
    o.F_T_G.linear()(0, 0) = 2.0;
    expected_field = "F_T_G";
    expected_text = "F_T_G: must be a finite proper rigid transform";
  }
  SECTION("F_T_G with NaN") {
    o.F_T_G.translation().x() = std::numeric_limits<double>::quiet_NaN();
    expected_field = "F_T_G";
    expected_text = "finite proper rigid transform";
  }
  SECTION("F_T_G a reflection") {
    o.F_T_G.linear()(2, 2) = -1.0;
    expected_field = "F_T_G";
    expected_text = "det +1";
  }
  SECTION("cutoff below 1 Hz") {
    o.cutoff_frequency_hz = 0.5;
    expected_field = "cutoff_frequency_hz";
    expected_text = "cutoff_frequency_hz: must be in [1, 1000] Hz";
  }
  SECTION("cutoff above 1000 Hz") {
    o.cutoff_frequency_hz = 1500.0;
    expected_field = "cutoff_frequency_hz";
    expected_text = "Hz (1000 turns libfranka's filter off), got 1500";
  }
  SECTION("cutoff NaN") {
    o.cutoff_frequency_hz = std::numeric_limits<double>::quiet_NaN();
    expected_field = "cutoff_frequency_hz";
    expected_text = "must be in [1, 1000] Hz (1000 turns libfranka's filter off), got nan";
  }
  SECTION("translational stiffness above 3000 N/m") {
    o.cartesian_stiffness[1] = 3500.0;
    expected_field = "cartesian_stiffness[1]";
    expected_text =
        "cartesian_stiffness[1]: must be in [10, 3000] N/m (libfranka setCartesianImpedance), got "
        "3500";
  }
  SECTION("rotational stiffness below 1 Nm/rad") {
    o.cartesian_stiffness[5] = 0.5;
    expected_field = "cartesian_stiffness[5]";
    expected_text = "must be in [1, 300] Nm/rad";
  }
  SECTION("a torque threshold of zero") {
    o.collision.lower_torque_nm[3] = 0.0;
    expected_field = "collision.lower_torque_nm[3]";
    expected_text = "must be a finite positive threshold [Nm]";
  }
  SECTION("an upper torque threshold below the lower") {
    o.collision.upper_torque_nm[6] = 5.0;
    expected_field = "collision.upper_torque_nm[6]";
    expected_text = "must be finite and at least the lower threshold 12 [Nm], got 5";
  }
  SECTION("an upper force threshold that is infinite") {
    o.collision.upper_force[2] = std::numeric_limits<double>::infinity();
    expected_field = "collision.upper_force[2]";
    expected_text = "at least the lower threshold";
  }
  SECTION("a log buffer of more than an hour") {
    o.log_capacity_cycles = kMaxLogCycles + 1;
    expected_field = "log_capacity_cycles";
    expected_text = "log_capacity_cycles: must be at most 3600000 (one hour at 1 kHz), got 3600001";
  }
  SECTION("a negative force threshold") {
    o.collision.lower_force[0] = -1.0;
    expected_field = "collision.lower_force[0]";
    expected_text = "[N or Nm], got -1";
  }
  std::string field;
  const std::string text = refusal(o, &field);
  CHECK(field == expected_field);
  CHECK_THAT(text, Catch::Matchers::Contains(expected_text));
  CHECK_THROWS_AS(FrankaBackend(o), Error);
}

TEST_CASE("franka backend: no robot at 127.0.0.1 ends the run cleanly, aborted, naming it") {
  FrankaOptions o = valid();
  FrankaBackend backend(o);
  HoldSource source;
  CountingLog log;
  const auto t0 = std::chrono::steady_clock::now();
  const RunSummary s = backend.run(source, &log);
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  INFO(s.message);
  CHECK(s.status == RunStatus::Aborted);
  CHECK(std::string(to_string(s.status)) == "aborted");
  CHECK_THAT(s.message, Catch::Matchers::StartsWith(
                            "franka: connecting to the robot at 127.0.0.1 failed: network: "));
  CHECK_THAT(s.message, Catch::Matchers::Contains("Connection to FCI refused"));
  CHECK(elapsed < 5.0);
  // Nothing was planned, sent or logged.
  CHECK(source.begun == 0);
  CHECK(source.calls == 0);
  CHECK(log.records == 0);
  CHECK(s.cycles == 0);
  CHECK(std::isnan(s.final_position_error_m));
}

TEST_CASE("franka backend: an address that does not resolve is a clean failure too") {
  HoldSource source;
  double elapsed = 0.0;  // the resolver's time, not checked: it depends on the machine's DNS
  const RunSummary s = run_against("no-such-robot.invalid", &elapsed, &source);  // RFC 6761
  INFO(s.message);
  CHECK(s.status == RunStatus::Aborted);
  CHECK_THAT(s.message, Catch::Matchers::StartsWith(
                            "franka: connecting to the robot at no-such-robot.invalid failed: "));
  CHECK(source.begun == 0);
}

TEST_CASE("franka backend: a robot with another server version is refused, naming the versions") {
  FakeCommandServer server("127.0.0.2", FakeCommandServer::Mode::RefuseVersion);
  HoldSource source;
  double elapsed = 0.0;
  const RunSummary s = run_against("127.0.0.2", &elapsed, &source);
  INFO(s.message);
  CHECK(server.client_version() == 5);  // libfranka 0.9.2 speaks research interface 5
  CHECK(server.answered());
  CHECK(s.status == RunStatus::Aborted);
  CHECK_THAT(s.message,
             Catch::Matchers::StartsWith("franka: connecting to the robot at 127.0.0.2 failed: "));
  CHECK_THAT(s.message, Catch::Matchers::Contains(
                            "(robot server version 4, libfranka 0.9.2 speaks version 5"));
  CHECK(elapsed < 5.0);
  CHECK(source.begun == 0);
}

TEST_CASE("franka backend: a robot that accepts but sends no state times out cleanly") {
  FakeCommandServer server("127.0.0.4", FakeCommandServer::Mode::AcceptButSendNoState);
  HoldSource source;
  double elapsed = 0.0;
  const RunSummary s = run_against("127.0.0.4", &elapsed, &source);
  INFO(s.message);
  CHECK(server.answered());
  CHECK(s.status == RunStatus::Aborted);
  CHECK_THAT(s.message, Catch::Matchers::StartsWith(
                            "franka: connecting to the robot at 127.0.0.4 failed: network: "));
  CHECK(elapsed < 5.0);
  CHECK(source.begun == 0);
  CHECK(s.cycles == 0);
}

namespace {

/// A made-up libfranka state at the libfranka start posture, O_T_EE = O_T_EE_c = its TCP pose.
franka::RobotState robot_state(const Isometry3d& F_T_G) {
  franka::RobotState s;
  const Joints q = libfranka_start_posture();
  for (int i = 0; i < 7; ++i) s.q[static_cast<std::size_t>(i)] = q(i);
  s.O_T_EE = franka_array(tcp_pose(q, F_T_G).matrix());
  s.O_T_EE_c = s.O_T_EE;
  return s;
}

/// Moves x by `dx` [m] over `T` [s] with a quintic time law (at rest at both ends), then ends;
/// optionally with a first pose that is off the start by `first_offset` [m] (a faulty source).
class LineSource final : public CommandSource {
 public:
  LineSource(double dx, double T, double first_offset = 0.0)
      : dx_(dx), T_(T), first_offset_(first_offset) {}
  StartResult begin(const RobotState& start) override {
    start_ = start.R_T_G;
    return {};
  }
  void next(const RobotState& state, Command& out) noexcept override {
    seen_t.push_back(state.t_s);  // reserved by the test: no allocation here
    const double u = std::min(state.t_s / T_, 1.0);
    const double s = u * u * u * (10 - 15 * u + 6 * u * u);
    Isometry3d T = start_;
    T.translation().x() += dx_ * s + (state.t_s == 0.0 ? first_offset_ : 0.0);
    out.sample.pose = T.matrix();
    out.gripper = state.t_s >= T_ ? GripperCommand::Release : GripperCommand::None;
    out.finished = state.t_s >= T_;
  }
  std::vector<double> seen_t;

 private:
  double dx_, T_, first_offset_;
  Isometry3d start_{Isometry3d::Identity()};
};

struct CycleFixture {
  Isometry3d F_T_G = default_F_T_G();
  franka::RobotState s = robot_state(F_T_G);
  RobotState start;
  RecordingGripper gripper{true};
  RunRecorder recorder;
  CycleFixture() {
    franka_to_state(s, 0.0, F_T_G, start);
    start.R_T_G = franka_to_isometry(s.O_T_EE_c);
  }
};

}  // namespace

TEST_CASE("franka cycle: first command is O_T_EE_c, time from the Durations, MotionFinished") {
  CycleFixture f;
  LineSource source(0.001, 0.004);  // 1 mm in 4 ms
  source.seen_t.reserve(16);
  REQUIRE(source.begin(f.start).ok);
  CommandChecker checker(f.start.R_T_G, f.start.q);
  std::vector<CycleRecord> records;
  records.reserve(2);
  CartesianPoseCycle cycle(source, f.gripper, f.recorder, checker, f.start, f.F_T_G, &records);

  // The commanded pose the robot reports differs from O_T_EE by far less than the tolerance:
  // the first command must be O_T_EE_c itself, bit for bit.
  f.s.O_T_EE_c[12] += 1e-9;
  const franka::CartesianPose first = cycle(f.s, franka::Duration(0));
  CHECK(first.O_T_EE == f.s.O_T_EE_c);
  CHECK_FALSE(first.motion_finished);
  CHECK_FALSE(cycle.start_moved());

  // 1 ms, 1 ms, then a lost packet (2 ms): t accumulates the Durations, not the calls.
  const std::array<unsigned, 3> periods{{1, 1, 2}};
  franka::CartesianPose last = first;
  for (const unsigned ms : periods) last = cycle(f.s, franka::Duration(ms));
  CHECK(cycle.time() == Approx(0.004).margin(1e-15));
  REQUIRE(source.seen_t.size() == 4);
  CHECK(source.seen_t[0] == 0.0);
  CHECK(source.seen_t[1] == Approx(0.001));
  CHECK(source.seen_t[3] == Approx(0.004));
  CHECK(f.recorder.summary().overruns == 1);
  CHECK(f.recorder.summary().cycles == 4);

  // The finished command is the source's pose with motion_finished set.
  CHECK(last.motion_finished);
  const Eigen::Matrix4d sent = Eigen::Map<const Eigen::Matrix4d>(last.O_T_EE.data());
  CHECK(sent.isApprox(cycle.last_command().sample.pose, 0.0));
  CHECK(sent(0, 3) - f.start.R_T_G.translation().x() == Approx(0.001));
  // The gripper got the release; the log kept 2 records and counted the other 2.
  CHECK(f.gripper.last() == GripperCommand::Release);
  CHECK_FALSE(f.gripper.holding());
  CHECK(records.size() == 2);
  CHECK(records.capacity() == 2);
  CHECK(cycle.unlogged() == 2);
  CHECK(records[1].t_s == Approx(0.001));
  CHECK(records[0].has_tau);
  CHECK(checker.cycles() == 4);
}

TEST_CASE("franka cycle: a robot that moved since the start was read ends the motion at once") {
  CycleFixture f;
  LineSource source(0.05, 1.0);
  source.seen_t.reserve(4);
  REQUIRE(source.begin(f.start).ok);
  CommandChecker checker(f.start.R_T_G, f.start.q);
  CartesianPoseCycle cycle(source, f.gripper, f.recorder, checker, f.start, f.F_T_G, nullptr);
  f.s.O_T_EE_c[13] += 1e-3;  // 1 mm away from where the plan starts
  const franka::CartesianPose out = cycle(f.s, franka::Duration(0));
  CHECK(cycle.start_moved());
  CHECK(out.motion_finished);
  CHECK(out.O_T_EE == f.s.O_T_EE_c);  // at rest where the robot is
}

TEST_CASE("franka cycle: a source whose first pose is not the start breaks the start rule") {
  CycleFixture f;
  LineSource source(0.0, 0.002, 1e-3);  // first pose 1 mm off
  source.seen_t.reserve(8);
  REQUIRE(source.begin(f.start).ok);
  CommandChecker checker(f.start.R_T_G, f.start.q);
  CartesianPoseCycle cycle(source, f.gripper, f.recorder, checker, f.start, f.F_T_G, nullptr);
  const franka::CartesianPose first = cycle(f.s, franka::Duration(0));
  CHECK(first.O_T_EE == f.s.O_T_EE_c);  // the robot still gets its own pose
  CHECK(checker.has(Rule::StartPose));
  CHECK(checker.violation_count() >= 1);
}

namespace {

/// Refuses to plan (begin() fails) and remembers the start it was given.
class RefusingSource final : public CommandSource {
 public:
  StartResult begin(const RobotState& start) override {
    ++begun;
    start_pose = start.R_T_G;
    start_q = start.q;
    return {false, "the target is out of reach"};
  }
  void next(const RobotState&, Command& out) noexcept override { out.finished = true; }
  int begun{0};
  Isometry3d start_pose{Isometry3d::Identity()};
  Joints start_q{Joints::Zero()};
};

struct IdleRobotPoses {
  Isometry3d measured = tcp_pose(libfranka_start_posture(), default_F_T_G());
  Isometry3d commanded = measured;
  IdleRobotPoses() { commanded.translation().y() += 2e-4; }  // O_T_EE_c ≠ O_T_EE on purpose
};

}  // namespace

TEST_CASE("franka backend on a stand-in robot: configured, then the start is O_T_EE_c") {
  const IdleRobotPoses poses;
  FakeRobot robot("127.0.0.5", poses.measured, poses.commanded, 0);
  FrankaOptions o = valid();
  o.host = "127.0.0.5";
  o.F_T_G.translation() << 0.0, 0.0, 0.2;
  o.enforce_realtime = false;
  FrankaBackend backend(o);
  RefusingSource source;
  const RunSummary s = backend.run(source, nullptr);
  INFO(s.message);
  CHECK(s.status == RunStatus::Unreachable);
  CHECK(s.message ==
        "franka: planning the motion for the robot at 127.0.0.5 refused the motion: the target "
        "is out of reach");
  // Connect, setCollisionBehavior, setEE, setK, setCartesianImpedance; no Move.
  CHECK(robot.commands() == std::vector<std::uint32_t>{0, 4, 9, 8, 6});
  // EE = G: NE_T_EE = F_T_NE⁻¹ · F_T_G with F_T_NE = identity.
  CHECK(robot.ne_t_ee().isApprox(o.F_T_G.matrix(), 1e-15));
  // The plan starts from the commanded pose, not the measured one, at the robot's joints.
  REQUIRE(source.begun == 1);
  CHECK(source.start_pose.isApprox(poses.commanded, 1e-15));
  CHECK(position_error(source.start_pose, poses.measured) == Approx(2e-4));
  CHECK(source.start_q.isApprox(libfranka_start_posture(), 0.0));
  CHECK(s.cycles == 0);
}

TEST_CASE(
    "franka backend on a stand-in robot: a reflex at the start is aborted, recovered only "
    "on request") {
  const IdleRobotPoses poses;
  const bool recovery = GENERATE(false, true);
  const char* address = recovery ? "127.0.0.6" : "127.0.0.7";
  FakeRobot robot(address, poses.measured, poses.commanded, 6);  // Move: kReflexAborted
  FrankaOptions o = valid();
  o.host = address;
  o.automatic_error_recovery = recovery;
  o.enforce_realtime = false;  // this machine's kernel is not PREEMPT_RT
  FrankaBackend backend(o);
  HoldSource source;
  CountingLog log;
  const auto t0 = std::chrono::steady_clock::now();
  const RunSummary s = backend.run(source, &log);
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  INFO(s.message);
  CHECK(s.status == RunStatus::Aborted);
  CHECK_THAT(s.message, Catch::Matchers::StartsWith("franka: running the motion on the robot at " +
                                                    std::string(address) + " failed: "));
  CHECK_THAT(s.message, Catch::Matchers::Contains("aborted by reflex"));
  CHECK(source.begun == 1);
  CHECK(elapsed < 5.0);
  // libfranka raised this thread to SCHED_FIFO (it can, as root); run() restored it.
  int policy = -1;
  sched_param param{};
  REQUIRE(pthread_getschedparam(pthread_self(), &policy, &param) == 0);
  CHECK(policy == SCHED_OTHER);
  const std::vector<std::uint32_t> commands = robot.commands();
  REQUIRE(commands.size() >= 6);
  CHECK(commands[5] == 1);  // the Move
  if (recovery) {
    CHECK_THAT(s.message, Catch::Matchers::EndsWith("; automatic error recovery done"));
    CHECK(commands.back() == 12);
  } else {
    CHECK_THAT(s.message, Catch::Matchers::EndsWith("(automatic error recovery not requested)"));
    CHECK(std::count(commands.begin(), commands.end(), 12u) == 0);
  }
}

TEST_CASE("franka backend on a stand-in robot: a refused Move is aborted without recovery") {
  const IdleRobotPoses poses;
  FakeRobot robot("127.0.0.8", poses.measured, poses.commanded, 3);  // kCommandNotPossible…
  FrankaOptions o = valid();
  o.host = "127.0.0.8";
  o.automatic_error_recovery = true;  // only for reflexes, not for a refusal
  o.enforce_realtime = false;
  FrankaBackend backend(o);
  HoldSource source;
  const RunSummary s = backend.run(source, nullptr);
  INFO(s.message);
  CHECK(s.status == RunStatus::Aborted);
  CHECK_THAT(s.message, Catch::Matchers::StartsWith(
                            "franka: running the motion on the robot at 127.0.0.8 failed: "
                            "libfranka: Move command rejected: command not possible in the "
                            "current mode"));
  const std::vector<std::uint32_t> commands = robot.commands();
  CHECK(commands == std::vector<std::uint32_t>{0, 4, 9, 8, 6, 1});
  CHECK(s.cycles == 0);
}

TEST_CASE("franka backend on a stand-in robot: a whole motion, from O_T_EE_c to MotionFinished") {
  const IdleRobotPoses poses;
  FakeRobot robot("127.0.0.9", poses.measured, poses.commanded, 0);
  FrankaOptions o = valid();
  o.host = "127.0.0.9";
  o.enforce_realtime = false;
  o.log_capacity_cycles = 100;
  RecordingGripper gripper(true);
  FrankaBackend backend(o, &gripper);
  HoldSource source;  // holds the start for 10 ms, then finished
  CountingLog log;
  const RunSummary s = backend.run(source, &log);
  INFO(s.message);
  CHECK(s.status == RunStatus::Reached);
  CHECK(s.message.empty());
  // One callback per 1 ms state: t = 0, 1, …, 10 ms; the eleventh command is the finished one.
  CHECK(s.cycles == 11);
  CHECK(source.calls == 11);
  CHECK(s.duration_s == Approx(0.010));
  CHECK(s.overruns == 0);
  CHECK(log.records == 11);
  CHECK(s.limit_violations == 0);
  CHECK(s.final_position_error_m < 1e-9);
  // What reached the robot: first O_T_EE_c exactly as it reported it, the last one finished.
  const std::vector<bool> sent = robot.motion_commands();
  REQUIRE(sent.size() >= 11);
  CHECK(std::count(sent.begin(), sent.end(), true) >= 1);
  CHECK(sent.back());
  CHECK_FALSE(sent.front());
  const std::array<double, 16> first = robot.first_command();
  const Eigen::Matrix4d first_pose = Eigen::Map<const Eigen::Matrix4d>(first.data());
  CHECK(first_pose.isApprox(poses.commanded.matrix(), 1e-12));
  const std::vector<std::uint32_t> commands = robot.commands();
  CHECK(commands == std::vector<std::uint32_t>{0, 4, 9, 8, 6, 1});
}

namespace {

/// Jumps 1 cm along x after 2 ms and stays there until 20 ms: far above the Panda's
/// acceleration and jerk limits in one cycle (a broken stream).
class JumpSource final : public CommandSource {
 public:
  StartResult begin(const RobotState& start) override {
    start_ = start.R_T_G;
    return {};
  }
  void next(const RobotState& state, Command& out) noexcept override {
    Isometry3d T = start_;
    if (state.t_s > 0.0015) T.translation().x() += 0.01;
    out.sample.pose = T.matrix();
    out.finished = state.t_s >= 0.02;
  }

 private:
  Isometry3d start_{Isometry3d::Identity()};
};

}  // namespace

TEST_CASE("franka backend on a stand-in robot: a stream that breaks the rules is rejected") {
  const IdleRobotPoses poses;
  FakeRobot robot("127.0.0.10", poses.measured, poses.commanded, 0);
  FrankaOptions o = valid();
  o.host = "127.0.0.10";
  o.enforce_realtime = false;
  FrankaBackend backend(o);
  JumpSource source;
  const RunSummary s = backend.run(source, nullptr);
  INFO(s.message);
  CHECK(s.status == RunStatus::Rejected);
  CHECK(s.limit_violations > 0);
  CHECK(s.max_commanded.v == Approx(10.0));  // 1 cm in 1 ms
  CHECK_THAT(s.message,
             Catch::Matchers::StartsWith("franka: the command stream broke the robot's rules "
                                         "(libfranka's rate limiter was on): "));
  CHECK_THAT(s.message, Catch::Matchers::Contains("cycle 2: velocity 10 > 1.7 (m/s)"));
  CHECK(s.cycles == 21);
}
