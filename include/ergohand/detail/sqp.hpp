// SPDX-License-Identifier: BSD-3-Clause
/// @file
/// A small SQP method with fixed capacity for the posture optimiser's warm re-solves
/// (docs/optimisation.md §6). Unlike NLopt's SLSQP it keeps its quasi-Newton Hessian between
/// solves, so that the next solve after the user moved a few degrees starts with the
/// curvature of the last one and converges in a few iterations.
///
///     minimise f(y)  subject to  h(y) = 0,  c(y) ≤ 0,  lb ≤ y ≤ ub
///
/// Each iteration solves the QP of the local model with detail::DenseQp, steps along its
/// solution with a backtracking line search on the ℓ1 merit function f + μ(‖h‖₁ + ‖c⁺‖₁),
/// and updates the Hessian approximation B by damped BFGS (Powell 1978), and with it an
/// inverse factor W (W Wᵀ = B⁻¹) that the QP starts from, so that no iteration factorises B.
/// With SqpSettings::newton and a problem that provides the Lagrangian's Hessian, B is that
/// Hessian instead, made positive definite on the active constraints where it is not (BFGS
/// when that fails too), and a run whose quadratic rate predicts the next step within the
/// tolerance stops without the QP that would confirm it (SqpSettings::predicted_stop).
/// When the linearised constraints have no solution, the step comes from an elastic QP
/// (detail/elastic_step.hpp). Iterates stay inside the bounds. A start from which the
/// constraints cannot be reached is given up early (QpInfeasible, Stalled) rather than after the
/// whole budget: the caller has other starts. No allocation. Real-time: yes (bounded by the
/// evaluation budget).
#pragma once

#include <ergohand/detail/dense_qp.hpp>
#include <ergohand/detail/elastic_step.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>
#include <utility>

namespace ergohand::detail {

struct SqpSettings {
  double xtol_rel{1e-9};  ///< stop when the step ‖d‖∞ ≤ xtol_rel · max(1, ‖y‖∞)
  double constraint_tolerance{1e-9};  ///< … and every constraint is violated by at most this
  int max_evaluations{100};
  /// Newton steps: B is the problem's Hessian of the Lagrangian at each new point (with the
  /// last QP's multipliers) instead of the BFGS update, when the problem provides it.
  bool newton{false};
  /// With newton: also stop when the next step is predicted below xtol_rel from the rate of
  /// two full Newton steps in a row (Sqp::solve), without the QP that would confirm it.
  bool predicted_stop{true};
};

enum class SqpResult {
  Converged,  ///< KKT point: the QP step vanished at a feasible point
  /// The linearised constraints have no solution within the bounds, or (twice in a row) the
  /// local model cannot reduce the violation at all: a locally infeasible start.
  QpInfeasible,
  LineSearchFailed,  ///< no step decreased the merit function
  Stalled,           ///< infeasible, and the violation fell by < 20 % over 16 evaluations
  MaxEvaluations,
  NumericFailure,  ///< a non-finite value, or the evaluator asked to stop
};

/// `Problem` evaluates at y and exposes the results:
///   bool evaluate(const Vector& y)         false on a non-finite value or a stop request
///   double value() const;  Vector gradient() const
///   int num_equalities() const; int num_inequalities() const
///   double equality(int i) const;   Vector equality_gradient(int i) const
///   double inequality(int i) const; Vector inequality_gradient(int i) const   (c_i ≤ 0)
/// and, for SqpSettings::newton,
///   void lagrangian_hessian(const Values& u, Matrix& H) const
///     H = ∇²(f − Σ_i u_i h_i + Σ_i u_{me+i} c_i) at the evaluated point
template <int N, int MaxEqualities, int MaxInequalities>
class Sqp {
 public:
  using Vector = Eigen::Matrix<double, N, 1>;
  using Matrix = Eigen::Matrix<double, N, N>;
  /// Constraints of the QP: the nonlinear rows and the 2N bounds.
  static constexpr int kMaxRows = MaxEqualities + MaxInequalities + 2 * N;
  using Qp = DenseQp<N, kMaxRows>;

 private:
  template <typename P, typename = void>
  struct HasHessian : std::false_type {};
  template <typename P>
  struct HasHessian<P, std::void_t<decltype(std::declval<const P&>().lagrangian_hessian(
                           std::declval<const typename Qp::Values&>(), std::declval<Matrix&>()))>>
      : std::true_type {};

 public:
  /// B, the Hessian model of the Lagrangian; kept from one solve to the next.
  [[nodiscard]] const Matrix& hessian() const noexcept { return B_; }
  /// W with W Wᵀ = B⁻¹ as the last run left it: the start of each QP (for tests).
  [[nodiscard]] const Matrix& inverse_factor() const noexcept { return W_; }
  /// Also forgets the QP's last active set, so that a run after a reset does not depend on
  /// the runs before it (the QPs within a run start from the active set of the one before).
  void reset_hessian(const Matrix& B) noexcept {
    B_ = B;
    factor_current_ = false;
    qp_.forget_active_set();
  }
  /// B = I (a cold start), whose factor W = I needs no factorisation.
  void reset_hessian() noexcept {
    B_.setIdentity();
    W_.setIdentity();
    factor_current_ = true;
    qp_.forget_active_set();
  }

  /// Runs from y (clamped into the bounds); y is the last accepted iterate on return.
  template <typename Problem>
  SqpResult solve(Problem& p, Vector& y, const Vector& lb, const Vector& ub,
                  const SqpSettings& settings, int& evaluations) noexcept {
    y = y.cwiseMax(lb).cwiseMin(ub);
    evaluations = 0;
    const auto evaluate = [&](const Vector& at) {
      ++evaluations;
      return p.evaluate(at);
    };
    if (!evaluate(y)) return SqpResult::NumericFailure;
    // W from B afresh once per run (B not positive definite: the QP would have no solution),
    // unless W is exact: B was just reset to I, or the last update was a Newton one. The
    // BFGS updates below keep W, so rounding cannot drift further than one run's updates.
    if (!factor_current_) {
      if (!Qp::inverse_cholesky_transpose(B_, W_)) return SqpResult::QpInfeasible;
      factor_current_ = true;
    }
    const int me = p.num_equalities(), mi = p.num_inequalities();
    double mu = 1.0;
    bool newton_model = false;   // B is the Newton Hessian at y
    double previous_step = 0.0;  // the last full Newton step (0: none)
    int unrelaxable = 0, checkpoint = 0;
    double violation_checkpoint = std::numeric_limits<double>::infinity();
    for (;;) {
      // The local QP in the step d: rows [equalities; inequalities], and the bounds
      // lb − y ≤ d ≤ ub − y as simple bounds.
      const double f = p.value();
      const Vector g = p.gradient();
      const int rows = me + mi;
      A_.resize(rows, N);
      b_.resize(rows);
      for (int i = 0; i < me; ++i) {
        A_.row(i) = p.equality_gradient(i).transpose();
        b_(i) = -p.equality(i);
      }
      for (int i = 0; i < mi; ++i) {
        A_.row(me + i) = -p.inequality_gradient(i).transpose();
        b_(me + i) = p.inequality(i);
      }
      d_lower_ = lb - y;
      d_upper_ = ub - y;
      const double violation0 = violation(p);
      Vector d;
      tau_ = 0.0;
      if (qp_.solve_factored(W_, g, A_, b_, me, d_lower_, d_upper_, d, u_) != Qp::Result::Optimal &&
          !elastic_.solve(B_, g, A_, b_, me, d_lower_, d_upper_, d, tau_, u_))
        return SqpResult::QpInfeasible;
      // Early exits from starts that lead nowhere (a feasible start is never given up).
      const bool infeasible = violation0 > settings.constraint_tolerance;
      unrelaxable = tau_ >= 1.0 - 1e-9 ? unrelaxable + 1 : 0;
      if (unrelaxable >= 2) return SqpResult::QpInfeasible;
      if (evaluations - checkpoint >= kStallWindow) {
        if (infeasible && violation0 > kStallRatio * violation_checkpoint)
          return SqpResult::Stalled;
        violation_checkpoint = violation0;
        checkpoint = evaluations;
      }
      const double step = d.cwiseAbs().maxCoeff();
      const double y_scale = std::max(1.0, y.cwiseAbs().maxCoeff());
      if (step <= settings.xtol_rel * y_scale && !infeasible) return SqpResult::Converged;

      // The ℓ1 merit's penalty: large enough that d descends on the merit (Nocedal & Wright,
      // Numerical Optimization, 2nd ed., eq. 18.36) and, after a plain QP step, above every
      // multiplier of the nonlinear constraints. An elastic QP's multipliers measure its own
      // penalty on τ, not the problem's curvature: they are used neither here nor in the
      // BFGS update (why: docs/optimisation.md §2).
      if (tau_ > 0.0) {
        u_.head(me + mi).setZero();
      } else {
        for (int i = 0; i < me + mi; ++i) mu = std::max(mu, 1.5 * std::abs(u_(i)));
      }
      if (infeasible && tau_ < 1.0) {
        const double curvature = 0.5 * d.dot(B_.lazyProduct(d));
        mu = std::max(mu, 1.1 * (g.dot(d) + curvature) / (0.5 * (1.0 - tau_) * violation0));
      }
      const double merit0 = f + mu * violation0;
      // The model's decrease of the merit along d (an elastic step removes 1 − τ of the
      // violation).
      const double slope = std::min(g.dot(d) - mu * (1.0 - tau_) * violation0, 0.0);

      double alpha = 1.0;
      Vector y_new;
      for (;;) {
        if (evaluations >= settings.max_evaluations) return SqpResult::MaxEvaluations;
        y_new = (y + alpha * d).cwiseMax(lb).cwiseMin(ub);
        if (!evaluate(y_new)) return SqpResult::NumericFailure;
        const double merit = p.value() + mu * violation(p);
        if (merit <= merit0 + 1e-4 * alpha * slope) break;
        // A feasible point whose step is too short for the merit to resolve: converged to
        // rounding (otherwise the search would halve its way down to LineSearchFailed).
        if (alpha == 1.0 && !infeasible && step <= 100.0 * settings.xtol_rel * y_scale)
          return SqpResult::Converged;
        alpha *= 0.5;
        if (alpha < 1e-10) return SqpResult::LineSearchFailed;
      }
      // Newton's quadratic rate: after two full Newton steps in a row, the second at most 1 %
      // of the first, the next is about step · (step / previous)². At a feasible point, ten
      // times that within xtol_rel is convergence; the QP that would confirm it (and whose
      // step the other rule would not take either) is skipped (docs/optimisation.md §2).
      const bool full_newton = newton_model && alpha == 1.0 && tau_ == 0.0;
      if (full_newton && settings.predicted_stop && previous_step > 0.0 &&
          step <= 1e-2 * previous_step) {
        const double rate = step / previous_step;
        if (10.0 * step * rate * rate <=
                settings.xtol_rel * std::max(1.0, y_new.cwiseAbs().maxCoeff()) &&
            violation(p) <= settings.constraint_tolerance) {
          y = y_new;
          return SqpResult::Converged;
        }
      }
      previous_step = full_newton ? step : 0.0;
      // Newton: the Lagrangian's Hessian at the new point with this QP's multipliers, made
      // positive definite on the active constraints if need be (the QP needs that); else,
      // and without newton, the BFGS update. W_ from a factorisation is exact, from BFGS it
      // drifts (refactorised at the next run's start).
      bool exact = false;
      if constexpr (HasHessian<Problem>::value) {
        if (settings.newton) exact = newton_update(p, me, mi);
      }
      if (!exact) bfgs_update(p, g, y_new - y, me, mi);
      factor_current_ = newton_model = exact;
      y = y_new;
      if (evaluations >= settings.max_evaluations) return SqpResult::MaxEvaluations;
    }
  }

 private:
  /// B = the problem's Hessian H of the Lagrangian at the evaluated point, with W_ its
  /// factor; false (B_, W_ untouched) when no positive definite form is found.
  /// At these optima H is often indefinite while its reduced Hessian, on the tangent space of
  /// the active constraints, is positive definite (the second-order condition asks no more).
  /// Then H + ρ Σ âᵢâᵢᵀ over the unit normals âᵢ of the last QP's active rows and bounds is
  /// positive definite for a large enough ρ (Debreu's lemma), and the QP that keeps those
  /// constraints active has the same step: where A d = b, ρ‖A d‖² is a constant. The
  /// multipliers shift by ρ times the normalised residuals, which vanish at the solution: the
  /// steps keep Newton's quadratic rate (a shift ρI would not; docs/optimisation.md §2).
  template <typename Problem>
  bool newton_update(const Problem& p, int me, int mi) noexcept {
    p.lagrangian_hessian(u_, hessian_);
    if (Qp::inverse_cholesky_transpose(hessian_, W_)) {  // W_ untouched on failure
      B_ = hessian_;
      return true;
    }
    // An elastic step's multipliers say nothing about the active set.
    return tau_ == 0.0 && convexified_update(p, me, mi);
  }

  /// B = H + ρ Σ âᵢâᵢᵀ (newton_update) for the first ρ of 1, 100, 10⁴ that is positive
  /// definite; false when none is, or nothing is active.
  template <typename Problem>
  bool convexified_update(const Problem& p, int me, int mi) noexcept {
    Matrix normals = Matrix::Zero();  // Σ âᵢâᵢᵀ
    bool active = false;
    const int rows = me + mi;
    for (int i = 0; i < rows; ++i) {
      if (i >= me && u_(i) == 0.0) continue;
      const Vector a = i < me ? p.equality_gradient(i) : p.inequality_gradient(i - me);
      const double norm2 = a.squaredNorm();
      if (!(norm2 > 0.0)) continue;
      normals.noalias() += a * (a.transpose() * (1.0 / norm2));
      active = true;
    }
    for (int j = 0; j < N; ++j) {  // the bounds' normals are unit vectors
      if (u_(rows + j) == 0.0 && u_(rows + N + j) == 0.0) continue;
      normals(j, j) += 1.0;
      active = true;
    }
    if (!active) return false;  // nothing active: H itself would have to be positive definite
    for (const double rho : {1.0, 1e2, 1e4}) {
      const Matrix shifted = hessian_ + rho * normals;
      if (Qp::inverse_cholesky_transpose(shifted, W_)) {
        B_ = shifted;
        return true;
      }
    }
    return false;
  }

  /// Damped BFGS on the change of the Lagrangian's gradient (the same multipliers) over the
  /// step s, from g, the objective's gradient at its start (the QP's rows hold the
  /// constraints' there), to the evaluated point; W_ with it.
  template <typename Problem>
  void bfgs_update(const Problem& p, const Vector& g, const Vector& s, int me, int mi) noexcept {
    Vector gamma =
        lagrangian_gradient(p, p.gradient(), me, mi) - lagrangian_gradient_at_rows(g, me, mi);
    const Vector Bs = B_.lazyProduct(s);
    const double sBs = s.dot(Bs);
    if (!(sBs > 1e-300)) return;
    const double sg = s.dot(gamma);
    if (sg < 0.2 * sBs) {
      const double theta = 0.8 * sBs / (sBs - sg);
      gamma = theta * gamma + (1.0 - theta) * Bs;
    }
    // Two divisions, not 2N² (B stays exactly symmetric: each term is (a_i a_j) · c).
    const double sg_damped = s.dot(gamma);
    const double inverse_sg = 1.0 / sg_damped, inverse_sbs = 1.0 / sBs;
    B_ += (gamma * gamma.transpose()) * inverse_sg - (Bs * Bs.transpose()) * inverse_sbs;
    // The same update of W, in factored form (Dennis & Schnabel 1983, Numerical Methods for
    // Unconstrained Optimization, §9.4): with B = M Mᵀ, v = Mᵀ s and β = √(sᵀγ / sᵀBs),
    // M + a vᵀ with a = (γ − β Bs) / (β sᵀBs) is a factor of the updated B. W = M⁻ᵀ and
    // W v = s, so Sherman–Morrison gives W − s (Wᵀ a)ᵀ / β: two matrix-vector products
    // instead of a factorisation (det W is divided by β > 0).
    const double beta = std::sqrt(sg_damped * inverse_sbs);
    const Vector a = (gamma - beta * Bs) * (inverse_sbs / beta);
    const Vector w = W_.transpose().lazyProduct(a) * (1.0 / beta);
    W_ -= s * w.transpose();
  }

  /// ‖h‖₁ + ‖c⁺‖₁ at the evaluated point.
  template <typename Problem>
  static double violation(const Problem& p) noexcept {
    double v = 0.0;
    for (int i = 0; i < p.num_equalities(); ++i) v += std::abs(p.equality(i));
    for (int i = 0; i < p.num_inequalities(); ++i) v += std::max(p.inequality(i), 0.0);
    return v;
  }

  /// ∇f + Σ λ_h ∇h + Σ λ_c ∇c with the QP's multipliers (bounds are linear: left out, they
  /// cancel in the difference).
  /// Rows with a zero multiplier (most inequalities) are skipped: they add exactly nothing.
  template <typename Problem>
  [[nodiscard]] Vector lagrangian_gradient(const Problem& p, const Vector& g, int me,
                                           int mi) const noexcept {
    Vector out = g;
    for (int i = 0; i < me; ++i)
      if (u_(i) != 0.0) out -= u_(i) * p.equality_gradient(i);
    for (int i = 0; i < mi; ++i)
      if (u_(me + i) != 0.0) out += u_(me + i) * p.inequality_gradient(i);
    return out;
  }

  /// The same at the QP's point, from the QP's rows (A_ holds ∇h and −∇c there): the same
  /// values bit for bit, without evaluating the gradients again.
  [[nodiscard]] Vector lagrangian_gradient_at_rows(const Vector& g, int me, int mi) const noexcept {
    Vector out = g;
    for (int i = 0; i < me + mi; ++i)
      if (u_(i) != 0.0) out -= u_(i) * A_.row(i).transpose();
    return out;
  }

  /// The QP of each iteration starts from the active set of the one before (DenseQp's
  /// warm start): consecutive steps of a run mostly keep their active constraints.
  static Qp warm_qp() noexcept {
    Qp qp;
    qp.set_warm_start(true);
    return qp;
  }

  static constexpr int kStallWindow = 16;
  static constexpr double kStallRatio = 0.8;

  Matrix B_{Matrix::Identity()};
  Matrix W_{Matrix::Identity()};  ///< W Wᵀ = B⁻¹, the QP's start (set from B by each run)
  Matrix hessian_{Matrix::Identity()};  ///< the problem's Hessian of the Lagrangian (newton)
  bool factor_current_{true};  ///< W_ is B_'s exact factor (after a reset or a Newton update)
  double tau_{0.0};            ///< relaxation of the last step (0: the plain QP)
  Qp qp_{warm_qp()};
  ElasticStep<N, kMaxRows> elastic_{};  ///< the step when the QP has no solution
  typename Qp::Rows A_{};
  typename Qp::Values b_{}, u_{};
  Vector d_lower_{Vector::Zero()}, d_upper_{Vector::Zero()};  ///< bounds of the QP's step
};

}  // namespace ergohand::detail
