// SPDX-License-Identifier: BSD-3-Clause
/// @file
/// What the multi-start strategy (optimizer.hpp) and its local methods (detail/sqp.hpp,
/// detail/nlopt_backend.hpp) share: the outcome of one local run, and the state of one solve
/// that every run reads and counts into. Eigen only.
#pragma once

#include <ergohand/detail/assert.hpp>
#include <ergohand/problem.hpp>
#include <ergohand/solution.hpp>
#include <ergohand/types.hpp>

#include <chrono>
#include <limits>

namespace ergohand::detail {

/// How one local run (own SQP or NLopt) from one start ended, in the strategy's own terms.
enum class LocalOutcome {
  Converged,          ///< a KKT point (NLopt: success or roundoff-limited)
  MaxEvaluations,     ///< the run's evaluation cap or the solve's budget was reached
  MaxTime,            ///< the solve's time budget ran out
  Stalled,            ///< the violation stopped falling (own SQP)
  LocallyInfeasible,  ///< the linearised constraints have no solution here (own SQP)
  Failed,             ///< a non-finite value, a failed line search or an NLopt error
};

[[nodiscard]] constexpr const char* to_string(LocalOutcome o) noexcept {
  switch (o) {
    case LocalOutcome::Converged:
      return "converged";
    case LocalOutcome::MaxEvaluations:
      return "max_evaluations";
    case LocalOutcome::MaxTime:
      return "max_time";
    case LocalOutcome::Stalled:
      return "stalled";
    case LocalOutcome::LocallyInfeasible:
      return "locally_infeasible";
    case LocalOutcome::Failed:
      return "failed";
  }
  return "unknown";
}

/// One local run: where it ended and the library's own verdict on that posture.
struct LocalRun {
  JointVectord q{JointVectord::Zero()};  ///< [rad] end point, inside the impaired bounds
  double objective{std::numeric_limits<double>::infinity()};
  double violation{std::numeric_limits<double>::infinity()};  ///< [m or rad] largest violation
  LocalOutcome outcome{LocalOutcome::Failed};
  SolvePath path{SolvePath::None};
  [[nodiscard]] bool converged() const noexcept { return outcome == LocalOutcome::Converged; }
};

/// The state of one solve that the local methods share: the evaluator bound to the problem,
/// the variable scaling y = s ⊙ q, the budgets and what has been spent of them.
struct SolveContext {
  using Clock = std::chrono::steady_clock;

  ProblemEvaluator<double> eval{};
  JointVectord scale{JointVectord::Ones()};  ///< s: the local runs' variable is y = s ⊙ q
  int evaluations{0};                        ///< objective evaluations so far
  int attempts{0};                           ///< local runs started so far
  Clock::time_point deadline{};

  [[nodiscard]] double time_left() const noexcept {
    return std::chrono::duration<double>(deadline - Clock::now()).count();
  }
  /// q = y ⊘ s, exactly the same bits for the same y (the evaluator caches on q).
  [[nodiscard]] JointVectord unscaled(const double* y) const noexcept {
    ERGOHAND_ASSERT(y != nullptr, "SolveContext::unscaled: null y");
    return Eigen::Map<const JointVectord>(y).cwiseQuotient(scale);
  }
  /// q clamped into the impaired bounds.
  [[nodiscard]] JointVectord clamp(const JointVectord& q) const noexcept {
    return q.cwiseMax(eval.bounds().lower).cwiseMin(eval.bounds().upper);
  }
};

}  // namespace ergohand::detail
