// SPDX-License-Identifier: BSD-3-Clause
/// @file
/// The posture optimiser: a multi-start strategy over two local methods, ergohand's own SQP
/// (detail/sqp.hpp) and NLopt (detail/nlopt_backend.hpp), with the library's own feasibility
/// check after every run (docs/optimisation.md §1–§2). Needs NLopt: link
/// ergohand::optimizer. The vocabulary (Status, SolverOptions, Solution) is in solution.hpp.
///
/// Header-only by default: the strategy (detail/optimizer_engine.hpp) is included at the end.
/// A project that defines ERGOHAND_SEPARATE_COMPILATION in every translation unit sees the
/// declarations only and compiles the members once, in src/optimizer.cpp (CMake, from the
/// source tree: ergohand::optimizer_compiled); docs/performance.md, "Separate compilation".
#pragma once

#include <ergohand/problem.hpp>
#include <ergohand/solution.hpp>
#include <ergohand/types.hpp>

#include <memory>

#if defined(ERGOHAND_SEPARATE_COMPILATION)
#define ERGOHAND_OPTIMIZER_INLINE
#else
#define ERGOHAND_OPTIMIZER_INLINE inline
#endif

namespace ergohand {

namespace detail {
class OptimizerEngine;
}  // namespace detail

/// Solves HandoverProblems. Movable, not copyable: its solver state (NLopt's objects, whose
/// callbacks point into it, and the SQP's kept Hessian) lives on the heap and moves with the
/// optimiser. A moved-from optimiser may be destroyed or assigned to; solving with it
/// rebuilds the state. One optimiser per thread; reuse it across solves (the constraint
/// structure is re-registered only when the number of region faces or the presence of the
/// equality changes).
class HandoverOptimizer {
 public:
  /// @throws std::bad_alloc when NLopt cannot create its objects
  explicit HandoverOptimizer(SolverOptions options = {});
  HandoverOptimizer(const HandoverOptimizer&) = delete;
  HandoverOptimizer& operator=(const HandoverOptimizer&) = delete;
  HandoverOptimizer(HandoverOptimizer&&) noexcept;
  HandoverOptimizer& operator=(HandoverOptimizer&&) noexcept;
  ~HandoverOptimizer();

  [[nodiscard]] const SolverOptions& options() const noexcept { return options_; }
  /// Takes effect at the next solve, which validates them.
  void set_options(const SolverOptions& o) noexcept { options_ = o; }

  /// Cold solve: the SQP from the measured posture, the nominal posture and their midpoint
  /// (SolverOptions::cold_starts; the midpoint only when the first two found different
  /// optima) and from the mirror branch of the best of them (SolverOptions::mirror_start),
  /// every start clamped into the impaired bounds; NLopt SLSQP from the starts where the SQP
  /// failed when none reached a feasible optimum; the best feasible optimum is kept.
  /// Invalid problems or options give Status::InvalidInput with Solution::validation set.
  [[nodiscard]] Solution solve(const HandoverProblemd& problem) noexcept;
  /// Warm solve, started from `warm_start` (typically the previous q*) clamped into the
  /// impaired bounds. Real-time: no (bounded by SolverOptions::max_time_s, and NLopt, which
  /// allocates, runs when the SQP fails); run it off the 1 kHz loop.
  [[nodiscard]] Solution solve(const HandoverProblemd& problem,
                               const JointVectord& warm_start) noexcept;

 private:
  Solution solve_impl(const HandoverProblemd& problem, const JointVectord* warm) noexcept;

  SolverOptions options_;
  std::unique_ptr<detail::OptimizerEngine> engine_;  ///< null only when moved from
};

}  // namespace ergohand

#if !defined(ERGOHAND_SEPARATE_COMPILATION)
#include <ergohand/detail/optimizer_engine.hpp>
#endif
