// SPDX-License-Identifier: BSD-3-Clause
/// @file
/// Two related samples: the paired t-test with Cohen's d_z and the Wilcoxon signed-rank
/// test, exact for small samples (docs/stats.md §5; Wilcoxon 1945, Biometrics Bull. 1:80-83).
/// The differences are d_i = b_i − a_i (second condition minus first).
#pragma once

#include <ergohand/stats/detail/distributions.hpp>
#include <ergohand/stats/friedman.hpp>
#include <ergohand/types.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

namespace ergohand::stats {

/// Smallest sample for paired_t() (one degree of freedom).
inline constexpr int kMinPairedT = 2;
/// Smallest number of non-zero differences for wilcoxon(). With n non-zero differences the
/// smallest two-sided exact p-value is 2^(1−n): n ≥ 6 can reach p < 0.05 (docs/stats.md §5).
inline constexpr int kMinWilcoxon = 1;
/// Largest number of non-zero differences with the exact distribution; above, the normal
/// approximation (docs/stats.md §5).
inline constexpr int kMaxWilcoxonExact = 50;

/// Result of paired_t().
struct PairedT {
  double t{0};                ///< d̄ / (s_d / √n)
  double df{0};               ///< n − 1
  double p{0};                ///< two-sided
  double cohen_dz{0};         ///< d̄ / s_d
  double mean_difference{0};  ///< d̄, the unit of the data
  int n{0};
};

/// Result of wilcoxon().
struct Wilcoxon {
  double W{0};        ///< W⁺, the sum of the ranks of |d| over the positive differences
  double p{0};        ///< two-sided
  bool exact{false};  ///< p from the exact permutation distribution (else normal approx.)
  double z{0};        ///< normal approximation's z (continuity- and tie-corrected); 0 if exact
  double rank_biserial{0};  ///< matched-pairs rank-biserial r = (W⁺ − W⁻)/(W⁺ + W⁻)
  int n{0};                 ///< pairs
  int n_nonzero{0};         ///< pairs with d ≠ 0 (zeros are dropped, Wilcoxon's rule)
};

namespace detail {

/// d = b − a, checked. @throws Error "a"/"b"
[[nodiscard]] inline Eigen::VectorXd differences(const Eigen::VectorXd& a, const Eigen::VectorXd& b,
                                                 int min_n, const char* test) {
  if (a.size() != b.size()) throw Error("b", "not as many values as a");
  if (a.size() < min_n)
    throw Error("a", std::to_string(a.size()) + " pairs; " + test + " needs at least " +
                         std::to_string(min_n));
  if (!a.allFinite()) throw Error("a", "a value is NaN or infinite");
  if (!b.allFinite()) throw Error("b", "a value is NaN or infinite");
  return b - a;
}

}  // namespace detail

/// The paired t-test of H0 "mean(b − a) = 0": t = d̄/(s_d/√n), n − 1 degrees of freedom.
/// @throws Error "a"/"b" when the sizes differ, n < kMinPairedT, a value is not finite or the
///   differences are constant (s_d = 0). Real-time: no
[[nodiscard]] inline PairedT paired_t(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  const Eigen::VectorXd d = detail::differences(a, b, kMinPairedT, "the paired t-test");
  PairedT r;
  r.n = static_cast<int>(d.size());
  r.mean_difference = d.mean();
  const double sd = std::sqrt((d.array() - r.mean_difference).square().sum() / double(r.n - 1));
  if (!(sd > 1e-12 * std::max(std::abs(r.mean_difference), d.cwiseAbs().maxCoeff())) || !(sd > 0))
    throw Error("b", "constant differences b - a; the paired t-test is not defined");
  r.df = double(r.n - 1);
  r.t = r.mean_difference / (sd / std::sqrt(double(r.n)));
  r.cohen_dz = r.mean_difference / sd;
  r.p = 2.0 * detail::students_t_upper(r.df, std::abs(r.t));
  r.p = std::min(r.p, 1.0);
  return r;
}

/// The Wilcoxon signed-rank test of H0 "the differences b − a are symmetric about 0". Zero
/// differences are dropped; |d| is ranked with mid-ranks. Exact (n_nonzero ≤
/// kMaxWilcoxonExact): p = min(1, 2 min(P(W⁺ ≤ w), P(W⁺ ≥ w))) over the 2^n equally likely
/// sign assignments of the observed ranks (with ties: conditional on the mid-ranks). Else
/// z = (W⁺ − n(n+1)/4 ∓ ½) / √(n(n+1)(2n+1)/24 − Σ(t³ − t)/48).
/// @throws Error "a"/"b" when the sizes differ, a value is not finite, or every difference
///   is zero. Real-time: no
[[nodiscard]] inline Wilcoxon wilcoxon(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  const Eigen::VectorXd d = detail::differences(a, b, kMinWilcoxon, "the Wilcoxon test");
  Wilcoxon r;
  r.n = static_cast<int>(d.size());
  std::vector<double> magnitude;
  std::vector<bool> positive;
  for (Eigen::Index i = 0; i < d.size(); ++i)
    if (d(i) != 0) {
      magnitude.push_back(std::abs(d(i)));
      positive.push_back(d(i) > 0);
    }
  r.n_nonzero = static_cast<int>(magnitude.size());
  if (r.n_nonzero < kMinWilcoxon)
    throw Error("b", "every difference b - a is zero; the Wilcoxon test is not defined");
  double ties = 0;
  const std::vector<double> rank = detail::midranks(magnitude, ties);
  double w_plus = 0;
  for (std::size_t i = 0; i < rank.size(); ++i)
    if (positive[i]) w_plus += rank[i];
  const auto m = double(r.n_nonzero);
  const double total = m * (m + 1.0) / 2.0;
  r.W = w_plus;
  r.rank_biserial = (2.0 * w_plus - total) / total;
  if (r.n_nonzero <= kMaxWilcoxonExact) {
    // Doubled mid-ranks are integers; count sign assignments by their doubled W⁺.
    const auto max_sum = static_cast<std::size_t>(std::lround(2.0 * total));
    std::vector<double> count(max_sum + 1, 0.0);
    count[0] = 1.0;
    std::size_t reach = 0;
    for (const double rk : rank) {
      const auto step = static_cast<std::size_t>(std::lround(2.0 * rk));
      reach += step;
      for (std::size_t s = reach; s >= step; --s) count[s] += count[s - step];
    }
    const auto w2 = static_cast<std::size_t>(std::lround(2.0 * w_plus));
    double below = 0, above = 0, all = 0;
    for (std::size_t s = 0; s <= max_sum; ++s) {
      all += count[s];
      if (s <= w2) below += count[s];
      if (s >= w2) above += count[s];
    }
    r.exact = true;
    r.p = std::min(1.0, 2.0 * std::min(below, above) / all);
    return r;
  }
  const double mean = total / 2.0;
  const double var = m * (m + 1.0) * (2.0 * m + 1.0) / 24.0 - ties / 48.0;
  const double diff = w_plus - mean;
  const double correction = diff > 0 ? 0.5 : (diff < 0 ? -0.5 : 0.0);
  r.z = (diff - correction) / std::sqrt(var);
  r.p = std::min(1.0, 2.0 * detail::normal_upper(std::abs(r.z)));
  return r;
}

}  // namespace ergohand::stats
