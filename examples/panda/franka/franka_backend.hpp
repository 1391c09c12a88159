// SPDX-License-Identifier: BSD-3-Clause
/// @file
/// The `franka` backend (docs/panda.md §8): runs a CommandSource on a real Panda through
/// libfranka 0.9.2, with the CartesianPose motion generator and the robot's internal Cartesian
/// impedance controller (ControllerMode::kCartesianImpedance). This header uses no libfranka
/// type, so a program that links `ergohand_panda_franka` needs no libfranka include path;
/// franka_backend.cpp holds everything that touches libfranka.
///
/// Frames: before the motion the backend sets libfranka's end-effector frame EE to the TCP G
/// (Robot::setEE with NE_T_EE = F_T_NE⁻¹ · F_T_G) and the stiffness frame K to EE, so the
/// robot's O_T_EE is R_T_G and the robot checks the same stream that the dry backend checks.
///
/// Errors: a bad option throws ergohand::Error at construction; everything that happens at run
/// time (no robot at the address, a refused version, a reflex, a lost connection, a rejected
/// command) ends run() with RunStatus::Aborted and a message that names it; run() never throws
/// a libfranka exception.
#pragma once

#include <ergohand/types.hpp>
#include "../backend.hpp"
#include "../kinematics.hpp"

#include <array>
#include <cstddef>
#include <memory>
#include <string>

namespace ergohand::panda {

/// Collision thresholds for Robot::setCollisionBehavior (its four-array overload: the same
/// values during acceleration and nominal motion). Between lower and upper the robot reports
/// contact; above upper it stops with a reflex (a ControlException). Defaults: the values of
/// libfranka 0.9.2's example generate_cartesian_pose_motion.cpp.
struct CollisionThresholds {
  std::array<double, 7> lower_torque_nm{{20, 20, 18, 18, 16, 14, 12}};  ///< [Nm], per joint
  std::array<double, 7> upper_torque_nm{{20, 20, 18, 18, 16, 14, 12}};  ///< [Nm], per joint
  std::array<double, 6> lower_force{{20, 20, 20, 25, 25, 25}};  ///< x, y, z [N]; R, P, Y [Nm]
  std::array<double, 6> upper_force{{20, 20, 20, 25, 25, 25}};  ///< x, y, z [N]; R, P, Y [Nm]
};

/// How the franka backend connects and configures the robot.
struct FrankaOptions {
  /// The robot's (the Control's) IP address or host name, as for franka::Robot. Required.
  std::string host;
  /// Flange to TCP G [m]: becomes libfranka's F_T_EE (setEE); the commands are poses of G.
  Isometry3d F_T_G{default_F_T_G()};
  /// franka::RealtimeConfig: true = kEnforce (the control loop needs SCHED_FIFO priority, and
  /// throws a RealtimeException without it), false = kIgnore (only for tests on a non-RT PC).
  bool enforce_realtime{true};
  /// libfranka's rate limiter on the commanded pose. Passed explicitly (0.9.2's default is
  /// true, 0.10's false). The stream is planned within the limits either way.
  bool limit_rate{true};
  /// libfranka's low-pass filter of the commanded pose [Hz], in [1, 1000]; 1000 turns it off.
  /// Passed explicitly; 100 Hz is franka::kDefaultCutoffFrequency.
  double cutoff_frequency_hz{100.0};
  /// Stiffness of the robot's Cartesian impedance controller in K = G (setCartesianImpedance):
  /// x, y, z in [10, 3000] N/m, then R, P, Y in [1, 300] Nm/rad. Default: the values of the
  /// kCartesianImpedance example in Franka's libfranka documentation.
  std::array<double, 6> cartesian_stiffness{{2000, 2000, 2000, 100, 100, 100}};
  CollisionThresholds collision;
  /// Run Robot::automaticErrorRecovery once after a ControlException (a reflex), so the robot
  /// is ready for the next motion. The motion itself is not resumed. Off unless requested.
  bool automatic_error_recovery{false};
  /// How many cycle records the --log buffer holds (preallocated before the motion: the 1 kHz
  /// loop does not allocate); later cycles are counted, not logged. 120 000 = 2 min, about
  /// 47 MB; at most kMaxLogCycles.
  std::size_t log_capacity_cycles{120000};
};

/// The largest FrankaOptions::log_capacity_cycles: one hour at 1 kHz.
inline constexpr std::size_t kMaxLogCycles = 3600000;

/// Checks every option; throws Error(field, reason), e.g. Error("host", "is empty: …").
void validate(const FrankaOptions& options);

/// The libfranka backend. Real-time: run()'s control loop is (no allocation, no exception
/// from the callback); connecting and configuring before it are not.
class FrankaBackend final : public Backend {
 public:
  /// @param gripper receives the commands' gripper requests in the loop (non-blocking); null:
  ///   a RecordingGripper (holding) that only remembers them. A real 2F-85 driver is not part
  ///   of this backend (docs/panda.md §8). Not owned; must outlive run().
  /// @throws Error for an invalid option (validate()).
  explicit FrankaBackend(FrankaOptions options, Gripper* gripper = nullptr);
  ~FrankaBackend() override;
  FrankaBackend(const FrankaBackend&) = delete;
  FrankaBackend& operator=(const FrankaBackend&) = delete;

  /// Connects to options().host, configures the robot (collision behaviour, EE = G, K = EE,
  /// Cartesian stiffness), reads the start state (R_T_G = the last commanded pose O_T_EE_c,
  /// libfranka 0.9.2's rule), calls source.begin() and streams source.next() at 1 kHz until a
  /// command is `finished` (sent with franka::MotionFinished). The log, if any, receives the
  /// buffered records after the motion. Never throws a libfranka exception: failures are a
  /// RunSummary with status Aborted and a message naming the failing step and the host.
  [[nodiscard]] RunSummary run(CommandSource& source, CycleLog* log) override;

  [[nodiscard]] const FrankaOptions& options() const noexcept { return options_; }

 private:
  FrankaOptions options_;
  std::unique_ptr<RecordingGripper> own_gripper_;
  Gripper* gripper_;
};

}  // namespace ergohand::panda
