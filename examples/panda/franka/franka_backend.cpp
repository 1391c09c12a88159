// SPDX-License-Identifier: BSD-3-Clause
// The franka backend on libfranka 0.9.2 (docs/panda.md §8). API facts from libfranka 0.9.2's
// include/franka/robot.h, control_types.h, exception.h and its example
// generate_cartesian_pose_motion.cpp.
#include "franka_backend.hpp"

#include "../command_check.hpp"
#include "../realtime.hpp"
#include "franka_cycle.hpp"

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

[[noreturn]] void fail(const std::string& field, const std::string& reason) {
  throw Error(field, reason);
}

/// A number as a message shows it: "1500", "0.5", "nan".
std::string num(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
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
      fail(indexed(lo.c_str(), i),
           "must be a finite positive threshold [" + std::string(unit) + "], got " + num(lower[i]));
    if (!std::isfinite(upper[i]) || upper[i] < lower[i])
      fail(indexed(up.c_str(), i), "must be finite and at least the lower threshold " +
                                       num(lower[i]) + " [" + unit + "], got " + num(upper[i]));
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
             num(o.cutoff_frequency_hz));
  for (std::size_t i = 0; i < 6; ++i) {
    const bool translational = i < 3;
    const double lo = translational ? 10.0 : 1.0, hi = translational ? 3000.0 : 300.0;
    const double k = o.cartesian_stiffness[i];
    if (!(k >= lo && k <= hi))
      fail(indexed("cartesian_stiffness", i),
           "must be in [" + std::to_string(static_cast<int>(lo)) + ", " +
               std::to_string(static_cast<int>(hi)) + "] " + (translational ? "N/m" : "Nm/rad") +
               " (libfranka setCartesianImpedance), got " + num(k));
  }
  check_thresholds(o.collision.lower_torque_nm, o.collision.upper_torque_nm, "lower_torque_nm",
                   "upper_torque_nm", "Nm");
  check_thresholds(o.collision.lower_force, o.collision.upper_force, "lower_force", "upper_force",
                   "N or Nm");
  if (o.log_capacity_cycles > kMaxLogCycles)
    fail("log_capacity_cycles", "must be at most " + std::to_string(kMaxLogCycles) +
                                    " (one hour at 1 kHz), got " +
                                    std::to_string(o.log_capacity_cycles));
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
  // libfranka's control loop puts the calling thread at the highest SCHED_FIFO priority
  // (control_loop.cpp) and leaves it there; the caller gets its own scheduling back.
  const SchedulingGuard scheduling;
  RunRecorder recorder;
  std::vector<CycleRecord> records;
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
      const Isometry3d NE_T_G = franka_to_isometry(before.F_T_NE).inverse() * options_.F_T_G;
      robot.setEE(franka_array(NE_T_G.matrix()));
      robot.setK(franka_array(Eigen::Matrix4d::Identity()));
      robot.setCartesianImpedance(options_.cartesian_stiffness);

      step = Step::Read;
      const franka::RobotState first = robot.readOnce();
      RobotState start;
      franka_to_state(first, 0.0, options_.F_T_G, start);
      start.R_T_G = franka_to_isometry(first.O_T_EE_c);  // the start is the last commanded pose
      step = Step::Plan;
      const StartResult begun = source.begin(start);
      if (!begun.ok)
        return recorder.finish(RunStatus::Unreachable, "franka: " + where(Step::Plan) +
                                                           " refused the motion: " + begun.message);

      CommandChecker checker(start.R_T_G, start.q);
      if (log != nullptr) records.reserve(options_.log_capacity_cycles);
      CartesianPoseCycle cycle(source, *gripper_, recorder, checker, start, options_.F_T_G,
                               log != nullptr ? &records : nullptr);
      const auto callback = [&cycle](const franka::RobotState& s, franka::Duration period) {
        return cycle(s, period);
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
      if (cycle.start_moved()) {
        status = RunStatus::Aborted;
        msg << "franka: the robot at " << options_.host
            << " moved between reading its state and the start of the motion; nothing was sent";
      } else if (checker.violation_count() > 0) {
        status = RunStatus::Rejected;
        msg << "franka: the command stream broke the robot's rules (libfranka's rate limiter "
            << (options_.limit_rate ? "was" : "was not") << " on): " << checker.report();
      }
      if (cycle.unlogged() > 0)
        msg << (msg.tellp() > 0 ? "; " : "") << cycle.unlogged() << " cycles not logged";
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
