// SPDX-License-Identifier: BSD-3-Clause
// The franka backend on libfranka 0.9.2 (docs/panda.md §8). API facts from libfranka 0.9.2's
// include/franka/robot.h, control_types.h, exception.h and its example
// generate_cartesian_pose_motion.cpp.
#include "franka_backend.hpp"

#include "../command_check.hpp"

#include <Eigen/Core>
#include <franka/control_types.h>
#include <franka/duration.h>
#include <franka/exception.h>
#include <franka/robot.h>
#include <franka/robot_state.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace ergohand::panda {
namespace {

using Array16 = std::array<double, 16>;

/// libfranka's column-major 4x4 as an isometry.
Isometry3d to_isometry(const Array16& a) noexcept {
  Isometry3d T;
  T.matrix() = Eigen::Map<const Eigen::Matrix4d>(a.data());
  return T;
}

/// An isometry as libfranka's column-major 4x4 (bottom row exactly 0 0 0 1).
Array16 to_array(const Eigen::Matrix4d& M) noexcept {
  Array16 a{};
  Eigen::Map<Eigen::Matrix4d>(a.data()) = M;
  a[3] = a[7] = a[11] = 0.0;
  a[15] = 1.0;
  return a;
}

template <std::size_t N>
Joints to_joints(const std::array<double, N>& a) noexcept {
  static_assert(N == 7);
  return Eigen::Map<const Joints>(a.data());
}

[[noreturn]] void fail(const std::string& field, const std::string& reason) {
  throw Error(field, reason);
}

std::string indexed(const char* name, std::size_t i) {
  return std::string(name) + "[" + std::to_string(i) + "]";
}

template <std::size_t N>
void check_thresholds(const std::array<double, N>& lower, const std::array<double, N>& upper,
                      const char* lower_name, const char* upper_name, const char* unit) {
  for (std::size_t i = 0; i < N; ++i) {
    const std::string lo = std::string("collision.") + lower_name;
    const std::string up = std::string("collision.") + upper_name;
    if (!std::isfinite(lower[i]) || lower[i] <= 0.0)
      fail(indexed(lo.c_str(), i), "must be a finite positive threshold [" + std::string(unit) +
                                       "], got " + std::to_string(lower[i]));
    if (!std::isfinite(upper[i]) || upper[i] < lower[i])
      fail(indexed(up.c_str(), i), "must be finite and at least the lower threshold " +
                                       std::to_string(lower[i]) + " [" + unit + "], got " +
                                       std::to_string(upper[i]));
  }
}

/// A tag for what the backend was doing when libfranka threw, for the message.
enum class Step { Connect, Configure, Read, Plan, Motion, Recovery };

const char* describe(Step s) noexcept {
  switch (s) {
    case Step::Connect:
      return "connecting to the robot at";
    case Step::Configure:
      return "configuring the robot at";
    case Step::Read:
      return "reading the state of the robot at";
    case Step::Plan:
      return "planning the motion for the robot at";
    case Step::Motion:
      return "running the motion on the robot at";
    case Step::Recovery:
      return "automatic error recovery on the robot at";
  }
  return "talking to the robot at";
}

/// The franka::RobotState as the backend's RobotState (R_T_G measured = O_T_EE with EE = G).
void to_state(const franka::RobotState& s, double t, const Isometry3d& F_T_G,
              RobotState& out) noexcept {
  out.t_s = t;
  out.q = to_joints(s.q);
  out.dq = to_joints(s.dq);
  out.tau = to_joints(s.tau_J_d);
  out.has_tau = true;
  out.R_T_G = to_isometry(s.O_T_EE);
  Isometry3d fk;
  Jacobian J;
  tcp_pose_and_jacobian(out.q, F_T_G, fk, J);  // twist from our own Jacobian (no franka::Model)
  out.twist = J * out.dq;
}

}  // namespace

void validate(const FrankaOptions& o) {
  if (o.host.empty())
    fail("host", "is empty: give the robot's IP address or host name (--host ADDR)");
  if (std::any_of(o.host.begin(), o.host.end(), [](char c) { return c == ' ' || c == '\t'; }))
    fail("host", "'" + o.host + "' contains white space");
  const Eigen::Matrix4d& M = o.F_T_G.matrix();
  const Eigen::Matrix3d R = M.topLeftCorner<3, 3>();
  if (!M.allFinite() || !M.row(3).isApprox(Eigen::RowVector4d(0, 0, 0, 1), 0.0) ||
      !(R.transpose() * R).isIdentity(1e-9) || R.determinant() <= 0.0)
    fail("F_T_G", "must be a finite proper rigid transform (orthonormal rotation, det +1)");
  if (!(o.cutoff_frequency_hz >= 1.0 && o.cutoff_frequency_hz <= 1000.0))
    fail("cutoff_frequency_hz",
         "must be in [1, 1000] Hz (1000 turns libfranka's filter off), got " +
             std::to_string(o.cutoff_frequency_hz));
  for (std::size_t i = 0; i < 6; ++i) {
    const bool translational = i < 3;
    const double lo = translational ? 10.0 : 1.0, hi = translational ? 3000.0 : 300.0;
    const double k = o.cartesian_stiffness[i];
    if (!(k >= lo && k <= hi))
      fail(indexed("cartesian_stiffness", i),
           "must be in [" + std::to_string(static_cast<int>(lo)) + ", " +
               std::to_string(static_cast<int>(hi)) + "] " + (translational ? "N/m" : "Nm/rad") +
               " (libfranka setCartesianImpedance), got " + std::to_string(k));
  }
  check_thresholds(o.collision.lower_torque_nm, o.collision.upper_torque_nm, "lower_torque_nm",
                   "upper_torque_nm", "Nm");
  check_thresholds(o.collision.lower_force, o.collision.upper_force, "lower_force", "upper_force",
                   "N or Nm");
}

FrankaBackend::FrankaBackend(FrankaOptions options, Gripper* gripper)
    : options_(std::move(options)), gripper_(gripper) {
  validate(options_);
  if (gripper_ == nullptr) {
    own_gripper_ = std::make_unique<RecordingGripper>(true);
    gripper_ = own_gripper_.get();
  }
}

FrankaBackend::~FrankaBackend() = default;

RunSummary FrankaBackend::run(CommandSource& source, CycleLog* log) {
  RunRecorder recorder;
  std::vector<CycleRecord> records;
  long unlogged = 0;
  Step step = Step::Connect;
  const auto where = [&](Step s) { return std::string(describe(s)) + " " + options_.host; };
  // The records up to the end (or the failure) of the motion go to the log after it.
  const auto flush = [&] {
    if (log != nullptr)
      for (const CycleRecord& r : records) log->record(r);
    records.clear();
  };

  try {
    franka::Robot robot(options_.host, options_.enforce_realtime ? franka::RealtimeConfig::kEnforce
                                                                 : franka::RealtimeConfig::kIgnore);
    // The recovery runs only on request and only after a reflex (ControlException below).
    const auto recover = [&](const std::string& what) {
      std::string m = "franka: " + where(Step::Motion) + " failed: " + what;
      if (!options_.automatic_error_recovery)
        return m + " (automatic error recovery not requested)";
      try {
        robot.automaticErrorRecovery();
        return m + "; automatic error recovery done";
      } catch (const std::exception& e) {
        return m + "; " + where(Step::Recovery) + " failed: " + e.what();
      }
    };

    try {
      step = Step::Configure;
      const auto& c = options_.collision;
      robot.setCollisionBehavior(c.lower_torque_nm, c.upper_torque_nm, c.lower_force,
                                 c.upper_force);
      step = Step::Read;
      const franka::RobotState before = robot.readOnce();
      step = Step::Configure;
      // EE = G: NE_T_EE = F_T_NE⁻¹ · F_T_G; K = EE, so the stiffness acts at the TCP.
      const Isometry3d NE_T_G = to_isometry(before.F_T_NE).inverse() * options_.F_T_G;
      robot.setEE(to_array(NE_T_G.matrix()));
      robot.setK(to_array(Eigen::Matrix4d::Identity()));
      robot.setCartesianImpedance(options_.cartesian_stiffness);

      step = Step::Read;
      const franka::RobotState first = robot.readOnce();
      RobotState start;
      to_state(first, 0.0, options_.F_T_G, start);
      start.R_T_G = to_isometry(first.O_T_EE_c);  // the start is the last commanded pose
      step = Step::Plan;
      const StartResult begun = source.begin(start);
      if (!begun.ok)
        return recorder.finish(RunStatus::Unreachable, "franka: " + where(Step::Plan) +
                                                           " refused the motion: " + begun.message);

      CommandChecker checker(start.R_T_G, start.q);
      if (log != nullptr) records.reserve(options_.log_capacity_cycles);
      RobotState state = start;
      Command command;
      double t = 0.0;
      bool start_moved = false;
      bool first_call = true;
      const Isometry3d F_T_G = options_.F_T_G;

      // 0.9.2 style: time accumulates from the Duration (zero on the first call); the first
      // command is the robot's own O_T_EE_c at t == 0, every later one the source's pose.
      const auto callback = [&](const franka::RobotState& s,
                                franka::Duration period) -> franka::CartesianPose {
        t += period.toSec();
        if (period.toMSec() > 1) recorder.overrun();
        to_state(s, t, F_T_G, state);
        source.next(state, command);
        gripper_->command(command.gripper);
        recorder.cycle(state, command);
        if (log != nullptr) {
          if (records.size() < records.capacity()) {
            records.push_back({t, Isometry3d(command.sample.pose), state.R_T_G, state.q, state.tau,
                               true, command.phase});
          } else {
            ++unlogged;
          }
        }
        if (first_call) {
          first_call = false;
          const Array16 now = s.O_T_EE_c;
          franka::CartesianPose hold(now);
          if (position_error(to_isometry(now), start.R_T_G) > 1e-6 ||
              rotation_error(to_isometry(now), start.R_T_G) > 1e-6) {
            start_moved = true;  // the robot moved since readOnce: stop at once, at rest
            return franka::MotionFinished(hold);
          }
          checker.command(command.sample.pose, kControlPeriod);  // the source's first pose
          return command.finished ? franka::MotionFinished(hold) : hold;
        }
        const double dt = std::max(period.toSec(), kControlPeriod);
        checker.command(command.sample.pose, dt);
        franka::CartesianPose out(to_array(command.sample.pose));
        return command.finished ? franka::MotionFinished(out) : out;
      };
      step = Step::Motion;
      robot.control(callback, franka::ControllerMode::kCartesianImpedance, options_.limit_rate,
                    options_.cutoff_frequency_hz);
      checker.finish();

      RunSummary& s = recorder.summary();
      s.max_commanded = checker.max_commanded();
      s.limit_violations = checker.violation_count();
      RunStatus status = RunStatus::Reached;
      std::ostringstream msg;
      if (start_moved) {
        status = RunStatus::Aborted;
        msg << "franka: the robot at " << options_.host
            << " moved between reading its state and the start of the motion; nothing was sent";
      } else if (checker.violation_count() > 0) {
        status = RunStatus::Rejected;
        msg << "franka: the command stream broke " << checker.violation_count()
            << " rule(s) (libfranka's rate limiter " << (options_.limit_rate ? "was" : "was not")
            << " on): " << checker.report();
      }
      if (unlogged > 0) msg << (msg.tellp() > 0 ? "; " : "") << unlogged << " cycles not logged";
      flush();
      return recorder.finish(status, msg.str());
    } catch (const franka::ControlException& e) {
      // A reflex or a rejected command: the robot stopped.
      flush();
      return recorder.finish(RunStatus::Aborted, recover(e.what()));
    }
  } catch (const franka::IncompatibleVersionException& e) {
    flush();
    std::ostringstream m;
    m << "franka: " << where(step) << " failed: " << e.what() << " (robot server version "
      << e.server_version << ", libfranka 0.9.2 speaks version " << e.library_version
      << ": a Panda with system image 4.2.1 or later)";
    return recorder.finish(RunStatus::Aborted, m.str());
  } catch (const franka::NetworkException& e) {
    flush();
    return recorder.finish(RunStatus::Aborted,
                           "franka: " + where(step) + " failed: network: " + e.what());
  } catch (const franka::RealtimeException& e) {
    flush();
    return recorder.finish(RunStatus::Aborted,
                           "franka: " + where(step) + " failed: " + e.what() +
                               " (give the process real-time priority, see docs/panda.md §8)");
  } catch (const franka::Exception& e) {
    flush();
    return recorder.finish(RunStatus::Aborted, "franka: " + where(step) + " failed: " + e.what());
  } catch (const std::invalid_argument& e) {  // libfranka's check of a command's frame
    flush();
    return recorder.finish(RunStatus::Aborted, "franka: " + where(step) +
                                                   " failed: a command was refused: " + e.what());
  } catch (const std::exception& e) {
    flush();
    return recorder.finish(RunStatus::Aborted, "franka: " + where(step) + " failed: " + e.what());
  }
}

}  // namespace ergohand::panda
