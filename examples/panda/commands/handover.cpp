// SPDX-License-Identifier: BSD-3-Clause
// `ergohand_panda handover` (handover.hpp; docs/cli.md, "ergohand_panda handover"; docs/online.md
// §4). Three threads: the receiver (UDP → StreamSample → TargetSolver::update →
// HandoverSession::publish), the log writer, and this one, which runs the backend's 1 kHz loop
// with a SessionSource (at SCHED_FIFO priority with --realtime).
#include "handover.hpp"

#include <ergohand/online/handover_session.hpp>
#include <ergohand/online/target_solver.hpp>
#include "../online/handover_request.hpp"
#include "../online/session_source.hpp"
#include "../online/stream_receiver.hpp"
#include "../realtime.hpp"
#include "cli/commands/stream_options.hpp"
#include "cli/io.hpp"
#include "move.hpp"

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <string>
#include <thread>

namespace ergohand::panda::app {

namespace {

using online::EventRecord;
using online::SessionClock;
using online::SessionLog;

constexpr double kInf = std::numeric_limits<double>::infinity();

/// The checked command line.
struct HandoverOptions {
  std::string backend, host, input, log;
  online::StreamOptions stream;
  double timeout_s{kInf};
  bool realtime{false};
};

HandoverOptions check_command_line(const HandoverCommandLine& cl) {
  HandoverOptions o;
  if (cl.realtime && cl.backend == "franka")
    throw Failure("--realtime",
                  "is for --backend dry and sim (libfranka gives its control loop the "
                  "SCHED_FIFO priority itself)");
  if (const std::string missing = backend_missing(cl.backend); !missing.empty())
    throw Failure("--backend", missing);
  if (cl.backend == "franka" && cl.host.empty())
    throw Failure("--host", "is required for --backend franka (the robot's address)");
  if (cl.backend != "franka" && !cl.host.empty())
    throw Failure("--host", "is only for --backend franka");
  if (!cl.has_port) throw Failure("--port", "is required (the UDP port of the MVN stream)");
  o.stream.port =
      static_cast<std::uint16_t>(cli::detail::parse_integer("--port", cl.port, 1, 65535));
  if (cl.has_bind) o.stream.bind = cli::detail::parse_ipv4("--bind", cl.bind);
  if (cl.has_timeout) o.timeout_s = cli::detail::parse_positive("--timeout", cl.timeout, 1e6);
  o.backend = cl.backend;
  o.host = cl.host;
  o.input = cl.input;
  o.log = cl.log;
  o.realtime = cl.realtime;
  return o;
}

/// The robot side's reachability check of a target: IK of the grasp and the approach pose
/// within the joint limits with the 2° margin, as `ergohand_panda target` checks it. Seeded
/// with the last reachable target's joints. Solver thread only.
class Reach {
 public:
  Reach(const Isometry3d& F_T_G, const Joints& q_ref) : F_T_G_(F_T_G), seed_(q_ref) {
    ik_.q_ref = q_ref;
  }
  bool operator()(const HandoverTargetd& t, std::string& why) {
    const Reachability at = check_reachability(t.grasp, F_T_G_, seed_, ik_);
    if (!at.reachable) {
      why = "target: " + at.message;
      return false;
    }
    IkOptions near = ik_;
    near.q_ref = at.ik.q;
    const Reachability ap = check_reachability(t.approach, F_T_G_, at.ik.q, near);
    if (!ap.reachable) {
      why = "approach: " + ap.message;
      return false;
    }
    seed_ = at.ik.q;
    return true;
  }

 private:
  Isometry3d F_T_G_;
  Joints seed_;
  IkOptions ik_;
};

/// What the receiver thread leaves for the main thread, read after it joined (and `stop`).
struct Shared {
  std::atomic<bool> stop{false};
  std::uint64_t delivered{0};       ///< complete posture samples the receiver decoded
  SolverCounters solver;            ///< of the receiver's TargetSolver
  std::string solver_error;         ///< why the TargetSolver could not be built
  online::SolveInFlight in_flight;  ///< the sample being solved, for the control thread
};

EventRecord event(double t, const char* name, const char* detail = nullptr) {
  EventRecord e;
  e.t_s = t;
  e.event = name;
  e.detail = detail;
  return e;
}

/// The receiver thread: decodes the stream, builds the TargetSolver once the model is known
/// (the request's subject, or the stream's) and re-solves every sample as it arrives, then
/// publishes the target to the control thread (lock-free; docs/online.md §4). A warm solve
/// takes a few microseconds, so solving here rather than waking a solver thread keeps a thread
/// wake-up out of the latency. Poses before the model (docs/cli.md, `handover`) are not solved.
void receiver_thread(Shared& sh, online::StreamReceiver& rx, const HandoverRequest& r,
                     HandoverSession& session, const SessionClock& clock, SessionLog* log) {
  std::unique_ptr<TargetSolver> solver;
  rx.run(
      clock, sh.stop,
      [&](const online::StreamSample& s) {
        ++sh.delivered;
        if (log) {
          online::PostureRecord p;
          p.t_s = s.arrival_s;
          p.stream_t_s = s.stream_t_s;
          p.sample = s.sample_counter;
          for (int i = 0; i < kNumJoints; ++i) p.q[static_cast<std::size_t>(i)] = s.q(i);
          log->push_posture(p);
        }
        if (!solver) return;
        sh.in_flight.begin(s.arrival_s);
        const TargetUpdate u = solver->update(PostureSample{s.arrival_s, s.q, s.stream_t_s});
        session.publish(u);
        sh.in_flight.end();
        if (log && !u.valid()) {
          EventRecord ev = event(u.arrival_s, u.plausible() ? "target_refused" : "sample_refused",
                                 u.plausible() ? to_string(u.verdict) : to_string(u.sample));
          online::set_text(ev, solver->last_reason().c_str());
          log->push_solver(ev);
        }
      },
      [&](const Anthropometryd& a) {
        if (log) {
          EventRecord ev = event(clock.now(), "model", r.subject ? "subject" : "stream");
          ev.has_value = true;
          ev.value_name = "carrying_angle_deg";
          ev.value = rad_to_deg(a.carrying_angle);
          std::snprintf(ev.text, sizeof ev.text,
                        "upper arm %.4f m, forearm %.4f m, shoulder from L5/S1 %.4f m",
                        a.elbow_from_shoulder.norm(), a.wrist_from_elbow.norm(),
                        a.shoulder_from_l5.norm());
          log->push_receiver(ev);
        }
        HandoverProblemd problem = r.problem;
        problem.arm = make_arm_model(a, r.side, r.joint_map);
        try {
          solver = std::make_unique<TargetSolver>(problem, r.scene.handover, r.session, r.solver,
                                                  Reach(r.scene.F_T_G, r.q_ref));
        } catch (const std::exception& e) {
          sh.solver_error = e.what();
          if (log) {
            EventRecord ev = event(clock.now(), "solver_failed");
            online::set_text(ev, e.what());
            log->push_solver(ev);
          }
          session.request_abort();
        }
      },
      [&](const std::string& why) {
        if (!log) return;
        EventRecord ev = event(clock.now(), "model_refused");
        online::set_text(ev, why.c_str());
        log->push_receiver(ev);
      });
  if (solver) sh.solver = solver->counters();
}

/// The backend of the command line, paced by the wall clock (the stream is live).
std::unique_ptr<Backend> make_backend(const HandoverOptions& o, const HandoverRequest& r) {
  const double max_s = std::isfinite(o.timeout_s) ? o.timeout_s + 60.0 : 3600.0;
  if (o.backend == "dry") {
    DryOptions d;
    d.F_T_G = r.scene.F_T_G;
    d.realtime = true;
    d.max_duration_s = max_s;
    return std::make_unique<DryBackend>(r.start_q, d);
  }
#if ERGOHAND_PANDA_HAVE_SIM
  if (o.backend == "sim") {
    sim::SimOptions s;
    s.model.F_T_G = r.scene.F_T_G;
    s.model.G_T_obj = r.scene.handover.obj_T_G.inverse();
    s.gains = r.gains;
    s.start_q = r.start_q;
    s.realtime = true;
    s.max_duration_s = max_s;
    return std::make_unique<sim::SimBackend>(s);
  }
#endif
#if ERGOHAND_PANDA_HAVE_FRANKA
  if (o.backend == "franka") {
    FrankaOptions f;
    f.host = o.host;
    f.F_T_G = r.scene.F_T_G;
    if (r.has_gains) {
      for (int i = 0; i < 3; ++i) {
        f.cartesian_stiffness[static_cast<std::size_t>(i)] = r.gains.translational_stiffness;
        f.cartesian_stiffness[static_cast<std::size_t>(i + 3)] = r.gains.rotational_stiffness;
      }
    }
    return std::make_unique<FrankaBackend>(f);
  }
#endif
  throw Failure("--backend", backend_missing(o.backend));
}

json number_or_null(double x) { return std::isfinite(x) ? json(x) : json(nullptr); }

}  // namespace

int run_handover_command(const HandoverCommandLine& cl) {
  // The command line, then the whole request, then the backend: all before anything listens.
  const HandoverOptions o = check_command_line(cl);
  ergohand::cli::Input in(o.input);
  const json request_json = ergohand::cli::parse_request(in.read_all());
  HandoverRequest r;
  try {
    r = read_handover_request(request_json, o.backend);
  } catch (const Error& e) {
    throw Failure(cli::request_field(e.field()), e.reason());
  }
  online::StreamOptions stream = o.stream;
  stream.side = r.side;
  stream.calibration_samples = r.calibration_samples;
  std::unique_ptr<Backend> backend = make_backend(o, r);
  // --realtime: this thread, which runs the 1 kHz loop, at the highest SCHED_FIFO priority.
  // The threads started below take the caller's policy back, and so does this one at the end.
  // On two CPUs or more it has the last one to itself: the other threads run on the rest.
  const SchedulingGuard scheduling;
  const CpuSplit cpus;
  const bool pinned = o.realtime && cpus.split();
  if (o.realtime) {
    if (const std::string why = set_fifo_priority(); !why.empty())
      throw Failure("--realtime", "cannot give the control loop SCHED_FIFO priority: " + why +
                                      " (it needs root, CAP_SYS_NICE or a real-time priority "
                                      "limit, ulimit -r; docs/online.md §4)");
    if (pinned)
      if (const std::string why = cpus.pin_control(); !why.empty())
        throw Failure("--realtime", "cannot keep the control loop on one CPU: " + why);
  }
  const auto feed_thread = [&] {  // the receiver and the log writer
    scheduling.apply();
    if (pinned) (void)cpus.pin_others();  // a refusal leaves it where the loop is: slower only
  };
  HandoverSession session(r.session, r.scene.handover.obj_T_G);
  std::unique_ptr<SessionLog> log;
  if (!o.log.empty()) {
    log = std::make_unique<SessionLog>();
    if (const std::string why = log->open(o.log); !why.empty())
      throw Failure("--log", "cannot open " + cli::quote(o.log) + " for writing: " + why);
  }
  std::unique_ptr<online::StreamReceiver> rx;
  try {
    rx = std::make_unique<online::StreamReceiver>(stream, r.subject);
  } catch (const xsens::UdpError& e) {
    throw Failure("--port", e.what(), cli::kExitInternal);
  }

  cli::install_signal_handlers();
  const SessionClock clock;
  Shared shared;
  std::atomic<bool> log_stop{false};
  std::thread writer;
  if (log)
    writer = std::thread([&] {
      feed_thread();
      log->run(log_stop);
    });
  std::thread receiver([&] {
    feed_thread();
    receiver_thread(shared, *rx, r, session, clock, log.get());
  });

  online::SessionSource source(session, clock, o.timeout_s, &cli::detail::g_stop_signal, log.get(),
                               &shared.in_flight);
  const std::string control_scheduling = scheduling_of_this_thread();
  const std::string control_cpus = cpus_of_this_thread();
  const RunSummary run = backend->run(source, nullptr);

  shared.stop.store(true);
  receiver.join();

  const online::SourceResult& res = source.result();
  const SessionCounters& c = session.counters();
  const LatencyHistogram& lat = source.latency();
  // A run the backend refused (a broken rule, the robot's reflex) did not hand over.
  std::string status = "aborted";
  if (run.status == RunStatus::Reached && res.state == SessionState::Done)
    status = "handed_over";
  else if (run.status == RunStatus::Reached && res.timed_out)
    status = "timeout";
  std::string why;
  if (status != "handed_over") {
    if (run.status != RunStatus::Reached)
      why = std::string(to_string(run.status)) + ": " + run.message;
    else if (!shared.solver_error.empty())
      why = "the solver could not start: " + shared.solver_error;
    else if (!rx->error().empty())
      why = "the stream: " + rx->error();
    else if (res.timed_out)
      why = "--timeout " + num(o.timeout_s) + " s passed in state " + to_string(res.state);
    else if (res.interrupted)
      why = "stopped by a signal in state " + std::string(to_string(res.state));
    else
      why = std::string("the session aborted: ") + to_string(res.hold);
  }
  const json summary = {{"status", status},
                        {"samples", rx->counters().samples},
                        {"rejected", shared.solver.rejected},
                        {"solves", shared.solver.solves},
                        {"replans", c.replans},
                        {"stream_gaps", c.stream_gaps},
                        {"max_gap_ms", c.max_gap_s * 1e3},
                        {"time_to_present_s", number_or_null(res.time_to_present_s)},
                        {"final_position_error_m", number_or_null(res.final_position_error_m)},
                        {"latency_us",
                         {{"p50", number_or_null(lat.quantile(0.5) * 1e6)},
                          {"p99", number_or_null(lat.quantile(0.99) * 1e6)}}},
                        {"overruns", static_cast<std::uint64_t>(run.overruns) + c.overruns}};

  if (log) {
    log_stop.store(true, std::memory_order_release);
    writer.join();
    const online::StreamCounters& sc = rx->counters();
    json end = summary;
    end["event"] = "summary";
    end["t_s"] = clock.now();
    end["stream"] = {{"datagrams", sc.datagrams},
                     {"rejected_datagrams", sc.rejected_datagrams},
                     {"stale", sc.stale},
                     {"before_model", sc.before_model},
                     {"partial_body", sc.partial_body},
                     {"calibration", sc.calibration},
                     {"delivered", shared.delivered},
                     {"skipped", shared.delivered - shared.solver.samples}};
    end["log_dropped"] = log->dropped();
    end["scheduling"] = control_scheduling;
    end["control_cpus"] = control_cpus;
    end["solve_waits"] = {{"cycles", source.solve_waits().cycles},
                          {"max_us", source.solve_waits().max_s * 1e6}};
    if (!why.empty()) end["message"] = why;
    log->write_line(end.dump());
    if (!log->close())
      throw Failure("--log", "cannot write " + cli::quote(o.log), cli::kExitInternal);
  }
  ergohand::cli::Output(std::string()).write_line(summary);
  if (status == "handed_over") return cli::kExitOk;
  throw Failure("session", status + ": " + why, cli::kExitInternal);
}

}  // namespace ergohand::panda::app
