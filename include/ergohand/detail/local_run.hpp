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

#include <algorithm>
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
  Clock::time_point start{};                 ///< when the solve started
  Clock::time_point deadline{};              ///< start + the time budget

  /// A solve's time budget starts at t0 (its first clock read).
  void start_budget(Clock::time_point t0, double max_time_s) noexcept {
    start = t0;
    deadline =
        t0 + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(max_time_s));
    next_clock_read_ = 1;
    expired_ = false;
  }
  /// [s] what is left of the budget, from a clock read.
  [[nodiscard]] double time_left() const noexcept {
    return std::chrono::duration<double>(deadline - Clock::now()).count();
  }
  /// Whether the budget is spent, for the checks before each evaluation and each local run.
  /// A clock read costs about 1 % of a warm solve, so the clock is read only when the
  /// evaluations reach a scheduled count: the first at 1; after a read at n evaluations with
  /// E of the budget B spent, the next where the average rate so far would spend half of
  /// what is left, n + max(1, ⌊n (B − E) / (2E)⌋). At a steady rate (E includes the solve's
  /// set-up, so the rate is overestimated) that read still comes before the deadline, and the reads
  /// close in as it nears: about log₂(B / (E/n)) of them in a solve that spends its whole budget.
  /// A run slowed down (preempted, say) after a read can overrun by at most the evaluations
  /// to the next one. Once spent, the budget stays spent (no further reads).
  [[nodiscard]] bool out_of_time() noexcept {
    if (expired_) return true;
    if (evaluations < next_clock_read_) return false;
    const Clock::time_point now = Clock::now();
    if (now >= deadline) return expired_ = true;
    const double spent = std::chrono::duration<double>(now - start).count();
    const double left = std::chrono::duration<double>(deadline - now).count();
    // Past int's range (a huge budget) the clock is simply not read again before the cap.
    const double ahead = spent > 0.0 ? evaluations * left / (2.0 * spent) : 0.0;
    next_clock_read_ = ahead >= static_cast<double>(std::numeric_limits<int>::max() - evaluations)
                           ? std::numeric_limits<int>::max()
                           : evaluations + std::max(1, static_cast<int>(ahead));
    return false;
  }
  /// The evaluation count of out_of_time()'s next clock read (for tests).
  [[nodiscard]] int next_clock_read() const noexcept { return next_clock_read_; }
  /// q = y ⊘ s, exactly the same bits for the same y (the evaluator caches on q).
  [[nodiscard]] JointVectord unscaled(const double* y) const noexcept {
    ERGOHAND_ASSERT(y != nullptr, "SolveContext::unscaled: null y");
    return Eigen::Map<const JointVectord>(y).cwiseQuotient(scale);
  }
  /// q clamped into the impaired bounds.
  [[nodiscard]] JointVectord clamp(const JointVectord& q) const noexcept {
    return q.cwiseMax(eval.bounds().lower).cwiseMin(eval.bounds().upper);
  }

 private:
  int next_clock_read_{1};
  bool expired_{false};
};

}  // namespace ergohand::detail
