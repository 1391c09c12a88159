// SPDX-License-Identifier: BSD-3-Clause
/// @file
/// ergohand's own SQP (detail/sqp.hpp) as a local method of the multi-start strategy: the
/// problem seen in the scaled variable y = s ⊙ q, and the SQP's results in the strategy's
/// terms. Eigen only.
#pragma once

#include <ergohand/detail/local_run.hpp>
#include <ergohand/detail/sqp.hpp>
#include <ergohand/types.hpp>

#include <cmath>

namespace ergohand::detail {

/// The evaluator of a SolveContext in the scaled variable y, as detail::Sqp expects it.
/// Each evaluate() counts one evaluation and fails once the time budget has run out
/// (SolveContext::out_of_time).
struct SqpView {
  SolveContext& c;
  bool evaluate(const JointVectord& y) noexcept {
    if (c.out_of_time()) return false;
    c.eval.evaluate(c.unscaled(y.data()));
    ++c.evaluations;
    return std::isfinite(c.eval.objective_value()) && std::isfinite(c.eval.equality()) &&
           all_finite(c.eval.inequalities().head(c.eval.num_inequalities()));
  }
  [[nodiscard]] double value() const noexcept { return c.eval.objective_value(); }
  [[nodiscard]] JointVectord gradient() const noexcept {
    return c.eval.objective_gradient().cwiseQuotient(c.scale);
  }
  [[nodiscard]] int num_equalities() const noexcept { return c.eval.has_equality() ? 1 : 0; }
  [[nodiscard]] int num_inequalities() const noexcept { return c.eval.num_inequalities(); }
  [[nodiscard]] double equality(int) const noexcept { return c.eval.equality(); }
  [[nodiscard]] JointVectord equality_gradient(int) const noexcept {
    return c.eval.equality_gradient().cwiseQuotient(c.scale);
  }
  [[nodiscard]] double inequality(int i) const noexcept { return c.eval.inequalities()(i); }
  [[nodiscard]] JointVectord inequality_gradient(int i) const noexcept {
    return c.eval.inequality_jacobian().row(i).transpose().cwiseQuotient(c.scale);
  }
  /// ∇²_y of the SQP's Lagrangian f − u_h h + Σ u_i c_i with the QP's multipliers `u`
  /// ([equality; inequalities]) at the evaluated point: diag(1/s) ∇²_q diag(1/s).
  template <typename Multipliers>
  void lagrangian_hessian(const Multipliers& u, JointMatrix<double>& H) const noexcept {
    const int me = num_equalities(), mi = num_inequalities();
    c.eval.lagrangian_hessian(me > 0 ? -u(0) : 0.0, u.segment(me, mi), H);
    const JointVectord inverse_scale = c.scale.cwiseInverse();
    H = inverse_scale.asDiagonal() * H * inverse_scale.asDiagonal();
  }
};

/// The SQP's result in the strategy's terms; a run that stopped early because the time
/// budget ran out (`out_of_time`) is MaxTime.
[[nodiscard]] constexpr LocalOutcome sqp_outcome(SqpResult r, bool out_of_time) noexcept {
  switch (r) {
    case SqpResult::Converged:
      return LocalOutcome::Converged;
    case SqpResult::MaxEvaluations:
      return LocalOutcome::MaxEvaluations;
    case SqpResult::QpInfeasible:
      return out_of_time ? LocalOutcome::MaxTime : LocalOutcome::LocallyInfeasible;
    case SqpResult::Stalled:
      return out_of_time ? LocalOutcome::MaxTime : LocalOutcome::Stalled;
    default:
      return out_of_time ? LocalOutcome::MaxTime : LocalOutcome::Failed;
  }
}

}  // namespace ergohand::detail
