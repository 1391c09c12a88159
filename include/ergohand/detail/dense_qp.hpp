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
/// turn negative. It needs no feasible start, and J = L⁻ᵀ Q (G = L Lᵀ, or any given W with
/// W Wᵀ = G⁻¹ in place of L⁻ᵀ) and the upper-triangular R are updated as constraints enter
/// (one Householder reflection) and leave (Givens rotations).
/// Simple bounds lower ≤ x ≤ upper are handled as unit constraints without rows, and a solve
/// can start from the last one's active set (set_warm_start). Fixed-size Eigen storage: no
/// allocation. Real-time: yes.
#pragma once

#include <ergohand/detail/assert.hpp>

#include <Eigen/Core>

#include <algorithm>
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
    return run(&G, g, A, b, num_equalities, nullptr, nullptr, x, multipliers);
  }

  /// The same with simple bounds lower ≤ x ≤ upper besides the rows of A (−∞/+∞ for none).
  /// They are constraints m…m+N−1 (x_j ≥ lower_j) and m+N…m+2N−1 (x_j ≤ upper_j), m =
  /// A.rows(), in `multipliers` too; as unit rows they cost a coefficient, not a dot product.
  /// A.rows() + 2N ≤ MaxConstraints.
  Result solve(const Matrix& G, const Vector& g, const Rows& A, const Values& b, int num_equalities,
               const Vector& lower, const Vector& upper, Vector& x, Values& multipliers) noexcept {
    return run(&G, g, A, b, num_equalities, &lower, &upper, x, multipliers);
  }

  /// The same with G given by an inverse factor W, W Wᵀ = G⁻¹ (any square W: L⁻ᵀ for
  /// G = L Lᵀ, or the factor the SQP keeps through its BFGS updates), instead of G: no
  /// factorisation. W must be nonsingular.
  Result solve_factored(const Matrix& inverse_factor, const Vector& g, const Rows& A,
                        const Values& b, int num_equalities, const Vector& lower,
                        const Vector& upper, Vector& x, Values& multipliers) noexcept {
    // A plain copy: as an Eigen assignment inlined into a large caller (the SQP's loop), GCC
    // 12 emitted it as an out-of-line unrolled kernel three times the size.
    std::copy_n(inverse_factor.data(), N * N, J_.data());
    return run(nullptr, g, A, b, num_equalities, &lower, &upper, x, multipliers);
  }

  /// W = L⁻ᵀ for G = L Lᵀ (so that W Wᵀ = G⁻¹), in plain loops: Eigen's LLT and triangular
  /// solves take their dynamic-size kernels for an 8 × 8 matrix. False when G is not
  /// positive definite. Divisions are by the N reciprocals of L's diagonal only (why:
  /// docs/performance.md).
  static bool inverse_cholesky_transpose(const Matrix& G, Matrix& W) noexcept {
    // Only L's strict lower triangle is used, each entry written before it is read: no
    // setZero, a string instruction that cost about a tenth of this function.
    Matrix L;
    Vector inverse_diagonal;
    for (int j = 0; j < N; ++j) {
      double diagonal = G(j, j);
      for (int k = 0; k < j; ++k) diagonal -= L(j, k) * L(j, k);
      if (!(diagonal > 0.0)) return false;
      // 1/√d = √d · (1/d): the square root and the division run side by side, not one
      // after the other (this chain is the factorisation's latency). L(j, j) is not needed.
      inverse_diagonal(j) = std::sqrt(diagonal) * (1.0 / diagonal);
      for (int i = j + 1; i < N; ++i) {
        double sum = G(i, j);
        for (int k = 0; k < j; ++k) sum -= L(i, k) * L(j, k);
        L(i, j) = sum * inverse_diagonal(j);
      }
    }
    // Column c of L⁻¹ by forward substitution; W = (L⁻¹)ᵀ, stored row by row.
    W.setZero();
    for (int c = 0; c < N; ++c) {
      for (int i = c; i < N; ++i) {
        double sum = i == c ? 1.0 : 0.0;
        for (int k = c; k < i; ++k) sum -= L(i, k) * W(c, k);
        W(c, i) = sum * inverse_diagonal(i);
      }
    }
    return true;
  }

  /// Warm start: the next solve first adds, among the constraints that were active at the end
  /// of the last one, those still violated, in the order they became active, and only then
  /// the most violated of all. Any violated constraint is a valid choice in the dual method, so
  /// the solution is the same (to rounding); a good hint saves scans and drops. Off by default.
  void set_warm_start(bool on) noexcept { warm_start_ = on; }
  /// Forgets the last active set: the next solve runs cold (as after construction).
  void forget_active_set() noexcept { active_count_ = 0; }

  /// Number of constraints added or dropped by the last solve (for tests of the warm start).
  [[nodiscard]] int last_changes() const noexcept { return changes_; }

 private:
  /// The solve, with J_ = L⁻ᵀ from G, or (G null) with the J_ the caller set.
  Result run(const Matrix* G, const Vector& g, const Rows& A, const Values& b, int num_equalities,
             const Vector* lower, const Vector* upper, Vector& x, Values& multipliers) noexcept {
    const int m = static_cast<int>(A.rows());
    const int total = lower != nullptr ? m + 2 * N : m;
    ERGOHAND_ASSERT(b.size() == A.rows(), "DenseQp::solve: one bound per constraint row");
    ERGOHAND_ASSERT(num_equalities >= 0 && num_equalities <= m,
                    "DenseQp::solve: num_equalities outside [0, rows]");
    ERGOHAND_ASSERT(total <= MaxConstraints, "DenseQp::solve: more constraints than capacity");
    A_ = &A;
    b_ = &b;
    lower_ = lower;
    upper_ = upper;
    m_ = m;
    // The hint: the last solve's active set, before it is overwritten.
    int hint_count = 0;
    if (warm_start_) {
      hint_count = active_count_;
      for (int k = 0; k < hint_count; ++k) hint_[k] = active_[k];
    }
    changes_ = 0;
    multipliers.setZero(total);
    for (int i = 0; i < total; ++i) active_flag_[i] = false;
    // J Jᵀ = G⁻¹: the unconstrained minimum is −J Jᵀ g.
    active_count_ = 0;
    if (G != nullptr && !inverse_cholesky_transpose(*G, J_)) return Result::NotConvex;
    x = -(J_.lazyProduct(J_.transpose().lazyProduct(g))).eval();
    const double scale = 1.0 + g.cwiseAbs().maxCoeff();
    for (int i = 0; i < m; ++i) {  // violations are compared per unit normal
      // Unit rows: no square root and division for them.
      const double squared = A.row(i).squaredNorm();
      squared_norm_(i) = squared;
      inverse_norm_(i) = squared == 1.0 || !(squared > 0.0) ? 1.0 : 1.0 / std::sqrt(squared);
    }

    for (int i = 0; i < num_equalities; ++i) {
      normal_direction(i);
      step_direction();
      const double zn = z_.dot(A.row(i).transpose());
      if (!(std::abs(zn) > kDependent * squared_norm_(i))) return Result::Infeasible;
      const double t = -slack(i, x) / zn;
      x += t * z_;
      u_.head(active_count_) -= t * r_.head(active_count_);
      if (!add(i, t)) return Result::Infeasible;
    }

    int hint_next = 0;
    for (int iteration = 0; iteration < kMaxIterations; ++iteration) {
      int p = -1;
      // First the hint's constraints that are still violated, then the most violated one
      // (scaled by its normal's length).
      const double threshold = -kTolerance * scale;
      while (p < 0 && hint_next < hint_count) {
        const int i = hint_[hint_next++];
        if (i >= num_equalities && i < total && !active_flag_[i] && scaled_slack(i, x) < threshold)
          p = i;
      }
      if (p < 0) {  // rows, then lower and upper bounds (scaled_slack, unrolled by kind)
        double worst = threshold;
        const auto consider = [&](int i, double s) {
          if (!active_flag_[i] && s < worst) {
            worst = s;
            p = i;
          }
        };
        for (int i = num_equalities; i < m; ++i)
          consider(i, (A.row(i).dot(x.transpose()) - b(i)) * inverse_norm_(i));
        if (lower != nullptr) {
          for (int j = 0; j < N; ++j) consider(m + j, x(j) - (*lower)(j));
          for (int j = 0; j < N; ++j) consider(m + N + j, (*upper)(j)-x(j));
        }
      }
      if (p < 0) {
        for (int k = 0; k < active_count_; ++k) multipliers(active_[k]) = u_(k);
        return Result::Optimal;
      }
      double u_p = 0.0;
      const double n_squared = p < m ? squared_norm_(p) : 1.0;
      for (;; ++iteration) {
        if (iteration >= kMaxIterations) return Result::IterationLimit;
        normal_direction(p);
        step_direction();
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
        const double zn = normal_dot(p, z_);
        const double t2 =
            z_.squaredNorm() > kDependent * n_squared && zn > 0.0 ? -slack(p, x) / zn : kInf;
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

  static constexpr int kMaxIterations = 8 * MaxConstraints;
  static constexpr double kTolerance = 1e-12;
  static constexpr double kDependent = 1e-24;
  static constexpr double kInf = std::numeric_limits<double>::infinity();

  /// n_i · v for constraint i (a row of A, or ±e_j for a bound).
  [[nodiscard]] double normal_dot(int i, const Vector& v) const noexcept {
    if (i < m_) return A_->row(i).dot(v.transpose());
    const int j = (i - m_) % N;
    return i - m_ < N ? v(j) : -v(j);
  }

  /// n_i · x − b_i: ≥ 0 when constraint i holds (bounds: x_j − lower_j, upper_j − x_j).
  [[nodiscard]] double slack(int i, const Vector& x) const noexcept {
    if (i < m_) return A_->row(i).dot(x.transpose()) - (*b_)(i);
    const int j = (i - m_) % N;
    return i - m_ < N ? x(j) - (*lower_)(j) : (*upper_)(j)-x(j);
  }

  [[nodiscard]] double scaled_slack(int i, const Vector& x) const noexcept {
    return i < m_ ? slack(i, x) * inverse_norm_(i) : slack(i, x);
  }

  /// d = Jᵀ n_i (for a bound, ± row j of J).
  void normal_direction(int i) noexcept {
    if (i < m_) {
      d_ = J_.transpose().lazyProduct(A_->row(i).transpose());
      return;
    }
    const int j = (i - m_) % N;
    if (i - m_ < N) {
      d_ = J_.row(j).transpose();
    } else {
      d_ = -J_.row(j).transpose();
    }
  }

  /// z = primal direction in the null space of the active normals, r = change of their
  /// multipliers per unit step, both for the constraint whose d = Jᵀ n normal_direction set.
  void step_direction() noexcept {
    const int q = active_count_;
    z_.setZero();
    for (int j = q; j < N; ++j) z_ += d_(j) * J_.col(j);
    for (int k = q - 1; k >= 0; --k) {  // r = R⁻¹ d[0:q], R upper triangular
      double sum = d_(k);
      for (int j = k + 1; j < q; ++j) sum -= R_(k, j) * r_(j);
      r_(k) = sum / R_(k, k);
    }
  }

  /// Adds constraint i (normal's d_ from the last step_direction) with multiplier u.
  bool add(int i, double u) noexcept {
    const int q = active_count_;
    if (q >= N) return false;
    // Reflect d[q:] onto d[q] and J's columns alike, so that J's first q+1 columns span the
    // active normals: one Householder reflection H = I − β v vᵀ (one square root, and no
    // chain of N − q dependent Givens rotations).
    double tail = 0.0;
    for (int j = q + 1; j < N; ++j) tail += d_(j) * d_(j);
    if (tail > 0.0) {
      const double dq = d_(q);
      const double sigma = std::sqrt(dq * dq + tail);  // no overflow here (see givens)
      const double alpha = dq > 0.0 ? -sigma : sigma;  // H d[q:] = α e_q
      d_(q) -= alpha;                                  // d[q:] is now v
      Vector w = Vector::Zero();                       // β J v, by columns
      for (int j = q; j < N; ++j) w += d_(j) * J_.col(j);
      w *= 1.0 / (sigma * (sigma + std::abs(dq)));  // β = 2 / vᵀv
      for (int j = q; j < N; ++j) J_.col(j) -= d_(j) * w;
      d_(q) = alpha;
      for (int j = q + 1; j < N; ++j) d_(j) = 0.0;
    }
    if (!(std::abs(d_(q)) > 1e-12 * (1.0 + d_.head(q + 1).cwiseAbs().maxCoeff())))
      return false;  // linearly dependent on the active set
    R_.col(q).head(q + 1) = d_.head(q + 1);
    active_[q] = i;
    active_flag_[i] = true;
    ++changes_;
    u_(q) = u;
    ++active_count_;
    return true;
  }

  /// Drops active constraint number k and restores R's triangular form.
  void drop(int k) noexcept {
    const int q = active_count_;
    active_flag_[active_[k]] = false;
    ++changes_;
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
  std::array<int, N> active_{}, hint_{};
  std::array<bool, MaxConstraints> active_flag_{};
  Eigen::Matrix<double, MaxConstraints, 1> inverse_norm_{}, squared_norm_{};
  // The problem of the running solve (set by run(), valid only during it).
  const Rows* A_{nullptr};
  const Values* b_{nullptr};
  const Vector *lower_{nullptr}, *upper_{nullptr};
  int m_{0};
  int active_count_{0};
  int changes_{0};
  bool warm_start_{false};
};

}  // namespace ergohand::detail
