// SPDX-License-Identifier: BSD-3-Clause
// A downstream program of ergohand::stats (Boost.Math): a paired t-test whose statistic is
// known in closed form. d = b − a = (0.5, 0.3, 0.6, 0.4, 0.7): d̄ = 0.5, s_d = √0.025, so
// t = d̄/(s_d/√5) = √50 with 4 degrees of freedom, and the two-sided p is about 0.002.
#include <ergohand/stats/stats.hpp>

#include <cmath>
#include <cstdio>

int main() {
  Eigen::VectorXd a(5), b(5);
  a << 1, 2, 3, 4, 5;
  b = a + Eigen::VectorXd((Eigen::VectorXd(5) << 0.5, 0.3, 0.6, 0.4, 0.7).finished());
  const ergohand::stats::PairedT r = ergohand::stats::paired_t(a, b);
  const bool ok =
      std::abs(r.t - std::sqrt(50.0)) < 1e-9 && r.df == 4.0 && r.p > 0.001 && r.p < 0.003;
  std::printf("ergohand stats: t = %.6f, df = %.0f, p = %.6f, %s\n", r.t, r.df, r.p,
              ok ? "ok" : "FAILED");
  return ok ? 0 : 1;
}
