// SPDX-License-Identifier: BSD-3-Clause
// The `ergohand_panda` executable (docs/panda.md §9): `target` (where the gripper must be and
// whether the Panda reaches it) and `move --backend dry|sim|franka` (the handover move). JSON
// in, JSON out, with the conventions of `ergohand` (docs/cli.md): exit 0 / 2 / 1, one
// `error: <field>: <reason>` line on stderr, nothing on stdout for bad input.
#include "cli/failure.hpp"
#include "cli/io.hpp"
#include "commands/handover.hpp"
#include "commands/move.hpp"
#include "commands/target.hpp"

#include <CLI/CLI.hpp>

#include <exception>
#include <new>
#include <string>

namespace {

using namespace ergohand::panda::app;
using ergohand::cli::kExitInternal;
using ergohand::cli::kExitInvalid;
using ergohand::cli::kExitOk;

constexpr const char* kHelp =
    R"(ergohand_panda - the handover on a Franka Emika Panda (docs/panda.md)

Usage:
  ergohand_panda target [--input FILE]
  ergohand_panda move --backend dry|sim|franka [--host ADDR] [--log FILE] [--input FILE]
                      [--error-recovery] [--no-realtime]
  ergohand_panda handover --backend dry|sim|franka [--host ADDR] --port P [--bind ADDR]
                          [--input FILE] [--log FILE] [--timeout S] [--realtime]

A pose is {"position": [x, y, z] [m], "quaternion_wxyz": [w, x, y, z]}, the quaternion unit
within 1e-3 (normalised). Joint vectors are [7] in degrees.

target request:
  scene        {"R_T_B": pose (required), "H_T_obj": pose (default identity),
                "obj_T_G": pose (required), "F_T_G": pose (default 2F-85: z 0.1544 m),
                "approach_distance": m (0.10), "retreat_distance": m (0.10)}
  hand_pose    pose of the hand in B, or
  solution     a whole `ergohand solve` answer with status "optimal" (its hand_pose)
  q_ref_deg    [7] IK's reference posture, default libfranka's start posture
target answer:
  R_T_G, approach, retreat   poses of the TCP G in R
  reachable    true when the target and the approach pose have IK solutions within the
               joint limits with a 2 deg margin (false is still exit 0)
  q_deg        [7] IK at the target, or null
  joint_margins_deg, position_error_m, rotation_error_deg, message

move request:
  scene        as for target, every member optional (F_T_G and the distances are used)
  target       a pose of G in R, or a target answer
  start_q_deg  [7] start posture (dry, sim; refused for franka: the robot's is used)
  limits       {"preset": "comfort" (default) | "panda", velocity, acceleration, jerk,
                angular_velocity, angular_acceleration, angular_jerk}: no higher than the
               Panda's (1.7 m/s, 13 m/s^2, 6500 m/s^3, 2.5 rad/s, 25 rad/s^2, 12500 rad/s^3)
  gains        {translational_stiffness, rotational_stiffness, nullspace_stiffness, and their
                *_damping (default 2 sqrt(K)), regularisation}
  release      release the object and retreat after the hold (default: true for sim only)
  hold_s       time at the target [s], default 1
move answer (the last stdout line):
  status       "reached" | "unreachable" | "aborted" | "rejected" (exit 0 only for reached)
  duration_s, final_position_error_m, final_rotation_error_deg, max_tracking_error_m,
  max_commanded {v, a, j, w, alpha, zeta}, limit_violations, cycles, overruns, message
--log FILE     one JSON line per cycle: t_s, phase, commanded, measured (poses of G in R),
               q_deg, tau (sim and franka)

handover request (docs/online.md; the MVN stream on UDP port P, as `ergohand listen`):
  subject, side, joint_map, impairment, range_of_motion, task, q_nominal_deg, alpha,
  zeta_deg, solver   as for `ergohand solve` (no q_measured_deg: it is the stream's);
               without subject the model comes from the stream (type 13 segments, the
               carrying angle = median elbow valgus of the first calibration_samples (30))
  scene        as for target (R_T_B and obj_T_G required; H_T_obj default: the task's
               object_in_hand)
  start_q_deg  [7] (dry, sim; refused for franka), q_ref_deg [7] IK reference
  limits, gains   as for move
  session      {hysteresis_position_m, hysteresis_angle_deg, watchdog_s, abort_s,
                grasp_radius_m, grasp_dwell_s, grasp_force_n, release_s,
                max_joint_speed_deg_s, rom_margin_deg}
handover answer (the last stdout line):
  status       "handed_over" | "aborted" | "timeout" (exit 0 only for handed_over)
  samples, rejected, solves, replans, stream_gaps, max_gap_ms, time_to_present_s,
  final_position_error_m, latency_us {p50, p99}, overruns
--log FILE     one JSON line per posture sample used (t_s, cycle_s, q_m_deg, q_star_deg,
               psi_measured, psi, target, robot, state, verdict, latency_us), one per event
               (event: state, replan, target, watchdog, ...), and the summary (event: summary)
--timeout S    the session ends after S s in total (status timeout unless handed over)
--realtime     dry, sim: the 1 kHz loop at the highest SCHED_FIFO priority, as libfranka
               runs it (needs root, CAP_SYS_NICE or ulimit -r; refused, exit 2, otherwise)

Exit codes: 0 success, 2 invalid input (nothing moved), 1 run-time failure.
)";

/// Reads the whole request (stdin or --input) and parses it.
json read_request(const std::string& input) {
  ergohand::cli::Input in(input);
  return ergohand::cli::parse_request(in.read_all());
}

int run_target_command(const std::string& input) {
  const json answer = run_target(read_request(input));
  ergohand::cli::Output(std::string()).write_line(answer);
  return kExitOk;
}

int run_move_command(const MoveCommandLine& cl) {
  // The command line first, then the whole request, then the plan: all before anything moves.
  if (const std::string missing = backend_missing(cl.backend); !missing.empty())
    throw Failure("--backend", missing);
  if (cl.backend == "franka" && cl.host.empty())
    throw Failure("--host", "is required for --backend franka (the robot's address)");
  if (cl.backend != "franka" && !cl.host.empty())
    throw Failure("--host", "is only for --backend franka");
  const MoveRequest request = read_move_request(read_request(cl.input), cl);
  check_before_moving(request);
  std::unique_ptr<JsonLinesLog> log;
  if (!cl.log.empty()) log = std::make_unique<JsonLinesLog>(cl.log);
  const ergohand::panda::RunSummary s = run_move(request, cl, log.get());
  if (log && !log->close())
    throw Failure("--log", "cannot write " + ergohand::cli::quote(cl.log), kExitInternal);
  ergohand::cli::Output(std::string()).write_line(summary_to_json(s));
  if (s.status == ergohand::panda::RunStatus::Reached) return kExitOk;
  // "error: <backend>: <status>: <message>", without the backend's own "<backend>: " prefix.
  std::string message = s.message;
  if (message.rfind(cl.backend + ": ", 0) == 0) message.erase(0, cl.backend.size() + 2);
  throw Failure(cl.backend, std::string(to_string(s.status)) + ": " + message, kExitInternal);
}

int run(int argc, char** argv) {
  // --help anywhere (also after a command, before its required options) prints the one help.
  for (int i = 1; i < argc; ++i)
    if (std::string(argv[i]) == "--help" || std::string(argv[i]) == "-h") {
      ergohand::cli::Output(std::string()).write_text(kHelp);
      return kExitOk;
    }
  CLI::App app{"ergohand_panda"};
  app.set_help_flag();
  app.require_subcommand(0, 1);
  std::string target_input;
  CLI::App* target = app.add_subcommand("target", "where the gripper must be");
  target->add_option("--input", target_input);
  MoveCommandLine cl;
  CLI::App* move = app.add_subcommand("move", "the handover move");
  move->add_option("--backend", cl.backend)->required();
  move->add_option("--host", cl.host);
  move->add_option("--log", cl.log);
  move->add_option("--input", cl.input);
  move->add_flag("--error-recovery", cl.error_recovery);
  move->add_flag("--no-realtime", cl.no_realtime);
  HandoverCommandLine hl;
  CLI::App* handover = app.add_subcommand("handover", "the online handover (docs/online.md)");
  handover->add_option("--backend", hl.backend)->required();
  handover->add_option("--host", hl.host);
  handover->add_option("--port", hl.port);
  handover->add_option("--bind", hl.bind);
  handover->add_option("--input", hl.input);
  handover->add_option("--log", hl.log);
  handover->add_option("--timeout", hl.timeout);
  handover->add_flag("--realtime", hl.realtime);
  try {
    app.parse(argc, argv);
  } catch (const CLI::RequiredError&) {
    throw Failure("--backend", "is required (dry, sim or franka)");
  } catch (const CLI::ArgumentMismatch& e) {
    const std::string what = e.what();
    const std::size_t colon = what.find(':');
    if (what.rfind("-", 0) == 0 && colon != std::string::npos)
      throw Failure(ergohand::cli::excerpt(what.substr(0, colon)), "needs a value");
    throw Failure("command", ergohand::cli::excerpt(what, ergohand::cli::kMaxErrorLine));
  } catch (const CLI::ParseError& e) {
    throw Failure("command", ergohand::cli::excerpt(e.what(), ergohand::cli::kMaxErrorLine));
  }
  if (*target) return run_target_command(target_input);
  if (*move) return run_move_command(cl);
  if (*handover) {
    hl.has_port = handover->count("--port") > 0;
    hl.has_bind = handover->count("--bind") > 0;
    hl.has_timeout = handover->count("--timeout") > 0;
    return run_handover_command(hl);
  }
  throw Failure("command", "missing (target, move or handover; see ergohand_panda --help)");
}

}  // namespace

int main(int argc, char** argv) {
  ergohand::cli::guard_standard_streams();
  try {
    return run(argc, argv);
  } catch (const Failure& e) {
    return ergohand::cli::report_error(e.field(), e.reason(), e.exit_code());
  } catch (const ergohand::Error& e) {
    return ergohand::cli::report_error(e.field(), e.reason(), kExitInvalid);
  } catch (const std::bad_alloc&) {
    return ergohand::cli::report_error("internal", "out of memory", kExitInternal);
  } catch (const std::exception& e) {
    return ergohand::cli::report_error("internal", e.what(), kExitInternal);
  } catch (...) {
    return ergohand::cli::report_error("internal", "unknown failure", kExitInternal);
  }
}
