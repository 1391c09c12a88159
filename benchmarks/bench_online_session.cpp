// SPDX-License-Identifier: BSD-3-Clause
// The online handover's real-time figures (issue 13 §3; docs/online.md §5, docs/performance.md
// "The online session end to end"): `ergohand_panda handover --backend sim` runs for --duration
// seconds (default 60) against a synthetic MVN user (tests/helpers/synthetic_user.hpp) streamed
// over loopback at --rate Hz (default 240). The user sways a little (±2° at the trunk and shoulder,
// 0.5 Hz), so that every sample is re-solved, and never takes the object: the robot approaches,
// presents and holds until --timeout ends the session. The program's summary line carries the
// latency (a sample's arrival to the control cycle that first uses its target, p50 and p99) and
// the overruns (control cycles that started after their millisecond).
//
// Not a Google Benchmark: one wall-clock session of a child process, not a repeated function.
// The peer, run after the session for as long: an empty loop paced by the same CyclePacer as the
// sim and dry backends. Its late cycles are the machine's floor: no 1 kHz user-space loop on it
// can have fewer overruns ("machine": cycles late by more than 0.1, 0.5 and 1 ms, the worst).
// Prints one JSON line: the session's summary, the peer's, and "pass" (p99 <= 1000 us and 0
// overruns).
// Exit 0 when the session ran (whatever "pass" says), 1 when it could not be run.
//
// The streamer's clock runs --drift-ppm (default 20) fast, as the MVN PC's crystal differs
// from the robot PC's: with both on one clock, each sample would arrive at one of a few fixed
// phases of the 1 ms cycle, set by the start, and the latency's p99 would depend on where
// they fell. 20 ppm moves the phase by 1.2 ms in a minute: every phase occurs.
// --realtime passes --realtime to the program (the control loop at SCHED_FIFO priority) and
// runs the peer at that priority too.
//
//   bench_online_session [--duration S] [--rate HZ] [--drift-ppm D] [--backend sim|dry]
//                        [--log FILE] [--realtime]
#include <ergohand/anthropometry.hpp>
#include <ergohand/types.hpp>
#include "backend.hpp"
#include "helpers/synthetic_user.hpp"
#include "helpers/udp_ports.hpp"
#include "realtime.hpp"

#include <fcntl.h>
#include <nlohmann/json.hpp>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#ifndef ERGOHAND_PANDA_PATH
#error "ERGOHAND_PANDA_PATH must name the ergohand_panda binary"
#endif

extern char** environ;

namespace {

using namespace ergohand;
using nlohmann::json;

/// Runs an empty 1 kHz loop paced by panda::CyclePacer for `seconds` and counts how late its
/// cycles started: what the machine itself costs every real-time loop on it.
json pacing_floor(double seconds) {
  using Clock = std::chrono::steady_clock;
  panda::CyclePacer pacer;
  const long cycles = std::lround(seconds / panda::kControlPeriod);
  long late_100us = 0, late_500us = 0, late_1ms = 0, overruns = 0;
  double worst_us = 0;
  const Clock::time_point start = Clock::now();
  for (long k = 0; k < cycles; ++k) {
    if (pacer.wait(k) > 0.0) ++overruns;
    const double late_us =
        std::chrono::duration<double, std::micro>(
            Clock::now() - start -
            std::chrono::duration<double>(static_cast<double>(k) * panda::kControlPeriod))
            .count();
    late_100us += late_us > 100.0;
    late_500us += late_us > 500.0;
    late_1ms += late_us > 1000.0;
    worst_us = std::max(worst_us, late_us);
  }
  return {{"cycles", cycles},
          {"overruns", overruns},
          {"late_over_100us", late_100us},
          {"late_over_500us", late_500us},
          {"late_over_1ms", late_1ms},
          {"worst_late_us", worst_us}};
}

std::string temp_path(const char* what) {
  char name[64];
  std::snprintf(name, sizeof name, "/tmp/ergohand_bench_%s_XXXXXX", what);
  const int fd = mkstemp(name);
  if (fd < 0) return "";
  ::close(fd);
  return name;
}

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

int fail(const std::string& why) {
  std::cerr << "bench_online_session: " << why << '\n';
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  double duration_s = 60.0, rate_hz = 240.0, drift_ppm = 20.0;
  std::string backend = "sim", log;
  bool realtime = false;
  for (int i = 1; i < argc; i += 2) {
    const std::string k = argv[i];
    if (k == "--realtime") {
      realtime = true;
      --i;  // a flag: no value
      continue;
    }
    if (i + 1 >= argc) return fail("option " + k + " needs a value");
    const std::string v = argv[i + 1];
    if (k == "--duration")
      duration_s = std::atof(v.c_str());
    else if (k == "--rate")
      rate_hz = std::atof(v.c_str());
    else if (k == "--drift-ppm")
      drift_ppm = std::atof(v.c_str());
    else if (k == "--backend")
      backend = v;
    else if (k == "--log")
      log = v;
    else
      return fail("unknown option " + k);
  }
  if (!(duration_s > 0 && rate_hz > 0)) return fail("--duration and --rate must be positive");
  if (!(std::abs(drift_ppm) <= 1000.0)) return fail("--drift-ppm must be in [-1000, 1000]");

  // The request of tests/test_cli_panda_handover.cpp (scenario 1) with the comfort limits.
  const double s = std::sqrt(0.5);
  const json pose_b = {{"position", {1.0, 0.0, -0.3}}, {"quaternion_wxyz", {0.0, 0.0, 0.0, 1.0}}};
  const json grip = {{"position", {0.0, 0.0, 0.0}}, {"quaternion_wxyz", {s, 0.0, -s, 0.0}}};
  const json request = {{"subject", {{"stature_m", 1.83}, {"carrying_angle_deg", 10.0}}},
                        {"impairment", {{"preset", "wrist_blocked"}}},
                        {"task",
                         {{"region", {{"box_min", {0.2, -0.6, 0.0}}, {"box_max", {0.8, 0.2, 0.6}}}},
                          {"equality", {{"axis", "y"}, {"value", -0.20}}}}},
                        {"scene", {{"R_T_B", pose_b}, {"obj_T_G", grip}}},
                        {"start_q_deg", {0, -45, 0, -135, 0, 90, 45}}};
  const std::string input = temp_path("request"), out = temp_path("out"), err = temp_path("err");
  const bool temp_log = log.empty();
  if (temp_log) log = temp_path("log");
  {
    std::ofstream f(input);
    f << request.dump();
  }
  const std::uint16_t port = test::free_udp_port();
  char timeout[32];
  std::snprintf(timeout, sizeof timeout, "%g", duration_s);
  std::vector<std::string> args{ERGOHAND_PANDA_PATH,
                                "handover",
                                "--backend",
                                backend,
                                "--port",
                                std::to_string(port),
                                "--bind",
                                "127.0.0.1",
                                "--input",
                                input,
                                "--log",
                                log,
                                "--timeout",
                                timeout};
  if (realtime) args.emplace_back("--realtime");
  std::vector<char*> argv_c;
  for (std::string& a : args) argv_c.push_back(a.data());
  argv_c.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 1, out.c_str(), O_WRONLY | O_TRUNC, 0);
  posix_spawn_file_actions_addopen(&actions, 2, err.c_str(), O_WRONLY | O_TRUNC, 0);
  pid_t pid = 0;
  const int spawned =
      posix_spawn(&pid, ERGOHAND_PANDA_PATH, &actions, nullptr, argv_c.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (spawned != 0) return fail("cannot start " + std::string(ERGOHAND_PANDA_PATH));
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (!test::udp_port_bound(port)) {
    int status = 0;
    if (std::chrono::steady_clock::now() > give_up || ::waitpid(pid, &status, WNOHANG) == pid)
      return fail("handover did not bind its port: " + read_file(err));
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }

  const test::SyntheticBody body(from_stature(1.83, Side::Right, deg_to_rad(10.0)));
  JointVectord q0;
  q0 << 5, 10, 30, 5, 60, 10, 10, -5;
  q0 = deg_to_rad(q0);
  test::StreamSchedule schedule;
  // The MVN PC's clock, not the robot PC's: it runs drift_ppm fast.
  schedule.rate_hz = rate_hz * (1.0 + drift_ppm * 1e-6);
  schedule.duration_s = duration_s + 5.0;  // longer than the session
  test::MvnStreamer streamer(
      body,
      [q0](double t) {
        JointVectord q = q0;
        const double sway = deg_to_rad(2.0) * std::sin(2 * kPi<double> * 0.5 * t);
        q(0) += sway;
        q(2) += sway;
        return q;
      },
      schedule, port);
  streamer.start();
  int status = 0;
  ::waitpid(pid, &status, 0);
  streamer.stop();
  streamer.join();
  std::string last;
  {
    std::istringstream is(read_file(out));
    for (std::string line; std::getline(is, line);)
      if (!line.empty()) last = line;
  }
  if (last.empty()) return fail("no summary line; stderr: " + read_file(err));
  json summary = json::parse(last, nullptr, false);
  if (summary.is_discarded()) return fail("the summary is not JSON: " + last);
  const json& p99 = summary["latency_us"]["p99"];
  summary["pass"] = p99.is_number() && p99.get<double>() <= 1000.0 && summary["overruns"] == 0;
  summary["duration_s"] = duration_s;
  summary["rate_hz"] = rate_hz;
  summary["drift_ppm"] = drift_ppm;
  summary["backend"] = backend;
  summary["samples_sent"] = streamer.counts().samples;
  summary["realtime"] = realtime;
  {
    // The log's summary line says how the control loop was scheduled.
    std::istringstream is(read_file(log));
    std::string end;
    for (std::string line; std::getline(is, line);)
      if (line.find("\"event\":\"summary\"") != std::string::npos) end = line;
    const json e = json::parse(end, nullptr, false);
    for (const char* k : {"scheduling", "control_cpus", "solve_waits"})
      summary[k] = e.is_object() && e.contains(k) ? e[k] : json();
  }
  {
    // The peer at the session's scheduling: with --realtime, at SCHED_FIFO on the last CPU.
    const panda::SchedulingGuard scheduling;
    const panda::CpuSplit cpus;
    if (realtime) {
      if (const std::string why = panda::set_fifo_priority(); !why.empty())
        return fail("--realtime: cannot raise the peer loop: " + why);
      if (cpus.split())
        if (const std::string why = cpus.pin_control(); !why.empty())
          return fail("--realtime: cannot keep the peer loop on one CPU: " + why);
    }
    summary["machine"] = pacing_floor(duration_s);
  }
  std::cout << summary.dump() << '\n';
  std::remove(input.c_str());
  std::remove(out.c_str());
  std::remove(err.c_str());
  if (temp_log) std::remove(log.c_str());
  return 0;
}
