// SPDX-License-Identifier: BSD-3-Clause
/// @file
/// `ergohand_panda handover --backend dry|sim|franka [--host ADDR] --port P [--bind ADDR]
/// [--input FILE] [--log FILE] [--timeout S] [--realtime]` (docs/cli.md, "ergohand_panda
/// handover"; docs/online.md §4): the online handover. The MVN stream is received on a
/// thread, which re-solves every new posture as it arrives, and the session (ergohand/online)
/// drives the backend's 1 kHz loop. Defined in handover.cpp (its own translation unit).
#pragma once

#include <string>

namespace ergohand::panda::app {

/// The command line of `handover`, as given (checked by run_handover_command).
struct HandoverCommandLine {
  std::string backend;   ///< "dry", "sim" or "franka"
  std::string host;      ///< franka: the robot's address
  std::string port;      ///< --port P (required), the UDP port of the MVN stream
  std::string bind;      ///< --bind ADDR, empty: 0.0.0.0
  std::string input;     ///< --input FILE, empty: stdin
  std::string log;       ///< --log FILE, empty: none
  std::string timeout;   ///< --timeout S, empty: none
  bool realtime{false};  ///< --realtime (dry, sim): the control loop at SCHED_FIFO priority
  bool has_port{false}, has_bind{false}, has_timeout{false};
};

/// Runs the session: checks the command line and the whole request (exit 2 naming the field,
/// nothing listens or moves), binds the port, runs the threads and the backend, prints the
/// summary line. @return 0 for "handed_over"
/// @throws cli::Failure: invalid input (exit 2); a run-time failure or a session that did not
///         hand over (exit 1, after the summary line)
int run_handover_command(const HandoverCommandLine& cl);

}  // namespace ergohand::panda::app
