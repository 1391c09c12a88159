// SPDX-License-Identifier: BSD-3-Clause
// The rules of docs/cli.md that every command shares, against the built binary: a table of bad
// inputs (one row per case, every command), read errors, request size, duplicate keys,
// quoting, plausibility ranges, whole answer lines under SIGTERM, determinism, and the
// documented `status` / `path` values against --help and the library.
#include <ergohand/core.hpp>
#include "../examples/cli/json/fields.hpp"
#include "../examples/cli/json/parse.hpp"
#include "../examples/cli/json/write.hpp"
#include "helpers/cli_runner.hpp"

#include <catch2/catch.hpp>
#include <fcntl.h>
#include <nlohmann/json.hpp>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <limits>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#ifndef ERGOHAND_SOURCE_DIR
#error "ERGOHAND_SOURCE_DIR must name the source tree (for docs/cli.md)"
#endif

namespace {

using nlohmann::json;
using namespace ergohand::test;

json fk_request() {
  return json::parse(R"({"subject": {"stature_m": 1.83}, "q_deg": [0, 0, 0, 0, 90, 0, 0, 0]})");
}

json solve_request() {
  return json::parse(R"({
    "subject": {"stature_m": 1.83},
    "impairment": {"preset": "wrist_blocked"},
    "q_measured_deg": [5, 10, 30, 0, 60, 0, 10, -5],
    "task": {"region": {"box_min": [0.2, -0.6, 0.0], "box_max": [0.8, 0.2, 0.6]},
             "equality": {"axis": "y", "value": -0.20}}})");
}

json plan_request() {
  return json::parse(R"({"start": {"position": [0.3, 0.0, 0.5], "quaternion_wxyz": [0, 1, 0, 0]},
    "target": {"position": [0.6, 0.2, 0.3], "quaternion_wxyz": [0, 0.8, 0.6, 0]}})");
}

/// `base` with the value at the JSON pointer `pointer` replaced.
json with(json base, const char* pointer, json value) {
  base[json::json_pointer(pointer)] = std::move(value);
  return base;
}

json vector_subject(double scale) {
  return {{"shoulder_from_l5", {0.0, -0.19 * scale, 0.47 * scale}},
          {"elbow_from_shoulder", {0.0, 0.0, -0.31}},
          {"wrist_from_elbow", {0.0, 0.0, -0.26}}};
}

const char* const kCsvHeader = "t,q1_deg,q2_deg,q3_deg,q4_deg,q5_deg,q6_deg,q7_deg,q8_deg\n";

/// One rejected run: exit code, nothing on stdout, one stderr line "error: <field>: ..." of at
/// most 1000 bytes before its newline.
void require_error(const Run& r, int exit_code, const std::string& field) {
  INFO("stdout: " << r.out.substr(0, 300) << "\nstderr: " << r.err.substr(0, 300));
  CHECK(r.exit_code == exit_code);
  CHECK(r.out.empty());
  const std::vector<std::string> lines = lines_of(r.err);
  REQUIRE(lines.size() == 1);
  CHECK(r.err.back() == '\n');
  CHECK(lines[0].rfind("error: " + field + ": ", 0) == 0);
  CHECK(lines[0].size() <= 1000);
}

/// The text of docs/cli.md.
std::string cli_doc() {
  std::ifstream in(std::string(ERGOHAND_SOURCE_DIR) + "/docs/cli.md");
  REQUIRE(in);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

/// Every "quoted" word in `text`.
std::set<std::string> quoted_words(const std::string& text) {
  std::set<std::string> words;
  const std::regex word("\"([a-z_]+)\"");
  for (auto it = std::sregex_iterator(text.begin(), text.end(), word); it != std::sregex_iterator();
       ++it)
    words.insert((*it)[1]);
  return words;
}

/// The part of `text` from the line starting with `start` (after leading blanks) to the next
/// line that starts, after the same indentation, with `next` (or the end).
std::string entry(const std::string& text, const std::string& start, const std::string& next) {
  const std::size_t a = text.find(start);
  REQUIRE(a != std::string::npos);
  const std::size_t b = text.find(next, a + start.size());
  return text.substr(a, b == std::string::npos ? std::string::npos : b - a);
}

/// Waits (up to 20 s) until process `pid` catches `sig`, i.e. has installed its handler.
void wait_for_handler(pid_t pid, int sig) {
  for (int i = 0; i < 2000; ++i) {
    std::ifstream status("/proc/" + std::to_string(pid) + "/status");
    for (std::string line; std::getline(status, line);)
      if (line.rfind("SigCgt:", 0) == 0 &&
          ((std::stoull(line.substr(7), nullptr, 16) >> (sig - 1)) & 1u))
        return;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  FAIL("the child never installed its handler for signal " << sig);
}

}  // namespace

TEST_CASE("contract: every command rejects bad input with its exit code and field",
          "[cli][errors][contract]") {
  struct Case {
    const char* name;
    std::vector<std::string> args;
    std::string input;
    int exit_code;
    std::string field;
  };
  // Static: GENERATE runs the body once per case, and building the 16 MiB request alone takes
  // most of a second under the sanitizers.
  static const std::string long_value(1 << 20, 'x');
  static const std::string oversized = std::string((16u << 20) + 16, ' ') + fk_request().dump();
  static const std::string dup_top = R"({"subject": {"stature_m": 1.8}, "q_deg": [0,0,0,0,0,0,0,0],
                                  "q_deg": [0,0,0,0,0,0,0,0]})";
  static const std::string dup_nested =
      R"({"subject": {"stature_m": 1.8, "stature_m": 1.7}, "q_deg": [0,0,0,0,0,0,0,0]})";
  static const TempFile rec(std::string(kCsvHeader) + "0,0,0,0,0,90,0,0,0\n0.01,0,0,0,0,x,0,0,0\n");
  static const std::vector<Case> cases = {
      // Command line, every command.
      {"no command", {}, "", 2, "command"},
      {"unknown command", {"inverse"}, "", 2, "command"},
      {"fk unknown option", {"fk", "--frobnicate"}, "", 2, "--frobnicate"},
      {"fk unexpected argument", {"fk", "extra"}, "", 2, "command"},
      {"solve option without value", {"solve", "--input"}, "", 2, "--input"},
      {"solve --output= empty", {"solve", "--output="}, "", 2, "--output"},
      {"plan --csv with --batch", {"plan", "--csv", "--batch"}, plan_request().dump(), 2, "--csv"},
      {"fk --csv", {"fk", "--csv"}, fk_request().dump(), 2, "--csv"},
      {"metrics --batch", {"metrics", "--batch"}, "", 2, "--batch"},
      {"metrics bad filter", {"metrics", "--filter", "median:5"}, "", 2, "--filter"},
      {"mvnx without file", {"mvnx"}, "", 2, "file"},
      {"mvnx bad side", {"mvnx", "a.mvnx", "--side", "up"}, "", 2, "--side"},
      {"listen bad port", {"listen", "--port", "0"}, "", 2, "--port"},
      {"listen unknown option", {"listen", "--bogus"}, "", 2, "--bogus"},
      {"replay without file", {"replay"}, "", 2, "file"},
      {"replay bad speed", {"replay", "x.mvnx", "--speed", "0"}, "", 2, "--speed"},
      {"report unknown option", {"report", "--bogus"}, "", 2, "--bogus"},
      {"report bad kind", {"report", "--kind", "pdf"}, "", 2, "--kind"},
      {"report --svg not a directory", {"report", "--svg", "/nonexistent/x"}, "", 2, "--svg"},
      {"stats unknown option", {"stats", "--bogus"}, "", 2, "--bogus"},
      {"study unexpected argument", {"study", "extra"}, "", 2, "command"},
      // Files that are directories.
      {"fk --input DIR", {"fk", "--input", "/"}, "", 2, "--input"},
      {"solve --batch --input DIR", {"solve", "--batch", "--input", "/"}, "", 2, "--input"},
      {"plan --input DIR", {"plan", "--input", "/"}, "", 2, "--input"},
      {"metrics --input DIR", {"metrics", "--input", "/"}, "", 2, "--input"},
      {"report --input DIR", {"report", "--input", "/"}, "", 2, "--input"},
      {"stats --input DIR", {"stats", "--input", "/"}, "", 2, "--input"},
      {"study --input DIR", {"study", "--input", "/"}, "", 2, "--input"},
      {"mvnx DIR", {"mvnx", "/"}, "", 2, "file"},
      // Malformed, oversized and duplicate-key requests.
      {"fk malformed", {"fk"}, "{", 2, "input"},
      {"fk oversized request", {"fk"}, oversized, 2, "input"},
      {"fk duplicate key", {"fk"}, dup_top, 2, "q_deg"},
      {"fk nested duplicate key", {"fk"}, dup_nested, 2, "subject.stature_m"},
      {"solve 1e999", {"solve"}, R"({"alpha": 1e999})", 2, "alpha"},
      {"plan duplicate key", {"plan"}, R"({"rate_hz": 1, "rate_hz": 2})", 2, "rate_hz"},
      {"metrics bad cell", {"metrics", "--input", rec.path()}, "", 2, "line 3"},
      {"report malformed", {"report"}, "{", 2, "input"},
      {"stats malformed", {"stats"}, "{", 2, "input"},
      {"stats duplicate key", {"stats"}, R"({"csv": "a", "csv": "b"})", 2, "csv"},
      {"stats without csv", {"stats"}, R"({"metrics": ["T_f"]})", 2, "csv"},
      {"stats missing csv file",
       {"stats"},
       R"({"csv": "/nonexistent/trials.csv", "metrics": ["T_f"]})",
       2,
       "csv"},
      {"study malformed", {"study"}, "{", 2, "input"},
      {"study duplicate key", {"study"}, R"({"seed": 1, "seed": 2})", 2, "seed"},
      {"study zero repetitions", {"study"}, R"({"repetitions": 0})", 2, "repetitions"},
      // A long offending value is quoted, not echoed (the line stays under 1000 bytes).
      {"fk long side", {"fk"}, with(fk_request(), "/side", long_value).dump(), 2, "side"},
      {"solve long preset",
       {"solve"},
       with(solve_request(), "/impairment/preset", long_value).dump(),
       2,
       "impairment.preset"},
      {"plan long preset",
       {"plan"},
       with(plan_request(), "/limits", {{"preset", long_value}}).dump(),
       2,
       "limits.preset"},
      // (An argument is at most 128 KiB long on Linux.)
      {"long option name",
       {"fk", "--" + long_value.substr(0, 100000)},
       "",
       2,
       "--" + long_value.substr(0, 98) + "..."},
      // Plausibility ranges (docs/model.md §7, docs/cli.md): a 1000 km arm is not a person.
      {"fk segment of 1e200 m",
       {"fk"},
       with(fk_request(), "/subject", vector_subject(1e200)).dump(),
       2,
       "subject.shoulder_from_l5"},
      {"solve segment of 1e200 m",
       {"solve"},
       with(solve_request(), "/subject", vector_subject(1e200)).dump(),
       2,
       "subject.shoulder_from_l5"},
      {"solve alpha 1e300", {"solve"}, with(solve_request(), "/alpha", 1e300).dump(), 2, "alpha"},
      {"solve d_safe 1e9",
       {"solve"},
       with(solve_request(), "/task/d_safe", 1e9).dump(),
       2,
       "task.d_safe"},
      {"solve max_time_s 0",
       {"solve"},
       with(solve_request(), "/solver", {{"max_time_s", 0}}).dump(),
       2,
       "solver.max_time_s"},
      {"solve max_evaluations 0.5",
       {"solve"},
       with(solve_request(), "/solver", {{"max_evaluations", 0.5}}).dump(),
       2,
       "solver.max_evaluations"},
      {"plan target 1e300 m away",
       {"plan"},
       with(plan_request(), "/target/position", {1e300, 0, 0}).dump(),
       2,
       "target.position"},
      {"plan --csv target 1e300 m away",
       {"plan", "--csv"},
       with(plan_request(), "/target/position", {0, 1e300, 0}).dump(),
       2,
       "target.position"},
  };
  const std::size_t k = GENERATE_COPY(range(std::size_t{0}, cases.size()));
  const Case& c = cases[k];
  INFO("case " << k << ": " << c.name);
  require_error(run_cli(c.args, c.input), c.exit_code, c.field);
}

TEST_CASE("contract: stdin that cannot be read is invalid input naming input",
          "[cli][errors][contract]") {
  SECTION("stdin a directory") {
    for (const std::vector<std::string>& args : std::vector<std::vector<std::string>>{
             {"fk"}, {"solve", "--batch"}, {"plan"}, {"plan", "--csv"}, {"metrics"}}) {
      INFO(args.front());
      require_error(run_cli_with(args, "", Stdin{"/", false}), 2, "input");
    }
  }
  SECTION("stdin closed") {
    for (const std::vector<std::string>& args :
         std::vector<std::vector<std::string>>{{"fk"}, {"solve", "--batch"}, {"metrics"}}) {
      INFO(args.front());
      require_error(run_cli_with(args, "", Stdin{"", true}), 2, "input");
    }
  }
}

TEST_CASE("contract: a batch answers an oversized or duplicate-key line in place",
          "[cli][batch][contract]") {
  const std::string good = fk_request().dump();
  const std::string input = good + "\n" + std::string((16u << 20) + 1, ' ') + "\n" + good + "\n" +
                            R"({"side": "left", "side": "right"})" + "\n" + good + "\n";
  const Run r = run_cli({"fk", "--batch"}, input);
  CHECK(r.exit_code == 2);
  CHECK(r.err.empty());
  const std::vector<std::string> lines = lines_of(r.out);
  REQUIRE(lines.size() == 5);
  for (std::size_t i : {0u, 2u, 4u}) CHECK(json::parse(lines[i]).contains("wrist"));
  const json big = json::parse(lines[1]), dup = json::parse(lines[3]);
  CHECK(big.at("status") == "invalid_input");
  CHECK(big.at("field") == "input");
  CHECK_THAT(big.at("error").get<std::string>(), Catch::Contains("16 MiB"));
  CHECK(dup.at("field") == "side");
  CHECK_THAT(dup.at("error").get<std::string>(), Catch::Contains("duplicate key 'side'"));
}

TEST_CASE("contract: SIGTERM never leaves half an answer on stdout", "[cli][signals][contract]") {
  // 16 faces make each answer longer than a pipe's atomic 4096 bytes; a reader that pauses
  // lets the pipe fill, so the tool is blocked inside an answer when SIGTERM arrives.
  json request = solve_request();
  json faces = {{1, 0, 0, 0.8},  {-1, 0, 0, -0.2}, {0, 1, 0, 0.2},
                {0, -1, 0, 0.6}, {0, 0, 1, 0.6},   {0, 0, -1, 0.0}};
  for (int i = 0; faces.size() < 16; ++i) faces.push_back({1, 1, 0, 1.5 + 0.1 * i});
  request["task"]["region"] = {{"halfspaces", faces}};
  std::string input;
  for (int i = 0; i < 400; ++i) input += request.dump() + "\n";
  TempFile in(input);

  int pipe_fd[2];
  REQUIRE(pipe(pipe_fd) == 0);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, in.path().c_str(), O_RDONLY, 0);
  posix_spawn_file_actions_adddup2(&actions, pipe_fd[1], 1);
  posix_spawn_file_actions_addclose(&actions, pipe_fd[0]);
  posix_spawn_file_actions_addopen(&actions, 2, "/dev/null", O_WRONLY, 0);
  const pid_t pid = spawn_cli({"solve", "--batch"}, actions);
  close(pipe_fd[1]);

  wait_for_handler(pid, SIGTERM);
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));  // not reading: the pipe fills
  REQUIRE(kill(pid, SIGTERM) == 0);
  std::string out;
  char buf[65536];
  for (ssize_t n; (n = read(pipe_fd[0], buf, sizeof buf)) != 0;) {
    if (n < 0 && errno == EINTR) continue;
    REQUIRE(n > 0);
    out.append(buf, static_cast<std::size_t>(n));
  }
  close(pipe_fd[0]);
  int status = 0;
  REQUIRE(waitpid(pid, &status, 0) == pid);
  REQUIRE(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 128 + SIGTERM);
  REQUIRE(!out.empty());
  CHECK(out.back() == '\n');
  const std::vector<std::string> lines = lines_of(out);
  CHECK(lines.size() < 400);  // stopped early
  REQUIRE(lines.front().size() > 4096);
  for (const std::string& line : lines) CHECK(json::parse(line).at("status") == "optimal");
}

TEST_CASE("contract: SIGINT while waiting for the request exits 130 with one line",
          "[cli][signals][contract]") {
  int in_fd[2];
  REQUIRE(pipe(in_fd) == 0);  // the write end stays open: the tool waits for its request
  TempFile out, err;
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, in_fd[0], 0);
  posix_spawn_file_actions_addclose(&actions, in_fd[1]);
  posix_spawn_file_actions_addopen(&actions, 1, out.path().c_str(), O_WRONLY | O_TRUNC, 0);
  posix_spawn_file_actions_addopen(&actions, 2, err.path().c_str(), O_WRONLY | O_TRUNC, 0);
  const pid_t pid = spawn_cli({"fk"}, actions);
  close(in_fd[0]);
  wait_for_handler(pid, SIGINT);
  REQUIRE(kill(pid, SIGINT) == 0);
  int status = 0;
  REQUIRE(waitpid(pid, &status, 0) == pid);
  close(in_fd[1]);
  REQUIRE(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 128 + SIGINT);
  CHECK(out.read().empty());
  CHECK_THAT(err.read(), Catch::StartsWith("error: signal: stopped by SIGINT"));
}

TEST_CASE("contract: answers do not depend on the machine's load by default",
          "[cli][solve][contract]") {
  // Without a "solver" block the solve is bounded by evaluations only: the same request gives
  // the same answer (but for the measured wall time), and max_time only when a budget is asked.
  json a = json::parse(run_cli({"solve"}, solve_request().dump()).out);
  json b = json::parse(run_cli({"solve"}, solve_request().dump()).out);
  a.erase("solve_time_us");
  b.erase("solve_time_us");
  CHECK(a == b);
  CHECK(a.at("status") == "optimal");
  const Run tiny =
      run_cli({"solve"}, with(solve_request(), "/solver", {{"max_time_s", 1e-9}}).dump());
  REQUIRE(tiny.exit_code == 0);
  CHECK(json::parse(tiny.out).at("status") == "max_time");
}

TEST_CASE("contract: plan's last sample is the target, also 900 m away", "[cli][plan][contract]") {
  for (const double x : {0.6, 900.0}) {
    const json request =
        with(with(plan_request(), "/target/position", {x, 0.2, 0.3}), "/rate_hz", 0.5);
    const Run r = run_cli({"plan"}, request.dump());
    INFO("target x " << x << ": " << r.err);
    REQUIRE(r.exit_code == 0);
    const json samples = json::parse(r.out).at("samples");
    REQUIRE(samples.size() >= 2);
    const json& last = samples.back();
    CHECK(last[1].get<double>() == Approx(x).epsilon(1e-12));
    CHECK(last[2].get<double>() == Approx(0.2).epsilon(1e-12));
    CHECK(last[3].get<double>() == Approx(0.3).epsilon(1e-12));
  }
}

TEST_CASE("contract: no numeric answer field is null", "[cli][contract]") {
  for (const auto& [command, request] : std::vector<std::pair<std::string, json>>{
           {"fk", fk_request()}, {"solve", solve_request()}, {"plan", plan_request()}}) {
    const Run r = run_cli({command}, request.dump());
    INFO(command << ": " << r.err);
    REQUIRE(r.exit_code == 0);
    CHECK(r.out.find("null") == std::string::npos);
  }
}

TEST_CASE("docs/cli.md lists the status and path values that --help and the library give",
          "[cli][help][contract]") {
  const std::string doc = cli_doc();
  const std::string help = run_cli({"solve", "--help"}).out;
  std::set<std::string> help_status = quoted_words(entry(help, "  status ", "  q_deg "));
  help_status.erase("error");  // the fields of an invalid_input answer, not statuses
  help_status.erase("field");
  const std::set<std::string> help_path = quoted_words(entry(help, "  path ", "  constraints "));
  const std::set<std::string> doc_status = quoted_words(entry(doc, "* `status`:", "\n* "));
  const std::set<std::string> doc_path = quoted_words(entry(doc, "* `attempts` and `path`", "\n"));
  std::set<std::string> lib_status, lib_path;
  using ergohand::SolvePath;
  using ergohand::Status;
  for (Status s : {Status::Optimal, Status::Infeasible, Status::InvalidInput, Status::MaxTime,
                   Status::MaxEvaluations, Status::SolverFailure})
    lib_status.insert(ergohand::to_string(s));
  // None is never answered: invalid input is an error.
  for (SolvePath p : {SolvePath::Slsqp, SolvePath::Auglag, SolvePath::SlsqpRestart, SolvePath::Sqp,
                      SolvePath::SqpRestart})
    lib_path.insert(ergohand::to_string(p));
  CHECK(help_status == lib_status);
  CHECK(doc_status == lib_status);
  CHECK(help_path == lib_path);
  CHECK(doc_path == lib_path);
  // Every command is implemented: nothing is documented as "rejected" or "planned".
  CHECK(doc.find("not implemented") == std::string::npos);
  CHECK(doc.find("Planned") == std::string::npos);
}

TEST_CASE("contract: a non-finite number is an internal error naming the field, not null",
          "[cli][contract]") {
  using ergohand::cli::Failure;
  ergohand::cli::json answer = {{"status", "optimal"}, {"constraints", {{{"value", 0.25}}}}};
  CHECK_NOTHROW(ergohand::cli::require_finite(answer));
  answer["constraints"][0]["value"] = std::numeric_limits<double>::quiet_NaN();
  try {
    ergohand::cli::require_finite(answer);
    FAIL("a NaN passed");
  } catch (const Failure& f) {
    CHECK(f.exit_code() == 1);
    CHECK(f.field() == "internal");
    CHECK(f.reason() == "the answer field constraints[0].value is not a finite number");
  }
  answer["constraints"][0]["value"] = std::numeric_limits<double>::infinity();
  CHECK_THROWS_AS(ergohand::cli::require_finite(answer), Failure);
}

TEST_CASE("contract: one table renames library fields to request paths", "[cli][contract]") {
  using ergohand::cli::request_field;
  CHECK(request_field("stature") == "subject.stature_m");
  CHECK(request_field("carrying_angle") == "subject.carrying_angle_deg");
  CHECK(request_field("shoulder_from_l5") == "subject.shoulder_from_l5");
  CHECK(request_field("q_measured[3]") == "q_measured_deg[3]");
  CHECK(request_field("zeta") == "zeta_deg");
  CHECK(request_field("warm_start") == "warm_start_deg");
  CHECK(request_field("options.max_time_s") == "solver.max_time_s");
  CHECK(request_field("via[1].orientation") == "via[1].quaternion_wxyz");
  CHECK(request_field("target.orientation") == "target.quaternion_wxyz");
  // Request paths and names without an entry are unchanged.
  for (const char* same : {"alpha", "task.d_safe", "impairment.diagonal[6]", "subject.stature_m",
                           "q_measured_deg[3]", "start.velocity", "zeta_degrees", "optionsX"})
    CHECK(request_field(same) == same);
}

TEST_CASE("contract: quoted values are cut at 100 bytes, not inside a UTF-8 character",
          "[cli][contract]") {
  using ergohand::cli::excerpt;
  using ergohand::cli::quote;
  CHECK(quote("up") == "'up'");
  CHECK(quote(std::string(100, 'a')) == "'" + std::string(100, 'a') + "'");
  CHECK(quote(std::string(101, 'a')) == "'" + std::string(100, 'a') + "...'");
  // "é" is two bytes: a cut after byte 100 would split the one at bytes 100-101.
  const std::string text = std::string(99, 'a') + "\xc3\xa9" + "bbb";
  CHECK(excerpt(text) == std::string(99, 'a') + "...");
  const std::string line = ergohand::cli::error_line("field", std::string(5000, 'x') + "\n");
  CHECK(line.size() == 1000 + 1);  // with the "..." and the newline
  CHECK(line.find('\n') == line.size() - 1);
}
