// SPDX-License-Identifier: BSD-3-Clause
// Tests of the pieces of `ergohand_panda handover` between its threads (examples/panda/online;
// docs/online.md §4): the control cycle's wait for a solve in flight. The whole program runs
// end to end in test_cli_panda_handover.cpp.
#include "../examples/panda/online/session_clock.hpp"
#include "../examples/panda/online/solve_in_flight.hpp"

#include <catch2/catch.hpp>

#include <atomic>
#include <chrono>
#include <thread>

using ergohand::panda::online::SessionClock;
using ergohand::panda::online::SolveInFlight;

TEST_CASE("SolveInFlight: no wait without a sample in flight, or for one that arrived long ago",
          "[panda][online]") {
  const SessionClock clock;
  SolveInFlight f;
  CHECK(f.wait(clock) == 0.0);
  f.begin(clock.now());
  f.end();
  CHECK(f.wait(clock) == 0.0);
  // Arrived 10 ms ago and still not published: late already, the cycle does not wait.
  std::this_thread::sleep_for(std::chrono::milliseconds(10));
  f.begin(clock.now() - 0.01);
  const double start = clock.now();
  const double waited = f.wait(clock);
  CHECK(waited >= 0.0);
  CHECK(waited < SolveInFlight::kMaxWaitS);
  CHECK(clock.now() - start < 0.5);  // (a preempted test thread, not the wait)
}

TEST_CASE("SolveInFlight: the cycle waits until the receiver publishes, at most the bound",
          "[panda][online]") {
  const SessionClock clock;
  SECTION("a solve that ends within the bound: the wait ends with it, the update visible") {
    SolveInFlight f;
    int published = 0;  // written by the receiver before end(), read after the wait
    std::atomic<bool> started{false};
    f.begin(clock.now());
    std::thread receiver([&] {
      started = true;
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
      published = 42;
      f.end();
    });
    while (!started) {
    }
    const double waited = f.wait(clock, 5.0);
    CHECK(published == 42);  // 0 had the wait not waited for the receiver's 2 ms
    CHECK(waited < 5.0);
    receiver.join();
  }
  SECTION("a solve that takes longer: the cycle goes on after the bound") {
    SolveInFlight f;
    const double arrival = clock.now();
    f.begin(arrival);
    const double waited = f.wait(clock);
    // Not before the bound after the arrival (a preempted test thread may have waited less).
    CHECK(clock.now() - arrival >= SolveInFlight::kMaxWaitS);
    CHECK(waited < 0.5);
    f.end();
  }
  SECTION("the bound counts from the wait's start as well as from the arrival") {
    SolveInFlight f;
    std::atomic<bool> stop{false};
    // Samples keep arriving and are never published: each arrival alone would restart the wait.
    f.begin(clock.now());
    std::thread receiver([&] {
      while (!stop) f.begin(clock.now());
    });
    // Without the bound from its start the wait would not return: `stop` is set after it.
    const double waited = f.wait(clock, 2e-3);
    stop = true;
    receiver.join();
    CHECK(waited < 0.5);
  }
}
