// SPDX-License-Identifier: BSD-3-Clause
/// @file
/// A small dense convex QP solver with fixed capacity, for the SQP steps of the posture
/// optimiser (detail/sqp.hpp):
///
///     minimise ½ xᵀ G x + gᵀ x   subject to   E x = e,   C x ≥ c
///
/// with G symmetric positive definite. It is the dual active-set method of Goldfarb and
/// Idnani (Math. Programming 27, 1983): start at the unconstrained minimum, add the most
/// violated constraint, take primal and dual steps, drop constraints whose multiplier would
/// turn negative. It needs no feasible start, and J = L⁻ᵀ Q and the upper-triangular R are
/// updated by Givens rotations as constraints enter and leave. Fixed-size Eigen storage: no
/// allocation. Real-time: yes.
#pragma once

#include <ergohand/detail/assert.hpp>

#include <Eigen/Core>

#include <array>
#include <cmath>
#include <limits>

namespace ergohand::detail {

template <int N, int MaxConstraints>
class DenseQp {
 public:
  using Vector = Eigen::Matrix<double, N, 1>;
  using Matrix = Eigen::Matrix<double, N, N>;
  /// Constraint normals as rows; equalities first in `normals`, `bounds` alike.
  using Rows = Eigen::Matrix<double, Eigen::Dynamic, N, Eigen::RowMajor, MaxConstraints, N>;
  using Values = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, MaxConstraints, 1>;

  enum class Result { Optimal, Infeasible, NotConvex, IterationLimit };

  /// Solves the QP. Rows 0…num_equalities−1 of (A, b) are equalities A_i x = b_i, the
  /// others inequalities A_i x ≥ b_i.
  /// @param[out] x minimiser; @param[out] multipliers one per row (≥ 0 for inequalities)
  Result solve(const Matrix& G, const Vector& g, const Rows& A, const Values& b, int num_equalities,
               Vector& x, Values& multipliers) noexcept {
    const int m = static_cast<int>(A.rows());
    ERGOHAND_ASSERT(b.size() == A.rows(), "DenseQp::solve: one bound per constraint row");
    ERGOHAND_ASSERT(num_equalities >= 0 && num_equalities <= m,
                    "DenseQp::solve: num_equalities outside [0, rows]");
    multipliers.setZero(m);
    // J = L⁻ᵀ with G = L Lᵀ, so that J Jᵀ = G⁻¹; the unconstrained minimum is −J Jᵀ g.
    if (!inverse_cholesky_transpose(G)) return Result::NotConvex;
    x = -(J_.lazyProduct(J_.transpose().lazyProduct(g))).eval();
    active_count_ = 0;
    const double scale = 1.0 + g.cwiseAbs().maxCoeff();
    for (int i = 0; i < m; ++i) {  // violations are compared per unit normal
      // Bound rows are exact unit vectors: no square root and division for them.
      const double squared = A.row(i).squaredNorm();
      inverse_norm_(i) = squared == 1.0 || !(squared > 0.0) ? 1.0 : 1.0 / std::sqrt(squared);
    }

    for (int i = 0; i < num_equalities; ++i) {
      const Vector n = A.row(i).transpose();
      step_direction(n);
      const double zn = z_.dot(n);
      if (!(std::abs(zn) > kDependent * n.squaredNorm())) return Result::Infeasible;
      const double t = (b(i) - n.dot(x)) / zn;
      x += t * z_;
      u_.head(active_count_) -= t * r_.head(active_count_);
      if (!add(i, t)) return Result::Infeasible;
    }

    for (int iteration = 0; iteration < kMaxIterations; ++iteration) {
      // The most violated inequality (scaled by its normal's length).
      int p = -1;
      double worst = -kTolerance * scale;
      for (int i = num_equalities; i < m; ++i) {
        if (is_active(i)) continue;
        const double s = (A.row(i).dot(x) - b(i)) * inverse_norm_(i);
        if (s < worst) {
          worst = s;
          p = i;
        }
      }
      if (p < 0) {
        for (int k = 0; k < active_count_; ++k) multipliers(active_[k]) = u_(k);
        return Result::Optimal;
      }
      double u_p = 0.0;
      const Vector n = A.row(p).transpose();
      for (;; ++iteration) {
        if (iteration >= kMaxIterations) return Result::IterationLimit;
        step_direction(n);
        // Partial (dual) step: the first active inequality whose multiplier reaches 0.
        double t1 = kInf;
        int leave = -1;
        for (int k = 0; k < active_count_; ++k) {
          if (active_[k] < num_equalities || !(r_(k) > 0.0)) continue;
          const double ratio = u_(k) / r_(k);
          if (ratio < t1) {
            t1 = ratio;
            leave = k;
          }
        }
        // Full (primal) step: constraint p becomes satisfied.
        const double zn = z_.dot(n);
        const double t2 = z_.squaredNorm() > kDependent * n.squaredNorm() && zn > 0.0
                              ? (b(p) - n.dot(x)) / zn
                              : kInf;
        const double t = std::min(t1, t2);
        if (t == kInf) return Result::Infeasible;
        if (t2 < kInf) x += t * z_;
        u_.head(active_count_) -= t * r_.head(active_count_);
        u_p += t;
        if (t == t2) {
          if (!add(p, u_p)) return Result::Infeasible;
          break;
        }
        drop(leave);
      }
    }
    return Result::IterationLimit;
  }

 private:
  static constexpr int kMaxIterations = 8 * MaxConstraints;
  static constexpr double kTolerance = 1e-12;
  static constexpr double kDependent = 1e-24;
  static constexpr double kInf = std::numeric_limits<double>::infinity();

  [[nodiscard]] bool is_active(int i) const noexcept {
    for (int k = 0; k < active_count_; ++k)
      if (active_[k] == i) return true;
    return false;
  }

  /// z = primal direction in the null space of the active normals, r = change of their
  /// multipliers per unit step, both for the constraint with normal n.
  void step_direction(const Vector& n) noexcept {
    d_ = J_.transpose().lazyProduct(n);
    const int q = active_count_;
    z_.setZero();
    for (int j = q; j < N; ++j) z_ += d_(j) * J_.col(j);
    for (int k = q - 1; k >= 0; --k) {  // r = R⁻¹ d[0:q], R upper triangular
      double sum = d_(k);
      for (int j = k + 1; j < q; ++j) sum -= R_(k, j) * r_(j);
      r_(k) = sum / R_(k, k);
    }
  }

  /// J_ = L⁻ᵀ for G = L Lᵀ (plain loops: Eigen's LLT and triangular solves take their
  /// dynamic-size kernels for an 8 × 8 matrix). False when G is not positive definite.
  /// Divisions are by the N reciprocals of L's diagonal only (why: docs/performance.md).
  bool inverse_cholesky_transpose(const Matrix& G) noexcept {
    Matrix L = Matrix::Zero();
    Vector inverse_diagonal;
    for (int j = 0; j < N; ++j) {
      double diagonal = G(j, j);
      for (int k = 0; k < j; ++k) diagonal -= L(j, k) * L(j, k);
      if (!(diagonal > 0.0)) return false;
      L(j, j) = std::sqrt(diagonal);
      inverse_diagonal(j) = 1.0 / L(j, j);
      for (int i = j + 1; i < N; ++i) {
        double sum = G(i, j);
        for (int k = 0; k < j; ++k) sum -= L(i, k) * L(j, k);
        L(i, j) = sum * inverse_diagonal(j);
      }
    }
    // Column c of L⁻¹ by forward substitution; J = (L⁻¹)ᵀ, stored row by row.
    J_.setZero();
    for (int c = 0; c < N; ++c) {
      for (int i = c; i < N; ++i) {
        double sum = i == c ? 1.0 : 0.0;
        for (int k = c; k < i; ++k) sum -= L(i, k) * J_(c, k);
        J_(c, i) = sum * inverse_diagonal(i);
      }
    }
    return true;
  }

  /// Adds constraint i (normal's d_ from the last step_direction) with multiplier u.
  bool add(int i, double u) noexcept {
    const int q = active_count_;
    if (q >= N) return false;
    // Rotate d[q:] onto d[q] and J's columns alike, so that J's first q+1 columns span the
    // active normals.
    for (int j = N - 1; j > q; --j) {
      double c = 0, s = 0;
      if (!givens(d_(j - 1), d_(j), c, s)) continue;
      d_(j - 1) = c * d_(j - 1) + s * d_(j);
      d_(j) = 0.0;
      rotate_columns(j - 1, j, c, s);
    }
    if (!(std::abs(d_(q)) > 1e-12 * (1.0 + d_.head(q + 1).cwiseAbs().maxCoeff())))
      return false;  // linearly dependent on the active set
    R_.col(q).head(q + 1) = d_.head(q + 1);
    active_[q] = i;
    u_(q) = u;
    ++active_count_;
    return true;
  }

  /// Drops active constraint number k and restores R's triangular form.
  void drop(int k) noexcept {
    const int q = active_count_;
    for (int j = k; j < q - 1; ++j) {
      active_[j] = active_[j + 1];
      u_(j) = u_(j + 1);
      R_.col(j) = R_.col(j + 1);
    }
    --active_count_;
    for (int j = k; j < active_count_; ++j) {
      double c = 0, s = 0;
      if (!givens(R_(j, j), R_(j + 1, j), c, s)) continue;
      for (int col = j; col < active_count_; ++col) {
        const double a = R_(j, col), b = R_(j + 1, col);
        R_(j, col) = c * a + s * b;
        R_(j + 1, col) = -s * a + c * b;
      }
      R_(j + 1, j) = 0.0;
      rotate_columns(j, j + 1, c, s);
    }
  }

  /// c, s with [c s; −s c] (a, b)ᵀ = (ρ, 0)ᵀ; false when b is already 0.
  static bool givens(double a, double b, double& c, double& s) noexcept {
    if (b == 0.0) return false;
    const double rho = std::sqrt(a * a + b * b);  // |a|, |b| ≤ 1e150 here: no overflow
    c = a / rho;
    s = b / rho;
    return true;
  }

  void rotate_columns(int i, int j, double c, double s) noexcept {
    const Vector a = J_.col(i), b = J_.col(j);
    J_.col(i) = c * a + s * b;
    J_.col(j) = -s * a + c * b;
  }

  Matrix J_{Matrix::Identity()};
  Matrix R_{Matrix::Zero()};
  Vector d_{Vector::Zero()}, z_{Vector::Zero()}, r_{Vector::Zero()}, u_{Vector::Zero()};
  std::array<int, N> active_{};
  Eigen::Matrix<double, MaxConstraints, 1> inverse_norm_{};
  int active_count_{0};
};

}  // namespace ergohand::detail
