// SPDX-License-Identifier: BSD-3-Clause
/// @file
/// The posture optimiser: ergohand's own SQP (detail/sqp.hpp) with analytic gradients from
/// several starts, the library's own feasibility check after every run, and NLopt fallbacks
/// (SLSQP, AUGLAG + LBFGS, other starts) before a problem is declared infeasible (DESIGN.md §5;
/// docs/optimisation.md).
#pragma once

#include <ergohand/detail/sqp.hpp>
#include <ergohand/problem.hpp>
#include <ergohand/types.hpp>

#include <nlopt.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdint>
#include <limits>
#include <string>
#include <utility>

namespace ergohand {

/// Outcome of a solve. Only Optimal promises a converged posture meeting every constraint.
enum class Status {
  Optimal,         ///< converged, every constraint within SolverOptions::feasibility_tolerance
  Infeasible,      ///< no feasible posture found; q is the least-violating one
  InvalidInput,    ///< the problem failed validation; see Solution::message
  MaxTime,         ///< the time budget ran out; q is the best posture so far (check max_violation)
  MaxEvaluations,  ///< the evaluation budget ran out; q is the best posture so far
  SolverFailure,   ///< NLopt failed on every attempt; q is the best posture so far
};

[[nodiscard]] constexpr const char* to_string(Status s) noexcept {
  switch (s) {
    case Status::Optimal:
      return "optimal";
    case Status::Infeasible:
      return "infeasible";
    case Status::InvalidInput:
      return "invalid_input";
    case Status::MaxTime:
      return "max_time";
    case Status::MaxEvaluations:
      return "max_evaluations";
    case Status::SolverFailure:
      return "solver_failure";
  }
  return "unknown";
}

/// Which attempt produced the returned posture.
enum class SolvePath {
  None,          ///< nothing ran (invalid input)
  Slsqp,         ///< SLSQP from the warm or measured start
  Auglag,        ///< AUGLAG + LBFGS from that start, polished by SLSQP
  SlsqpRestart,  ///< SLSQP from another start (nominal posture, centre of the bounds, …)
  Sqp,           ///< ergohand's own SQP from the warm start or the measured posture
  SqpRestart,    ///< ergohand's own SQP from another start
};

[[nodiscard]] constexpr const char* to_string(SolvePath p) noexcept {
  switch (p) {
    case SolvePath::None:
      return "none";
    case SolvePath::Slsqp:
      return "slsqp";
    case SolvePath::Auglag:
      return "auglag";
    case SolvePath::SlsqpRestart:
      return "slsqp_restart";
    case SolvePath::Sqp:
      return "sqp";
    case SolvePath::SqpRestart:
      return "sqp_restart";
  }
  return "unknown";
}

/// Tuning of HandoverOptimizer. The defaults suit the paper's problems in metres and radians.
struct SolverOptions {
  /// [m or rad] a posture is feasible when no constraint is violated by more than this.
  double feasibility_tolerance{1e-6};
  /// [m] tolerance handed to NLopt per constraint; tighter than the acceptance so that
  /// converged points pass it.
  double constraint_tolerance{1e-9};
  double xtol_rel{1e-9};                 ///< NLopt relative step tolerance
  double ftol_abs{1e-14};                ///< NLopt absolute objective tolerance
  int max_evaluations{4000};             ///< objective evaluations over every attempt of one solve
  int max_evaluations_per_attempt{400};  ///< cap of one NLopt or SQP run
  /// Cap of the SQP from each further cold start: a start that has not converged by then is
  /// in a basin no better than the others in practice, and is abandoned (NLopt SLSQP then
  /// retries it only if no start reached a feasible point).
  int max_evaluations_per_restart{60};
  double max_time_s{0.05};  ///< [s] wall-time budget over every attempt of one solve
  /// Cold solves run the SQP from this many starts (measured posture, nominal posture, their
  /// midpoint, then shoulder-branch seeds) and keep the best: the problem has several local
  /// optima. 1 gives a single-start solve from the measured posture.
  int cold_starts{3};
  /// Cold solves then run the SQP once more from the mirror branch of the best optimum so
  /// far: its trunk flexion, shoulder abduction and shoulder flexion reflected about the
  /// nominal posture (the arm reaching the same point from the other side). On random
  /// problems this finds a better basin about once in 300 solves (docs/optimisation.md §2, §4).
  bool mirror_start{true};
  /// Cold solves also run AUGLAG + LBFGS from the measured posture and polish its result
  /// with SLSQP. Off by default: it costs ~150 evaluations and, with the mirror start, no
  /// longer finds better optima on the test and benchmark problems (SolverOptions::thorough()).
  bool cold_auglag{false};
  /// Run the starts with ergohand's own SQP (detail/sqp.hpp) rather than NLopt's SLSQP: the
  /// same method with a fixed-size QP solver, about twice as fast per iteration, and it keeps
  /// its quasi-Newton Hessian from one solve to the next, so that re-solving after the user
  /// moved a few degrees takes a few iterations. NLopt SLSQP takes over from any start where
  /// it does not reach a feasible KKT point.
  bool own_sqp{true};
  bool fallbacks{true};  ///< try AUGLAG + LBFGS and other starts when nothing is feasible
  int restarts{4};       ///< fallback SLSQP restarts after AUGLAG

  /// The defaults plus the cold AUGLAG attempt: cold solves about 4× slower, for offline use
  /// where the last basin matters more than time (docs/performance.md).
  [[nodiscard]] static SolverOptions thorough() noexcept {
    SolverOptions o;
    o.cold_auglag = true;
    return o;
  }
};

/// Result of HandoverOptimizer::solve(). All positions in B.
struct Solution {
  Status status{Status::InvalidInput};
  SolvePath path{SolvePath::None};
  /// Why, for InvalidInput: the offending field and the reason; ok() (empty field) otherwise.
  Validation validation{};
  std::string message{};  ///< deprecated: validation.message(), kept for one release
  JointVectord q{JointVectord::Constant(std::numeric_limits<double>::quiet_NaN())};  ///< q* [rad]
  double objective{std::numeric_limits<double>::quiet_NaN()};                        ///< f(q*)
  double psi{std::numeric_limits<double>::quiet_NaN()};           ///< Ψ(q*) [rad²]
  double psi_measured{std::numeric_limits<double>::quiet_NaN()};  ///< Ψ(q_m) [rad²]
  Vector3d object_position{Vector3d::Constant(std::numeric_limits<double>::quiet_NaN())};
  Vector3d elbow_position{Vector3d::Constant(std::numeric_limits<double>::quiet_NaN())};
  Isometry3d hand_pose{Isometry3d::Identity()};  ///< B_T_H(q*)
  ConstraintSummary<double> constraints{};       ///< every constraint's value and margin
  double max_violation{std::numeric_limits<double>::infinity()};  ///< [m or rad], ≥ 0
  int evaluations{0};       ///< objective evaluations over every attempt
  int attempts{0};          ///< NLopt runs
  double solve_time_us{0};  ///< wall time of solve()

  [[nodiscard]] bool ok() const noexcept { return status == Status::Optimal; }
};

/// Solves HandoverProblems. Owns its NLopt objects, which hold callbacks pointing at this
/// object: it is neither copyable nor movable. One optimiser per thread; reuse it across
/// solves (the constraint structure is re-registered only when the number of region faces or
/// the presence of the equality changes).
class HandoverOptimizer {
 public:
  explicit HandoverOptimizer(SolverOptions options = {}) : options_(options) {
    slsqp_ = nlopt_create(NLOPT_LD_SLSQP, kNumJoints);
    auglag_ = nlopt_create(NLOPT_AUGLAG, kNumJoints);
    nlopt_opt local = nlopt_create(NLOPT_LD_LBFGS, kNumJoints);
    if (!slsqp_ || !auglag_ || !local) {
      nlopt_destroy(local);
      destroy();
      throw std::bad_alloc();
    }
    nlopt_set_xtol_rel(local, 1e-10);
    nlopt_set_ftol_abs(local, 1e-14);
    nlopt_set_maxeval(local, 400);
    nlopt_set_local_optimizer(auglag_, local);  // copies it
    nlopt_destroy(local);
    for (nlopt_opt o : {slsqp_, auglag_}) nlopt_set_min_objective(o, &objective_cb, this);
  }
  ~HandoverOptimizer() { destroy(); }
  HandoverOptimizer(const HandoverOptimizer&) = delete;
  HandoverOptimizer& operator=(const HandoverOptimizer&) = delete;
  HandoverOptimizer(HandoverOptimizer&&) = delete;
  HandoverOptimizer& operator=(HandoverOptimizer&&) = delete;

  [[nodiscard]] const SolverOptions& options() const noexcept { return options_; }
  void set_options(const SolverOptions& o) noexcept { options_ = o; }

  /// Cold solve: the SQP from the measured posture, the nominal posture and their midpoint
  /// (SolverOptions::cold_starts; the midpoint only when the first two found different
  /// optima) and from the mirror branch of the best of them
  /// (SolverOptions::mirror_start), every start clamped into the impaired bounds; NLopt
  /// SLSQP from the starts where the SQP failed when none reached a feasible optimum; the best
  /// feasible optimum is kept.
  [[nodiscard]] Solution solve(const HandoverProblemd& problem) noexcept {
    return solve_impl(problem, nullptr);
  }
  /// Warm solve, started from `warm_start` (typically the previous q*) clamped into the
  /// impaired bounds. Real-time: no (bounded by SolverOptions::max_time_s, and NLopt, which
  /// allocates, runs when the SQP fails); run it off the 1 kHz loop.
  [[nodiscard]] Solution solve(const HandoverProblemd& problem,
                               const JointVectord& warm_start) noexcept {
    return solve_impl(problem, &warm_start);
  }

 private:
  using Clock = std::chrono::steady_clock;
  using JointMatrix = Eigen::Matrix<double, kNumJoints, kNumJoints>;
  /// [rad] two converged SQP runs closer than this found the same optimum.
  static constexpr double kSameOptimum = 1e-5;

  struct Attempt {
    JointVectord q{JointVectord::Zero()};
    double objective{std::numeric_limits<double>::infinity()};
    double violation{std::numeric_limits<double>::infinity()};
    nlopt_result result{NLOPT_FAILURE};
    SolvePath path{SolvePath::None};
    [[nodiscard]] bool converged() const noexcept {
      return (result > 0 && result != NLOPT_MAXEVAL_REACHED && result != NLOPT_MAXTIME_REACHED) ||
             result == NLOPT_ROUNDOFF_LIMITED;
    }
  };

  void destroy() noexcept {
    nlopt_destroy(slsqp_);
    nlopt_destroy(auglag_);
    slsqp_ = auglag_ = nullptr;
  }

  Solution solve_impl(const HandoverProblemd& problem, const JointVectord* warm) noexcept {
    const auto t0 = Clock::now();
    Solution sol;
    try {
      if (Validation v = validate(problem); !v) {
        sol.message = v.message();
        sol.validation = std::move(v);
        return finish_invalid(sol, t0);
      }
      if (warm && !all_finite(*warm)) {
        sol.validation = {"warm_start", "must be finite"};
        sol.message = sol.validation.message();
        return finish_invalid(sol, t0);
      }
    } catch (...) {  // std::bad_alloc while building a message
      sol.status = Status::SolverFailure;
      return sol;
    }

    eval_.reset(problem);
    // NLopt works on y = s ⊙ q with s_i = √(∂²f/∂q_i²), so that the objective's Hessian is
    // the identity SLSQP starts its quasi-Newton model from (docs/optimisation.md §5).
    const JointVectord& w = problem.impairment.w;
    const JointVectord healthy = JointVectord::Ones() - w;
    scale_ = (2.0 * (w.cwiseAbs2() + problem.terms.alpha * healthy.cwiseAbs2())).cwiseSqrt();
    // The kept SQP Hessian lives in y: it is meaningless after a cold start or a new scaling.
    if (!warm || scale_ != sqp_scale_) sqp_.reset_hessian();
    sqp_scale_ = scale_;
    evaluations_ = 0;
    attempts_ = 0;
    deadline_ = t0 + std::chrono::duration_cast<Clock::duration>(
                         std::chrono::duration<double>(options_.max_time_s));
    if (!configure()) {
      sol.status = Status::SolverFailure;
      sol.message = "NLopt rejected the problem set-up";
      return finish(sol, Attempt{}, problem, t0);
    }

    // The problem is non-convex (kinematic branches give several local optima), so a cold
    // solve searches from several starts; a warm solve trusts its start and falls back only
    // when it finds nothing feasible.
    Attempt best;
    const auto consider = [&](const Attempt& a) {
      if (better(a, best)) best = a;
    };
    const auto succeeded = [&](const Attempt& a) { return is_feasible(a) && a.converged(); };
    const auto solved = [&] { return succeeded(best); };
    const auto start_point = [&](int i) { return start(problem, warm, i); };
    const auto auglag_then_polish = [&] {
      const Attempt a = run(auglag_, start_point(0), SolvePath::Auglag);
      consider(a);
      if (!budget_exhausted()) consider(run(slsqp_, a.q, SolvePath::Auglag));
    };

    // 1. SQP from each start (a warm solve: one, with the kept Hessian), then from the mirror
    // branch of the best optimum; NLopt SLSQP from the starts where the SQP failed, while no
    // start reached a feasible optimum (with own_sqp off: NLopt SLSQP from every start).
    const int num_starts = warm ? 1 : std::max(1, options_.cold_starts);
    JointMatrix best_hessian = JointMatrix::Identity();
    const auto sqp_from = [&](const JointVectord& q0, SolvePath path) {
      if (!warm) sqp_.reset_hessian();
      const Attempt a = run_sqp(q0, path);
      if (better(a, best)) best_hessian = sqp_.hessian();
      consider(a);
      return a;
    };
    const auto slsqp_from_start = [&](int i) {
      consider(run(slsqp_, start_point(i), i == 0 ? SolvePath::Slsqp : SolvePath::SlsqpRestart));
    };
    // Bit i: the SQP failed from start i (starts after the 32nd are not retried with NLopt).
    std::uint32_t sqp_failed = 0;
    std::array<Attempt, 2> first{};  // the SQP runs from q_m and q_n
    for (int i = 0; i < num_starts && !budget_exhausted(); ++i) {
      // The midpoint of q_m and q_n is skipped when both led to the same optimum: it lies in
      // that basin too in practice (on the benchmark problems and the test seed always; on
      // one other seed of 1000 random problems it would have found one better optimum).
      if (i == 2 && succeeded(first[0]) && succeeded(first[1]) &&
          (first[0].q - first[1].q).cwiseAbs().maxCoeff() <= kSameOptimum)
        continue;
      if (!options_.own_sqp) {
        slsqp_from_start(i);
        continue;
      }
      const Attempt a = sqp_from(start_point(i), i == 0 ? SolvePath::Sqp : SolvePath::SqpRestart);
      if (i < 2) first[static_cast<std::size_t>(i)] = a;
      if (!succeeded(a)) sqp_failed |= i < 32 ? (1u << i) : 0u;
    }
    if (options_.own_sqp && !warm && options_.mirror_start && solved() && !budget_exhausted())
      sqp_from(mirror_branch(problem, best.q), SolvePath::SqpRestart);
    for (int i = 0; i < num_starts && !solved() && !budget_exhausted(); ++i)
      if (i < 32 && (sqp_failed & (1u << i)) != 0u) slsqp_from_start(i);
    // The next warm solve continues with the curvature of the best start.
    if (options_.own_sqp && !warm) sqp_.reset_hessian(best_hessian);
    // A feasible point where SLSQP stopped on its per-attempt cap: continue from it.
    if (is_feasible(best) && !best.converged() && !budget_exhausted())
      consider(run(slsqp_, best.q, best.path));
    // 2. Cold solves: the augmented Lagrangian often lands in a better basin.
    const bool cold_auglag = !warm && options_.cold_auglag && !budget_exhausted();
    if (cold_auglag) auglag_then_polish();
    // 3. Fallbacks when nothing feasible converged.
    if (!solved() && options_.fallbacks) {
      if (!cold_auglag && !budget_exhausted()) auglag_then_polish();
      for (int r = 0; r < options_.restarts && !solved() && !budget_exhausted(); ++r)
        consider(run(slsqp_, start_point(num_starts + r), SolvePath::SlsqpRestart));
    }

    if (is_feasible(best)) {
      if (best.converged())
        sol.status = Status::Optimal;
      else if (time_left() <= 0.0 || best.result == NLOPT_MAXTIME_REACHED)
        sol.status = Status::MaxTime;
      else if (evaluations_ >= options_.max_evaluations || best.result == NLOPT_MAXEVAL_REACHED)
        sol.status = Status::MaxEvaluations;
      else
        sol.status = Status::SolverFailure;
    } else if (time_left() <= 0.0) {
      sol.status = Status::MaxTime;
    } else if (evaluations_ >= options_.max_evaluations) {
      sol.status = Status::MaxEvaluations;
    } else {
      sol.status = Status::Infeasible;
    }
    return finish(sol, best, problem, t0);
  }

  /// Feasible beats infeasible; among feasible, converged beats stopped early (an attempt cut
  /// by its evaluation cap may sit a hair outside the optimum's constraints with a lower
  /// objective), then the lower objective; among infeasible, the smaller violation.
  [[nodiscard]] bool better(const Attempt& a, const Attempt& b) const noexcept {
    const bool fa = is_feasible(a), fb = is_feasible(b);
    if (fa != fb) return fa;
    if (!fa) return a.violation < b.violation;
    if (a.converged() != b.converged()) return a.converged();
    return a.objective < b.objective;
  }
  [[nodiscard]] bool is_feasible(const Attempt& a) const noexcept {
    return a.violation <= options_.feasibility_tolerance;
  }

  [[nodiscard]] double time_left() const noexcept {
    return std::chrono::duration<double>(deadline_ - Clock::now()).count();
  }
  [[nodiscard]] bool budget_exhausted() const noexcept {
    return time_left() <= 0.0 || evaluations_ >= options_.max_evaluations;
  }

  [[nodiscard]] JointVectord clamp(const JointVectord& q) const noexcept {
    return q.cwiseMax(eval_.bounds().lower).cwiseMin(eval_.bounds().upper);
  }

  /// Start i of a solve: 0 the warm start or the measured posture, 1 the nominal posture,
  /// 2 their midpoint, 3–6 shoulder-branch seeds, then a fixed low-discrepancy sequence.
  [[nodiscard]] JointVectord start(const HandoverProblemd& p, const JointVectord* warm,
                                   int i) const noexcept {
    switch (i) {
      case 0:
        return warm ? *warm : p.terms.q_measured;
      case 1:
        return p.terms.q_nominal;
      case 2:
        return (p.terms.q_nominal + p.terms.q_measured) / 2.0;
      case 3:
        return shoulder_variant(p, -40.0, 0.0, 0.0);
      case 4:
        return shoulder_variant(p, 0.0, -40.0, 0.0);
      case 5:
        return shoulder_variant(p, -40.0, 40.0, 70.0);
      case 6:
        return shoulder_variant(p, -40.0, -40.0, 0.0);
      default:
        return restart_point(i - 7);
    }
  }

  /// The nominal posture with the measured impaired joints, trunk upright and the shoulder's
  /// abduction and flexion set to the given angles [deg]: seeds for the other branches.
  [[nodiscard]] static JointVectord shoulder_variant(const HandoverProblemd& p,
                                                     double abduction_deg, double flexion_deg,
                                                     double rotation_deg) noexcept {
    JointVectord q =
        p.terms.q_nominal + p.impairment.w.cwiseProduct(p.terms.q_measured - p.terms.q_nominal);
    q(index(Joint::ShoulderAbduction)) = deg_to_rad(abduction_deg);
    q(index(Joint::ShoulderFlexion)) = deg_to_rad(flexion_deg);
    q(index(Joint::ShoulderInternalRotation)) = deg_to_rad(rotation_deg);
    return q;
  }

  /// q with trunk flexion, shoulder abduction and shoulder flexion reflected about the nominal
  /// posture: the same reach from the other shoulder branch.
  [[nodiscard]] static JointVectord mirror_branch(const HandoverProblemd& p,
                                                  const JointVectord& q) noexcept {
    JointVectord out = q;
    for (const Joint j : {Joint::TrunkFlexion, Joint::ShoulderAbduction, Joint::ShoulderFlexion})
      out(index(j)) = 2.0 * p.terms.q_nominal(index(j)) - q(index(j));
    return out;
  }

  /// Deterministic fallback starts: points of a Kronecker (additive irrational) sequence in
  /// the central 60 % of each impaired interval.
  [[nodiscard]] JointVectord restart_point(int r) const noexcept {
    const RangeOfMotiond& b = eval_.bounds();
    JointVectord u;
    for (int i = 0; i < kNumJoints; ++i) {
      const double step = std::sqrt(static_cast<double>(2 + 3 * i));
      u(i) = 0.2 + 0.6 * std::fmod(0.5 + (r + 1) * step, 1.0);
    }
    return b.lower + u.cwiseProduct(b.upper - b.lower);
  }

  /// Sets bounds, tolerances and, when the structure changed, the constraints.
  bool configure() noexcept {
    const RangeOfMotiond& b = eval_.bounds();
    const int m = eval_.num_inequalities();
    const bool eq = eval_.has_equality();
    for (nlopt_opt o : {slsqp_, auglag_}) {
      const JointVectord lower = b.lower.cwiseProduct(scale_);
      const JointVectord upper = b.upper.cwiseProduct(scale_);
      if (nlopt_set_lower_bounds(o, lower.data()) < 0) return false;
      if (nlopt_set_upper_bounds(o, upper.data()) < 0) return false;
      nlopt_set_xtol_rel(o, options_.xtol_rel);
      nlopt_set_ftol_abs(o, options_.ftol_abs);
      if (m != registered_inequalities_ || eq != registered_equality_) {
        nlopt_remove_inequality_constraints(o);
        nlopt_remove_equality_constraints(o);
        std::array<double, ProblemEvaluator<double>::kMaxInequalities> tol{};
        tol.fill(options_.constraint_tolerance);
        if (nlopt_add_inequality_mconstraint(o, static_cast<unsigned>(m), &inequality_cb, this,
                                             tol.data()) < 0)
          return false;
        if (eq &&
            nlopt_add_equality_constraint(o, &equality_cb, this, options_.constraint_tolerance) < 0)
          return false;
      }
    }
    registered_inequalities_ = m;
    registered_equality_ = eq;
    return true;
  }

  Attempt run(nlopt_opt opt, const JointVectord& start, SolvePath path) noexcept {
    Attempt a;
    a.path = path;
    a.q = clamp(start);
    const double left = time_left();
    const int evals_left =
        std::min(options_.max_evaluations - evaluations_, options_.max_evaluations_per_attempt);
    if (left <= 0.0 || evals_left <= 0) {
      a.result = left <= 0.0 ? NLOPT_MAXTIME_REACHED : NLOPT_MAXEVAL_REACHED;
      score(a);
      return a;
    }
    nlopt_set_maxtime(opt, left);
    nlopt_set_maxeval(opt, evals_left);
    numeric_failure_ = false;
    current_ = opt;
    double f = 0.0;
    ++attempts_;
    JointVectord y = a.q.cwiseProduct(scale_);
    a.result = nlopt_optimize(opt, y.data(), &f);
    a.q = clamp(unscaled(y.data()));  // y ⊘ s may round a hair past a bound
    current_ = nullptr;
    if (numeric_failure_) a.result = NLOPT_FAILURE;
    // NLopt writes its best point back even on failure; a non-finite one is useless.
    if (!all_finite(a.q)) a.q = clamp(start);
    score(a);
    return a;
  }

  /// The evaluator in NLopt's scaled variable y, as detail::Sqp expects it.
  struct SqpView {
    HandoverOptimizer& self;
    bool evaluate(const JointVectord& y) noexcept {
      if (self.time_left() <= 0.0) return false;
      ProblemEvaluator<double>& e = self.eval_;
      e.evaluate(self.unscaled(y.data()));
      ++self.evaluations_;
      return std::isfinite(e.objective_value()) && std::isfinite(e.equality()) &&
             all_finite(e.inequalities().head(e.num_inequalities()));
    }
    [[nodiscard]] double value() const noexcept { return self.eval_.objective_value(); }
    [[nodiscard]] JointVectord gradient() const noexcept {
      return self.eval_.objective_gradient().cwiseQuotient(self.scale_);
    }
    [[nodiscard]] int num_equalities() const noexcept { return self.eval_.has_equality() ? 1 : 0; }
    [[nodiscard]] int num_inequalities() const noexcept { return self.eval_.num_inequalities(); }
    [[nodiscard]] double equality(int) const noexcept { return self.eval_.equality(); }
    [[nodiscard]] JointVectord equality_gradient(int) const noexcept {
      return self.eval_.equality_gradient().cwiseQuotient(self.scale_);
    }
    [[nodiscard]] double inequality(int i) const noexcept { return self.eval_.inequalities()(i); }
    [[nodiscard]] JointVectord inequality_gradient(int i) const noexcept {
      return self.eval_.inequality_jacobian().row(i).transpose().cwiseQuotient(self.scale_);
    }
  };

  Attempt run_sqp(const JointVectord& start, SolvePath path) noexcept {
    Attempt a;
    a.path = path;
    a.q = clamp(start);
    detail::SqpSettings settings;
    settings.xtol_rel = options_.xtol_rel;
    settings.constraint_tolerance = options_.constraint_tolerance;
    settings.max_evaluations =
        std::min({options_.max_evaluations - evaluations_, options_.max_evaluations_per_attempt,
                  path == SolvePath::SqpRestart ? options_.max_evaluations_per_restart
                                                : options_.max_evaluations_per_attempt});
    if (settings.max_evaluations <= 0 || time_left() <= 0.0) {
      a.result = time_left() <= 0.0 ? NLOPT_MAXTIME_REACHED : NLOPT_MAXEVAL_REACHED;
      score(a);
      return a;
    }
    ++attempts_;
    JointVectord y = a.q.cwiseProduct(scale_);
    const JointVectord lower = eval_.bounds().lower.cwiseProduct(scale_);
    const JointVectord upper = eval_.bounds().upper.cwiseProduct(scale_);
    SqpView view{*this};
    int evaluations = 0;
    const detail::SqpResult r = sqp_.solve(view, y, lower, upper, settings, evaluations);
    a.q = clamp(unscaled(y.data()));
    switch (r) {
      case detail::SqpResult::Converged:
        a.result = NLOPT_XTOL_REACHED;
        break;
      case detail::SqpResult::MaxEvaluations:
        a.result = NLOPT_MAXEVAL_REACHED;
        break;
      default:
        a.result = time_left() <= 0.0 ? NLOPT_MAXTIME_REACHED : NLOPT_FAILURE;
        break;
    }
    // A failed run leaves no trustworthy curvature for the next solve.
    if (r != detail::SqpResult::Converged) sqp_.reset_hessian();
    score(a);
    return a;
  }

  /// The library's own verdict on a posture (NLopt 2.7.1's success codes are not trusted).
  void score(Attempt& a) noexcept {
    eval_.summarize(a.q, summary_);
    a.violation = summary_.max_violation;
    a.objective = eval_.objective_value();
    if (!std::isfinite(a.objective)) a.violation = std::numeric_limits<double>::infinity();
  }

  Solution& finish(Solution& sol, const Attempt& best, const HandoverProblemd& p,
                   Clock::time_point t0) noexcept {
    const ProblemEvaluator<double>& e = eval_;
    sol.path = best.path;
    sol.q = best.q;
    eval_.summarize(best.q, sol.constraints);
    sol.max_violation = sol.constraints.max_violation;
    sol.objective = e.objective_value();
    sol.psi = compensation_cost(p.impairment, best.q, p.terms.q_nominal);
    sol.psi_measured = compensation_cost(p.impairment, p.terms.q_measured, p.terms.q_nominal);
    sol.object_position = e.object_position();
    sol.elbow_position = e.elbow_position();
    sol.hand_pose = hand_pose(e.frames());
    sol.evaluations = evaluations_;
    sol.attempts = attempts_;
    sol.solve_time_us = std::chrono::duration<double, std::micro>(Clock::now() - t0).count();
    return sol;
  }

  static Solution& finish_invalid(Solution& sol, Clock::time_point t0) noexcept {
    sol.status = Status::InvalidInput;
    sol.solve_time_us = std::chrono::duration<double, std::micro>(Clock::now() - t0).count();
    return sol;
  }

  // --- NLopt callbacks: noexcept trampolines; a non-finite value stops the solver. ---------
  void flag_failure() noexcept {
    numeric_failure_ = true;
    if (current_) nlopt_force_stop(current_);
  }

  /// q = y ⊘ s, exactly the same bits for the same y (the evaluator caches on q).
  [[nodiscard]] JointVectord unscaled(const double* y) const noexcept {
    return Eigen::Map<const JointVectord>(y).cwiseQuotient(scale_);
  }

  static double objective_cb(unsigned /*n*/, const double* x, double* grad, void* data) noexcept {
    auto* self = static_cast<HandoverOptimizer*>(data);
    self->eval_.evaluate(self->unscaled(x));
    ++self->evaluations_;
    const double f = self->eval_.objective_value();
    if (!std::isfinite(f)) {
      self->flag_failure();
      return std::numeric_limits<double>::max();
    }
    if (grad)
      Eigen::Map<JointVectord>{grad} = self->eval_.objective_gradient().cwiseQuotient(self->scale_);
    return f;
  }

  static void inequality_cb(unsigned m, double* result, unsigned /*n*/, const double* x,
                            double* grad, void* data) noexcept {
    auto* self = static_cast<HandoverOptimizer*>(data);
    self->eval_.evaluate(self->unscaled(x));
    const auto rows = static_cast<Eigen::Index>(m);
    Eigen::Map<Eigen::VectorXd> c(result, rows);
    c = self->eval_.inequalities().head(rows);
    if (!all_finite(c)) {
      self->flag_failure();
      c.setConstant(1e10);
    }
    if (grad) {
      using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, kNumJoints, Eigen::RowMajor>;
      Eigen::Map<RowMajor>{grad, rows, kNumJoints} =
          self->eval_.inequality_jacobian().topRows(rows) *
          self->scale_.cwiseInverse().asDiagonal();
    }
  }

  static double equality_cb(unsigned /*n*/, const double* x, double* grad, void* data) noexcept {
    auto* self = static_cast<HandoverOptimizer*>(data);
    self->eval_.evaluate(self->unscaled(x));
    const double h = self->eval_.equality();
    if (!std::isfinite(h)) {
      self->flag_failure();
      return 1e10;
    }
    if (grad)
      Eigen::Map<JointVectord>{grad} = self->eval_.equality_gradient().cwiseQuotient(self->scale_);
    return h;
  }

  SolverOptions options_;
  nlopt_opt slsqp_{nullptr};
  nlopt_opt auglag_{nullptr};
  nlopt_opt current_{nullptr};
  ProblemEvaluator<double> eval_{};
  JointVectord scale_{JointVectord::Ones()};      ///< s: NLopt's variable is y = s ⊙ q
  JointVectord sqp_scale_{JointVectord::Ones()};  ///< the s that sqp_'s Hessian was built in
  detail::Sqp<kNumJoints, 1, ProblemEvaluator<double>::kMaxInequalities> sqp_{};
  ConstraintSummary<double> summary_{};
  int registered_inequalities_{-1};
  bool registered_equality_{false};
  int evaluations_{0};
  int attempts_{0};
  bool numeric_failure_{false};
  Clock::time_point deadline_{};
};

}  // namespace ergohand
