// SPDX-License-Identifier: BSD-3-Clause
/// @file
/// The seam between ergohand::stats and its heavy dependencies: the tail probabilities of
/// Boost.Math's distributions and Eigen's symmetric eigenvalue solver, each behind one plain
/// function. Header-only users get them inline. A project that defines
/// ERGOHAND_SEPARATE_COMPILATION sees the declarations only, without Boost's headers, and
/// links src/stats.cpp, which defines them once (CMake: ergohand::compiled;
/// docs/performance.md, "Separate compilation").
#pragma once

#include <Eigen/Core>

#if defined(ERGOHAND_SEPARATE_COMPILATION)
#define ERGOHAND_STATS_INLINE
#else
#define ERGOHAND_STATS_INLINE inline
#endif

namespace ergohand::stats::detail {

/// Φ(z), the standard normal distribution function.
[[nodiscard]] double normal_cdf(double z);
/// 1 − Φ(z), computed as the complement (accurate in the upper tail).
[[nodiscard]] double normal_upper(double z);
/// P(T ≥ t) for Student's t with `df` degrees of freedom.
[[nodiscard]] double students_t_upper(double df, double t);
/// P(X ≥ x) for χ² with `df` degrees of freedom.
[[nodiscard]] double chi_squared_upper(double df, double x);
/// P(F ≥ f) for Fisher's F with (df1, df2) degrees of freedom.
[[nodiscard]] double fisher_f_upper(double df1, double df2, double f);
/// The eigenvalues of the symmetric matrix `a` (its lower triangle), ascending.
[[nodiscard]] Eigen::VectorXd symmetric_eigenvalues(const Eigen::MatrixXd& a);

}  // namespace ergohand::stats::detail

#if !defined(ERGOHAND_SEPARATE_COMPILATION) || defined(ERGOHAND_STATS_DEFINE_DISTRIBUTIONS)
#include <Eigen/Eigenvalues>
#include <boost/math/distributions/chi_squared.hpp>
#include <boost/math/distributions/fisher_f.hpp>
#include <boost/math/distributions/normal.hpp>
#include <boost/math/distributions/students_t.hpp>

namespace ergohand::stats::detail {

ERGOHAND_STATS_INLINE double normal_cdf(double z) {
  return boost::math::cdf(boost::math::normal_distribution<double>(), z);
}

ERGOHAND_STATS_INLINE double normal_upper(double z) {
  return boost::math::cdf(boost::math::complement(boost::math::normal_distribution<double>(), z));
}

ERGOHAND_STATS_INLINE double students_t_upper(double df, double t) {
  return boost::math::cdf(
      boost::math::complement(boost::math::students_t_distribution<double>(df), t));
}

ERGOHAND_STATS_INLINE double chi_squared_upper(double df, double x) {
  return boost::math::cdf(
      boost::math::complement(boost::math::chi_squared_distribution<double>(df), x));
}

ERGOHAND_STATS_INLINE double fisher_f_upper(double df1, double df2, double f) {
  return boost::math::cdf(
      boost::math::complement(boost::math::fisher_f_distribution<double>(df1, df2), f));
}

ERGOHAND_STATS_INLINE Eigen::VectorXd symmetric_eigenvalues(const Eigen::MatrixXd& a) {
  return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(a, Eigen::EigenvaluesOnly).eigenvalues();
}

}  // namespace ergohand::stats::detail
#endif
