// SPDX-License-Identifier: BSD-3-Clause
/// @file
/// NLopt as a local method of the multi-start strategy: SLSQP and AUGLAG + LBFGS through
/// NLopt's C interface, with noexcept trampolines. The only ergohand header that includes
/// <nlopt.h> (docs/optimisation.md §2).
#pragma once

#include <ergohand/detail/local_run.hpp>
#include <ergohand/solution.hpp>

#include <nlopt.h>

#include <array>
#include <limits>
#include <new>

namespace ergohand::detail {

/// Which NLopt algorithm a run uses.
enum class NloptMethod {
  Slsqp,   ///< NLOPT_LD_SLSQP
  Auglag,  ///< NLOPT_AUGLAG with an NLOPT_LD_LBFGS sub-solver
};

/// Owns NLopt's optimiser objects. Their callbacks receive this object as data, and it refers
/// to `context`: both must stay where they are, so the backend is neither copyable nor
/// movable (HandoverOptimizer holds it on the heap and moves the pointer).
class NloptBackend {
 public:
  /// @throws std::bad_alloc when NLopt cannot create its objects
  explicit NloptBackend(SolveContext& context) : ctx_(context) {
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
  ~NloptBackend() { destroy(); }
  NloptBackend(const NloptBackend&) = delete;
  NloptBackend& operator=(const NloptBackend&) = delete;
  NloptBackend(NloptBackend&&) = delete;
  NloptBackend& operator=(NloptBackend&&) = delete;

  /// Sets the scaled bounds and the tolerances of the evaluator's current problem and, when
  /// the number of inequalities or the presence of the equality changed, re-registers the
  /// constraints. False when NLopt rejects the set-up.
  bool configure(const SolverOptions& options) noexcept {
    const RangeOfMotiond& b = ctx_.eval.bounds();
    const int m = ctx_.eval.num_inequalities();
    const bool eq = ctx_.eval.has_equality();
    for (nlopt_opt o : {slsqp_, auglag_}) {
      const JointVectord lower = b.lower.cwiseProduct(ctx_.scale);
      const JointVectord upper = b.upper.cwiseProduct(ctx_.scale);
      if (nlopt_set_lower_bounds(o, lower.data()) < 0) return false;
      if (nlopt_set_upper_bounds(o, upper.data()) < 0) return false;
      nlopt_set_xtol_rel(o, options.xtol_rel);
      nlopt_set_ftol_abs(o, options.ftol_abs);
      if (m != registered_inequalities_ || eq != registered_equality_) {
        nlopt_remove_inequality_constraints(o);
        nlopt_remove_equality_constraints(o);
        std::array<double, ProblemEvaluator<double>::kMaxInequalities> tol{};
        tol.fill(options.constraint_tolerance);
        if (nlopt_add_inequality_mconstraint(o, static_cast<unsigned>(m), &inequality_cb, this,
                                             tol.data()) < 0)
          return false;
        if (eq &&
            nlopt_add_equality_constraint(o, &equality_cb, this, options.constraint_tolerance) < 0)
          return false;
      }
    }
    registered_inequalities_ = m;
    registered_equality_ = eq;
    return true;
  }

  /// Runs `method` from q (inside the impaired bounds) with at most `max_evaluations`
  /// evaluations and `max_time_s` seconds; q becomes the end point, clamped into the bounds
  /// (the start again when NLopt's point is not finite).
  [[nodiscard]] LocalOutcome run(NloptMethod method, JointVectord& q, int max_evaluations,
                                 double max_time_s) noexcept {
    ERGOHAND_ASSERT(max_evaluations > 0 && max_time_s > 0.0, "NloptBackend::run: no budget");
    nlopt_opt opt = method == NloptMethod::Slsqp ? slsqp_ : auglag_;
    nlopt_set_maxtime(opt, max_time_s);
    nlopt_set_maxeval(opt, max_evaluations);
    numeric_failure_ = false;
    current_ = opt;
    const JointVectord start = q;
    JointVectord y = q.cwiseProduct(ctx_.scale);
    double f = 0.0;
    const nlopt_result r = nlopt_optimize(opt, y.data(), &f);
    q = ctx_.clamp(ctx_.unscaled(y.data()));  // y ⊘ s may round a hair past a bound
    current_ = nullptr;
    // NLopt writes its best point back even on failure; a non-finite one is useless.
    if (!all_finite(q)) q = start;
    return numeric_failure_ ? LocalOutcome::Failed : outcome(r);
  }

  /// NLopt's result in the strategy's terms. NLopt 2.7.1's success codes only mean "stopped
  /// by a tolerance": the strategy checks feasibility itself.
  [[nodiscard]] static constexpr LocalOutcome outcome(nlopt_result r) noexcept {
    switch (r) {
      case NLOPT_SUCCESS:
      case NLOPT_STOPVAL_REACHED:
      case NLOPT_FTOL_REACHED:
      case NLOPT_XTOL_REACHED:
      case NLOPT_ROUNDOFF_LIMITED:
        return LocalOutcome::Converged;
      case NLOPT_MAXEVAL_REACHED:
        return LocalOutcome::MaxEvaluations;
      case NLOPT_MAXTIME_REACHED:
        return LocalOutcome::MaxTime;
      default:
        return LocalOutcome::Failed;
    }
  }

 private:
  void destroy() noexcept {
    nlopt_destroy(slsqp_);
    nlopt_destroy(auglag_);
    slsqp_ = auglag_ = nullptr;
  }

  // --- NLopt callbacks: noexcept trampolines; a non-finite value stops the solver. ---------
  void flag_failure() noexcept {
    numeric_failure_ = true;
    if (current_) nlopt_force_stop(current_);
  }

  static double objective_cb(unsigned /*n*/, const double* x, double* grad, void* data) noexcept {
    auto* self = static_cast<NloptBackend*>(data);
    SolveContext& c = self->ctx_;
    c.eval.evaluate(c.unscaled(x));
    ++c.evaluations;
    const double f = c.eval.objective_value();
    if (!std::isfinite(f)) {
      self->flag_failure();
      return std::numeric_limits<double>::max();
    }
    if (grad) Eigen::Map<JointVectord>{grad} = c.eval.objective_gradient().cwiseQuotient(c.scale);
    return f;
  }

  static void inequality_cb(unsigned m, double* result, unsigned /*n*/, const double* x,
                            double* grad, void* data) noexcept {
    auto* self = static_cast<NloptBackend*>(data);
    SolveContext& ctx = self->ctx_;
    ctx.eval.evaluate(ctx.unscaled(x));
    const auto rows = static_cast<Eigen::Index>(m);
    Eigen::Map<Eigen::VectorXd> c(result, rows);
    c = ctx.eval.inequalities().head(rows);
    if (!all_finite(c)) {
      self->flag_failure();
      c.setConstant(1e10);
    }
    if (grad) {
      using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, kNumJoints, Eigen::RowMajor>;
      Eigen::Map<RowMajor>{grad, rows, kNumJoints} =
          ctx.eval.inequality_jacobian().topRows(rows) * ctx.scale.cwiseInverse().asDiagonal();
    }
  }

  static double equality_cb(unsigned /*n*/, const double* x, double* grad, void* data) noexcept {
    auto* self = static_cast<NloptBackend*>(data);
    SolveContext& c = self->ctx_;
    c.eval.evaluate(c.unscaled(x));
    const double h = c.eval.equality();
    if (!std::isfinite(h)) {
      self->flag_failure();
      return 1e10;
    }
    if (grad) Eigen::Map<JointVectord>{grad} = c.eval.equality_gradient().cwiseQuotient(c.scale);
    return h;
  }

  SolveContext& ctx_;
  nlopt_opt slsqp_{nullptr};
  nlopt_opt auglag_{nullptr};
  nlopt_opt current_{nullptr};
  int registered_inequalities_{-1};
  bool registered_equality_{false};
  bool numeric_failure_{false};
};

}  // namespace ergohand::detail
