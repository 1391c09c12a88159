// SPDX-License-Identifier: BSD-3-Clause
/// @file
/// The Friedman test of k related samples, with the tie correction and Kendall's W
/// (docs/stats.md §4; Friedman 1937, J. Am. Stat. Assoc. 32:675-701).
#pragma once

#include <ergohand/stats/detail/distributions.hpp>
#include <ergohand/types.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <cstddef>
#include <numeric>
#include <string>
#include <vector>

namespace ergohand::stats {

/// Smallest number of subjects for friedman(). The χ² approximation of the p-value is
/// rough below about 10 subjects for k = 3 (docs/stats.md §4).
inline constexpr int kMinFriedmanSubjects = 2;

/// Result of friedman().
struct Friedman {
  double chi2{0};                 ///< Friedman's statistic with the tie correction
  double df{0};                   ///< k − 1
  double p{0};                    ///< P(χ²(df) ≥ chi2)
  double kendall_w{0};            ///< chi2 / (n (k − 1)), in [0, 1]
  std::vector<double> rank_sums;  ///< R_j, the column sums of the within-subject ranks
  int n{0};
  int k{0};
};

namespace detail {

/// Mid-ranks (1-based) of v; adds Σ (t³ − t) over groups of t tied values to `ties`.
[[nodiscard]] inline std::vector<double> midranks(const std::vector<double>& v, double& ties) {
  std::vector<std::size_t> order(v.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return v[a] < v[b]; });
  std::vector<double> rank(v.size());
  for (std::size_t i = 0; i < order.size();) {
    std::size_t j = i;
    while (j + 1 < order.size() && v[order[j + 1]] == v[order[i]]) ++j;
    const double r = 0.5 * double(i + j) + 1.0;
    for (std::size_t m = i; m <= j; ++m) rank[order[m]] = r;
    const auto t = double(j - i + 1);
    ties += t * t * t - t;
    i = j + 1;
  }
  return rank;
}

}  // namespace detail

/// Friedman's test of y (n subjects × k conditions): each subject's values are ranked
/// (mid-ranks for ties), R_j = Σ_i r_ij, and
/// χ²_F = [12/(n k (k+1)) Σ_j R_j² − 3 n (k+1)] / [1 − Σ (t³ − t) / (n (k³ − k))],
/// referred to χ²(k − 1) (the tie correction as in Hollander & Wolfe 1999, §7.1).
/// @throws Error "y" when k < 2, n < kMinFriedmanSubjects, a value is not finite, or every
///   subject's values are all tied. Real-time: no
[[nodiscard]] inline Friedman friedman(const Eigen::MatrixXd& y) {
  const auto n = static_cast<int>(y.rows());
  const auto k = static_cast<int>(y.cols());
  if (k < 2) throw Error("y", "the Friedman test needs at least 2 conditions");
  if (n < kMinFriedmanSubjects)
    throw Error("y", std::to_string(n) + " subjects; the Friedman test needs at least " +
                         std::to_string(kMinFriedmanSubjects));
  if (!y.allFinite()) throw Error("y", "a value is NaN or infinite");
  Friedman r;
  r.n = n;
  r.k = k;
  r.rank_sums.assign(static_cast<std::size_t>(k), 0.0);
  double ties = 0;
  for (int i = 0; i < n; ++i) {
    std::vector<double> row(static_cast<std::size_t>(k));
    for (int j = 0; j < k; ++j) row[static_cast<std::size_t>(j)] = y(i, j);
    const std::vector<double> rank = detail::midranks(row, ties);
    for (std::size_t j = 0; j < rank.size(); ++j) r.rank_sums[j] += rank[j];
  }
  const auto dn = double(n), dk = double(k);
  const double denominator = 1.0 - ties / (dn * (dk * dk * dk - dk));
  if (!(denominator > 1e-12))
    throw Error("y",
                "constant data within every subject (all ranks tied); Friedman's "
                "statistic is not defined");
  double sum_sq = 0;
  for (const double rj : r.rank_sums) sum_sq += rj * rj;
  r.chi2 = (12.0 / (dn * dk * (dk + 1.0)) * sum_sq - 3.0 * dn * (dk + 1.0)) / denominator;
  r.chi2 = std::max(r.chi2, 0.0);
  r.df = dk - 1.0;
  r.p = detail::chi_squared_upper(r.df, r.chi2);
  r.kendall_w = r.chi2 / (dn * (dk - 1.0));
  return r;
}

}  // namespace ergohand::stats
