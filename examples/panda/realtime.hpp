// SPDX-License-Identifier: BSD-3-Clause
/// @file
/// Real-time scheduling of a control thread (docs/online.md §4, "Real-time scheduling"):
/// SCHED_FIFO at the highest priority, which libfranka's control loop gives the thread that
/// runs the robot (docs/panda.md §8.5), and a CPU of its own. `ergohand_panda handover
/// --realtime` asks for both for the dry and sim backends' wall-clock loops; the franka
/// backend leaves the priority to libfranka.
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

/// The calling thread's CPUs split in two: the last one for a real-time loop, the others for
/// the threads that feed it. A loop at SCHED_FIFO priority preempts every normal thread on its
/// CPU the moment it wakes, so a receiver woken onto that CPU (the idle one while the loop
/// sleeps) would be stopped mid-solve until the cycle is over: on the 2-core test machine
/// 0.8 % of the samples then waited a cycle more (docs/online.md §4). Nothing is split on one
/// CPU.
/// Restores the calling thread's CPUs on destruction.
class CpuSplit {
 public:
  CpuSplit() noexcept {
    CPU_ZERO(&all_);
    CPU_ZERO(&control_);
    CPU_ZERO(&others_);
    saved_ = pthread_getaffinity_np(pthread_self(), sizeof all_, &all_) == 0;
    if (!saved_ || CPU_COUNT(&all_) < 2) return;
    others_ = all_;
    for (int c = CPU_SETSIZE - 1; c >= 0; --c)
      if (CPU_ISSET(c, &all_)) {
        CPU_SET(c, &control_);
        CPU_CLR(c, &others_);
        break;
      }
    split_ = true;
  }
  ~CpuSplit() {
    if (saved_) pthread_setaffinity_np(pthread_self(), sizeof all_, &all_);
  }
  CpuSplit(const CpuSplit&) = delete;
  CpuSplit& operator=(const CpuSplit&) = delete;

  /// Whether there are two CPUs or more to split.
  [[nodiscard]] bool split() const noexcept { return split_; }
  /// Keeps the calling thread on the loop's CPU. @return empty, or the system's reason
  [[nodiscard]] std::string pin_control() const { return pin(control_); }
  /// Keeps the calling thread off the loop's CPU. @return empty, or the system's reason
  [[nodiscard]] std::string pin_others() const { return pin(others_); }

 private:
  static std::string pin(const cpu_set_t& set) {
    const int rc = pthread_setaffinity_np(pthread_self(), sizeof set, &set);
    return rc == 0 ? std::string() : std::string(std::strerror(rc));
  }

  cpu_set_t all_, control_, others_;
  bool saved_{false}, split_{false};
};

/// The CPUs the calling thread may run on, as text: "1", "0-1", "0,2-3".
[[nodiscard]] inline std::string cpus_of_this_thread() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (pthread_getaffinity_np(pthread_self(), sizeof set, &set) != 0) return "unknown";
  std::string out;
  for (int c = 0; c < CPU_SETSIZE; ++c) {
    if (!CPU_ISSET(c, &set)) continue;
    int last = c;
    while (last + 1 < CPU_SETSIZE && CPU_ISSET(last + 1, &set)) ++last;
    if (!out.empty()) out += ',';
    out += std::to_string(c);
    if (last > c) out += '-' + std::to_string(last);
    c = last;
  }
  return out;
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
