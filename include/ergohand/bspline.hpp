// SPDX-License-Identifier: BSD-3-Clause
/// @file
/// Clamped B-spline curves of any degree in R^Dim with fixed capacity: de Boor evaluation of
/// the point and its derivatives up to the third, and interpolation through waypoints with
/// prescribed velocity and acceleration at both ends (docs/trajectory.md §1).
#pragma once

#include <ergohand/detail/assert.hpp>
#include <ergohand/types.hpp>

#include <Eigen/Core>
#include <Eigen/LU>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

namespace ergohand {

/// A clamped B-spline `c(u) = Σ_i N_{i,p}(u) P_i`, u ∈ [u_min, u_max], with p + 1 equal knots at
/// each end, so the curve starts at the first control point and ends at the last.
///
/// Invariant: a non-decreasing knot vector of `n + p + 1` knots for `n` control points, clamped
/// at both ends, with `p + 1 ≤ n ≤ MaxControlPoints`. Storage is inline: nothing here touches
/// the heap.
/// @tparam Degree polynomial degree p ≥ 1 (default 5, the quintic, C⁴ at simple knots)
/// @tparam MaxControlPoints capacity
template <typename Scalar, int Dim, int Degree = 5, int MaxControlPoints = 32>
class BSpline {
  static_assert(Degree >= 1, "a B-spline needs degree >= 1");
  static_assert(Dim >= 1, "a B-spline needs dimension >= 1");
  static_assert(MaxControlPoints >= Degree + 1, "capacity below degree + 1");

 public:
  static constexpr int kDegree = Degree;
  static constexpr int kDim = Dim;
  static constexpr int kMaxControlPoints = MaxControlPoints;
  static constexpr int kMaxKnots = MaxControlPoints + Degree + 1;
  /// Highest derivative order evaluate() returns.
  static constexpr int kMaxOrder = 3;
  using Point = Eigen::Matrix<Scalar, Dim, 1>;
  using ControlPoints = Eigen::Matrix<Scalar, Dim, MaxControlPoints>;

  /// Degenerate spline (a single point at the origin over [0, 1]).
  BSpline() noexcept {
    num_ = Degree + 1;
    for (int i = 0; i < kMaxKnots; ++i) knots_[i] = i <= Degree ? Scalar(0) : Scalar(1);
    ctrl_.setZero();
  }

  /// Spline from a knot vector and control points.
  /// @param knots `n + p + 1` non-decreasing knots, the first p + 1 equal, the last p + 1 equal
  /// @param ctrl Dim × n control points (one per column), finite
  /// @throws Error("knots" | "control_points", …) when the invariant would not hold
  template <typename KnotVector, typename Derived>
  [[nodiscard]] static BSpline from_control_points(const KnotVector& knots,
                                                   const Eigen::MatrixBase<Derived>& ctrl) {
    const int n = static_cast<int>(ctrl.cols());
    if (ctrl.rows() != Dim)
      throw Error("control_points",
                  "expected " + std::to_string(Dim) + " rows, got " + std::to_string(ctrl.rows()));
    if (n < Degree + 1 || n > MaxControlPoints)
      throw Error("control_points", "need between " + std::to_string(Degree + 1) + " and " +
                                        std::to_string(MaxControlPoints) + " points, got " +
                                        std::to_string(n));
    if (static_cast<int>(knots.size()) != n + Degree + 1)
      throw Error("knots", "expected " + std::to_string(n + Degree + 1) + " knots for " +
                               std::to_string(n) + " control points, got " +
                               std::to_string(knots.size()));
    if (!ctrl.allFinite()) throw Error("control_points", "must be finite");
    BSpline s;
    s.num_ = n;
    for (int i = 0; i < n + Degree + 1; ++i) {
      s.knots_[i] = Scalar(knots[static_cast<std::size_t>(i)]);
      if (!std::isfinite(s.knots_[i]))
        throw Error("knots[" + std::to_string(i) + "]", "not finite");
      if (i > 0 && s.knots_[i] < s.knots_[i - 1])
        throw Error("knots[" + std::to_string(i) + "]", "knots must be non-decreasing");
    }
    for (int i = 1; i <= Degree; ++i)
      if (s.knots_[i] != s.knots_[0] || s.knots_[n + i - 1] != s.knots_[n + Degree])
        throw Error("knots", "not clamped: the first and the last " + std::to_string(Degree + 1) +
                                 " knots must be equal");
    if (!(s.knots_[n] > s.knots_[Degree])) throw Error("knots", "the parameter range is empty");
    s.ctrl_.leftCols(n) = ctrl.template cast<Scalar>();
    return s;
  }

  /// Interpolating spline through `points[k]` at parameters `u[k]` (k = 0…N, N ≥ 1), with
  /// first and second derivatives prescribed at both ends. With u = time, these are velocity and
  /// acceleration. N + 5 control points; interior knots by averaging the parameters
  /// (u0 and uN counted three times, Piegl & Tiller §9.2.2), which keeps the system regular.
  /// @param u strictly increasing parameters, one per point
  /// @param points Dim × (N + 1) waypoints
  /// @throws Error("u" | "points" | "d0" | …, …) for bad input or too many points
  template <typename ParamVector, typename Derived>
  [[nodiscard]] static BSpline interpolate(const ParamVector& u,
                                           const Eigen::MatrixBase<Derived>& points,
                                           const Point& d0, const Point& dd0, const Point& d1,
                                           const Point& dd1) {
    static_assert(Degree >= 3, "interpolation with end velocity and acceleration needs p >= 3");
    const int m = static_cast<int>(points.cols());  // N + 1
    const int n = m + 4;
    if (points.rows() != Dim)
      throw Error("points", "expected " + std::to_string(Dim) + " rows, got " +
                                std::to_string(points.rows()));
    if (m < 2) throw Error("points", "need at least 2 waypoints");
    if (n > MaxControlPoints)
      throw Error("points", std::to_string(m) + " waypoints exceed the capacity of " +
                                std::to_string(MaxControlPoints - 4));
    if (static_cast<int>(u.size()) != m)
      throw Error("u",
                  "expected " + std::to_string(m) + " parameters, got " + std::to_string(u.size()));
    if (!points.allFinite()) throw Error("points", "must be finite");
    if (!d0.allFinite()) throw Error("d0", "must be finite");
    if (!dd0.allFinite()) throw Error("dd0", "must be finite");
    if (!d1.allFinite()) throw Error("d1", "must be finite");
    if (!dd1.allFinite()) throw Error("dd1", "must be finite");
    std::array<Scalar, MaxControlPoints> ubar{};
    for (int k = 0; k < m; ++k) {
      const Scalar uk = Scalar(u[static_cast<std::size_t>(k)]);
      if (!std::isfinite(uk)) throw Error("u[" + std::to_string(k) + "]", "not finite");
      if (k > 0 && !(uk > Scalar(u[static_cast<std::size_t>(k - 1)])))
        throw Error("u[" + std::to_string(k) + "]", "parameters must be strictly increasing");
    }
    // Extended parameter sequence: u0 three times (point, d0, dd0), the interior ones, uN thrice.
    int c = 0;
    for (int r = 0; r < 3; ++r) ubar[c++] = Scalar(u[0]);
    for (int k = 1; k < m - 1; ++k) ubar[c++] = Scalar(u[static_cast<std::size_t>(k)]);
    for (int r = 0; r < 3; ++r) ubar[c++] = Scalar(u[static_cast<std::size_t>(m - 1)]);

    BSpline s;
    s.num_ = n;
    for (int i = 0; i <= Degree; ++i) {
      s.knots_[i] = ubar[0];
      s.knots_[n + i] = ubar[n - 1];
    }
    for (int j = 1; j <= n - Degree - 1; ++j) {
      Scalar sum(0);
      for (int i = j; i < j + Degree; ++i) sum += ubar[std::min(i, n - 1)];
      s.knots_[j + Degree] = sum / Scalar(Degree);
    }

    using System = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic, 0, MaxControlPoints,
                                 MaxControlPoints>;
    using Rhs = Eigen::Matrix<Scalar, Eigen::Dynamic, Dim, 0, MaxControlPoints, Dim>;
    System A = System::Zero(n, n);
    Rhs b(n, Dim);
    std::array<std::array<Scalar, Degree + 1>, kMaxOrder + 1> ders{};
    const auto row = [&](int r, Scalar uu, int order, const Point& value) {
      const int span = s.find_span(uu);
      s.basis_derivatives(span, uu, std::min(order, kMaxOrder), ders);
      for (int j = 0; j <= Degree; ++j) A(r, span - Degree + j) = ders[order][j];
      b.row(r) = value.transpose();
    };
    int r = 0;
    row(r++, ubar[0], 0, points.col(0).template cast<Scalar>());
    row(r++, ubar[0], 1, d0);
    row(r++, ubar[0], 2, dd0);
    for (int k = 1; k < m - 1; ++k)
      row(r++, Scalar(u[static_cast<std::size_t>(k)]), 0, points.col(k).template cast<Scalar>());
    row(r++, ubar[n - 1], 2, dd1);
    row(r++, ubar[n - 1], 1, d1);
    row(r++, ubar[n - 1], 0, points.col(m - 1).template cast<Scalar>());

    const Eigen::FullPivLU<System> lu(A);
    if (!lu.isInvertible()) throw Error("u", "the interpolation system is singular");
    const Rhs x = lu.solve(b);
    s.ctrl_.leftCols(n) = x.transpose();
    if (!s.ctrl_.leftCols(n).allFinite()) throw Error("u", "the interpolation is ill-conditioned");
    return s;
  }

  [[nodiscard]] int num_control_points() const noexcept { return num_; }
  [[nodiscard]] Scalar u_min() const noexcept { return knots_[Degree]; }
  [[nodiscard]] Scalar u_max() const noexcept { return knots_[num_]; }
  /// Knot i, 0 ≤ i < num_knots().
  [[nodiscard]] Scalar knot(int i) const noexcept {
    ERGOHAND_ASSERT(i >= 0 && i < num_knots(), "knot index out of range");
    return knots_[i];
  }
  [[nodiscard]] int num_knots() const noexcept { return num_ + Degree + 1; }
  [[nodiscard]] auto control_points() const noexcept { return ctrl_.leftCols(num_); }

  /// Point and derivatives `out[k] = d^k c/du^k (u)`, k = 0…order (order ≤ 3), by de Boor's
  /// recurrence on the basis derivatives (Piegl & Tiller A2.3). u outside [u_min, u_max] is
  /// clamped to the range; order outside 0…3 is clamped too.
  /// @param out order + 1 points (at least 1), written
  /// Real-time: yes.
  void evaluate(Scalar u, int order, Point* out) const noexcept {
    ERGOHAND_ASSERT(out != nullptr, "evaluate: out is null");
    order = std::clamp(order, 0, kMaxOrder);
    u = std::clamp(u, u_min(), u_max());
    const int span = find_span(u);
    ERGOHAND_ASSERT(span >= Degree && span < num_, "evaluate: knot span out of range");
    std::array<std::array<Scalar, Degree + 1>, kMaxOrder + 1> ders{};
    basis_derivatives(span, u, order, ders);
    for (int k = 0; k <= order; ++k) {
      out[k].setZero();
      for (int j = 0; j <= Degree; ++j) out[k] += ders[k][j] * ctrl_.col(span - Degree + j);
    }
  }

  /// c(u), clamped like evaluate(). Real-time: yes.
  [[nodiscard]] Point operator()(Scalar u) const noexcept {
    Point p;
    evaluate(u, 0, &p);
    return p;
  }

  /// d^k c/du^k (u), 0 ≤ k ≤ 3. Real-time: yes.
  [[nodiscard]] Point derivative(Scalar u, int k) const noexcept {
    std::array<Point, kMaxOrder + 1> d;
    evaluate(u, k, d.data());
    return d[static_cast<std::size_t>(std::clamp(k, 0, kMaxOrder))];
  }

  /// Index i of the knot span [u_i, u_{i+1}) that contains u (the last non-empty span at
  /// u_max). Real-time: yes.
  [[nodiscard]] int find_span(Scalar u) const noexcept {
    if (u >= knots_[num_]) {
      int i = num_ - 1;
      while (i > Degree && knots_[i] == knots_[num_]) --i;
      return i;
    }
    int lo = Degree, hi = num_;
    while (hi - lo > 1) {
      const int mid = (lo + hi) / 2;
      (u < knots_[mid] ? hi : lo) = mid;
    }
    return lo;
  }

 private:
  /// ders[k][j] = d^k N_{span−p+j,p}/du^k (u), k ≤ order.
  void basis_derivatives(
      int span, Scalar u, int order,
      std::array<std::array<Scalar, Degree + 1>, kMaxOrder + 1>& ders) const noexcept {
    constexpr int p = Degree;
    Scalar ndu[p + 1][p + 1] = {};
    Scalar left[p + 1] = {}, right[p + 1] = {};
    ndu[0][0] = Scalar(1);
    for (int j = 1; j <= p; ++j) {
      left[j] = u - knots_[span + 1 - j];
      right[j] = knots_[span + j] - u;
      Scalar saved(0);
      for (int r = 0; r < j; ++r) {
        ndu[j][r] = right[r + 1] + left[j - r];
        const Scalar temp = ndu[r][j - 1] / ndu[j][r];
        ndu[r][j] = saved + right[r + 1] * temp;
        saved = left[j - r] * temp;
      }
      ndu[j][j] = saved;
    }
    for (auto& d : ders) d.fill(Scalar(0));
    for (int j = 0; j <= p; ++j) ders[0][j] = ndu[j][p];
    Scalar a[2][p + 1] = {};
    for (int r = 0; r <= p; ++r) {
      int s1 = 0, s2 = 1;
      a[0][0] = Scalar(1);
      for (int k = 1; k <= std::min(order, p); ++k) {
        Scalar d(0);
        const int rk = r - k, pk = p - k;
        if (r >= k) {
          a[s2][0] = a[s1][0] / ndu[pk + 1][rk];
          d = a[s2][0] * ndu[rk][pk];
        }
        const int j1 = rk >= -1 ? 1 : -rk;
        const int j2 = (r - 1 <= pk) ? k - 1 : p - r;
        for (int j = j1; j <= j2; ++j) {
          a[s2][j] = (a[s1][j] - a[s1][j - 1]) / ndu[pk + 1][rk + j];
          d += a[s2][j] * ndu[rk + j][pk];
        }
        if (r <= pk) {
          a[s2][k] = -a[s1][k - 1] / ndu[pk + 1][r];
          d += a[s2][k] * ndu[r][pk];
        }
        ders[k][r] = d;
        std::swap(s1, s2);
      }
    }
    Scalar factor(p);
    for (int k = 1; k <= std::min(order, p); ++k) {
      for (int j = 0; j <= p; ++j) ders[k][j] *= factor;
      factor *= Scalar(p - k);
    }
  }

  int num_{Degree + 1};
  std::array<Scalar, kMaxKnots> knots_{};
  ControlPoints ctrl_;
};

template <int Dim, int Degree = 5, int MaxControlPoints = 32>
using BSplined = BSpline<double, Dim, Degree, MaxControlPoints>;

}  // namespace ergohand
