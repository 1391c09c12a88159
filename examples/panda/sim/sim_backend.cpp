// SPDX-License-Identifier: BSD-3-Clause
// The sim backend's control loop (sim_backend.hpp; docs/panda.md §7).
#include "sim_backend.hpp"

#include "../controller.hpp"

#include <chrono>
#include <cmath>
#include <string>

namespace ergohand::panda::sim {

namespace {

/// The options, validated before the model is built.
const SimOptions& checked(const SimOptions& o) {
  validate(o);
  return o;
}

std::string first_plant_violation(long cycle, const char* what, int joint, double value,
                                  double limit) {
  return "cycle " + std::to_string(cycle) + ": joint " + std::to_string(joint) + " " + what + " " +
         std::to_string(value) + " beyond " + std::to_string(limit);
}

}  // namespace

SimBackend::SimBackend(const SimOptions& options)
    : options_(checked(options)),
      sim_(options_.model, options_.compensate_object),
      gripper_(sim_) {}

RunSummary SimBackend::run(CommandSource& source, CycleLog* log) {
  const JointLimits lim = JointLimits::panda();
  const Isometry3d& F_T_G = options_.model.F_T_G;
  info_ = {};
  sim_.reset(options_.start_q);
  ImpedanceController controller(options_.gains, F_T_G, lim, true);

  RobotState state;
  state.q = sim_.q();
  state.has_tau = true;
  Jacobian J;
  tcp_pose_and_jacobian(state.q, F_T_G, state.R_T_G, J);
  RunRecorder recorder;
  const StartResult started = source.begin(state);
  if (!started.ok) return recorder.finish(RunStatus::Unreachable, started.message);

  CommandChecker checker(state.R_T_G, state.q, options_.limits, lim, options_.check);
  Command cmd;
  ImpedanceOutput out;
  std::string plant_message;  // the first violation of the robot's own limits (set once)
  bool diverged = false, timed_out = false, finished = false;
  const long max_cycles = static_cast<long>(std::ceil(options_.max_duration_s / kControlPeriod));
  const auto wall_start = std::chrono::steady_clock::now();
  CyclePacer pacer;

  for (long k = 0; !finished; ++k) {
    state.late_s = options_.realtime ? pacer.wait(k) : 0.0;
    if (state.late_s > 0.0) recorder.overrun();
    const Dynamics& dyn = sim_.sense();
    state.t_s = static_cast<double>(k) * kControlPeriod;
    state.q = sim_.q();
    state.dq = sim_.dq();
    state.tau = sim_.tau();
    tcp_pose_and_jacobian(state.q, F_T_G, state.R_T_G, J);
    state.twist = J * state.dq;
    if (!state.q.allFinite() || !state.dq.allFinite() || sim_.warnings() > 0) {
      diverged = true;
      break;
    }
    for (int i = 0; i < 7; ++i) {
      const bool out_of_range = state.q(i) < lim.q_min(i) || state.q(i) > lim.q_max(i);
      const bool too_fast = std::abs(state.dq(i)) > lim.dq_max(i);
      if (out_of_range) ++info_.joint_limit_cycles;
      if (too_fast) ++info_.joint_velocity_cycles;
      if (plant_message.empty() && (out_of_range || too_fast))  // the run's first: allocates once
        plant_message =
            out_of_range
                ? first_plant_violation(k, "position", i + 1, state.q(i),
                                        state.q(i) < lim.q_min(i) ? lim.q_min(i) : lim.q_max(i))
                : first_plant_violation(k, "velocity", i + 1, state.dq(i), lim.dq_max(i));
    }

    source.next(state, cmd);
    checker.command(cmd.sample.pose);
    if (cmd.has_q_d) checker.joints(cmd.q_d);
    gripper_.command(cmd.gripper);
    if (!gripper_.holding()) info_.released = true;

    const Joints& q_n = cmd.has_q_d ? cmd.q_d : options_.start_q;
    (void)controller.step(state.q, state.dq, cmd.sample, q_n, dyn.coriolis,
                          options_.feed_forward ? &dyn.mass : nullptr, out);
    if (sim_.actuate(out.tau)) {
      if (info_.torque_saturations == 0 && plant_message.empty())
        plant_message = "cycle " + std::to_string(k) + ": a motor torque reached tau_max";
      ++info_.torque_saturations;
    }
    recorder.cycle(state, cmd);
    if (log != nullptr) {
      CycleRecord r;
      r.t_s = state.t_s;
      r.commanded = Isometry3d(cmd.sample.pose);
      r.measured = state.R_T_G;
      r.q = state.q;
      r.tau = sim_.tau();
      r.has_tau = true;
      r.phase = cmd.phase;
      log->record(r);
    }
    finished = cmd.finished;
    if (!finished && k + 1 >= max_cycles) {
      timed_out = true;
      break;
    }
  }
  checker.finish();
  info_.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  const double simulated = static_cast<double>(recorder.summary().cycles) * kControlPeriod;
  info_.real_time_ratio = info_.wall_time_s > 0.0 ? simulated / info_.wall_time_s : 0.0;

  RunSummary& s = recorder.summary();
  s.max_commanded = checker.max_commanded();
  const long plant_violations =
      info_.joint_limit_cycles + info_.joint_velocity_cycles + info_.torque_saturations;
  s.limit_violations = checker.violation_count() + plant_violations;
  if (diverged)
    return recorder.finish(RunStatus::Aborted,
                           "the simulation diverged at t = " + std::to_string(state.t_s) + " s");
  if (timed_out)
    return recorder.finish(RunStatus::Aborted, "the command source did not finish within " +
                                                   std::to_string(options_.max_duration_s) +
                                                   " s (sim.max_duration_s)");
  if (s.limit_violations > 0) {
    std::string m = checker.report();
    if (plant_violations > 0)
      m += (m.empty() ? "" : "; ") + std::string("simulated robot: ") + plant_message + " (" +
           std::to_string(plant_violations) + " cycle(s) beyond a joint or torque limit)";
    return recorder.finish(RunStatus::Rejected, m);
  }
  return recorder.finish(RunStatus::Reached, "");
}

}  // namespace ergohand::panda::sim
