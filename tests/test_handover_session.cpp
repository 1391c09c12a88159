// SPDX-License-Identifier: BSD-3-Clause
// The online handover session (include/ergohand/online/, docs/online.md §1–§3), driven with
// synthetic inputs: every state transition, every fault, the parameters' checks, the
// plausibility check, the lock-free hand-off and the solver thread's work on the paper's
// problem.
#include <ergohand/online/handover_session.hpp>
#include <ergohand/online/latest_value.hpp>
#include <ergohand/online/sample_check.hpp>
#include <ergohand/online/session_types.hpp>
#include <ergohand/online/target_solver.hpp>
#include "helpers/session_updates.hpp"
#include "paper_scenario.hpp"

#include <catch2/catch.hpp>

#include <array>
#include <atomic>
#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <thread>
#include <vector>

using namespace ergohand;
using Catch::Matchers::Contains;

namespace {

#ifdef ERGOHAND_SANITIZED
constexpr int kHandOffRounds = 20000;
constexpr double kTripSpacingS = 0.87;  // a replan costs ~5 ms at -O0 under ASan
#else
constexpr int kHandOffRounds = 200000;
constexpr double kTripSpacingS = 0.13;
#endif

/// Runs `loop` until `done` holds or `max_s` of session time passed, publishing a valid update
/// every `period` cycles (from `source`, called with the time) unless `stream` says no.
struct Stream {
  Stream(test::SessionLoop& l, HandoverSession& s) : loop(l), session(s) {}
  test::SessionLoop& loop;
  HandoverSession& session;
  std::uint64_t seq = 0;
  int period = 10;
  std::function<bool(double)> stream = [](double) { return true; };
  std::function<TargetUpdate(std::uint64_t, double)> source;
  void run_until(const std::function<bool()>& done, double max_s) {
    const double end = loop.t + max_s;
    int k = 0;
    while (!done() && loop.t < end) {
      if (k++ % period == 0 && stream(loop.t)) session.publish(source(++seq, loop.t));
      loop.cycle();
    }
  }
};

Vector3d position_of(const SessionOutput& o) { return o.command.position; }

}  // namespace

TEST_CASE("validate(SessionParameters) names the field and the reason", "[online]") {
  CHECK(validate(SessionParameters{}).ok());
  struct Case {
    std::function<void(SessionParameters&)> edit;
    const char* field;
    const char* reason;
  };
  const std::vector<Case> cases = {
      {[](SessionParameters& p) { p.hysteresis_position_m = -0.01; },
       "session.hysteresis_position_m", "-0.01 is outside [0, 0.1]"},
      {[](SessionParameters& p) { p.hysteresis_angle_rad = NAN; }, "session.hysteresis_angle_rad",
       "must be finite, got nan"},
      {[](SessionParameters& p) { p.watchdog_s = 0.001; }, "session.watchdog_s",
       "0.001 is outside [0.005, 1]"},
      {[](SessionParameters& p) { p.abort_s = 0.0; }, "session.abort_s", "0 is outside (0, 60]"},
      {[](SessionParameters& p) { p.abort_s = 0.05; }, "session.abort_s",
       "0.05 s must exceed session.watchdog_s (0.1 s)"},
      {[](SessionParameters& p) { p.grasp_radius_m = 0.0; }, "session.grasp_radius_m",
       "0 is outside (0, 0.3]"},
      {[](SessionParameters& p) { p.grasp_dwell_s = 11.0; }, "session.grasp_dwell_s",
       "11 is outside [0, 10]"},
      {[](SessionParameters& p) { p.grasp_force_n = INFINITY; }, "session.grasp_force_n",
       "must be finite, got inf"},
      {[](SessionParameters& p) { p.release_s = -1.0; }, "session.release_s",
       "-1 is outside [0, 10]"},
      {[](SessionParameters& p) { p.arrival_tolerance_m = 0.0; }, "session.arrival_tolerance_m",
       "0 is outside (0, 0.05]"},
      {[](SessionParameters& p) { p.arrival_timeout_s = NAN; }, "session.arrival_timeout_s",
       "must be finite, got nan"},
      {[](SessionParameters& p) { p.max_joint_speed_rad_s = 0.0; }, "session.max_joint_speed_rad_s",
       "0 is outside (0, 100]"},
      {[](SessionParameters& p) { p.rom_margin_rad = 4.0; }, "session.rom_margin_rad",
       "4 is outside [0, 3.14159]"},
      {[](SessionParameters& p) { p.limits.jerk = 0.0; }, "session.limits.jerk",
       "must be a finite positive number"},
  };
  for (const Case& c : cases) {
    SessionParameters p;
    c.edit(p);
    const Validation v = validate(p);
    INFO(c.field);
    CHECK(v.field == c.field);
    CHECK_THAT(v.reason, Contains(c.reason));
    CHECK_THROWS_WITH(HandoverSession(p, Isometry3d::Identity()), Contains(c.field));
  }
  Isometry3d bad = Isometry3d::Identity();
  bad.linear() *= 2.0;
  CHECK_THROWS_WITH(HandoverSession(SessionParameters{}, bad), Contains("scene.obj_T_G.rotation"));
}

TEST_CASE("every enum has a name", "[online]") {
  CHECK(std::string(to_string(SessionState::Present)) == "present");
  CHECK(std::string(to_string(SessionState::Aborted)) == "aborted");
  CHECK(std::string(to_string(HoldReason::RejectedSamples)) == "rejected_samples");
  CHECK(std::string(to_string(SampleVerdict::OutsideRom)) == "outside_rom");
  CHECK(std::string(to_string(TargetVerdict::Unreachable)) == "unreachable");
  CHECK(std::string(to_string(GripperAction::Open)) == "open");
}

TEST_CASE("LatestValue: the newest value wins, never a torn one", "[online]") {
  LatestValue<int> v;
  int out = -1;
  CHECK_FALSE(v.take(out));
  v.publish(1);
  v.publish(2);
  REQUIRE(v.take(out));
  CHECK(out == 2);
  CHECK_FALSE(v.take(out));
  CHECK(out == 2);

  // Two threads: every value the reader takes is whole (all entries equal) and newer.
  struct Block {
    std::array<long, 32> x{};
  };
  LatestValue<Block> shared;
  std::atomic<bool> stop{false};
  std::thread writer([&] {
    Block b;
    for (long i = 1; i <= kHandOffRounds; ++i) {
      b.x.fill(i);
      shared.publish(b);
    }
    stop = true;
  });
  long last = 0, taken = 0, torn = 0, older = 0;
  Block b;
  for (;;) {
    const bool finished = stop;  // read before take(): then the last value is seen
    if (!shared.take(b)) {
      if (finished) break;
      continue;
    }
    ++taken;
    for (long e : b.x) torn += e != b.x[0];
    older += b.x[0] <= last;
    last = b.x[0];
  }
  writer.join();
  CHECK(torn == 0);
  CHECK(older == 0);
  CHECK(taken > 0);
  CHECK(last == kHandOffRounds);
}

TEST_CASE("SampleChecker measures joint speed between capture times when it has them", "[online]") {
  const RangeOfMotiond rom = rom_nasa_std_3000<double>();
  SessionParameters p;  // 15 rad/s
  // Two samples captured 4 ms apart (0.03 rad: 7.5 rad/s) that arrive 10 µs apart, as when
  // the receiving thread was delayed and found both waiting.
  PostureSample a;
  a.q = 0.5 * (rom.lower + rom.upper);
  a.arrival_s = 1.0;
  a.capture_s = 20.000;
  PostureSample b = a;
  b.arrival_s = 1.00001;
  b.capture_s = 20.004;
  b.q(4) += 0.03;
  SampleChecker with_capture(rom, p);
  CHECK(with_capture.check(a) == SampleVerdict::Accepted);
  CHECK(with_capture.check(b) == SampleVerdict::Accepted);
  // Without capture times (or with a capture time that does not advance) the arrivals count:
  // 3000 rad/s.
  SampleChecker by_arrival(rom, p);
  PostureSample a2 = a, b2 = b;
  a2.capture_s = b2.capture_s = std::numeric_limits<double>::quiet_NaN();
  CHECK(by_arrival.check(a2) == SampleVerdict::Accepted);
  CHECK(by_arrival.check(b2) == SampleVerdict::JointSpeed);
  SampleChecker stalled(rom, p);
  b2 = b;
  b2.capture_s = a.capture_s;
  CHECK(stalled.check(a) == SampleVerdict::Accepted);
  CHECK(stalled.check(b2) == SampleVerdict::JointSpeed);
}

TEST_CASE("SampleChecker refuses NaN, old, too fast and far-out samples", "[online]") {
  const RangeOfMotiond rom = rom_nasa_std_3000<double>();
  SessionParameters p;
  SampleChecker c(rom, p);
  PostureSample s;
  s.q = 0.5 * (rom.lower + rom.upper);
  s.arrival_s = 1.0;
  int joint = 7;
  CHECK(c.check(s, joint) == SampleVerdict::Accepted);
  CHECK(joint == -1);
  PostureSample n = s;
  n.arrival_s = 1.01;
  n.q(3) = NAN;
  CHECK(c.check(n) == SampleVerdict::NotFinite);
  n = s;
  CHECK(c.check(n) == SampleVerdict::NotNewer);  // same time stamp
  n.arrival_s = NAN;
  CHECK(c.check(n) == SampleVerdict::NotFinite);
  // 15 rad/s over 10 ms: 0.15 rad passes, 0.16 does not (joint 6 named).
  n = s;
  n.arrival_s = 1.01;
  n.q(5) += 0.16;
  CHECK(c.check(n, joint) == SampleVerdict::JointSpeed);
  CHECK(joint == 5);
  n.q(5) = s.q(5) + 0.14;
  CHECK(c.check(n) == SampleVerdict::Accepted);
  // The same jump is accepted again once enough time passed since the last accepted sample.
  PostureSample far = n;
  far.arrival_s = 1.02;
  far.q(2) += 1.0;
  CHECK(c.check(far) == SampleVerdict::JointSpeed);
  far.arrival_s = 1.01 + 1.0 / 15.0 + 1e-3;
  CHECK(c.check(far) == SampleVerdict::Accepted);
  // 20° beyond the range of motion is still plausible, 21° is not.
  PostureSample out = far;
  out.arrival_s = 5.0;
  out.q(1) = rom.upper(1) + deg_to_rad(19.5);
  CHECK(c.check(out) == SampleVerdict::Accepted);
  out.arrival_s = 10.0;
  out.q(1) = rom.upper(1) + deg_to_rad(21.0);
  CHECK(c.check(out, joint) == SampleVerdict::OutsideRom);
  CHECK(joint == 1);
}

TEST_CASE("LatencyHistogram: quantiles to its bin width", "[online]") {
  LatencyHistogram h;
  CHECK(std::isnan(h.quantile(0.5)));
  for (int i = 1; i <= 100; ++i) h.add(i * 10e-6);  // 10 µs … 1 ms
  CHECK(h.count() == 100);
  CHECK(h.max_s() == Approx(1e-3));
  CHECK(h.quantile(0.5) == Approx(500e-6).margin(LatencyHistogram::kBinS));
  CHECK(h.quantile(0.99) == Approx(990e-6).margin(LatencyHistogram::kBinS));
  h.add(0.5);  // beyond the last bin: reported exactly as the maximum
  CHECK(h.quantile(1.0) == 0.5);
  h.add(NAN);
  CHECK(h.count() == 102);
}

TEST_CASE("stopping_distance: the closed forms of docs/online.md Eq. 2", "[online]") {
  const double A = 1.0, J = 5.0;
  // Above A²/J = 0.2 m/s the deceleration saturates: v (v/A + A/J) / 2.
  CHECK(stopping_distance(0.25, 0.0, A, J) == Approx(0.25 * (0.25 / A + A / J) / 2));
  // Below: v √(v/J).
  CHECK(stopping_distance(0.1, 0.0, A, J) == Approx(0.1 * std::sqrt(0.1 / J)));
  CHECK(stopping_distance(0.0, 0.0, A, J) == 0.0);
  // Accelerating along the motion lengthens the stop; decelerating shortens it.
  CHECK(stopping_distance(0.1, 0.5, A, J) > stopping_distance(0.1, 0.0, A, J));
  CHECK(stopping_distance(0.1, -0.5, A, J) < stopping_distance(0.1, 0.0, A, J));
}

TEST_CASE("a session from idle to done: approach, present, grasp by dwell, release, retreat",
          "[online]") {
  SessionParameters p;
  HandoverSession session(p, Isometry3d::Identity());
  test::SessionLoop loop(session);
  const HandoverTargetd target = test::session_target(Vector3d(0.6, 0.1, 0.3), 0.3);
  const Vector3d far(0.0, 0.0, 2.0);
  bool hand_at_object = false;
  Stream stream{loop, session};
  stream.source = [&](std::uint64_t seq, double t) {
    return test::valid_update(seq, t, target,
                              hand_at_object ? Vector3d(target.grasp.translation()) : far);
  };
  // Without updates: idle at home, holding.
  for (int k = 0; k < 50; ++k) loop.cycle();
  CHECK(loop.out.state == SessionState::Idle);
  CHECK(loop.out.command.pose.isApprox(test::session_home().matrix(), 1e-12));
  CHECK(loop.out.gripper == GripperAction::Hold);
  CHECK_FALSE(loop.out.has_target);

  std::vector<SessionState> seen{SessionState::Idle};
  const auto record = [&] {
    if (loop.out.state != seen.back()) seen.push_back(loop.out.state);
    return false;
  };
  stream.run_until(
      [&] {
        record();
        return loop.out.state == SessionState::Present;
      },
      20.0);
  REQUIRE(loop.out.state == SessionState::Present);
  CHECK(loop.out.has_target);
  CHECK((position_of(loop.out) - target.grasp.translation()).norm() < 1e-9);
  CHECK(loop.out.command.velocity.norm() < 1e-9);
  CHECK(loop.out.q_m(0) == 0.1);
  CHECK(loop.out.q_star(0) == 0.2);
  CHECK(loop.out.psi == 0.1);
  CHECK(loop.out.psi_measured == 0.5);
  // The hand is away: no release, however long.
  stream.run_until([&] { return loop.out.state != SessionState::Present; }, 2.0);
  CHECK(loop.out.state == SessionState::Present);
  CHECK(loop.out.grasp_distance_m > p.grasp_radius_m);
  // The hand at the object: release after the dwell time.
  hand_at_object = true;
  const double t_hand = loop.t;
  stream.run_until(
      [&] {
        record();
        return loop.out.state == SessionState::Release;
      },
      2.0);
  REQUIRE(loop.out.state == SessionState::Release);
  CHECK(loop.t - t_hand == Approx(p.grasp_dwell_s).margin(0.012));  // + one update period
  CHECK(loop.out.gripper == GripperAction::Open);
  std::array<Vector3d, 3> last3{};  // the last three commanded positions
  stream.run_until(
      [&] {
        record();
        last3 = {last3[1], last3[2], position_of(loop.out)};
        return loop.out.state == SessionState::Done;
      },
      10.0);
  REQUIRE(loop.out.state == SessionState::Done);
  // Done after the command stood still: its first and second differences are zero.
  CHECK(last3[0] == last3[2]);
  CHECK(last3[1] == last3[2]);
  CHECK(session.finished(loop.t - test::SessionLoop::kDt));
  CHECK((position_of(loop.out) - target.retreat.translation()).norm() < 1e-9);
  CHECK(loop.out.gripper == GripperAction::Open);
  const std::vector<SessionState> expected{SessionState::Idle,    SessionState::Approach,
                                           SessionState::Present, SessionState::Release,
                                           SessionState::Retreat, SessionState::Done};
  CHECK(seen == expected);
  CHECK(loop.out.counters.targets_accepted == 1);
  CHECK(loop.out.counters.stream_gaps == 0);
  CHECK(session.latency().count() == loop.out.counters.updates);
  CHECK(session.latency().max_s() < 1.5e-3);  // published at t, consumed at t
}

TEST_CASE("present begins when the measured robot is at the grasp pose, or after a timeout",
          "[online]") {
  SessionParameters p;
  HandoverSession session(p, Isometry3d::Identity());
  const HandoverTargetd target = test::session_target(Vector3d(0.6, 0.1, 0.3), 0.3);
  // The robot follows the command with a first-order lag of 0.2 s, plus a constant offset.
  struct Run {
    double t_command_arrived = NAN, error_then = NAN, t_present = NAN, error_at_present = NAN;
    std::uint32_t events_at_present = 0;
  };
  const auto run = [&](const Vector3d& offset) {
    Run r;
    SessionInput in;
    SessionOutput out;
    in.R_T_G = test::session_home();
    Vector3d robot = in.R_T_G.translation();
    std::uint64_t seq = 0;
    for (int k = 0; k < 20000 && std::isnan(r.t_present); ++k) {
      in.t_s = 1e-3 * k;
      if (k % 10 == 0)
        session.publish(test::valid_update(++seq, in.t_s, target, Vector3d(0, 0, 2)));
      session.step(in, out);
      const double error = (in.R_T_G.translation() - target.grasp.translation()).norm();
      const bool command_there =
          (out.command.position - target.grasp.translation()).norm() < 1e-9 &&
          out.command.velocity.norm() < 1e-12;
      if (command_there && std::isnan(r.t_command_arrived)) {
        r.t_command_arrived = in.t_s;
        r.error_then = error;
      }
      if (out.state == SessionState::Present) {
        r.t_present = in.t_s;
        r.events_at_present = out.events;
        r.error_at_present = error;  // what the session saw in this cycle
      }
      robot += (1e-3 / 0.2) * (out.command.position - robot);
      in.R_T_G.matrix() = out.command.pose;
      in.R_T_G.translation() = robot + offset;
    }
    return r;
  };
  SECTION("a lagging robot: present once it is within arrival_tolerance_m") {
    const Run r = run(Vector3d::Zero());
    REQUIRE(std::isfinite(r.t_present));
    REQUIRE(r.error_then > 2 * p.arrival_tolerance_m);  // the command arrived first
    CHECK(r.t_present > r.t_command_arrived);
    CHECK(r.t_present < r.t_command_arrived + p.arrival_timeout_s);
    CHECK(r.error_at_present <= p.arrival_tolerance_m);
    CHECK((r.events_at_present & kEventArrivalTimeout) == 0);
    CHECK(session.counters().arrival_timeouts == 0);
  }
  SECTION("a robot that stays 2 mm off: present arrival_timeout_s after the command arrived") {
    const Run r = run(Vector3d(0.0, 0.002, 0.0));
    REQUIRE(std::isfinite(r.t_present));
    CHECK(r.t_present - r.t_command_arrived == Approx(p.arrival_timeout_s).margin(2e-3));
    CHECK((r.events_at_present & kEventArrivalTimeout) != 0);
    CHECK(session.counters().arrival_timeouts == 1);
    CHECK(r.error_at_present == Approx(0.002).margin(1e-5));
  }
}

TEST_CASE("grasp by force: an external force above the threshold releases at once", "[online]") {
  SessionParameters p;
  HandoverSession session(p, Isometry3d::Identity());
  test::SessionLoop loop(session);
  const HandoverTargetd target = test::session_target(Vector3d(0.55, 0.0, 0.35));
  Stream stream{loop, session};
  stream.source = [&](std::uint64_t seq, double t) {
    return test::valid_update(seq, t, target, Vector3d(0, 0, 2));
  };
  stream.run_until([&] { return loop.out.state == SessionState::Present; }, 20.0);
  REQUIRE(loop.out.state == SessionState::Present);
  loop.in.external_force_n = NAN;  // unknown: no release
  for (int k = 0; k < 100; ++k) loop.cycle();
  CHECK(loop.out.state == SessionState::Present);
  loop.in.external_force_n = 4.9;
  for (int k = 0; k < 100; ++k) loop.cycle();
  CHECK(loop.out.state == SessionState::Present);
  loop.in.external_force_n = 5.1;
  loop.cycle();
  CHECK(loop.out.state == SessionState::Release);
  CHECK((loop.out.events & kEventGraspDetected) != 0u);
}

TEST_CASE("hysteresis: a target replaces the current one beyond 1 cm or 3 degrees", "[online]") {
  SessionParameters p;
  HandoverSession session(p, Isometry3d::Identity());
  test::SessionLoop loop(session);
  HandoverTargetd current = test::session_target(Vector3d(0.6, 0.0, 0.3));
  Stream stream{loop, session};
  stream.source = [&](std::uint64_t seq, double t) {
    return test::valid_update(seq, t, current, Vector3d(0, 0, 2));
  };
  stream.run_until([&] { return loop.out.state == SessionState::Present; }, 20.0);
  REQUIRE(loop.out.counters.targets_accepted == 1);
  const Isometry3d first = loop.out.target.grasp;
  const auto after = [&](const HandoverTargetd& t) {
    current = t;
    stream.run_until([] { return false; }, 0.05);
    return loop.out.counters.targets_accepted;
  };
  CHECK(after(test::session_target(Vector3d(0.6, 0.009, 0.3))) == 1);
  CHECK(loop.out.target.grasp.isApprox(first));
  CHECK(after(test::session_target(Vector3d(0.6, 0.0, 0.3), deg_to_rad(2.9))) == 1);
  CHECK(loop.out.counters.targets_within_hysteresis > 0);
  CHECK(after(test::session_target(Vector3d(0.6, 0.0, 0.3), deg_to_rad(3.1))) == 2);
  CHECK(after(test::session_target(Vector3d(0.6, 0.0, 0.3115))) == 3);
  CHECK(loop.out.state == SessionState::Approach);  // moving to the new grasp pose
  stream.run_until([&] { return loop.out.state == SessionState::Present; }, 5.0);
  CHECK((position_of(loop.out) - Vector3d(0.6, 0.0, 0.3115)).norm() < 1e-9);
}

TEST_CASE("replans are continuous in pose, twist and acceleration", "[online]") {
  SessionParameters p;
  HandoverSession session(p, Isometry3d::Identity());
  test::SessionLoop loop(session);
  // A user who keeps moving: the target circles (radius 8 cm, period 3 s, turning 20°).
  Stream stream{loop, session};
  stream.period = 4;  // 250 Hz
  stream.source = [&](std::uint64_t seq, double t) {
    const double w = 2 * kPi<double> / 3.0;
    const HandoverTargetd tg =
        test::session_target(Vector3d(0.6, 0.08 * std::cos(w * t), 0.3 + 0.08 * std::sin(w * t)),
                             deg_to_rad(20.0) * std::sin(w * t));
    return test::valid_update(seq, t, tg, Vector3d(0, 0, 2));
  };
  const CartesianLimitsd& l = p.limits;
  const double dt = test::SessionLoop::kDt;
  loop.cycle();
  TrajectorySample<double> last = loop.out.command;
  bool have_last = true;
  int replans_checked = 0;
  double worst_a = 0, worst_v = 0, worst_p = 0;
  stream.run_until(
      [&] {
        const TrajectorySample<double>& c = loop.out.command;
        if (have_last) {
          // Across any cycle, and so across every replan, the command moves no more than the
          // limits allow within one cycle: no jump in pose, twist or acceleration.
          worst_p = std::max(worst_p, (c.position - last.position).norm() / (l.velocity * dt));
          worst_v = std::max(worst_v, (c.velocity - last.velocity).norm() / (l.acceleration * dt));
          worst_a = std::max(worst_a, (c.acceleration - last.acceleration).norm() / (l.jerk * dt));
          CHECK(c.orientation.angularDistance(last.orientation) <= l.angular_velocity * dt * 1.001);
          CHECK((c.angular_velocity - last.angular_velocity).norm() <=
                l.angular_acceleration * dt * 1.001);
          CHECK((c.angular_acceleration - last.angular_acceleration).norm() <=
                l.angular_jerk * dt * 1.001);
          CHECK(c.velocity.norm() <= l.velocity * 1.001);
          CHECK(c.acceleration.norm() <= l.acceleration * 1.001);
          replans_checked += (loop.out.events & kEventReplanned) != 0u;
        }
        last = c;
        have_last = true;
        return false;
      },
      6.0);
  CHECK(worst_p <= 1.001);
  CHECK(worst_v <= 1.001);
  CHECK(worst_a <= 1.001);
  CHECK(replans_checked > 20);
  CHECK(loop.out.counters.replan_failures == 0);
}

TEST_CASE("watchdog: a 150 ms gap mid-approach brakes within the bound, holds, resumes",
          "[online]") {
  SessionParameters p;
  HandoverSession session(p, Isometry3d::Identity());
  test::SessionLoop loop(session);
  const HandoverTargetd target = test::session_target(Vector3d(0.75, 0.15, 0.25));
  double gap_from = 1e9;
  Stream stream{loop, session};
  stream.period = 17;  // 60 Hz
  stream.stream = [&](double t) { return !(t >= gap_from && t < gap_from + 0.15); };
  stream.source = [&](std::uint64_t seq, double t) {
    return test::valid_update(seq, t, target, Vector3d(0, 0, 2));
  };
  // Into the approach, moving at speed.
  stream.run_until([&] { return loop.out.command.velocity.norm() > 0.2; }, 10.0);
  REQUIRE(loop.out.state == SessionState::Approach);
  gap_from = loop.t;
  double t_trip = 0;
  CartesianStated at_trip;
  PoseTrajectoryd stop;
  stream.run_until(
      [&] {
        if ((loop.out.events & kEventWatchdogTripped) == 0u) return false;
        t_trip = loop.t - test::SessionLoop::kDt;
        at_trip = session.trajectory().state(0.0);
        stop = session.trajectory();
        return true;
      },
      1.0);
  REQUIRE(t_trip > 0);
  // The last sample came at most one period before the gap: the trip follows within 100 ms.
  CHECK(t_trip - gap_from <= p.watchdog_s + 0.001);
  CHECK(loop.out.hold == HoldReason::NoSample);
  CHECK(loop.out.state == SessionState::Approach);
  CHECK(loop.out.counters.stream_gaps == 1);
  const StoppingBound bound = stopping_bound(at_trip, p.limits);
  double travelled = 0;
  stream.run_until(
      [&] {
        travelled = std::max(travelled, (position_of(loop.out) - at_trip.position).norm());
        return loop.out.hold == HoldReason::None;
      },
      1.0);
  CHECK(travelled <= bound.position_m);
  // The stop is the time-optimal one along the motion, not a shorter (harder) one.
  const double v = at_trip.velocity.norm();
  const double exact = stopping_distance(v, at_trip.acceleration.dot(at_trip.velocity) / v,
                                         p.limits.acceleration, p.limits.jerk);
  INFO("v " << v << " a " << at_trip.acceleration.transpose() << " exact " << exact << " bound "
            << bound.position_m);
  CHECK(travelled < exact);  // cut short by the resume
  // The whole stop, had the stream not come back: the time-optimal one along the motion.
  double stop_travel = 0;
  for (double tau = 0; tau <= stop.duration() + 1e-3; tau += 1e-3)
    stop_travel = std::max(stop_travel, (stop.sample(tau).position - at_trip.position).norm());
  CHECK(stop_travel <= bound.position_m);
  CHECK(stop_travel == Approx(exact).epsilon(1e-3));
  CHECK(stop.sample(stop.duration()).velocity.norm() == 0.0);
  // Resumed: on to the target.
  CHECK((loop.out.events & kEventWatchdogCleared) != 0u);
  stream.run_until([&] { return loop.out.state == SessionState::Present; }, 10.0);
  CHECK(loop.out.state == SessionState::Present);
  CHECK(loop.out.counters.stream_gaps == 1);
  CHECK(loop.out.counters.max_gap_s >= 0.15);
  CHECK(loop.out.counters.max_gap_s < 0.2);
}

TEST_CASE("watchdog: stops while following a moving target stay within the bound", "[online]") {
  // The target circles, so the commanded velocity and acceleration point in different
  // directions at the trip: the stop must still stay within stopping_bound().
  SessionParameters p;
  double worst_travel = 0, worst_turn = 0;  // over the one-axis stop
  for (double trip_at = 0.9; trip_at < 3.5; trip_at += kTripSpacingS) {
    HandoverSession session(p, Isometry3d::Identity());
    test::SessionLoop loop(session);
    Stream stream{loop, session};
    stream.period = 4;
    stream.stream = [&](double t) { return t < trip_at; };
    stream.source = [&](std::uint64_t seq, double t) {
      const double w = 2 * kPi<double> / 2.0;
      const HandoverTargetd tg =
          test::session_target(Vector3d(0.6, 0.1 * std::cos(w * t), 0.3 + 0.1 * std::sin(w * t)),
                               deg_to_rad(25.0) * std::sin(w * t));
      return test::valid_update(seq, t, tg, Vector3d(0, 0, 2));
    };
    CartesianStated at_trip;
    stream.run_until(
        [&] {
          if ((loop.out.events & kEventWatchdogTripped) == 0u) return false;
          at_trip = session.trajectory().state(0.0);
          return true;
        },
        5.0);
    REQUIRE(loop.out.hold == HoldReason::NoSample);
    const PoseTrajectoryd stop = session.trajectory();
    const StoppingBound bound = stopping_bound(at_trip, p.limits);
    double travel = 0, turn = 0;
    for (double tau = 0; tau <= stop.duration() + 1e-3; tau += 1e-3) {
      const TrajectorySample<double> x = stop.sample(tau);
      travel = std::max(travel, (x.position - at_trip.position).norm());
      turn = std::max(turn, x.orientation.angularDistance(at_trip.orientation));
    }
    INFO("trip at " << trip_at << " s: v " << at_trip.velocity.transpose() << ", a "
                    << at_trip.acceleration.transpose());
    CHECK(travel <= bound.position_m);
    CHECK(turn <= bound.angle_rad);
    worst_travel =
        std::max(worst_travel, travel / (bound.position_m / StoppingBound::kStopAllowance));
    worst_turn = std::max(worst_turn, turn / (bound.angle_rad / StoppingBound::kStopAllowance));
    CHECK(stop.sample(stop.duration()).velocity.norm() == 0.0);
  }
  // The stops were real ones (not cut short): the one-axis distance is nearly reached.
  CHECK(worst_travel > 0.5);
  CHECK(worst_turn > 0.5);
}

TEST_CASE("watchdog: at rest after a stop, then aborted after abort_s", "[online]") {
  SessionParameters p;
  HandoverSession session(p, Isometry3d::Identity());
  test::SessionLoop loop(session);
  const HandoverTargetd target = test::session_target(Vector3d(0.75, -0.1, 0.3));
  bool streaming = true;
  Stream stream{loop, session};
  stream.stream = [&](double) { return streaming; };
  stream.source = [&](std::uint64_t seq, double t) {
    return test::valid_update(seq, t, target, Vector3d(0, 0, 2));
  };
  stream.run_until([&] { return loop.out.command.velocity.norm() > 0.1; }, 10.0);
  streaming = false;
  const double t_stop = loop.t;
  stream.run_until([&] { return loop.out.state == SessionState::Aborted; }, 5.0);
  REQUIRE(loop.out.state == SessionState::Aborted);
  CHECK(loop.t - t_stop == Approx(p.abort_s).margin(0.02));
  CHECK(loop.out.hold == HoldReason::StreamTimeout);
  CHECK(loop.out.command.velocity.norm() < 1e-12);
  CHECK(loop.out.command.acceleration.norm() < 1e-12);
  CHECK(loop.out.gripper == GripperAction::Hold);
  // Samples that come back do not revive an aborted session.
  streaming = true;
  stream.run_until([] { return false; }, 0.5);
  CHECK(loop.out.state == SessionState::Aborted);
  CHECK(loop.out.counters.stream_gaps == 1);
}

TEST_CASE("watchdog: samples that keep arriving but are all implausible trip it too", "[online]") {
  SessionParameters p;
  HandoverSession session(p, Isometry3d::Identity());
  test::SessionLoop loop(session);
  const HandoverTargetd target = test::session_target(Vector3d(0.7, 0.0, 0.3));
  bool garbage = false;
  Stream stream{loop, session};
  stream.source = [&](std::uint64_t seq, double t) {
    return garbage ? test::rejected_update(seq, t)
                   : test::valid_update(seq, t, target, Vector3d(0, 0, 2));
  };
  stream.run_until([&] { return loop.out.state == SessionState::Approach; }, 5.0);
  garbage = true;
  stream.run_until([&] { return loop.out.hold != HoldReason::None; }, 1.0);
  CHECK(loop.out.hold == HoldReason::RejectedSamples);
  CHECK((loop.out.events & kEventWatchdogTripped) != 0u);
  CHECK(loop.out.counters.solver.rejected == 1);  // the newest update's cumulative count
  garbage = false;
  stream.run_until([&] { return loop.out.state == SessionState::Present; }, 10.0);
  CHECK(loop.out.state == SessionState::Present);
}

TEST_CASE("no valid target: idle at home, each such sample counted", "[online]") {
  SessionParameters p;
  HandoverSession session(p, Isometry3d::Identity());
  test::SessionLoop loop(session);
  Stream stream{loop, session};
  stream.source = [&](std::uint64_t seq, double t) {
    return test::infeasible_update(seq, t, Vector3d(0, 0, 2));
  };
  stream.run_until([] { return false; }, 3.0);  // longer than abort_s: still fine, samples come
  CHECK(loop.out.state == SessionState::Idle);
  CHECK(loop.out.command.pose.isApprox(test::session_home().matrix(), 1e-12));
  CHECK(loop.out.counters.targets_kept == stream.seq);
  CHECK((loop.out.events & kEventTargetKept) != 0u);
  CHECK(loop.out.hold == HoldReason::None);
}

TEST_CASE("an infeasible sample mid-approach keeps the last good target", "[online]") {
  SessionParameters p;
  HandoverSession session(p, Isometry3d::Identity());
  test::SessionLoop loop(session);
  const HandoverTargetd good = test::session_target(Vector3d(0.65, 0.05, 0.3));
  bool infeasible = false;
  Stream stream{loop, session};
  stream.source = [&](std::uint64_t seq, double t) {
    return infeasible ? test::infeasible_update(seq, t, Vector3d(0, 0, 2))
                      : test::valid_update(seq, t, good, Vector3d(0, 0, 2));
  };
  stream.run_until([&] { return loop.out.state == SessionState::Approach; }, 5.0);
  infeasible = true;
  stream.run_until([&] { return loop.out.state == SessionState::Present; }, 10.0);
  CHECK(loop.out.state == SessionState::Present);
  CHECK((position_of(loop.out) - good.grasp.translation()).norm() < 1e-9);
  CHECK(loop.out.counters.targets_kept > 10);
  CHECK(loop.out.hold == HoldReason::None);  // plausible samples feed the watchdog
}

TEST_CASE("request_abort, skipped updates, overruns, bad clocks and a bad start", "[online]") {
  SessionParameters p;
  HandoverSession session(p, Isometry3d::Identity());
  test::SessionLoop loop(session);
  const HandoverTargetd target = test::session_target(Vector3d(0.7, 0.0, 0.3));
  loop.cycle();
  // Three updates published between two cycles: the newest is used, two are counted skipped.
  for (std::uint64_t s = 1; s <= 3; ++s)
    session.publish(test::valid_update(s, loop.t - 0.0005, target, Vector3d(0, 0, 2)));
  loop.cycle();
  CHECK(loop.out.counters.updates == 1);
  CHECK(loop.out.counters.updates_skipped == 2);
  CHECK((loop.out.events & kEventUpdatesSkipped) != 0u);
  CHECK(loop.out.latency_s == Approx(0.0005));
  CHECK(loop.out.state == SessionState::Approach);
  session.count_overrun();
  session.count_overrun();
  loop.cycle();
  CHECK(loop.out.counters.overruns == 2);
  CHECK(std::isnan(loop.out.latency_s));  // nothing new this cycle
  // A clock that runs backwards or is NaN holds the last time.
  const Eigen::Matrix4d before = loop.out.command.pose;
  loop.t -= 0.5;
  loop.cycle();
  CHECK(loop.out.command.pose.isApprox(before, 1e-12));
  loop.t = NAN;
  loop.cycle();
  CHECK(loop.out.command.pose.isApprox(before, 1e-12));
  loop.t = 0.003;
  session.request_abort();
  loop.cycle();
  CHECK(loop.out.state == SessionState::Aborted);
  CHECK(loop.out.hold == HoldReason::AbortRequested);

  HandoverSession bad(p, Isometry3d::Identity());
  test::SessionLoop bad_loop(bad);
  bad_loop.in.R_T_G.translation().x() = NAN;
  bad_loop.cycle();
  CHECK(bad_loop.out.state == SessionState::Aborted);
  CHECK(bad_loop.out.hold == HoldReason::InvalidStart);
}

// --- The solver thread's work on the paper's problem ---------------------------------------

namespace {
HandoverScened paper_scene(const HandoverProblemd& problem, double stature) {
  HandoverScened scene;
  scene.R_T_B = paper::robot_T_body(stature);
  scene.H_T_obj = object_pose_in_hand(problem.task);
  return scene;
}
}  // namespace

TEST_CASE("TargetSolver: cold then warm solves, the target of q*, rejections", "[online]") {
  const double stature = 1.83;
  const HandoverProblemd problem = paper::problem(stature, -0.20);
  const HandoverScened scene = paper_scene(problem, stature);
  SolverOptions patient;  // solves end on their own, not on the clock (sanitizers, load)
  patient.max_time_s = 60.0;
  TargetSolver solver(problem, scene, SessionParameters{}, patient);
  PostureSample s{0.0, paper::measured_posture()};
  const TargetUpdate first = solver.update(s);
  REQUIRE(first.valid());
  CHECK(first.sequence == 1);
  CHECK(solver.last_reason().empty());
  // The target is handover_target() of the solve's hand pose, and q* what a cold solve gives.
  HandoverOptimizer cold(patient);
  const Solution ref = cold.solve(problem);
  REQUIRE(ref.ok());
  CHECK((first.q_star - ref.q).cwiseAbs().maxCoeff() < 1e-6);
  const HandoverTargetd t = handover_target(scene, solver.last_solution().hand_pose);
  CHECK(first.target.grasp.isApprox(t.grasp, 1e-12));
  CHECK(first.psi == Approx(ref.psi));
  CHECK(first.psi_measured == Approx(ref.psi_measured));
  // The user's hand's object point: R_T_B · B_T_H(q_m) · H_T_obj.
  ArmFrames<double> frames;
  forward_kinematics(problem.arm, s.q, frames);
  CHECK(
      first.R_p_obj_hand.isApprox((scene.R_T_B * hand_pose(frames) * scene.H_T_obj).translation()));
  // A small movement: a warm solve.
  s.arrival_s = 0.02;
  s.q(0) += 0.01;
  const TargetUpdate second = solver.update(s);
  CHECK(second.valid());
  CHECK(solver.last_solution().attempts >= 1);
  // Rejected samples: counted, no solve, q* kept.
  s.arrival_s = 0.04;
  s.q(4) = NAN;
  const TargetUpdate nan = solver.update(s);
  CHECK(nan.sample == SampleVerdict::NotFinite);
  CHECK(nan.verdict == TargetVerdict::SampleRejected);
  CHECK(nan.q_star == second.q_star);
  CHECK(nan.counters.rejected == 1);
  CHECK(nan.counters.solves == 2);
  CHECK(solver.last_reason() == "sample not_finite");
  s.q(4) = paper::measured_posture()(4) + 1.0;  // 1 rad in 20 ms
  s.arrival_s = 0.06;
  CHECK(solver.update(s).sample == SampleVerdict::JointSpeed);
  CHECK(solver.last_reason() == "sample joint_speed: joint 5 (elbow_flexion)");
  CHECK(solver.counters().samples == 4);
}

TEST_CASE("TargetSolver: infeasible and unreachable targets keep the last good one", "[online]") {
  const double stature = 1.58;
  HandoverProblemd problem = paper::problem(stature, 0.05);
  const HandoverScened scene = paper_scene(problem, stature);
  bool refuse = false;
  SolverOptions patient;  // solves end on their own, not on the clock (sanitizers, load)
  patient.max_time_s = 60.0;
  TargetSolver solver(problem, scene, SessionParameters{}, patient,
                      [&](const HandoverTargetd&, std::string& why) {
                        why = "TCP beyond the reach";
                        return !refuse;
                      });
  PostureSample s{0.0, paper::measured_posture()};
  const TargetUpdate good = solver.update(s);
  REQUIRE(good.valid());
  refuse = true;
  s.arrival_s = 0.02;
  const TargetUpdate far = solver.update(s);
  CHECK(far.verdict == TargetVerdict::Unreachable);
  CHECK(far.q_star == good.q_star);
  CHECK(far.counters.unreachable == 1);
  CHECK(solver.last_reason() == "unreachable: TCP beyond the reach");

  // A task no posture meets: the object 1.5 m to the side.
  problem.task.equality = CoordinateEquality<double>{Axis::Y, -1.5};
  TargetSolver infeasible(problem, scene, SessionParameters{}, patient);
  const TargetUpdate u = infeasible.update(PostureSample{0.0, paper::measured_posture()});
  CHECK(u.plausible());
  CHECK(u.verdict == TargetVerdict::Infeasible);
  CHECK(std::isnan(u.q_star(0)));  // there never was a good one
  CHECK(u.counters.infeasible == 1);
  CHECK_THAT(infeasible.last_reason(), Contains("infeasible"));
}

TEST_CASE("TargetSolver: bad set-up throws with the field", "[online]") {
  HandoverProblemd problem = paper::problem(1.83, 0.05);
  const HandoverScened scene = paper_scene(problem, 1.83);
  SessionParameters p;
  p.watchdog_s = 0;
  CHECK_THROWS_WITH(TargetSolver(problem, scene, p), Contains("session.watchdog_s"));
  HandoverScened s2 = scene;
  s2.approach_distance = -1;
  CHECK_THROWS_WITH(TargetSolver(problem, s2, SessionParameters{}),
                    Contains("scene.approach_distance"));
  SolverOptions o;
  o.max_time_s = 0;
  CHECK_THROWS_WITH(TargetSolver(problem, scene, SessionParameters{}, o),
                    Contains("options.max_time_s"));
  problem.zeta = -1;
  CHECK_THROWS_WITH(TargetSolver(problem, scene, SessionParameters{}), Contains("zeta"));
}
