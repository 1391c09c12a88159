// SPDX-License-Identifier: BSD-3-Clause
// The sim backend's speed (docs/panda.md §7): one 1 kHz control cycle of the simulated Panda
// (MuJoCo step, gravity compensation, impedance law) and a whole handover move through
// SimBackend::run. The counter `real_time_ratio` is simulated time over the measured time
// (CPU time for the cycle, wall-clock time for the move): above 1 the simulation runs faster
// than the robot's 1 kHz.
#include "controller.hpp"
#include "kinematics.hpp"
#include "motion.hpp"
#include "sim/panda_sim.hpp"
#include "sim/sim_backend.hpp"
#include "statistics.hpp"

#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>

using namespace ergohand;
using namespace ergohand::panda;

namespace {

/// One control cycle holding a pose 5 cm beside the start: sense(), the impedance law with
/// MuJoCo's Coriolis torques and mass matrix, actuate().
void BM_SimControlCycle(benchmark::State& state) {
  sim::PandaSim sim;
  const Joints q0 = libfranka_start_posture();
  sim.reset(q0);
  ImpedanceController controller;
  TrajectorySample<double> desired;
  Isometry3d target = tcp_pose(q0, default_F_T_G());
  target.translation().y() += 0.05;
  desired.pose = target.matrix();
  ImpedanceOutput out;
  long steps = 0;
  for (auto _ : state) {
    const sim::Dynamics& dyn = sim.sense();
    const Joints q = sim.q(), dq = sim.dq();
    (void)controller.step(q, dq, desired, q0, dyn.coriolis, &dyn.mass, out);
    benchmark::DoNotOptimize(sim.actuate(out.tau));
    if (++steps == 5000) {  // stay near the start: reset every 5 s of simulated time
      state.PauseTiming();
      sim.reset(q0);
      steps = 0;
      state.ResumeTiming();
    }
  }
  state.counters["real_time_ratio"] = benchmark::Counter(
      static_cast<double>(state.iterations()) * kControlPeriod, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_SimControlCycle)->Apply(bench::with_statistics)->Unit(benchmark::kMicrosecond);

/// A whole move from the libfranka start posture: joint-space leg to the approach pose, 10 cm
/// line to a target 0.5 m in front of the robot (gripper pointing down), 1 s hold, release,
/// retreat (motion.hpp's MoveSource on SimBackend::run).
void BM_SimHandoverMove(benchmark::State& state) {
  sim::SimBackend backend;
  Isometry3d target = Isometry3d::Identity();
  target.linear() = Eigen::AngleAxisd(kPi<double>, Eigen::Vector3d::UnitX()).toRotationMatrix();
  target.translation() << 0.5, 0.1, 0.35;
  MoveOptions mo;
  mo.release = true;
  MoveSource source(MoveGoal::backed_off(target), mo);
  double simulated = 0.0;
  for (auto _ : state) {
    const RunSummary s = backend.run(source, nullptr);
    if (s.status != RunStatus::Reached) {
      state.SkipWithError(("the move did not reach: " + s.message).c_str());
      break;
    }
    simulated += static_cast<double>(s.cycles) * kControlPeriod;
  }
  state.counters["real_time_ratio"] = benchmark::Counter(simulated, benchmark::Counter::kIsRate);
  state.counters["simulated_s"] = benchmark::Counter(simulated, benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_SimHandoverMove)
    ->Apply(bench::with_statistics)
    ->Repetitions(5)
    ->UseRealTime()  // the ratio against the wall clock
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
