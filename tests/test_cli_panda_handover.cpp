// SPDX-License-Identifier: BSD-3-Clause
// The online handover end to end (docs/online.md §5): synthetic users (tests/helpers/
// synthetic_user.hpp) streamed as MVN over loopback, first checked against `ergohand listen`
// (it decodes the q that was sent), then driving `ergohand_panda handover` through the six
// scenarios of the issue, each asserting the log and the summary line.
// ERGOHAND_CLI_PATH names ergohand_panda, ERGOHAND_MAIN_CLI_PATH the ergohand binary.
#include <ergohand/anthropometry.hpp>
#include <ergohand/online/handover_session.hpp>
#include <ergohand/types.hpp>
#include "../examples/panda/realtime.hpp"
#include "../examples/xsens/mapping.hpp"
#include "../examples/xsens/reassembler.hpp"
#include "../examples/xsens/stream.hpp"
#include "helpers/background_process.hpp"
#include "helpers/cli_runner.hpp"
#include "helpers/synthetic_user.hpp"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#ifndef ERGOHAND_MAIN_CLI_PATH
#error "ERGOHAND_MAIN_CLI_PATH must name the ergohand binary"
#endif

// The MVN stream rates of every case. In the sanitizer suite, where ergohand_panda runs under
// ThreadSanitizer (docs/online.md §5), each case runs once, at the faster rate: the one with
// the most interleavings of the program's threads per second.
#ifdef ERGOHAND_SANITIZED
#define ERGOHAND_STREAM_RATES 240.0
#else
#define ERGOHAND_STREAM_RATES 60.0, 240.0
#endif
// Scenario 1 runs on the simulated robot too when the sim backend is built (MuJoCo).
#if ERGOHAND_PANDA_HAVE_SIM
#define ERGOHAND_HANDOVER_BACKENDS "dry", "sim"
#else
#define ERGOHAND_HANDOVER_BACKENDS "dry"
#endif

namespace {

using nlohmann::json;
using namespace ergohand;
using namespace ergohand::test;

/// A standing posture [deg]: trunk upright, the arm a little forward, elbow bent 60°.
JointVectord standing_q() {
  JointVectord q;
  q << 5, 10, 30, 5, 60, 10, 10, -5;
  return deg_to_rad(q);
}

/// The paper's 1.83 m subject with a carrying angle of 10°.
Anthropometryd subject() { return from_stature(1.83, Side::Right, deg_to_rad(10.0)); }

}  // namespace

TEST_CASE("synthetic user: the euler mapping gives q back, the points match the model",
          "[online][synthetic]") {
  const Anthropometryd a = subject();
  const SyntheticBody body(a, deg_to_rad(30.0));
  // The T-pose gives the segment vectors back (the carrying angle is not in a T-pose).
  const xsens::MvnCalibration c = xsens::calibration_from_scale(body.tpose(), Side::Right);
  CHECK((c.anthropometry.shoulder_from_l5 - a.shoulder_from_l5).norm() < 1e-12);
  CHECK((c.anthropometry.elbow_from_shoulder - a.elbow_from_shoulder).norm() < 1e-12);
  CHECK((c.anthropometry.wrist_from_elbow - a.wrist_from_elbow).norm() < 1e-12);
  CHECK(c.anthropometry.hand_length == Approx(a.hand_length).epsilon(1e-12));
  xsens::MvnCalibration with_gamma = c;
  with_gamma.anthropometry.carrying_angle = a.carrying_angle;
  xsens::PoseMapper mapper(with_gamma, xsens::Mapping::Euler);
  for (int k = 0; k < 20; ++k) {
    JointVectord q = standing_q();
    // Postures over a wide range: trunk −10..40°, abduction −10..60°, flexion −40..85°, ...
    q(0) += deg_to_rad(-15.0 + 2.5 * k);
    q(1) += deg_to_rad(-20.0 + 3.5 * k);
    q(2) += deg_to_rad(-70.0 + 5.5 * k);
    q(3) += deg_to_rad(40.0 - 4.0 * k);
    q(4) += deg_to_rad(-50.0 + 4.0 * k);
    q(5) += deg_to_rad(-60.0 + 6.0 * k);
    q(6) += deg_to_rad(-30.0 + 3.0 * k);
    q(7) += deg_to_rad(-15.0 + 1.5 * k);
    INFO("posture " << k << ": " << rad_to_deg(q).transpose());
    const xsens::MvnPose pose = body.pose(q);
    double valgus = 0;
    const JointVectord back =
        xsens::euler_mapping(pose, Side::Right, xsens::FrameConvention::V4, &valgus);
    CHECK((back - q).cwiseAbs().maxCoeff() < 1e-12);
    CHECK(valgus == Approx(a.carrying_angle).margin(1e-12));
    // Positions and orientations agree with the model: the points of the mapped q are where
    // the body has them (the euler mapping's residuals, docs/xsens.md "Residuals").
    const xsens::MappedPose m = mapper.map(pose);
    CHECK(m.arm_residual < 1e-9);
    CHECK(m.trunk_residual < 1e-9);
  }
}

TEST_CASE("synthetic user: ergohand listen decodes the streamed q (60 and 240 Hz, with faults)",
          "[online][synthetic][stream]") {
  const double rate = GENERATE(ERGOHAND_STREAM_RATES);
  const bool faults = GENERATE(false, true);
  INFO(rate << " Hz, faults " << faults);
  const SyntheticBody body(subject());
  JointVectord q_end = standing_q();
  q_end(0) += deg_to_rad(15.0);
  q_end(2) += deg_to_rad(20.0);
  const PostureScript script = PostureScript(standing_q()).move_to(0.1, 0.3, q_end);
  StreamSchedule s;
  s.rate_hz = rate;
  s.duration_s = 0.5;
  s.tpose_period_s = 0.2;
  if (faults) {
    s.gaps = {{0.2, 0.25}};
    s.garbage_every = 3;
    s.duplicate_every = 7;
    s.reorder_every = 5;
  }
  const std::uint16_t port = free_udp_port();
  // The number of samples is known only after sending; listen stops on its timeout.
  BackgroundProcess listen(ERGOHAND_MAIN_CLI_PATH,
                           {"listen", "--port", std::to_string(port), "--timeout", "1"});
  REQUIRE(wait_for_udp_port(port));
  MvnStreamer streamer(
      body, [&script](double t) { return script.at(t); }, s, port);
  streamer.start();
  streamer.join();
  REQUIRE(streamer.error().empty());
  const Run r = listen.wait();
  INFO("listen stderr: " << r.err);
  REQUIRE(r.exit_code == 0);
  const StreamCounts& n = streamer.counts();
  const std::vector<std::string> lines = lines_of(r.out);
  // Every sample arrives, duplicates twice; garbage never makes a sample.
  CHECK(lines.size() == n.samples + n.duplicates);
  CHECK(n.samples == static_cast<std::uint64_t>(std::ceil(0.5 * rate)) -
                         (faults ? static_cast<std::uint64_t>(std::llround(0.05 * rate)) : 0));
  if (faults) {
    CHECK(n.garbage >= 5);
    CHECK(n.duplicates >= 1);
    CHECK(n.reordered >= 1);
  }
  std::map<std::uint32_t, JointVectord> by_counter;
  for (const SentSample& x : streamer.sent()) by_counter[x.sample] = x.q;
  std::map<std::uint32_t, int> seen;
  double worst_deg = 0;
  std::uint32_t previous = 0;
  int out_of_order = 0;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const json j = json::parse(lines[i]);
    const auto counter = j.at("sample").get<std::uint32_t>();
    REQUIRE(by_counter.count(counter) == 1);
    ++seen[counter];
    if (i > 0 && counter < previous) ++out_of_order;
    previous = counter;
    const std::vector<double> q = j.at("q_deg").get<std::vector<double>>();
    REQUIRE(q.size() == 8);
    for (int k = 0; k < kNumJoints; ++k)
      worst_deg = std::max(
          worst_deg, std::abs(q[static_cast<std::size_t>(k)] - rad_to_deg(by_counter[counter](k))));
  }
  CHECK(seen.size() == by_counter.size());
  CHECK(out_of_order == static_cast<int>(n.reordered));
  // float32 quaternions on the wire: a few 1e-5°.
  CHECK(worst_deg < 1e-3);
  // The summary line counts the garbage as rejected datagrams.
  CHECK_THAT(r.err, Catch::Contains(std::to_string(lines.size()) + " samples; " +
                                    std::to_string(n.datagrams) + " datagrams, " +
                                    std::to_string(n.garbage) + " rejected"));
}

// ---------------------------------------------------------------------------------------------
// ergohand_panda handover, end to end: the six scenarios of docs/online.md §5.

namespace {

json pose_json(std::vector<double> p, std::vector<double> q) {
  return {{"position", p}, {"quaternion_wxyz", q}};
}

Vector3d position_of(const json& pose) {
  const json& p = pose.at("position");
  REQUIRE(p.size() == 3);
  return {p[0].get<double>(), p[1].get<double>(), p[2].get<double>()};
}

JointVectord q_of_deg(const json& a) {
  REQUIRE(a.size() == 8);
  JointVectord q;
  for (int i = 0; i < kNumJoints; ++i)
    q(i) = deg_to_rad(a[static_cast<std::size_t>(i)].get<double>());
  return q;
}

json q_deg_json(const JointVectord& q) {
  json a = json::array();
  for (int i = 0; i < kNumJoints; ++i) a.push_back(rad_to_deg(q(i)));
  return a;
}

/// The person and task of docs/cli.md's `ergohand solve` example (1.83 m, wrist blocked, the
/// object at y_B = −0.20 m), with the carrying angle of subject().
json person_and_task() {
  return {{"subject", {{"stature_m", 1.83}, {"carrying_angle_deg", 10.0}}},
          {"impairment", {{"preset", "wrist_blocked"}}},
          {"task",
           {{"region", {{"box_min", {0.2, -0.6, 0.0}}, {"box_max", {0.8, 0.2, 0.6}}}},
            {"equality", {{"axis", "y"}, {"value", -0.20}}}}}};
}

/// The robot faces the person (test_cli_panda.cpp's scene): R_T_B = (RotZ(180°), (1, 0, −0.3)),
/// the gripper coming horizontally towards the person, obj_T_G = RotY(−90°).
json scene() {
  const double s = std::sqrt(0.5);
  return {{"R_T_B", pose_json({1.0, 0.0, -0.3}, {0.0, 0.0, 0.0, 1.0})},
          {"obj_T_G", pose_json({0.0, 0.0, 0.0}, {s, 0.0, -s, 0.0})}};
}

/// Faster than the comfort preset, so that a scenario takes a few seconds of wall time, and
/// slow enough for the Panda's joint limits along these motions (0.6 m/s, 2.5 m/s² broke the
/// joint acceleration limit of joint 2 during the retreat: the backend refused the run).
constexpr double kTestVelocity = 0.4, kTestAcceleration = 1.5, kTestJerk = 8.0;
json test_limits() {
  return {{"velocity", kTestVelocity}, {"acceleration", kTestAcceleration}, {"jerk", kTestJerk},
          {"angular_velocity", 0.8},   {"angular_acceleration", 3.0},       {"angular_jerk", 15.0}};
}

const std::vector<double> kStartDeg{0, -45, 0, -135, 0, 90, 45};  // libfranka's start posture

json handover_request() {
  json r = person_and_task();
  r["scene"] = scene();
  r["start_q_deg"] = kStartDeg;
  r["limits"] = test_limits();
  r["session"] = {{"abort_s", 1.0}, {"grasp_dwell_s", 0.3}, {"release_s", 0.3}};
  return r;
}

/// `ergohand solve` for the request's person and task at the measured posture q_m, then
/// `ergohand_panda target` for its hand pose in the request's scene: where the session should
/// take the gripper for a user who holds q_m.
struct OfflineTarget {
  std::string status;
  JointVectord q_star{JointVectord::Zero()};
  Vector3d R_p_G{Vector3d::Zero()};
};
OfflineTarget offline_target(const json& request, const JointVectord& q_m) {
  json solve = request;
  for (const char* k : {"scene", "start_q_deg", "limits", "session"}) solve.erase(k);
  solve["q_measured_deg"] = q_deg_json(q_m);
  const Run s = run_program(ERGOHAND_MAIN_CLI_PATH, {"solve"}, solve.dump());
  INFO("solve: " << s.err);
  REQUIRE(s.exit_code == 0);
  const json answer = json::parse(s.out);
  OfflineTarget t;
  t.status = answer.at("status").get<std::string>();
  t.q_star = q_of_deg(answer.at("q_deg"));
  if (t.status != "optimal") return t;
  const json target = {{"scene", request.at("scene")}, {"solution", answer}};
  const Run r = run_cli({"target"}, target.dump());
  INFO("target: " << r.err);
  REQUIRE(r.exit_code == 0);
  const json a = json::parse(r.out);
  CHECK(a.at("reachable") == true);
  t.R_p_G = position_of(a.at("R_T_G"));
  return t;
}

/// What a scenario runs.
struct SessionSetup {
  json request = handover_request();
  std::string backend{"dry"};
  double timeout_s{15.0};
  StreamSchedule schedule{};
  PostureScript script{standing_q()};
  /// Once the log says `present`, the user's hand moves to the q* the session follows
  /// (grasp detection: the hand at the object), over reach_s, reach_delay_s later: the
  /// samples the session uses first in `present` are still those of the posture it presented
  /// for (the log is read every 10 ms, and a sample can come after the state line).
  bool reach_when_present{true};
  double reach_s{0.4};
  double reach_delay_s{0.1};
  std::vector<std::string> extra_args;  ///< appended to the command line
};

/// One finished run of `ergohand_panda handover`, its log split by kind.
struct SessionRun {
  Run run;
  json summary;                ///< the last stdout line
  json end;                    ///< the log's summary line
  std::vector<json> samples;   ///< lines with q_m_deg
  std::vector<json> postures;  ///< "posture" events
  std::vector<json> events;    ///< every other event, in order
  std::vector<SentSample> sent;
  StreamCounts counts;
  double reach_start_s{std::nan("")};  ///< stream time of the reach (NaN: none)
  JointVectord reach_q{JointVectord::Zero()};

  [[nodiscard]] std::vector<json> named(const std::string& name) const {
    std::vector<json> out;
    for (const json& e : events)
      if (e.at("event") == name) out.push_back(e);
    return out;
  }
  /// The states the session went through, from the state events.
  [[nodiscard]] std::vector<std::string> states() const {
    std::vector<std::string> out;
    for (const json& e : named("state")) out.push_back(e.at("detail").get<std::string>());
    return out;
  }
};

/// The user's hand reach, shared by the test thread (which starts it) and the sender thread.
struct Reach {
  std::mutex mutex;
  double t0{1e9};  ///< stream time
  JointVectord from{JointVectord::Zero()}, to{JointVectord::Zero()};
  double duration{0.4};
};

/// The last complete line of `text` holding `needle`, or "".
std::string last_line_with(const std::string& text, const std::string& needle) {
  std::size_t end = text.rfind('\n');
  while (end != std::string::npos && end > 0) {
    const std::size_t begin = text.rfind('\n', end - 1);
    const std::size_t from = begin == std::string::npos ? 0 : begin + 1;
    const std::string line = text.substr(from, end - from);
    if (line.find(needle) != std::string::npos) return line;
    if (begin == std::string::npos) break;
    end = begin;
  }
  return "";
}

SessionRun run_session(const SessionSetup& setup) {
  TempFile input(setup.request.dump()), log;
  const std::uint16_t port = free_udp_port();
  char timeout[32];
  std::snprintf(timeout, sizeof timeout, "%g", setup.timeout_s);
  std::vector<std::string> args = {
      "handover", "--backend", setup.backend, "--port",     std::to_string(port),
      "--bind",   "127.0.0.1", "--input",     input.path(), "--log",
      log.path(), "--timeout", timeout};
  args.insert(args.end(), setup.extra_args.begin(), setup.extra_args.end());
  BackgroundProcess program(ERGOHAND_CLI_PATH, args);
  if (!wait_for_udp_port(port)) {
    const Run r = program.wait();
    FAIL("handover did not bind port " << port << ": exit " << r.exit_code << ", " << r.err);
  }
  Reach reach;
  reach.duration = setup.reach_s;
  const PostureScript& script = setup.script;
  const SyntheticBody body(subject());
  MvnStreamer streamer(
      body,
      [&reach, &script](double t) -> JointVectord {
        std::lock_guard<std::mutex> lock(reach.mutex);
        if (t < reach.t0) return script.at(t);
        const double s = std::min(1.0, (t - reach.t0) / reach.duration);
        return reach.from + (3 * s * s - 2 * s * s * s) * (reach.to - reach.from);
      },
      setup.schedule, port);
  SessionRun out;
  streamer.start();
  bool reached = !setup.reach_when_present;
  const auto give_up =
      std::chrono::steady_clock::now() + std::chrono::duration<double>(setup.timeout_s + 30.0);
  while (program.running() && std::chrono::steady_clock::now() < give_up) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    if (reached) continue;
    const std::string text = log.read();
    if (text.find("\"detail\":\"present\"") == std::string::npos) continue;
    const std::string line = last_line_with(text, "\"q_star_deg\":[");
    if (line.empty()) continue;
    const JointVectord q_star = q_of_deg(json::parse(line).at("q_star_deg"));
    std::lock_guard<std::mutex> lock(reach.mutex);
    reach.t0 = streamer.now_s() + setup.reach_delay_s;
    reach.from = script.at(reach.t0);
    reach.to = q_star;
    out.reach_start_s = reach.t0;
    out.reach_q = q_star;
    reached = true;
  }
  streamer.stop();
  streamer.join();
  REQUIRE(streamer.error().empty());
  out.run = program.wait();
  out.sent = streamer.sent();
  out.counts = streamer.counts();
  INFO("stdout: " << out.run.out << "\nstderr: " << out.run.err);
  const std::vector<std::string> stdout_lines = lines_of(out.run.out);
  REQUIRE(!stdout_lines.empty());
  out.summary = json::parse(stdout_lines.back());
  const std::string text = log.read();
  if (const char* keep = std::getenv("ERGOHAND_KEEP_LOG")) {  // for debugging: keep the log
    std::ofstream copy(keep);
    copy << text;
  }
  for (const std::string& line : lines_of(text)) {
    const json j = json::parse(line);
    if (j.contains("q_m_deg"))
      out.samples.push_back(j);
    else if (j.at("event") == "posture")
      out.postures.push_back(j);
    else if (j.at("event") == "summary")
      out.end = j;
    else
      out.events.push_back(j);
  }
  return out;
}

/// What every run must show: the summary's members, nothing dropped from the log, one
/// posture line per counted sample after the model, each one a sample the user sent, decoded
/// to its q.
void check_common(const SessionRun& r) {
  INFO("summary: " << r.summary.dump() << "\nstderr: " << r.run.err);
  for (const char* k :
       {"status", "samples", "rejected", "solves", "replans", "stream_gaps", "max_gap_ms",
        "time_to_present_s", "final_position_error_m", "latency_us", "overruns"})
    CHECK(r.summary.contains(k));
  REQUIRE(r.end.is_object());
  CHECK(r.end.at("log_dropped") == 0);
  // A cycle waits for a solve in flight for tens of microseconds, never a cycle's worth.
  CHECK(r.end.at("solve_waits").contains("cycles"));
  CHECK(r.end.at("solve_waits").at("max_us").get<double>() < 1000.0);
  // Poses before the model (before the first T-pose; the carrying-angle calibration) have no
  // posture line: their q is not yet the person's.
  const json& stream = r.end.at("stream");
  CHECK(r.postures.size() == r.summary.at("samples").get<std::size_t>() -
                                 stream.at("before_model").get<std::size_t>() -
                                 stream.at("calibration").get<std::size_t>());
  std::map<std::uint32_t, const SentSample*> sent;
  for (const SentSample& s : r.sent) sent[s.sample] = &s;
  double worst_deg = 0;
  for (const json& p : r.postures) {
    const auto counter = p.at("sample").get<std::uint32_t>();
    REQUIRE(sent.count(counter) == 1);
    const JointVectord q = q_of_deg(p.at("q_deg"));
    worst_deg = std::max(worst_deg, rad_to_deg((q - sent[counter]->q).cwiseAbs().maxCoeff()));
  }
  CHECK(worst_deg < 1e-3);
}

/// The first index of `states` holding each of `wanted`, in order; false when one is missing.
bool visits_in_order(const std::vector<std::string>& states,
                     const std::vector<std::string>& wanted) {
  std::size_t at = 0;
  for (const std::string& w : wanted) {
    while (at < states.size() && states[at] != w) ++at;
    if (at == states.size()) return false;
  }
  return true;
}

/// Largest per-component second divided difference of the robot's positions over the sample
/// lines (times cycle_s), each one equal to a component of the acceleration somewhere between:
/// never above the acceleration limit along a continuous motion [m/s²]. And the largest mean
/// speed between two lines [m/s].
std::pair<double, double> robot_derivative_bounds(const std::vector<json>& samples) {
  double accel = 0, speed = 0;
  for (std::size_t i = 2; i < samples.size(); ++i) {
    const double t0 = samples[i - 2].at("cycle_s"), t1 = samples[i - 1].at("cycle_s"),
                 t2 = samples[i].at("cycle_s");
    if (!(t1 - t0 > 5e-4 && t2 - t1 > 5e-4)) continue;  // the same cycle
    const Vector3d p0 = position_of(samples[i - 2].at("robot")),
                   p1 = position_of(samples[i - 1].at("robot")),
                   p2 = position_of(samples[i].at("robot"));
    const Vector3d d01 = (p1 - p0) / (t1 - t0), d12 = (p2 - p1) / (t2 - t1);
    speed = std::max(speed, d12.norm());
    accel = std::max(accel, (2 * (d12 - d01) / (t2 - t0)).cwiseAbs().maxCoeff());
  }
  return {accel, speed};
}

/// While the user stands still (q_m = standing_q()), every logged target is `expected`, to
/// 1 mm, and in `present` the robot is there, to 1 mm, at least once.
void check_still_user_target(const SessionRun& r, const Vector3d& expected) {
  int present = 0;
  for (const json& s : r.samples) {
    const bool still =
        rad_to_deg((q_of_deg(s.at("q_m_deg")) - standing_q()).cwiseAbs().maxCoeff()) < 1e-3;
    if (!still || s.at("target").is_null()) continue;
    CHECK((position_of(s.at("target")) - expected).norm() <= 1e-3);
    if (s.at("state") == "present") {
      ++present;
      CHECK((position_of(s.at("robot")) - expected).norm() <= 1e-3);
    }
  }
  CHECK(present >= 1);
}

}  // namespace

TEST_CASE("handover 1: a user who stands still gets the object at ergohand solve's target",
          "[online][handover]") {
  const double rate = GENERATE(ERGOHAND_STREAM_RATES);
  // dry: the logged robot pose is the command; sim: the impedance-controlled robot in MuJoCo,
  // which `present` waits for (arrival_tolerance_m).
  const std::string backend = GENERATE(as<std::string>{}, ERGOHAND_HANDOVER_BACKENDS);
  INFO(rate << " Hz, " << backend);
  SessionSetup setup;
  setup.backend = backend;
  setup.schedule.rate_hz = rate;
  setup.schedule.duration_s = 20.0;
  // This scenario's stream has no gap, and the check below says no watchdog tripped. The
  // 2-core VM the tests run on sometimes stalls for 100-120 ms under load (the samples then
  // arrive in a burst; docs/online.md §5), which would trip the default 100 ms watchdog:
  // scenario 3 tests the watchdog, this one allows 0.3 s.
  setup.request["session"]["watchdog_s"] = 0.3;
  const OfflineTarget expected = offline_target(setup.request, standing_q());
  REQUIRE(expected.status == "optimal");
  const SessionRun r = run_session(setup);
  check_common(r);
  INFO("summary: " << r.summary.dump() << "\nstderr: " << r.run.err);
  CHECK(r.run.exit_code == 0);
  CHECK(r.summary.at("status") == "handed_over");
  CHECK(visits_in_order(r.states(), {"approach", "present", "release", "retreat", "done"}));
  CHECK(r.summary.at("rejected") == 0);
  CHECK(r.summary.at("stream_gaps") == 0);
  CHECK(r.summary.at("final_position_error_m").get<double>() <= 1e-3);
  // Without --realtime the loop keeps the caller's scheduling and CPUs (this process's).
  CHECK(r.end.at("scheduling") == panda::scheduling_of_this_thread());
  CHECK(r.end.at("control_cpus") == panda::cpus_of_this_thread());
  REQUIRE(std::isfinite(r.reach_start_s));
  // While the user stands still, the target is solve's, to 1 mm; in `present` the robot is
  // there, to 1 mm. (The reach that follows changes q_m and with it the solve.)
  check_still_user_target(r, expected.R_p_G);
  // The q* the user reached for is solve's.
  CHECK(rad_to_deg((r.reach_q - expected.q_star).cwiseAbs().maxCoeff()) < 0.5);
}

TEST_CASE("handover --realtime: the 1 kHz loop at the highest SCHED_FIFO priority, or exit 2",
          "[online][handover][realtime]") {
  // A thread started here tries what the program will try (root, CAP_SYS_NICE or ulimit -r).
  std::string refused;
  std::thread probe([&] { refused = panda::set_fifo_priority(); });
  probe.join();
  CHECK(panda::set_fifo_priority(0) == "Invalid argument");  // FIFO priorities are 1-99
  SessionSetup setup;
  setup.schedule.rate_hz = 240.0;
  setup.schedule.duration_s = 20.0;
  setup.request["session"]["watchdog_s"] = 0.3;  // as in scenario 1
  setup.extra_args = {"--realtime"};
  if (!refused.empty()) {
    WARN("this process may not use SCHED_FIFO (" << refused << "): checking the refusal only");
    const Run r = run_cli({"handover", "--backend", "dry", "--port", "47913", "--realtime"},
                          setup.request.dump());
    CHECK(r.exit_code == 2);
    CHECK_THAT(r.err,
               Catch::Matchers::Contains(
                   "--realtime: cannot give the control loop SCHED_FIFO priority: " + refused));
    return;
  }
  const SessionRun r = run_session(setup);
  check_common(r);
  INFO("summary: " << r.summary.dump() << "\nstderr: " << r.run.err);
  CHECK(r.run.exit_code == 0);
  CHECK(r.summary.at("status") == "handed_over");
  CHECK(r.end.at("scheduling") == "SCHED_FIFO 99");  // (without the flag: scenario 1)
  // On two CPUs or more the loop has the last one of this process's to itself.
  const std::string cpus = panda::cpus_of_this_thread();
  INFO("this process's CPUs: " << cpus);
  const bool several = cpus.find_first_of(",-") != std::string::npos;
  const std::string last = cpus.substr(cpus.find_last_of(",-") + 1);
  CHECK(r.end.at("control_cpus") == (several ? last : cpus));
}

TEST_CASE("handover 1 without a subject: the model from type 13 and the carrying angle",
          "[online][handover]") {
  const double rate = GENERATE(ERGOHAND_STREAM_RATES);
  INFO(rate << " Hz, dry");
  SessionSetup setup;
  setup.request.erase("subject");
  setup.schedule.rate_hz = rate;
  setup.schedule.duration_s = 20.0;
  // The synthetic user is subject(): solve's target for that person is the one to reach.
  const OfflineTarget expected = offline_target(handover_request(), standing_q());
  REQUIRE(expected.status == "optimal");
  const SessionRun r = run_session(setup);
  check_common(r);
  INFO("summary: " << r.summary.dump() << "\nstderr: " << r.run.err);
  CHECK(r.run.exit_code == 0);
  CHECK(r.summary.at("status") == "handed_over");
  // The model event: from the stream, the segment lengths of the T-pose and the carrying angle
  // measured from the first calibration_samples poses (float32 on the wire).
  const std::vector<json> models = r.named("model");
  REQUIRE(models.size() == 1);
  CHECK(models[0].at("detail") == "stream");
  CHECK(std::abs(models[0].at("carrying_angle_deg").get<double>() - 10.0) < 1e-3);
  const Anthropometryd a = subject();
  double upper = 0, fore = 0, shoulder = 0;
  const std::string message = models[0].at("message").get<std::string>();
  REQUIRE(std::sscanf(message.c_str(), "upper arm %lf m, forearm %lf m, shoulder from L5/S1 %lf m",
                      &upper, &fore, &shoulder) == 3);
  CHECK(std::abs(upper - a.elbow_from_shoulder.norm()) < 1e-4);  // printed to 0.1 mm
  CHECK(std::abs(fore - a.wrist_from_elbow.norm()) < 1e-4);
  CHECK(std::abs(shoulder - a.shoulder_from_l5.norm()) < 1e-4);
  // The first calibration_samples poses (30) measure the carrying angle; every later one is
  // solved.
  CHECK(r.end.at("stream").at("calibration") == 30);
  CHECK(r.end.at("stream").at("skipped") == 0);
  // The person from the stream is subject(): the target is solve's for it, to 1 mm, and in
  // `present` the robot is there.
  check_still_user_target(r, expected.R_p_G);
}

TEST_CASE("handover 2: the target follows a user who shifts trunk and shoulder, continuously",
          "[online][handover]") {
  const double rate = GENERATE(ERGOHAND_STREAM_RATES);
  INFO(rate << " Hz, dry");
  SessionSetup setup;  // dry: the logged robot pose is the command itself
  // The trunk, shoulder abduction and flexion and the wrist blocked: the optimal posture keeps
  // the measured trunk and shoulder (within zeta), so the target follows them. (With only the
  // wrist blocked the optimum does not depend on the measured trunk and shoulder.)
  setup.request["impairment"] = {{"diagonal", {1, 1, 1, 0, 0, 0, 1, 1}}};
  setup.schedule.rate_hz = rate;
  setup.schedule.duration_s = 20.0;
  JointVectord shifted = standing_q();
  shifted(0) += deg_to_rad(12.0);  // trunk forward
  shifted(1) += deg_to_rad(8.0);   // shoulder abduction
  shifted(2) += deg_to_rad(15.0);  // shoulder flexion
  setup.script = PostureScript(standing_q()).move_to(0.3, 1.0, shifted);
  const OfflineTarget first = offline_target(setup.request, standing_q());
  const OfflineTarget last = offline_target(setup.request, shifted);
  REQUIRE(first.status == "optimal");
  REQUIRE(last.status == "optimal");
  const double moved = (last.R_p_G - first.R_p_G).norm();
  REQUIRE(moved > 0.03);  // the shift moves the target well beyond the 1 cm hysteresis
  const SessionRun r = run_session(setup);
  check_common(r);
  INFO("summary: " << r.summary.dump() << "\nstderr: " << r.run.err);
  CHECK(r.summary.at("status") == "handed_over");
  CHECK(r.summary.at("rejected") == 0);
  // The target followed: several new targets and replans, the last one (before the reach) the
  // shifted posture's to within the hysteresis.
  const std::vector<json> targets = r.named("target");
  CHECK(targets.size() >= 3);
  CHECK(r.summary.at("replans").get<int>() >= 3);
  CHECK(r.named("replan").size() == r.summary.at("replans").get<std::size_t>());
  bool followed = false;
  for (const json& s : r.samples) {
    if (s.at("target").is_null()) continue;
    const bool at_shifted =
        rad_to_deg((q_of_deg(s.at("q_m_deg")) - shifted).cwiseAbs().maxCoeff()) < 1e-3;
    if (at_shifted) {
      CHECK((position_of(s.at("target")) - last.R_p_G).norm() <= 0.01 + 1e-3);
      followed = true;
    }
  }
  CHECK(followed);
  CHECK(r.named("replan_failed").empty());
  // Continuity: between the logged cycles the motion keeps within the limits, replans
  // included (a jump in velocity would show as a huge second difference).
  const auto [accel, speed] = robot_derivative_bounds(r.samples);
  CHECK(speed <= kTestVelocity * (1 + 1e-3));
  CHECK(accel <= kTestAcceleration * (1 + 1e-3));
  CHECK(speed > 0.1);  // it moved
}

TEST_CASE("handover 3: a stream that stops for 150 ms mid-approach: stop, hold, resume",
          "[online][handover]") {
  const double rate = GENERATE(ERGOHAND_STREAM_RATES);
  INFO(rate << " Hz, dry");
  SessionSetup setup;
  setup.schedule.rate_hz = rate;
  setup.schedule.duration_s = 20.0;
  setup.schedule.gaps = {{1.0, 1.15}};
  const SessionRun r = run_session(setup);
  check_common(r);
  INFO("summary: " << r.summary.dump() << "\nstderr: " << r.run.err);
  CHECK(r.summary.at("status") == "handed_over");
  CHECK(r.summary.at("stream_gaps").get<int>() >= 1);
  CHECK(r.summary.at("max_gap_ms").get<double>() >= 150.0);
  CHECK(r.summary.at("max_gap_ms").get<double>() < 150.0 + 2000.0 / rate + 50.0);
  const std::vector<json> trips = r.named("watchdog");
  const std::vector<json> cleared = r.named("watchdog_cleared");
  REQUIRE(!trips.empty());
  REQUIRE(!cleared.empty());
  CHECK(trips.back().at("detail") == "no_sample");
  const double t_trip = trips.back().at("t_s"), t_back = cleared.back().at("t_s");
  CHECK(t_back > t_trip);
  // Mid-approach: the robot was moving when the stream stopped.
  const json* before = nullptr;
  const json* before2 = nullptr;
  const json* after = nullptr;
  for (const json& s : r.samples) {
    const double t = s.at("cycle_s");
    if (t < t_trip) {
      before2 = before;
      before = &s;
    } else if (!after && t >= t_back - 1e-9) {
      after = &s;
    }
  }
  REQUIRE(before != nullptr);
  REQUIRE(before2 != nullptr);
  REQUIRE(after != nullptr);
  CHECK(before->at("state") == "approach");
  const double v_before =
      (position_of(before->at("robot")) - position_of(before2->at("robot"))).norm() /
      (before->at("cycle_s").get<double>() - before2->at("cycle_s").get<double>());
  CHECK(v_before > 0.05);
  // The stop: from the command at the trip (the replan event of that cycle) to where the robot
  // is when the samples are back, within the documented bound (docs/online.md §3, Eq. 2) for
  // the worst state at the trip: the speed and acceleration limits.
  json stop;
  for (const json& e : r.named("replan"))
    if (std::abs(e.at("t_s").get<double>() - t_trip) < 1e-9) stop = e;
  REQUIRE(stop.is_object());
  const double bound =
      stopping_distance(kTestVelocity, kTestAcceleration, kTestAcceleration, kTestJerk);
  const double travelled = (position_of(after->at("robot")) - position_of(stop.at("pose"))).norm();
  INFO("stop: " << travelled << " m, bound " << bound << " m");
  CHECK(travelled <= bound + 1e-6);
  // Resumed: a replan after the samples came back.
  bool resumed = false;
  for (const json& e : r.named("replan")) resumed = resumed || e.at("t_s").get<double>() >= t_back;
  CHECK(resumed);
  const auto [accel, speed] = robot_derivative_bounds(r.samples);
  CHECK(speed <= kTestVelocity * (1 + 1e-3));
  CHECK(accel <= kTestAcceleration * (1 + 1e-3));
}

TEST_CASE("handover 4: a stream that never resumes: aborted, the robot at rest",
          "[online][handover]") {
  const double rate = GENERATE(ERGOHAND_STREAM_RATES);
  INFO(rate << " Hz, dry");
  SessionSetup setup;
  setup.schedule.rate_hz = rate;
  setup.schedule.duration_s = 1.0;  // mid-approach, then nothing
  setup.reach_when_present = false;
  const auto start = std::chrono::steady_clock::now();
  const SessionRun r = run_session(setup);
  const double took =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  check_common(r);
  INFO("summary: " << r.summary.dump() << "\nstderr: " << r.run.err);
  CHECK(r.run.exit_code == 1);
  CHECK(r.summary.at("status") == "aborted");
  CHECK_THAT(r.run.err, Catch::StartsWith("error: session: aborted: "));
  CHECK(r.summary.at("stream_gaps").get<int>() >= 1);
  CHECK(r.summary.at("time_to_present_s").is_null());
  const std::vector<std::string> states = r.states();
  REQUIRE(!states.empty());
  CHECK(states.back() == "aborted");
  CHECK(visits_in_order(states, {"approach", "aborted"}));
  REQUIRE(!r.named("watchdog").empty());
  // Aborted after abort_s (1 s) without a sample, well before the --timeout.
  const double t_trip = r.named("watchdog").back().at("t_s");
  double t_abort = 0;
  for (const json& e : r.named("state"))
    if (e.at("detail") == "aborted") t_abort = e.at("t_s");
  CHECK(t_abort - t_trip == Approx(1.0 - 0.1).margin(0.05));
  CHECK(took < setup.timeout_s);
  // At rest: the program ends once the stop's trajectory is over; the last command of the
  // stop is the one the robot holds (dry: the logged robot pose is the command).
  const std::vector<json> replans = r.named("replan");
  REQUIRE(!replans.empty());
  CHECK(std::abs(replans.back().at("t_s").get<double>() - t_trip) < 1e-9);
}

TEST_CASE("handover 5: garbage, duplicate and reordered datagrams: every good sample used",
          "[online][handover]") {
  const double rate = GENERATE(ERGOHAND_STREAM_RATES);
  INFO(rate << " Hz, dry");
  SessionSetup setup;
  setup.schedule.rate_hz = rate;
  setup.schedule.duration_s = 20.0;
  setup.schedule.garbage_every = 2;
  setup.schedule.duplicate_every = 5;
  setup.schedule.reorder_every = 7;
  setup.schedule.fault_window = {0.0, 1.5};
  const SessionRun r = run_session(setup);
  check_common(r);
  INFO("summary: " << r.summary.dump() << "\nend: " << r.end.dump() << "\nstderr: " << r.run.err);
  CHECK(r.summary.at("status") == "handed_over");
  CHECK(r.summary.at("rejected") == 0);
  CHECK(r.counts.garbage >= 20);
  CHECK(r.counts.duplicates >= 5);
  CHECK(r.counts.reordered >= 5);
  // Garbage is refused datagram by datagram; duplicates and the overtaken halves of the
  // reordered pairs are stale (not newer than a sample already used).
  const json& stream = r.end.at("stream");
  CHECK(stream.at("rejected_datagrams").get<std::uint64_t>() == r.counts.garbage);
  CHECK(stream.at("stale").get<std::uint64_t>() == r.counts.duplicates + r.counts.reordered);
  // Every sample that was the newest when it arrived is used, up to the last one received.
  std::map<std::uint32_t, int> logged;
  for (const json& p : r.postures) ++logged[p.at("sample").get<std::uint32_t>()];
  REQUIRE(!logged.empty());
  const std::uint32_t newest = logged.rbegin()->first;
  std::size_t missing = 0, late_used = 0;
  for (const SentSample& s : r.sent) {
    if (s.sample > newest) continue;
    if (s.late)
      late_used += logged.count(s.sample);
    else if (logged.count(s.sample) == 0)
      ++missing;
  }
  CHECK(missing == 0);
  CHECK(late_used == 0);
  for (const auto& [counter, n] : logged) CHECK(n == 1);
}

/// Scenario 6's task: the trunk, elbow and wrist blocked (diagonal 1 = blocked), the object at
/// least 0.45 m in front: feasible with the elbow at 60°, infeasible with it at 140°.
json infeasible_prone_request() {
  json r = handover_request();
  r["impairment"] = {{"diagonal", {1, 0, 0, 0, 1, 0, 1, 1}}};
  r["task"]["region"]["box_min"] = {0.45, -0.6, 0.0};
  return r;
}
JointVectord flexed_q() {
  JointVectord q = standing_q();
  q(4) = deg_to_rad(140.0);
  return q;
}

TEST_CASE("handover 6: an infeasible posture keeps the last good target, or the robot at home",
          "[online][handover]") {
  const bool ever_good = GENERATE(true, false);
  const double rate = ever_good ? 240.0 : 60.0;
  INFO(rate << " Hz, dry, " << (ever_good ? "feasible first" : "never feasible"));
  SessionSetup setup;
  setup.request = infeasible_prone_request();
  setup.schedule.rate_hz = rate;
  setup.schedule.duration_s = 20.0;
  setup.reach_when_present = false;  // the user never takes it
  setup.timeout_s = 4.0;
  REQUIRE(offline_target(setup.request, standing_q()).status == "optimal");
  REQUIRE(offline_target(setup.request, flexed_q()).status == "infeasible");
  setup.script = ever_good ? PostureScript(standing_q()).move_to(0.5, 0.5, flexed_q())
                           : PostureScript(flexed_q());
  const SessionRun r = run_session(setup);
  check_common(r);
  INFO("summary: " << r.summary.dump() << "\nstderr: " << r.run.err);
  CHECK(r.run.exit_code == 1);
  CHECK(r.summary.at("status") == "timeout");
  CHECK(r.summary.at("rejected") == 0);
  // Each infeasible sample's target is refused and logged with the solver's reason.
  const std::vector<json> refused = r.named("target_refused");
  REQUIRE(!refused.empty());
  int infeasible_events = 0;
  for (const json& e : refused) {
    // No feasible posture, or the solve's 0.1 s budget ran out looking for one; on the way
    // there some postures' targets are out of the Panda's reach.
    const std::string d = e.at("detail");
    infeasible_events += d == "infeasible" || d == "solve_failed";
    CHECK((d == "infeasible" || d == "solve_failed" || d == "unreachable"));
    CHECK(e.contains("message"));
  }
  // The target kept: the last one that replaced another (on the way from the feasible to the
  // infeasible posture the targets still change).
  const std::vector<json> targets = r.named("target");
  Vector3d kept = Vector3d::Zero();
  if (ever_good) {
    REQUIRE(!targets.empty());
    kept = position_of(targets.back().at("pose"));
  }
  int infeasible_lines = 0;
  for (const json& s : r.samples) {
    const bool flexed =
        rad_to_deg((q_of_deg(s.at("q_m_deg")) - flexed_q()).cwiseAbs().maxCoeff()) < 1e-3;
    if (!flexed) continue;
    ++infeasible_lines;
    CHECK((s.at("verdict") == "infeasible" || s.at("verdict") == "solve_failed"));
    if (ever_good) {  // the last good target is kept
      REQUIRE(!s.at("target").is_null());
      CHECK((position_of(s.at("target")) - kept).norm() <= 1e-9);
    } else {  // no target ever: the robot stays at home
      CHECK(s.at("target").is_null());
      CHECK(s.at("q_star_deg").is_null());
      // Idle, or (a sample used in the last cycles) aborted by the --timeout, still at home.
      CHECK((s.at("state") == "idle" || s.at("state") == "aborted"));
      CHECK((position_of(s.at("robot")) - position_of(r.samples.front().at("robot"))).norm() <
            1e-9);
    }
  }
  CHECK(infeasible_lines >= 3);
  CHECK(infeasible_events >= 3);
  if (ever_good) {
    // It went on to present the object at the last good target, and held it there.
    CHECK(visits_in_order(r.states(), {"approach", "present"}));
    CHECK((position_of(r.samples.back().at("robot")) - kept).norm() <= 1e-3);
  } else {
    CHECK(targets.empty());
    // Never left idle until the --timeout asked for the abort (a stop from rest).
    for (const std::string& state : r.states()) CHECK(state == "aborted");
    for (const json& e : r.named("replan"))
      CHECK(e.at("t_s").get<double>() >= setup.timeout_s - 0.1);
    CHECK(r.summary.at("solves").get<int>() >= 3);
  }
}
