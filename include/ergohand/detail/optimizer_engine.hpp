// SPDX-License-Identifier: BSD-3-Clause
/// @file
/// The optimiser's engine: the multi-start strategy over the two local methods (the stages of
/// docs/optimisation.md §2) and the solver state they share, behind HandoverOptimizer
/// (optimizer.hpp), which includes this header unless ERGOHAND_SEPARATE_COMPILATION is
/// defined. With it defined, exactly one translation unit includes this header and compiles
/// HandoverOptimizer's members (src/optimizer.cpp; docs/performance.md, "Separate
/// compilation"). Needs NLopt.
#pragma once

#include <ergohand/costs.hpp>
#include <ergohand/detail/assert.hpp>
#include <ergohand/detail/local_run.hpp>
#include <ergohand/detail/nlopt_backend.hpp>
#include <ergohand/detail/sqp_view.hpp>
#include <ergohand/detail/starts.hpp>
#include <ergohand/optimizer.hpp>
#include <ergohand/problem.hpp>
#include <ergohand/solution.hpp>
#include <ergohand/types.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <utility>

namespace ergohand {
namespace detail {

/// Everything a solve mutates, and the stages that mutate it. Heap-held by HandoverOptimizer
/// and never moved, because NLopt's callbacks and the backend refer to it.
class OptimizerEngine {
 public:
  /// A cold (`warm` null) or warm solve with `options` (HandoverOptimizer::solve).
  Solution solve(const SolverOptions& options, const HandoverProblemd& problem,
                 const JointVectord* warm) noexcept {
    const auto t0 = Clock::now();
    options_ = options;
    Solution sol;
    try {
      if (Validation v = check_input(problem, warm); !v) {
        sol.validation = std::move(v);
        finish_invalid(sol, t0);
        return sol;
      }
    } catch (...) {  // std::bad_alloc while building a message
      sol.status = Status::SolverFailure;
      return sol;
    }
    prepare(problem, warm, t0);
    // The problem is non-convex (kinematic branches give several local optima), so a cold
    // solve searches from several starts; a warm solve trusts its start and falls back only
    // when it finds nothing feasible (docs/optimisation.md §2, the table of stages).
    Search s{problem, warm, warm ? 1 : std::max(1, options_.cold_starts)};
    if (!warm) best_hessian_.setIdentity();
    run_starts(s);
    run_mirror_start(s);
    retry_failed_starts(s);
    if (options_.own_sqp && !warm) sqp_.reset_hessian(best_hessian_);
    continue_capped_run(s);
    const bool cold_auglag = !warm && options_.cold_auglag && !budget_exhausted();
    if (cold_auglag) auglag_then_polish(s);
    run_fallbacks(s, cold_auglag);
    if (nlopt_state_ == NloptState::Rejected) {
      sol.status = Status::SolverFailure;
      sol.validation = {"options", "NLopt rejected the problem set-up"};
      finish(sol, LocalRun{}, problem, t0);
      return sol;
    }
    sol.status = classify(s.best);
    finish(sol, s.best, problem, t0);
    return sol;  // every return names sol: no copy of the Solution (NRVO)
  }

 private:
  using Clock = SolveContext::Clock;
  using JointMatrix = Eigen::Matrix<double, kNumJoints, kNumJoints>;
  using SqpSolver = Sqp<kNumJoints, 1, ProblemEvaluator<double>::kMaxInequalities>;
  /// [rad] two converged SQP runs closer than this found the same optimum.
  static constexpr double kSameOptimum = 1e-5;

  /// One solve's search: its inputs and the best run so far.
  struct Search {
    const HandoverProblemd& problem;
    const JointVectord* warm{nullptr};
    int num_starts{1};
    LocalRun best{};
    std::uint32_t sqp_failed{0};  ///< bit i: the SQP failed from start i (i < 32)
  };

  /// The problem, the warm start and the options, in that order.
  [[nodiscard]] Validation check_input(const HandoverProblemd& problem,
                                       const JointVectord* warm) const {
    if (Validation v = validate(problem); !v) return v;
    if (warm && !all_finite(*warm)) return {"warm_start", "must be finite"};
    return validate(options_);
  }

  /// Binds the evaluator, sets the scaling y = s ⊙ q with s_i = √(∂²f/∂q_i²)
  /// (docs/optimisation.md §2) and resets the budgets. NLopt is configured by the first run
  /// that needs it (most solves need none).
  void prepare(const HandoverProblemd& problem, const JointVectord* warm,
               Clock::time_point t0) noexcept {
    SolveContext& c = ctx_;
    c.eval.reset(problem);
    c.scale = objective_hessian_diagonal(problem.impairment, problem.terms).cwiseSqrt();
    // The kept SQP Hessian lives in y: it is meaningless after a cold start or a new scaling.
    if (!warm || c.scale != sqp_scale_) sqp_.reset_hessian();
    sqp_scale_ = c.scale;
    c.evaluations = 0;
    c.attempts = 0;
    c.start_budget(t0, options_.max_time_s);
    nlopt_state_ = NloptState::Unconfigured;
    summary_current_ = false;
  }

  // --- The stages of a solve ---------------------------------------------------------------

  /// Stage 1: the SQP from each start (a warm solve: one, with the kept Hessian); with
  /// own_sqp off, NLopt SLSQP instead.
  void run_starts(Search& s) noexcept {
    std::array<LocalRun, 2> first{};  // the SQP runs from q_m and q_n
    // (Start 0's run checks the budget itself: out_of_budget.)
    for (int i = 0; i < s.num_starts && (i == 0 || !budget_exhausted()); ++i) {
      // The midpoint of q_m and q_n is skipped when both led to the same optimum: it lies in
      // that basin too in practice (docs/optimisation.md §2).
      if (i == 2 && succeeded(first[0]) && succeeded(first[1]) &&
          (first[0].q - first[1].q).cwiseAbs().maxCoeff() <= kSameOptimum)
        continue;
      if (!options_.own_sqp) {
        slsqp_from_start(s, i);
        continue;
      }
      const LocalRun a = sqp_from(s, start(s, i), i == 0 ? SolvePath::Sqp : SolvePath::SqpRestart);
      if (i < 2) first[static_cast<std::size_t>(i)] = a;
      if (!succeeded(a)) s.sqp_failed |= i < 32 ? (1u << i) : 0u;
    }
  }

  /// Stage 2 (cold solves): the SQP from the mirror branch of the best optimum.
  void run_mirror_start(Search& s) noexcept {
    if (options_.own_sqp && !s.warm && options_.mirror_start && succeeded(s.best) &&
        !budget_exhausted())
      sqp_from(s, mirror_branch(s.problem, s.best.q), SolvePath::SqpRestart);
  }

  /// Stage 3: NLopt SLSQP from the starts where the SQP failed, while no start reached a
  /// feasible optimum (starts after the 32nd are not retried).
  void retry_failed_starts(Search& s) noexcept {
    for (int i = 0; i < s.num_starts && !succeeded(s.best) && !budget_exhausted(); ++i)
      if (i < 32 && (s.sqp_failed & (1u << i)) != 0u) slsqp_from_start(s, i);
  }

  /// A feasible point where a run stopped on its per-attempt cap: NLopt SLSQP continues.
  void continue_capped_run(Search& s) noexcept {
    if (is_feasible(s.best) && !s.best.converged() && !budget_exhausted())
      consider(s, run_nlopt(NloptMethod::Slsqp, s.best.q, s.best.path));
  }

  /// Stage 4: AUGLAG + LBFGS from start 0, polished by SLSQP.
  void auglag_then_polish(Search& s) noexcept {
    const LocalRun a = run_nlopt(NloptMethod::Auglag, start(s, 0), SolvePath::Auglag);
    consider(s, a);
    if (!budget_exhausted()) consider(s, run_nlopt(NloptMethod::Slsqp, a.q, SolvePath::Auglag));
  }

  /// Stages 4–5 when nothing feasible converged: AUGLAG (unless it ran already), then SLSQP
  /// from further starts.
  void run_fallbacks(Search& s, bool auglag_ran) noexcept {
    if (succeeded(s.best) || !options_.fallbacks) return;
    if (!auglag_ran && !budget_exhausted()) auglag_then_polish(s);
    for (int r = 0; r < options_.restarts && !succeeded(s.best) && !budget_exhausted(); ++r)
      consider(s,
               run_nlopt(NloptMethod::Slsqp, start(s, s.num_starts + r), SolvePath::SlsqpRestart));
  }

  /// The Status of a solve whose best run is `best`.
  [[nodiscard]] Status classify(const LocalRun& best) const noexcept {
    const SolveContext& c = ctx_;
    if (is_feasible(best)) {
      if (best.converged()) return Status::Optimal;
      if (c.time_left() <= 0.0 || best.outcome == LocalOutcome::MaxTime) return Status::MaxTime;
      if (c.evaluations >= options_.max_evaluations || best.outcome == LocalOutcome::MaxEvaluations)
        return Status::MaxEvaluations;
      return Status::SolverFailure;
    }
    if (c.time_left() <= 0.0) return Status::MaxTime;
    if (c.evaluations >= options_.max_evaluations) return Status::MaxEvaluations;
    return Status::Infeasible;
  }

  // --- Ranking -----------------------------------------------------------------------------

  void consider(Search& s, const LocalRun& a) const noexcept {
    if (better(a, s.best)) s.best = a;
  }
  [[nodiscard]] bool succeeded(const LocalRun& a) const noexcept {
    return is_feasible(a) && a.converged();
  }
  /// Feasible beats infeasible; among feasible, converged beats stopped early (a run cut by
  /// its evaluation cap may sit a hair outside the optimum's constraints with a lower
  /// objective), then the lower objective; among infeasible, the smaller violation.
  [[nodiscard]] bool better(const LocalRun& a, const LocalRun& b) const noexcept {
    const bool fa = is_feasible(a), fb = is_feasible(b);
    if (fa != fb) return fa;
    if (!fa) return a.violation < b.violation;
    if (a.converged() != b.converged()) return a.converged();
    return a.objective < b.objective;
  }
  [[nodiscard]] bool is_feasible(const LocalRun& a) const noexcept {
    return a.violation <= options_.feasibility_tolerance;
  }
  [[nodiscard]] bool budget_exhausted() noexcept {
    return ctx_.out_of_time() || ctx_.evaluations >= options_.max_evaluations;
  }

  /// Start i of the search (detail/starts.hpp).
  [[nodiscard]] JointVectord start(const Search& s, int i) const noexcept {
    return start_point(s.problem, s.warm, ctx_.eval.bounds(), i);
  }

  // --- Local runs --------------------------------------------------------------------------

  /// A run from `start` (clamped) with no budget left (`late`: no time) ends there, with the
  /// reason.
  [[nodiscard]] bool out_of_budget(LocalRun& a, int evaluations_left, bool late) noexcept {
    if (!late && evaluations_left > 0) return false;
    a.outcome = late ? LocalOutcome::MaxTime : LocalOutcome::MaxEvaluations;
    score(a);
    return true;
  }

  LocalRun run_nlopt(NloptMethod method, const JointVectord& start, SolvePath path) noexcept {
    SolveContext& c = ctx_;
    LocalRun a;
    a.path = path;
    a.q = c.clamp(start);
    const int evals_left =
        std::min(options_.max_evaluations - c.evaluations, options_.max_evaluations_per_attempt);
    if (out_of_budget(a, evals_left, c.out_of_time())) return a;
    if (nlopt_state_ == NloptState::Unconfigured)
      nlopt_state_ = nlopt_.configure(options_) ? NloptState::Configured : NloptState::Rejected;
    if (nlopt_state_ == NloptState::Rejected) {  // the solve reports it (solve())
      score(a);
      return a;
    }
    // NLopt keeps its own time limit and takes one ≤ 0 for none: from a fresh read (the
    // schedule of SolveContext::out_of_time can lag the deadline).
    const double time_left = c.time_left();
    if (out_of_budget(a, evals_left, !(time_left > 0.0))) return a;
    ++c.attempts;
    a.outcome = nlopt_.run(method, a.q, evals_left, time_left);
    score(a);
    return a;
  }

  void slsqp_from_start(Search& s, int i) noexcept {
    consider(s, run_nlopt(NloptMethod::Slsqp, start(s, i),
                          i == 0 ? SolvePath::Slsqp : SolvePath::SlsqpRestart));
  }

  /// The SQP from q0 (a cold solve: with B = I and BFGS; a warm one: with Newton steps from
  /// the kept B), ranked; a cold solve keeps the Hessian of its best run (a warm solve's one
  /// run leaves its own in the SQP).
  LocalRun sqp_from(Search& s, const JointVectord& q0, SolvePath path) noexcept {
    if (!s.warm) sqp_.reset_hessian();
    LocalRun a = run_sqp(q0, path, s.warm != nullptr);
    if (!s.warm && better(a, s.best)) best_hessian_ = sqp_.hessian();
    consider(s, a);
    return a;
  }

  /// Newton steps (the exact Hessian of the Lagrangian) for warm re-solves, which start near
  /// an optimum; BFGS for cold starts, from which Newton found worse local optima more often
  /// (docs/optimisation.md §2).
  LocalRun run_sqp(const JointVectord& start, SolvePath path, bool newton) noexcept {
    SolveContext& c = ctx_;
    LocalRun a;
    a.path = path;
    a.q = c.clamp(start);
    SqpSettings settings;
    settings.xtol_rel = options_.xtol_rel;
    settings.constraint_tolerance = options_.constraint_tolerance;
    settings.newton = newton;
    settings.max_evaluations =
        std::min({options_.max_evaluations - c.evaluations, options_.max_evaluations_per_attempt,
                  path == SolvePath::SqpRestart ? options_.max_evaluations_per_restart
                                                : options_.max_evaluations_per_attempt});
    if (out_of_budget(a, settings.max_evaluations, c.out_of_time())) return a;
    ++c.attempts;
    JointVectord y = a.q.cwiseProduct(c.scale);
    const JointVectord lower = c.eval.bounds().lower.cwiseProduct(c.scale);
    const JointVectord upper = c.eval.bounds().upper.cwiseProduct(c.scale);
    SqpView view{c};
    int evaluations = 0;
    const SqpResult r = sqp_.solve(view, y, lower, upper, settings, evaluations);
    a.q = c.clamp(c.unscaled(y.data()));
    a.outcome = sqp_outcome(r, r != SqpResult::Converged && c.time_left() <= 0.0);
    // A failed run leaves no trustworthy curvature for the next solve.
    if (r != SqpResult::Converged) sqp_.reset_hessian();
    score(a);
    return a;
  }

  /// The library's own verdict on a posture (NLopt 2.7.1's success codes are not trusted).
  void score(LocalRun& a) noexcept {
    ctx_.eval.summarize(a.q, summary_);
    summary_q_ = a.q;
    summary_current_ = true;
    a.violation = summary_.max_violation;
    a.objective = ctx_.eval.objective_value();
    if (!std::isfinite(a.objective)) a.violation = std::numeric_limits<double>::infinity();
  }

  void finish(Solution& sol, const LocalRun& best, const HandoverProblemd& p,
              Clock::time_point t0) noexcept {
    SolveContext& c = ctx_;
    sol.path = best.path;
    sol.q = best.q;
    if (summary_current_ && best.q == summary_q_) {  // scored last (a warm solve's one run)
      c.eval.evaluate(best.q);                       // cached: the evaluator is still there
      sol.constraints.assign_used(summary_);
    } else {
      c.eval.summarize(best.q, sol.constraints);
    }
    sol.max_violation = sol.constraints.max_violation;
    sol.objective = c.eval.objective_value();
    sol.psi = compensation_cost(p.impairment, best.q, p.terms.q_nominal);
    sol.psi_measured = compensation_cost(p.impairment, p.terms.q_measured, p.terms.q_nominal);
    sol.object_position = c.eval.object_position();
    sol.elbow_position = c.eval.elbow_position();
    sol.hand_pose = hand_pose(c.eval.frames());
    sol.evaluations = c.evaluations;
    sol.attempts = c.attempts;
    sol.solve_time_us = std::chrono::duration<double, std::micro>(Clock::now() - t0).count();
  }

  static void finish_invalid(Solution& sol, Clock::time_point t0) noexcept {
    sol.status = Status::InvalidInput;
    sol.solve_time_us = std::chrono::duration<double, std::micro>(Clock::now() - t0).count();
  }

  /// Whether NLopt holds this solve's problem set-up.
  enum class NloptState { Unconfigured, Configured, Rejected };

  SolverOptions options_;  ///< those of the solve that runs
  NloptState nlopt_state_{NloptState::Unconfigured};
  SolveContext ctx_{};
  NloptBackend nlopt_{ctx_};
  SqpSolver sqp_{};
  JointVectord sqp_scale_{JointVectord::Ones()};  ///< the s that sqp_'s Hessian was built in
  /// A cold solve's SQP Hessian at its best run so far, I at its start (not in Search: a warm
  /// solve has no use for it, and setting it up writes 512 bytes).
  JointMatrix best_hessian_{JointMatrix::Identity()};
  ConstraintSummary<double> summary_{};           ///< of the last run scored in this solve …
  JointVectord summary_q_{JointVectord::Zero()};  ///< … at this posture
  bool summary_current_{false};
};

}  // namespace detail

// --- HandoverOptimizer's members (declared in optimizer.hpp) --------------------------------

ERGOHAND_OPTIMIZER_INLINE HandoverOptimizer::HandoverOptimizer(SolverOptions options)
    : options_(options), engine_(std::make_unique<detail::OptimizerEngine>()) {}
ERGOHAND_OPTIMIZER_INLINE HandoverOptimizer::HandoverOptimizer(HandoverOptimizer&&) noexcept =
    default;
ERGOHAND_OPTIMIZER_INLINE HandoverOptimizer& HandoverOptimizer::operator=(
    HandoverOptimizer&&) noexcept = default;
ERGOHAND_OPTIMIZER_INLINE HandoverOptimizer::~HandoverOptimizer() = default;

ERGOHAND_OPTIMIZER_INLINE Solution
HandoverOptimizer::solve(const HandoverProblemd& problem) noexcept {
  return solve_impl(problem, nullptr);
}

ERGOHAND_OPTIMIZER_INLINE Solution
HandoverOptimizer::solve(const HandoverProblemd& problem, const JointVectord& warm_start) noexcept {
  return solve_impl(problem, &warm_start);
}

ERGOHAND_OPTIMIZER_INLINE Solution
HandoverOptimizer::solve_impl(const HandoverProblemd& problem, const JointVectord* warm) noexcept {
  if (!engine_) {  // a moved-from optimiser
    try {
      engine_ = std::make_unique<detail::OptimizerEngine>();
    } catch (...) {  // std::bad_alloc
      Solution sol;
      sol.status = Status::SolverFailure;
      return sol;
    }
  }
  return engine_->solve(options_, problem, warm);
}

}  // namespace ergohand
