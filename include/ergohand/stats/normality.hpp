// SPDX-License-Identifier: BSD-3-Clause
/// @file
/// The Anderson–Darling test for normality with mean and variance estimated from the sample
/// ("case 3"), its small-sample modification A²* and p-value (docs/stats.md §2;
/// D'Agostino & Stephens 1986, Goodness-of-Fit Techniques, ch. 4, Table 4.9).
#pragma once

#include <ergohand/stats/detail/distributions.hpp>
#include <ergohand/types.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

namespace ergohand::stats {

/// Smallest sample for the Anderson–Darling p-value: Table 4.9's formulas are fitted for
/// n ≥ 8 (docs/stats.md §2).
inline constexpr int kMinAndersonDarling = 8;

/// p-value of the modified statistic A²* (case 3), D'Agostino & Stephens (1986) Table 4.9:
/// four quadratics in A²* on [0, 0.2), [0.2, 0.34), [0.34, 0.6) and [0.6, ∞), clamped to
/// [0, 1]. Real-time: yes
[[nodiscard]] inline double anderson_darling_p(double a2_star) noexcept {
  const double a = a2_star;
  double p = 0;
  if (a >= 0.6)
    p = std::exp(1.2937 - 5.709 * a + 0.0186 * a * a);
  else if (a >= 0.34)
    p = std::exp(0.9177 - 4.279 * a - 1.38 * a * a);
  else if (a >= 0.2)
    p = 1.0 - std::exp(-8.318 + 42.796 * a - 59.938 * a * a);
  else
    p = 1.0 - std::exp(-13.436 + 101.14 * a - 223.73 * a * a);
  return std::clamp(p, 0.0, 1.0);
}

/// Result of anderson_darling().
struct AndersonDarling {
  double A2{0};  ///< A² with the sample mean and standard deviation (n − 1 divisor)
  /// A²* = A² (1 + 0.75/n + 2.25/n²) (the JSON name)
  // NOLINTNEXTLINE(readability-identifier-naming)
  double A2_star{0};
  double p{0};  ///< p-value of H0 "the sample is normal" (Table 4.9), in [0, 1]
  int n{0};     ///< sample size
};

/// The Anderson–Darling test, case 3 (normal, both parameters estimated):
/// A² = −n − (1/n) Σ_{i=1..n} (2i − 1) [ln Φ(z_(i)) + ln(1 − Φ(z_(n+1−i)))],
/// z = (x − x̄)/s, then A²* and the p-value of D'Agostino & Stephens (1986) Table 4.9.
/// @param x sample (any order)
/// @throws Error "x" when n < kMinAndersonDarling, a value is not finite, or the data are
///   constant (s = 0). Real-time: no (sorts a copy)
[[nodiscard]] inline AndersonDarling anderson_darling(const Eigen::VectorXd& x) {
  const auto n = static_cast<int>(x.size());
  if (n < kMinAndersonDarling)
    throw Error("x", std::to_string(n) + " values; the Anderson-Darling test needs at least " +
                         std::to_string(kMinAndersonDarling));
  if (!x.allFinite()) throw Error("x", "a value is NaN or infinite");
  std::vector<double> v(x.data(), x.data() + x.size());
  std::sort(v.begin(), v.end());
  const double mean = x.mean();
  double ss = 0;
  for (const double a : v) ss += (a - mean) * (a - mean);
  const double s = std::sqrt(ss / double(n - 1));
  if (!(s > 1e-12 * std::max(1.0, std::abs(mean)))) {
    std::ostringstream os;
    os.precision(17);
    os << "constant data (every value " << v.front() << ")";
    throw Error("x", os.str());
  }
  double sum = 0;
  for (int i = 0; i < n; ++i) {
    const double lo = (v[static_cast<std::size_t>(i)] - mean) / s;
    const double hi = (v[static_cast<std::size_t>(n - 1 - i)] - mean) / s;
    // ln Φ(lo) + ln(1 − Φ(hi)), the upper tail by the complement for accuracy.
    sum +=
        double(2 * i + 1) * (std::log(detail::normal_cdf(lo)) + std::log(detail::normal_upper(hi)));
  }
  AndersonDarling r;
  r.n = n;
  r.A2 = -double(n) - sum / double(n);
  const auto dn = double(n);
  r.A2_star = r.A2 * (1.0 + 0.75 / dn + 2.25 / (dn * dn));
  r.p = anderson_darling_p(r.A2_star);
  return r;
}

}  // namespace ergohand::stats
