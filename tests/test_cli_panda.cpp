// SPDX-License-Identifier: BSD-3-Clause
// The `ergohand_panda` executable against its contract (docs/panda.md §9): target answers for a
// scene worked out by hand, an unreachable target (reachable: false, exit 0), every bad input
// with its message and exit 2 (nothing on stdout), and `move` end to end on the dry backend
// (and on sim when the build has it), and every bad command line and request of `handover`
// (its sessions over the stream are tests/test_cli_panda_handover.cpp). The binary runs as a
// child process (cli_runner.hpp; ERGOHAND_CLI_PATH names ergohand_panda here).
#include <ergohand/types.hpp>
#include "helpers/approx.hpp"
#include "helpers/cli_runner.hpp"
#include "panda/json.hpp"  // read_gains: one reader tested directly

#include <arpa/inet.h>
#include <catch2/catch.hpp>
#include <netinet/in.h>
#include <nlohmann/json.hpp>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <string>
#include <vector>

namespace {

using nlohmann::json;
using namespace ergohand;
using namespace ergohand::test;
using Catch::Matchers::Contains;
using Catch::Matchers::StartsWith;

json pose(std::vector<double> p, std::vector<double> q) {
  return {{"position", p}, {"quaternion_wxyz", q}};
}

/// The robot faces the person: R_T_B = (RotZ(180°), (1, 0, −0.3)), so R_p = (1 − x_B, −y_B,
/// z_B − 0.3). The hand at B_p_H = (0.35, −0.15, 0.6), aligned with B; the object at
/// H_p_obj = (0, 0.03, −0.08): B_p_obj = (0.35, −0.12, 0.52), R_p_obj = (0.65, 0.12, 0.22).
/// The grip obj_T_G = RotY(−90°) at the object's origin: z_G = −x_B = +x_R (the gripper comes
/// from the robot towards the person, horizontally), x_G = z_B = z_R, y_G = y_B = −y_R.
/// So R_T_G has position (0.65, 0.12, 0.22) and rotation columns (0,0,1), (0,−1,0), (1,0,0);
/// approach and retreat (0.10 m back along −z_G) are at (0.55, 0.12, 0.22).
json scene() {
  const double s = std::sqrt(0.5);
  return {{"R_T_B", pose({1.0, 0.0, -0.3}, {0.0, 0.0, 0.0, 1.0})},
          {"H_T_obj", pose({0.0, 0.03, -0.08}, {1.0, 0.0, 0.0, 0.0})},
          {"obj_T_G", pose({0.0, 0.0, 0.0}, {s, 0.0, -s, 0.0})}};
}

json target_request() {
  return {{"scene", scene()}, {"hand_pose", pose({0.35, -0.15, 0.6}, {1.0, 0.0, 0.0, 0.0})}};
}

const std::vector<double> kStartDeg{0, -45, 0, -135, 0, 90, 45};  // libfranka's start posture

Eigen::Vector3d vec3(const json& j) {
  REQUIRE(j.size() == 3);
  return {j[0].get<double>(), j[1].get<double>(), j[2].get<double>()};
}

Eigen::Matrix3d rotation(const json& p) {
  const json& q = p["quaternion_wxyz"];
  REQUIRE(q.size() == 4);
  return Eigen::Quaterniond(q[0].get<double>(), q[1].get<double>(), q[2].get<double>(),
                            q[3].get<double>())
      .toRotationMatrix();
}

json answer_of(const Run& r) {
  INFO("stderr: " << r.err);
  REQUIRE(r.exit_code == 0);
  REQUIRE(r.err.empty());
  REQUIRE(lines_of(r.out).size() == 1);
  return json::parse(r.out);
}

/// Rejected with exit 2, nothing on stdout, one line "error: <field>: <reason...>".
void require_error(const Run& r, const std::string& field, const std::string& reason_part) {
  require_rejected(r, field);
  CHECK_THAT(r.err, Contains(reason_part));
}

}  // namespace

TEST_CASE("target: the scene worked out by hand, reachable, with IK within the limits",
          "[panda][cli][target]") {
  const json a = answer_of(run_cli({"target"}, target_request().dump()));
  CHECK_THAT(vec3(a["R_T_G"]["position"]), IsApprox(Eigen::Vector3d(0.65, 0.12, 0.22), 1e-12));
  Eigen::Matrix3d R;
  R << 0, 0, 1, 0, -1, 0, 1, 0, 0;
  CHECK_THAT(rotation(a["R_T_G"]), IsApprox(R, 1e-12));
  CHECK_THAT(vec3(a["approach"]["position"]), IsApprox(Eigen::Vector3d(0.55, 0.12, 0.22), 1e-12));
  CHECK_THAT(vec3(a["retreat"]["position"]), IsApprox(Eigen::Vector3d(0.55, 0.12, 0.22), 1e-12));
  CHECK_THAT(rotation(a["approach"]), IsApprox(R, 1e-12));
  CHECK(a["reachable"] == true);
  CHECK(a["message"] == "reachable");
  REQUIRE(a["q_deg"].size() == 7);
  REQUIRE(a["joint_margins_deg"].size() == 7);
  for (const json& m : a["joint_margins_deg"]) CHECK(m.get<double>() >= 2.0 - 1e-9);
  CHECK(a["position_error_m"].get<double>() <= 1e-6);
  CHECK(a["rotation_error_deg"].get<double>() <= 1e-4);
  // Keys in the documented order (an insertion-ordered parse of the same line).
  std::vector<std::string> keys;
  const nlohmann::ordered_json ordered =
      nlohmann::ordered_json::parse(run_cli({"target"}, target_request().dump()).out);
  for (const auto& [k, v] : ordered.items()) keys.push_back(k);
  CHECK(keys == std::vector<std::string>{"R_T_G", "approach", "retreat", "reachable", "q_deg",
                                         "joint_margins_deg", "position_error_m",
                                         "rotation_error_deg", "message"});

  // The same hand pose given as an `ergohand solve` answer, with a retreat distance of 0.15 m.
  json req = target_request();
  req["solution"] = {{"status", "optimal"}, {"hand_pose", req["hand_pose"]}, {"q_deg", {0, 0}}};
  req.erase("hand_pose");
  req["scene"]["retreat_distance"] = 0.15;
  const json b = answer_of(run_cli({"target"}, req.dump()));
  CHECK_THAT(vec3(b["R_T_G"]["position"]), IsApprox(Eigen::Vector3d(0.65, 0.12, 0.22), 1e-12));
  CHECK_THAT(vec3(b["retreat"]["position"]), IsApprox(Eigen::Vector3d(0.50, 0.12, 0.22), 1e-12));
}

TEST_CASE("target: out of the Panda's reach is reachable: false with exit 0",
          "[panda][cli][target]") {
  json req = target_request();
  req["hand_pose"]["position"] = {-0.9, -0.15, 0.6};  // R_p_G x = 1.9 m
  const json a = answer_of(run_cli({"target"}, req.dump()));
  CHECK(a["reachable"] == false);
  CHECK(a["q_deg"].is_null());
  CHECK_THAT(a["message"].get<std::string>(), StartsWith("target: position out of workspace"));
  CHECK(a["position_error_m"].get<double>() > 0.5);
}

TEST_CASE("target: bad input is exit 2 with one error line and nothing on stdout",
          "[panda][cli][target][error]") {
  json r = target_request();
  r.erase("scene");
  require_error(run_cli({"target"}, r.dump()), "scene", "is required");
  r = target_request();
  r["scene"].erase("R_T_B");
  require_error(run_cli({"target"}, r.dump()), "scene.R_T_B", "is required");
  r = target_request();
  r["scene"]["obj_T_G"]["quaternion_wxyz"] = {1, 1, 0, 0};
  require_error(run_cli({"target"}, r.dump()), "scene.obj_T_G.quaternion_wxyz",
                "not a unit quaternion (norm 1.41421, tolerance 0.001)");
  r = target_request();
  r["scene"]["R_T_B"]["quaternion_wxyz"][2] = nullptr;  // what a NaN becomes in JSON
  require_error(run_cli({"target"}, r.dump()), "scene.R_T_B.quaternion_wxyz[2]",
                "expected a number, got null");
  require_error(run_cli({"target"}, R"({"scene": {"R_T_B": {"position": [NaN, 0, 0]}}})"), "input",
                "invalid JSON");
  r = target_request();
  r["scene"]["R_T_B"]["position"] = {12, 0, 0};
  require_error(run_cli({"target"}, r.dump()), "scene.R_T_B.position",
                "distance 12 m is outside the plausible range [0, 10] m");
  r = target_request();
  r["scene"]["R_T_B"]["orientation"] = {1, 0, 0, 0};
  require_error(run_cli({"target"}, r.dump()), "scene.R_T_B.orientation",
                "unknown member of a pose");
  r = target_request();
  r["scene"]["approach_distance"] = 0.8;
  require_error(run_cli({"target"}, r.dump()), "scene.approach_distance",
                "0.8 m is outside the plausible range [0, 0.5] m");
  r = target_request();
  r["solution"] = {{"status", "optimal"}, {"hand_pose", r["hand_pose"]}};
  require_error(run_cli({"target"}, r.dump()), "hand_pose", "exactly one");
  r.erase("hand_pose");
  r["solution"]["status"] = "infeasible";
  require_error(run_cli({"target"}, r.dump()), "solution.status",
                "is 'infeasible': only an optimal solution's hand pose is a target");
  r = target_request();
  r["q_ref_deg"] = {0, -45, 0, 0, 0, 90, 45};
  require_error(run_cli({"target"}, r.dump()), "q_ref_deg[3]",
                "joint 4 = 0 deg is outside the Panda's limits [-176");
  r = target_request();
  r["q_ref_deg"] = {0, 0, 0};
  require_error(run_cli({"target"}, r.dump()), "q_ref_deg", "expected 7 numbers, got 3");
  require_error(run_cli({}), "command", "missing");
}

namespace {

/// A move request from the target answer of target_request().
json move_request() {
  const json a = answer_of(run_cli({"target"}, target_request().dump()));
  return {{"scene", scene()}, {"target", a}, {"start_q_deg", kStartDeg}};
}

}  // namespace

TEST_CASE("move: bad input is refused before anything moves", "[panda][cli][move][error]") {
  const json good = move_request();
  require_error(run_cli({"move"}, good.dump()), "--backend", "is required");
  require_error(run_cli({"move", "--backend", "bogus"}, good.dump()), "--backend",
                "unknown backend 'bogus' (expected dry, sim or franka)");
#if ERGOHAND_PANDA_HAVE_FRANKA
  require_error(run_cli({"move", "--backend", "franka"}, good.dump()), "--host",
                "is required for --backend franka");
#else
  require_error(run_cli({"move", "--backend", "franka", "--host", "127.0.0.1"}, good.dump()),
                "--backend", "franka is not in this build: libfranka 0.9.2 was not found");
#endif
  require_error(run_cli({"move", "--backend", "dry", "--host", "10.0.0.2"}, good.dump()), "--host",
                "is only for --backend franka");
  const std::vector<std::string> dry{"move", "--backend", "dry"};
  json r = good;
  r["start_q_deg"] = {0, -45, 0, -135, 0, 90, 170};
  require_error(run_cli(dry, r.dump()), "start_q_deg[6]",
                "joint 7 = 170 deg is outside the Panda's limits");
  r.erase("start_q_deg");
  require_error(run_cli(dry, r.dump()), "start_q_deg", "is required");
  r = good;
  r["limits"] = {{"velocity", 2.0}};
  require_error(run_cli(dry, r.dump()), "limits.velocity",
                "2 m/s is above the Panda's limit of 1.7 m/s");
  r["limits"] = {{"preset", "panda"}, {"angular_jerk", 20000}};
  require_error(run_cli(dry, r.dump()), "limits.angular_jerk",
                "20000 rad/s³ is above the Panda's limit of 12500 rad/s³");
  r["limits"] = {{"jerk", -1}};
  require_error(run_cli(dry, r.dump()), "limits.jerk", "must be positive");
  r = good;
  r["target"] = pose({0.5, 0.0, 0.4}, {0.9, 0.0, 0.0, 0.0});
  require_error(run_cli(dry, r.dump()), "target.quaternion_wxyz",
                "not a unit quaternion (norm 0.9, tolerance 0.001)");
  r["target"] = pose({1.5, 0.0, 0.4}, {0.0, 1.0, 0.0, 0.0});
  require_error(run_cli(dry, r.dump()), "target", "unreachable: target: position out of workspace");
  r = good;
  r["target"]["reachable"] = false;
  require_error(run_cli(dry, r.dump()), "target.reachable", "cannot reach it");
  r = good;
  r["gains"] = {{"translational_stiffness", -5}};
  require_error(run_cli(dry, r.dump()), "gains.translational_stiffness", "must be a finite number");
  r["gains"] = {{"damping_ratio", -1}};
  require_error(run_cli(dry, r.dump()), "gains.damping_ratio", "must be a finite number >= 0");
  r["gains"] = {{"damping_ratio", 0.7}, {"rotational_damping", 5}};
  require_error(run_cli(dry, r.dump()), "gains.damping_ratio",
                "cannot be combined with translational_damping or rotational_damping");
  r = good;
  r["hold_s"] = 1000;
  require_error(run_cli(dry, r.dump()), "hold_s", "outside [0, 600] s");
  // An unwritable log is refused before the motion.
  require_error(
      run_cli({"move", "--backend", "dry", "--log", "/nonexistent/dir/log.jsonl"}, good.dump()),
      "--log", "cannot open");
}

TEST_CASE("move --backend dry: end to end, with the log and the summary line",
          "[panda][cli][move]") {
  TempFile log;
  const Run run = run_cli({"move", "--backend", "dry", "--log", log.path()}, move_request().dump());
  const json s = answer_of(run);
  CHECK(s["status"] == "reached");
  CHECK(s["limit_violations"] == 0);
  CHECK(s["overruns"] == 0);
  CHECK(s["final_position_error_m"].get<double>() <= 1e-6);
  CHECK(s["final_rotation_error_deg"].get<double>() <= 1e-4);
  // The comfort limits (the default) hold on every command.
  CHECK(s["max_commanded"]["v"].get<double>() <= 0.25);
  CHECK(s["max_commanded"]["w"].get<double>() <= 0.5);
  for (const char* k : {"v", "a", "j", "w", "alpha", "zeta"}) CHECK(s["max_commanded"].contains(k));
  const std::vector<std::string> lines = lines_of(log.read());
  REQUIRE(static_cast<long>(lines.size()) == s["cycles"].get<long>());
  const json first = json::parse(lines.front()), last = json::parse(lines.back());
  CHECK(first["t_s"] == 0.0);
  CHECK_FALSE(first.contains("tau"));
  CHECK(first["q_deg"].size() == 7);
  for (int i = 0; i < 7; ++i)
    CHECK(first["q_deg"][static_cast<std::size_t>(i)].get<double>() ==
          Approx(kStartDeg[static_cast<std::size_t>(i)]).margin(1e-6));
  CHECK(last["t_s"].get<double>() == Approx(s["duration_s"].get<double>()).margin(1e-9));
  CHECK_THAT(vec3(last["commanded"]["position"]),
             IsApprox(Eigen::Vector3d(0.65, 0.12, 0.22), 1e-9));  // no release: ends at the target
}

#if ERGOHAND_PANDA_HAVE_SIM
TEST_CASE("move --backend sim: reaches the target, releases and retreats", "[panda][cli][move]") {
  TempFile log;
  const Run run = run_cli({"move", "--backend", "sim", "--log", log.path()}, move_request().dump());
  const json s = answer_of(run);
  CHECK(s["status"] == "reached");
  CHECK(s["limit_violations"] == 0);
  CHECK(s["final_position_error_m"].get<double>() <= 2e-3);
  CHECK(s["final_rotation_error_deg"].get<double>() <= 1.0);
  CHECK(s["max_tracking_error_m"].get<double>() <= 0.02);
  const std::vector<std::string> lines = lines_of(log.read());
  REQUIRE(!lines.empty());
  const json last = json::parse(lines.back());
  CHECK(last["tau"].size() == 7);
  CHECK(last["phase"] == "retreat");
  CHECK_THAT(vec3(last["commanded"]["position"]),
             IsApprox(Eigen::Vector3d(0.55, 0.12, 0.22), 1e-9));
}
#endif

TEST_CASE("--help names every request and answer field of the contract", "[panda][cli][help]") {
  for (const std::vector<std::string>& args : std::vector<std::vector<std::string>>{
           {"--help"}, {"target", "--help"}, {"move", "--help"}}) {
    const Run r = run_cli(args);
    CHECK(r.exit_code == 0);
    CHECK(r.err.empty());
    for (const char* word : {"scene",
                             "R_T_B",
                             "H_T_obj",
                             "obj_T_G",
                             "F_T_G",
                             "hand_pose",
                             "solution",
                             "q_ref_deg",
                             "R_T_G",
                             "approach",
                             "retreat",
                             "reachable",
                             "q_deg",
                             "joint_margins_deg",
                             "position_error_m",
                             "rotation_error_deg",
                             "target",
                             "start_q_deg",
                             "limits",
                             "gains",
                             "--backend",
                             "--host",
                             "--log",
                             "status",
                             "reached",
                             "unreachable",
                             "aborted",
                             "rejected",
                             "duration_s",
                             "final_position_error_m",
                             "final_rotation_error_deg",
                             "max_tracking_error_m",
                             "max_commanded",
                             "alpha",
                             "zeta",
                             "limit_violations",
                             "cycles",
                             "overruns",
                             "t_s",
                             "commanded",
                             "measured",
                             "tau"})
      CHECK_THAT(r.out, Contains(word));
  }
}

#if ERGOHAND_PANDA_HAVE_FRANKA
TEST_CASE("move --backend franka without a robot: exit 1, the summary and the connection named",
          "[panda][cli][move][franka]") {
  json r = move_request();
  r.erase("start_q_deg");
  require_error(
      run_cli({"move", "--backend", "franka", "--host", "127.0.0.1"}, move_request().dump()),
      "start_q_deg", "not used by --backend franka");
  const auto t0 = std::chrono::steady_clock::now();
  const Run run =
      run_cli({"move", "--backend", "franka", "--host", "127.0.0.1", "--no-realtime"}, r.dump());
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  INFO("stdout: " << run.out << "\nstderr: " << run.err);
  CHECK(elapsed < 5.0);
  CHECK(run.exit_code == 1);
  REQUIRE(lines_of(run.out).size() == 1);
  const json s = json::parse(run.out);
  CHECK(s["status"] == "aborted");
  CHECK(s["cycles"] == 0);
  CHECK(s["final_position_error_m"].is_null());
  REQUIRE(lines_of(run.err).size() == 1);
  CHECK_THAT(run.err, StartsWith("error: franka: aborted: ") &&
                          Contains("connecting to the robot at 127.0.0.1 failed: network: "
                                   "libfranka: Connection to FCI refused"));
  CHECK_THAT(run.err, !StartsWith("error: franka: aborted: franka: "));
}
#endif

// --- handover: every bad input is exit 2 naming the field, before anything listens or moves --

namespace {

/// A handover request: the paper's person and task (as `ergohand solve` takes them, without
/// q_measured_deg), the scene of target_request() and the start posture.
json handover_request() {
  json r = json::parse(R"({
    "subject": {"stature_m": 1.83}, "side": "right",
    "impairment": {"preset": "wrist_blocked"},
    "q_nominal_deg": [0, 0, 0, 0, 90, 0, 0, 0],
    "task": {"region": {"box_min": [0.2, -0.6, 0.0], "box_max": [0.8, 0.2, 0.6]},
             "equality": {"axis": "y", "value": -0.20},
             "d_safe": 0.20, "d_elbow": 0.25, "object_in_hand": [0, 0, 0]}})");
  r["scene"] = scene();
  r["start_q_deg"] = kStartDeg;
  return r;
}

Run run_handover(const json& request, std::vector<std::string> extra = {}) {
  std::vector<std::string> args = {"handover", "--backend", "dry", "--port",
                                   "47911",    "--timeout", "2"};
  args.insert(args.end(), extra.begin(), extra.end());
  return run_cli(args, request.dump());
}

}  // namespace

TEST_CASE("handover: a bad command line is exit 2 naming the option",
          "[panda][cli][handover][error]") {
  const std::string req = handover_request().dump();
  require_error(run_cli({"handover", "--backend", "dry"}, req), "--port", "is required");
  require_error(run_cli({"handover", "--backend", "dry", "--port", "abc"}, req), "--port",
                "must be an integer in [1, 65535], got 'abc'");
  require_error(run_cli({"handover", "--backend", "dry", "--port", "70000"}, req), "--port",
                "must be an integer in [1, 65535], got '70000'");
  require_error(run_cli({"handover", "--port", "47911"}, req), "--backend", "is required");
  require_error(run_cli({"handover", "--backend", "mujoco", "--port", "47911"}, req), "--backend",
                "unknown backend 'mujoco' (expected dry, sim or franka)");
  require_error(run_handover(handover_request(), {"--host", "10.0.0.2"}), "--host",
                "is only for --backend franka");
  require_error(run_cli({"handover", "--backend", "franka", "--host", "10.0.0.2", "--port", "47911",
                         "--realtime"},
                        req),
                "--realtime",
                "is for --backend dry and sim (libfranka gives its control loop the SCHED_FIFO "
                "priority itself)");
  require_error(run_handover(handover_request(), {"--bind", "localhost"}), "--bind",
                "must be an IPv4 address such as 127.0.0.1 or 0.0.0.0, got 'localhost'");
  require_error(
      run_cli({"handover", "--backend", "dry", "--port", "47911", "--timeout", "-1"}, req),
      "--timeout", "must be a number in (0, 1e+06], got '-1'");
  require_error(run_handover(handover_request(), {"--log", "/nonexistent-dir/h.jsonl"}), "--log",
                "cannot open '/nonexistent-dir/h.jsonl' for writing: No such file or directory");
}

TEST_CASE("handover: a bad request is exit 2 naming the field", "[panda][cli][handover][error]") {
  json r = handover_request();
  r.erase("scene");
  require_error(run_handover(r), "scene", "is required");
  r = handover_request();
  r["scene"].erase("obj_T_G");
  require_error(run_handover(r), "scene.obj_T_G", "is required");
  r = handover_request();
  r.erase("impairment");
  require_error(run_handover(r), "impairment", "is required");
  r = handover_request();
  r.erase("task");
  require_error(run_handover(r), "task", "is required");
  r = handover_request();
  r["task"]["d_safe"] = -1;
  require_error(run_handover(r), "task.d_safe", "");
  r = handover_request();
  r["subject"] = {{"stature_m", 5.0}};
  require_error(run_handover(r), "subject.stature_m", "");
  r = handover_request();
  r["q_measured_deg"] = {0, 0, 0, 0, 90, 0, 0, 0};
  require_error(run_handover(r), "q_measured_deg", "comes from the stream, not from the request");
  r = handover_request();
  r.erase("start_q_deg");
  require_error(run_handover(r), "start_q_deg", "is required");
  r = handover_request();
  r["start_q_deg"] = {0, -45, 0, 0, 0, 90, 45};
  require_error(run_handover(r), "start_q_deg[3]", "joint 4 = 0 deg is outside the Panda's limits");
  r = handover_request();
  r["q_ref_deg"] = {0, 0, 0};
  require_error(run_handover(r), "q_ref_deg", "expected 7 numbers, got 3");
  r = handover_request();
  r["limits"] = {{"velocity", 5.0}};
  require_error(run_handover(r), "limits.velocity", "5 m/s is above the Panda's limit of 1.7 m/s");
  r = handover_request();
  r["solver"] = {{"max_evaluations", 0.5}};
  require_error(run_handover(r), "solver.max_evaluations", "must be an integer");
}

TEST_CASE("gains: the designed damping unless a task-space damping is given",
          "[panda][cli][move]") {
  using panda::app::read_gains;
  CHECK(read_gains(json::object()).damping_ratio == 1.0);
  CHECK(read_gains({{"gains", {{"translational_stiffness", 400}}}}).damping_ratio == 1.0);
  CHECK(read_gains({{"gains", {{"damping_ratio", 0.7}}}}).damping_ratio == 0.7);
  // A damping given is the diagonal law's: ζ = 0, that damping and the other's 2·√K.
  const panda::ImpedanceGains g = read_gains({{"gains", {{"translational_damping", 50}}}});
  CHECK(g.damping_ratio == 0.0);
  CHECK(g.translational_damping == 50.0);
  CHECK(g.rotational_damping == Approx(2.0 * std::sqrt(50.0)));
  CHECK(read_gains({{"gains", {{"rotational_damping", 3}}}}).damping_ratio == 0.0);
}

TEST_CASE("handover: bad session parameters are exit 2 naming the field",
          "[panda][cli][handover][error]") {
  json r = handover_request();
  r["session"] = {{"watchdog_s", 0.0}};
  require_error(run_handover(r), "session.watchdog_s", "0 is outside [0.005, 1]");
  r["session"] = {{"watchdog_s", 0.5}, {"abort_s", 0.2}};
  require_error(run_handover(r), "session.abort_s", "0.2 s must exceed session.watchdog_s (0.5 s)");
  r["session"] = {{"hysteresis_angle_deg", 45}};
  require_error(run_handover(r), "session.hysteresis_angle_deg", "45 is outside [0, 28.6479]");
  r["session"] = {{"max_joint_speed_deg_s", 0}};
  require_error(run_handover(r), "session.max_joint_speed_deg_s", "0 is outside (0, 5729.58]");
  r["session"] = {{"grasp_radius_m", "far"}};
  require_error(run_handover(r), "session.grasp_radius_m", "expected a number, got string");
  r["session"] = {{"grasp_force_n", 500}};
  require_error(run_handover(r), "session.grasp_force_n", "500 is outside (0, 100]");
  r["session"] = {{"arrival_tolerance_m", 0.0}};
  require_error(run_handover(r), "session.arrival_tolerance_m", "0 is outside (0, 0.05]");
  r["session"] = {{"arrival_timeout_s", 11}};
  require_error(run_handover(r), "session.arrival_timeout_s", "11 is outside [0, 10]");
  r["session"] = {{"watchdog", 0.1}};
  require_error(run_handover(r), "session.watchdog", "unknown member");
  r["session"] = 3;
  require_error(run_handover(r), "session", "expected a JSON object, got number");
  r = handover_request();
  r["calibration_samples"] = 10;
  require_error(run_handover(r), "calibration_samples",
                "only without a subject (the carrying angle is then measured from the stream)");
  r.erase("subject");
  r["calibration_samples"] = 0;
  require_error(run_handover(r), "calibration_samples", "must be an integer in [1, 10000], got 0");
}

TEST_CASE("handover: a port already in use is exit 1 naming --port, after the request passed",
          "[panda][cli][handover][error]") {
  // Hold the port with a socket of our own (UDP, 127.0.0.1, the kernel's choice of port).
  const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
  REQUIRE(fd >= 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = 0;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  REQUIRE(::bind(fd, reinterpret_cast<const sockaddr*>(&a), sizeof a) == 0);
  socklen_t len = sizeof a;
  REQUIRE(::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len) == 0);
  const std::string port = std::to_string(ntohs(a.sin_port));
  const Run r = run_cli(
      {"handover", "--backend", "dry", "--port", port, "--bind", "127.0.0.1", "--timeout", "1"},
      handover_request().dump());
  ::close(fd);
  INFO("stderr: " << r.err);
  CHECK(r.exit_code == 1);
  CHECK(r.out.empty());
  CHECK(r.err ==
        "error: --port: cannot bind UDP port " + port + " on 127.0.0.1: Address already in use\n");
}
