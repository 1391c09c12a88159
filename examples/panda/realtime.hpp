// SPDX-License-Identifier: BSD-3-Clause
/// @file
/// Real-time scheduling of a control thread (docs/online.md §4, "Real-time scheduling"):
/// SCHED_FIFO at the highest priority, which libfranka's control loop gives the thread that
/// runs the robot (docs/panda.md §8.5). `ergohand_panda handover --realtime` asks for it for
/// the dry and sim backends' wall-clock loops; the franka backend leaves it to libfranka.
#pragma once

#include <pthread.h>
#include <sched.h>

#include <cstring>
#include <string>

namespace ergohand::panda {

/// Saves the calling thread's scheduling policy and priority; restores them on destruction,
/// and on any thread with apply() (a thread started from a raised one inherits its policy).
class SchedulingGuard {
 public:
  SchedulingGuard() noexcept {
    saved_ = pthread_getschedparam(pthread_self(), &policy_, &param_) == 0;
  }
  ~SchedulingGuard() { apply(); }
  SchedulingGuard(const SchedulingGuard&) = delete;
  SchedulingGuard& operator=(const SchedulingGuard&) = delete;

  /// Gives the calling thread the saved policy and priority (lowering needs no privilege).
  void apply() const noexcept {
    if (saved_) pthread_setschedparam(pthread_self(), policy_, &param_);
  }

 private:
  bool saved_{false};
  int policy_{SCHED_OTHER};
  sched_param param_{};
};

/// Puts the calling thread under SCHED_FIFO at `priority` (default: the highest, as
/// libfranka does). A thread at that priority runs until it blocks, before every thread of
/// the normal policy; the kernel's real-time throttling (95 % of each second by default)
/// still leaves the others some time.
/// @return empty when done, otherwise the system's reason (strerror): "Operation not
///         permitted" without root, CAP_SYS_NICE or an rtprio limit (ulimit -r), "Invalid
///         argument" for a priority outside [1, 99]
[[nodiscard]] inline std::string set_fifo_priority(
    int priority = sched_get_priority_max(SCHED_FIFO)) {
  sched_param p{};
  p.sched_priority = priority;
  const int rc = pthread_setschedparam(pthread_self(), SCHED_FIFO, &p);
  return rc == 0 ? std::string() : std::string(std::strerror(rc));
}

/// The calling thread's policy and priority as text: "SCHED_FIFO 99", "SCHED_OTHER 0".
[[nodiscard]] inline std::string scheduling_of_this_thread() {
  int policy = 0;
  sched_param p{};
  if (pthread_getschedparam(pthread_self(), &policy, &p) != 0) return "unknown";
  const char* name = policy == SCHED_FIFO    ? "SCHED_FIFO"
                     : policy == SCHED_RR    ? "SCHED_RR"
                     : policy == SCHED_OTHER ? "SCHED_OTHER"
                                             : "another policy";
  return std::string(name) + " " + std::to_string(p.sched_priority);
}

}  // namespace ergohand::panda
