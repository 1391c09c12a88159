// SPDX-License-Identifier: BSD-3-Clause
/// @file
/// One-way repeated-measures ANOVA with Mauchly's sphericity test and the Greenhouse–Geisser
/// correction (docs/stats.md §3; Mauchly 1940, Greenhouse & Geisser 1959).
#pragma once

#include <ergohand/stats/detail/distributions.hpp>
#include <ergohand/types.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace ergohand::stats {

/// Smallest number of subjects for rm_anova(): 2, and at least as many subjects as
/// conditions when Mauchly's test is computed (k ≥ 3), so that the contrasts' covariance
/// can be of full rank (docs/stats.md §3).
inline constexpr int kMinRmAnovaSubjects = 2;

/// Result of rm_anova(). NaN where a value is not defined (Mauchly for k = 2).
struct RmAnova {
  double F{0};                    ///< MS_condition / MS_error
  double df1{0};                  ///< k − 1
  double df2{0};                  ///< (n − 1)(k − 1)
  double p{0};                    ///< P(F(df1, df2) ≥ F), sphericity assumed
  double partial_eta2{0};         ///< SS_condition / (SS_condition + SS_error)
  bool sphericity_tested{false};  ///< k ≥ 3: Mauchly's W and p below are defined
  /// Mauchly's W, in (0, 1] (the JSON name)
  // NOLINTNEXTLINE(readability-identifier-naming)
  double mauchly_W{std::numeric_limits<double>::quiet_NaN()};
  double mauchly_chi2{std::numeric_limits<double>::quiet_NaN()};  ///< χ² approximation
  double mauchly_df{std::numeric_limits<double>::quiet_NaN()};    ///< (k−1)k/2 − 1
  double mauchly_p{std::numeric_limits<double>::quiet_NaN()};     ///< P(χ²(df) ≥ mauchly_chi2)
  double gg_epsilon{1};    ///< Greenhouse–Geisser ε̂ in [1/(k−1), 1]; 1 for k = 2
  double p_gg{0};          ///< p with df1·ε̂ and df2·ε̂
  double ss_condition{0};  ///< n Σ_j (ȳ_.j − ȳ)²
  double ss_subjects{0};   ///< k Σ_i (ȳ_i. − ȳ)²
  double ss_error{0};      ///< SS_total − SS_condition − SS_subjects
  int n{0};                ///< subjects
  int k{0};                ///< conditions
};

/// One-way repeated-measures ANOVA of y (n subjects × k conditions):
/// F = [SS_c/(k−1)] / [SS_e/((n−1)(k−1))]. Mauchly (k ≥ 3): with S the sample covariance
/// (n − 1 divisor) of y's columns and C a k × (k−1) orthonormal contrast matrix, Σ = Cᵀ S C,
/// W = det Σ / (tr Σ / p)^p (p = k − 1), χ² = −(n − 1 − (2p² + p + 2)/(6p)) ln W with
/// p(p+1)/2 − 1 degrees of freedom, as SPSS reports it. Greenhouse–Geisser:
/// ε̂ = (tr Σ)² / (p tr Σ²).
/// @throws Error "y" when k < 2, n < kMinRmAnovaSubjects, n < k with k ≥ 3, a value is not
///   finite, the data are constant, or the error variance is zero. Real-time: no
[[nodiscard]] inline RmAnova rm_anova(const Eigen::MatrixXd& y) {
  const auto n = static_cast<int>(y.rows());
  const auto k = static_cast<int>(y.cols());
  if (k < 2) throw Error("y", "repeated-measures ANOVA needs at least 2 conditions");
  if (n < kMinRmAnovaSubjects)
    throw Error("y", std::to_string(n) + " subjects; repeated-measures ANOVA needs at least " +
                         std::to_string(kMinRmAnovaSubjects));
  if (k >= 3 && n < k)
    throw Error("y", std::to_string(n) + " subjects for " + std::to_string(k) +
                         " conditions; Mauchly's test needs at least as many subjects as "
                         "conditions");
  if (!y.allFinite()) throw Error("y", "a value is NaN or infinite");
  RmAnova r;
  r.n = n;
  r.k = k;
  const double grand = y.mean();
  const Eigen::MatrixXd c = y.array() - grand;  // centred first: large offsets lose nothing
  const Eigen::VectorXd col = c.colwise().mean().transpose();
  const Eigen::VectorXd row = c.rowwise().mean();
  const double ss_total = c.squaredNorm();
  r.ss_condition = double(n) * col.squaredNorm();
  r.ss_subjects = double(k) * row.squaredNorm();
  // The residual y_ij − ȳ_i. − ȳ_.j + ȳ directly, rather than by subtraction of the sums.
  const Eigen::MatrixXd e = (c.colwise() - row).rowwise() - col.transpose();
  r.ss_error = e.squaredNorm();
  if (!(ss_total > 0)) throw Error("y", "constant data (every value equal)");
  if (!(r.ss_error > 1e-24 * ss_total))
    throw Error("y",
                "zero error variance (every subject differs from every other by a "
                "constant); F is not defined");
  r.df1 = double(k - 1);
  r.df2 = double(n - 1) * double(k - 1);
  r.F = (r.ss_condition / r.df1) / (r.ss_error / r.df2);
  r.partial_eta2 = r.ss_condition / (r.ss_condition + r.ss_error);
  r.p = detail::fisher_f_upper(r.df1, r.df2, r.F);
  r.p_gg = r.p;
  if (k == 2) return r;

  // Orthonormal Helmert contrasts: column j compares condition j+1 with the first j.
  const int p = k - 1;
  Eigen::MatrixXd contrasts = Eigen::MatrixXd::Zero(k, p);
  for (int j = 0; j < p; ++j) {
    const double norm = std::sqrt(double(j + 1) * double(j + 2));
    for (int i = 0; i <= j; ++i) contrasts(i, j) = 1.0 / norm;
    contrasts(j + 1, j) = -double(j + 1) / norm;
  }
  const Eigen::MatrixXd centred = c.rowwise() - col.transpose();
  const Eigen::MatrixXd s = centred.transpose() * centred / double(n - 1);
  const Eigen::MatrixXd sigma = contrasts.transpose() * s * contrasts;
  const Eigen::VectorXd lambda = detail::symmetric_eigenvalues(sigma).cwiseMax(0.0);
  const double trace = lambda.sum();
  r.gg_epsilon = trace * trace / (double(p) * lambda.squaredNorm());
  r.p_gg = detail::fisher_f_upper(r.df1 * r.gg_epsilon, r.df2 * r.gg_epsilon, r.F);
  // ln W = Σ ln λ − p ln(tr/p), from the eigenvalues (no overflow of det for large p).
  r.sphericity_tested = true;
  double log_w = -double(p) * std::log(trace / double(p));
  for (int i = 0; i < p; ++i) log_w += std::log(lambda(i));
  log_w = std::min(log_w, 0.0);  // W ≤ 1 (AM-GM); rounding may overshoot 0
  r.mauchly_W = std::exp(log_w);
  r.mauchly_df = double(p) * double(p + 1) / 2.0 - 1.0;
  const double factor = double(n - 1) - (2.0 * p * p + p + 2.0) / (6.0 * p);
  r.mauchly_chi2 = -factor * log_w;
  if (r.mauchly_W > 0 && std::isfinite(r.mauchly_chi2) && r.mauchly_chi2 >= 0)
    r.mauchly_p = detail::chi_squared_upper(r.mauchly_df, r.mauchly_chi2);
  else
    r.mauchly_p = 0;  // singular contrast covariance: sphericity rejected outright
  return r;
}

}  // namespace ergohand::stats
