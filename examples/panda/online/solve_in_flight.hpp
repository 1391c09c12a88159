// SPDX-License-Identifier: BSD-3-Clause
/// @file
/// The posture sample between its arrival and its target's publication, for the control
/// thread of `ergohand_panda handover` (docs/online.md §4, "The wait for a solve in flight").
/// A control cycle that begins while a sample is being solved waits for it, up to a bound,
/// instead of running with the previous target for one more millisecond.
#pragma once

#include "session_clock.hpp"

#include <atomic>

namespace ergohand::panda::online {

/// One sample in flight at a time (one receiver thread). Lock-free: an atomic arrival time.
class SolveInFlight {
 public:
  /// The longest a control cycle waits [s]: above the p99 of a sample's solve, target and
  /// reachability check on the receiver thread (10–45 µs measured, docs/online.md §4), and
  /// 5 % of the 1 ms cycle.
  static constexpr double kMaxWaitS = 50e-6;

  /// Receiver thread, before the solve of a sample that arrived at `arrival_s` (session clock).
  void begin(double arrival_s) noexcept { since_.store(arrival_s, std::memory_order_relaxed); }
  /// Receiver thread, after HandoverSession::publish() of that sample's update: a wait that
  /// sees it see the published update too.
  void end() noexcept { since_.store(kNone, std::memory_order_release); }

  /// Control thread, before HandoverSession::step(): spins while a sample is in flight that
  /// arrived less than `max_wait_s` ago, and for at most `max_wait_s`. Real-time: yes (no
  /// lock, no system call but the clock; bounded).
  /// @return the time waited [s] (0 when nothing was in flight)
  double wait(const SessionClock& clock, double max_wait_s = kMaxWaitS) const noexcept {
    double since = since_.load(std::memory_order_acquire);
    if (since == kNone) return 0.0;
    const double start = clock.now();
    double now = start;
    while (since != kNone && now - since < max_wait_s && now - start < max_wait_s) {
      now = clock.now();
      since = since_.load(std::memory_order_acquire);
    }
    return now - start;
  }

 private:
  static constexpr double kNone = -1.0;  ///< no sample in flight (session times are >= 0)
  std::atomic<double> since_{kNone};
};

}  // namespace ergohand::panda::online
