// SPDX-License-Identifier: BSD-3-Clause
/// @file
/// The SQP's step when its QP has no solution (detail/sqp.hpp): the elastic QP, in which the
/// nonlinear rows are relaxed towards the current point by one extra variable, as Kraft's
/// SLSQP does. Eigen only. No allocation. Real-time: yes.
#pragma once

#include <ergohand/detail/dense_qp.hpp>

#include <algorithm>

namespace ergohand::detail {

/// Far from the feasible set the linearised constraints A d ≥ b (the first `me` rows
/// equalities) may contradict each other or the bounds lower ≤ d ≤ upper. The elastic QP
/// relaxes the rows by one variable τ ∈ [0, 1], A_i d ≥ b_i − τ b_i⁺ (equalities A_i d =
/// (1 − τ) b_i), under a heavy penalty ½ρτ²: d = 0, τ = 1 is always feasible, so it always
/// has a solution, and its d reduces the violation as far as the model allows.
/// `Qp` is the SQP's own QP (DenseQp<N, MaxRows>), whose rows, bounds and multipliers these are.
template <int N, int MaxRows>
class ElasticStep {
 public:
  using Qp = DenseQp<N, MaxRows>;
  using Vector = typename Qp::Vector;

  /// The step d and its relaxation τ for the model ½dᵀBd + gᵀd; the rows' multipliers go to
  /// the first rows of `multipliers`, and the bounds' (N + N after them) are zeroed: they are
  /// not used. False when the QP fails (numerically).
  bool solve(const typename Qp::Matrix& B, const Vector& g, const typename Qp::Rows& A,
             const typename Qp::Values& b, int me, const Vector& lower, const Vector& upper,
             Vector& d, double& tau, typename Qp::Values& multipliers) noexcept {
    constexpr double kRho = 1e6;
    const int rows = static_cast<int>(A.rows());
    Matrix G = Matrix::Zero();
    G.template topLeftCorner<N, N>() = B;
    G(N, N) = kRho * (1.0 + B.diagonal().maxCoeff());
    ElasticVector ge = ElasticVector::Zero();
    ge.template head<N>() = g;
    A_.resize(rows, N + 1);
    b_.resize(rows);
    A_.template leftCols<N>() = A;
    b_ = b;
    for (int i = 0; i < rows; ++i)  // satisfied inequalities are not tightened
      A_(i, N) = i < me ? b(i) : std::max(b(i), 0.0);
    // The bounds of d, and 0 ≤ τ ≤ 1.
    ElasticVector lo, up;
    lo << lower, 0.0;
    up << upper, 1.0;
    ElasticVector x;
    if (qp_.solve(G, ge, A_, b_, me, lo, up, x, u_) != ElasticQp::Result::Optimal) return false;
    d = x.template head<N>();
    tau = x(N);
    multipliers.head(rows) = u_.head(rows);
    multipliers.segment(rows, 2 * N).setZero();  // (nor are those of the failed QP)
    return true;
  }

 private:
  using ElasticQp = DenseQp<N + 1, MaxRows + 2>;
  using Matrix = typename ElasticQp::Matrix;
  using ElasticVector = typename ElasticQp::Vector;

  ElasticQp qp_{};
  typename ElasticQp::Rows A_{};
  typename ElasticQp::Values b_{}, u_{};
};

}  // namespace ergohand::detail
