// SPDX-License-Identifier: BSD-3-Clause
// Solve latency on random feasible problems of the paper's form (paper_problems.hpp): the
// default cold solve, SolverOptions::thorough(), a single-start cold solve, and the online
// warm solve, started from the previous optimum after the measured posture moved up to ±3°
// per joint. Each iteration
// solves the next problem of a fixed set, so the time is a mean over problems; the
// per-problem distribution (p50, p99, max) is compare_solvers' job.
#include "paper_problems.hpp"
#include "statistics.hpp"

#include <benchmark/benchmark.h>

#include <cstddef>
#include <type_traits>
#include <utility>

using namespace ergohand;

namespace {

const std::vector<bench::PaperCase>& cases() {
  static const std::vector<bench::PaperCase> c = bench::paper_cases(64, 2024);
  return c;
}

/// Solves the next problem per iteration; `untimed(case)` runs first with the timer paused.
template <typename Solve, typename Untimed>
void run_solves(benchmark::State& state, Solve&& solve, Untimed&& untimed) {
  const std::vector<bench::PaperCase>& all = cases();  // generated before any timing
  std::size_t k = 0;
  long evaluations = 0, optimal = 0, solves = 0;
  for (auto _ : state) {
    const bench::PaperCase& c = all[k++ % all.size()];
    if constexpr (!std::is_same_v<std::decay_t<Untimed>, std::nullptr_t>) {
      state.PauseTiming();
      untimed(c);
      state.ResumeTiming();
    }
    const Solution s = solve(c);
    evaluations += s.evaluations;
    optimal += s.ok() ? 1 : 0;
    ++solves;
    benchmark::DoNotOptimize(s.q);
  }
  state.counters["evaluations"] = static_cast<double>(evaluations) / static_cast<double>(solves);
  state.counters["optimal_fraction"] = static_cast<double>(optimal) / static_cast<double>(solves);
}

template <typename Solve>
void run_solves(benchmark::State& state, Solve&& solve) {
  run_solves(state, std::forward<Solve>(solve), nullptr);
}

void BM_SolveCold(benchmark::State& state) {
  HandoverOptimizer opt;
  run_solves(state, [&](const bench::PaperCase& c) { return opt.solve(c.problem); });
}

void BM_SolveColdSingleStart(benchmark::State& state) {
  SolverOptions o;
  o.cold_starts = 1;
  o.mirror_start = false;
  HandoverOptimizer opt(o);
  run_solves(state, [&](const bench::PaperCase& c) { return opt.solve(c.problem); });
}

void BM_SolveColdThorough(benchmark::State& state) {
  HandoverOptimizer opt(SolverOptions::thorough());
  run_solves(state, [&](const bench::PaperCase& c) { return opt.solve(c.problem); });
}

/// Online use: the previous re-solve of the user's problem (untimed) leaves the SQP's
/// Hessian behind, then the measured posture moves and the timed re-solve starts from the
/// previous optimum.
void BM_SolveWarm(benchmark::State& state) {
  HandoverOptimizer opt;
  run_solves(
      state, [&](const bench::PaperCase& c) { return opt.solve(c.moved, c.reference_q); },
      [&](const bench::PaperCase& c) {
        benchmark::DoNotOptimize(opt.solve(c.problem, c.reference_q).q);
      });
}

}  // namespace

BENCHMARK(BM_SolveCold)->Apply(bench::with_statistics)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SolveColdSingleStart)->Apply(bench::with_statistics)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SolveColdThorough)->Apply(bench::with_statistics)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SolveWarm)->Apply(bench::with_statistics)->Unit(benchmark::kMicrosecond);
BENCHMARK_MAIN();
