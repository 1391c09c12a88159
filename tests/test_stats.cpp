// SPDX-License-Identifier: BSD-3-Clause
// ergohand::stats (docs/stats.md) against published reference values: NIST StRD one-way ANOVA
// certified sums of squares (SiRstv, AtmWtAg, SmLs07), Field's repeated-measures example with
// Mauchly's test and the Greenhouse–Geisser correction, Hollander & Wolfe's Friedman and
// Wilcoxon examples, Student's sleep data for the paired t-test, the A-D p-value against
// D'Agostino & Stephens' percentage points; closed-form distribution tails where they exist;
// and every bad input named in issue 15 (field and reason).
#include <ergohand/stats/stats.hpp>
#include "helpers/errors.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

// This unit links ergohand::stats_compiled: the distributions and eigenvalues are compiled
// once, in src/stats.cpp, and it sees their declarations only, without Boost.Math's headers.
#if !defined(ERGOHAND_SEPARATE_COMPILATION) || defined(BOOST_STATS_NORMAL_HPP)
#error "test_stats must see the declarations of the separately compiled distributions only"
#endif

using namespace ergohand::stats;
using ergohand::test::error_of;

namespace {

constexpr double kPi = 3.14159265358979323846;

/// NIST's one-way layout (I treatments × J replicates) as a repeated-measures design with
/// the replicate as the subject: y(j, i) = group i's j-th value.
Eigen::MatrixXd as_design(const std::vector<std::vector<double>>& groups) {
  Eigen::MatrixXd y(static_cast<Eigen::Index>(groups[0].size()),
                    static_cast<Eigen::Index>(groups.size()));
  for (std::size_t i = 0; i < groups.size(); ++i)
    for (std::size_t j = 0; j < groups[i].size(); ++j)
      y(static_cast<Eigen::Index>(j), static_cast<Eigen::Index>(i)) = groups[i][j];
  return y;
}

/// The eight subjects × four conditions of Field (2009), Discovering Statistics Using SPSS,
/// 3rd ed., ch. 13 (the "Bushtucker" data: retching times [s] for four foods).
Eigen::MatrixXd field_bushtucker() {
  Eigen::MatrixXd y(8, 4);
  y << 8, 7, 1, 6, 9, 5, 2, 5, 6, 2, 3, 8, 5, 3, 1, 9, 8, 4, 5, 8, 7, 5, 6, 7, 10, 2, 7, 2, 12, 6,
      8, 1;
  return y;
}

/// Hollander & Wolfe (1973), Nonparametric Statistical Methods, p. 140: rounding first base,
/// 22 players × 3 methods [s].
Eigen::MatrixXd rounding_times() {
  Eigen::MatrixXd y(22, 3);
  y << 5.40, 5.50, 5.55, 5.85, 5.70, 5.75, 5.20, 5.60, 5.50, 5.55, 5.50, 5.40, 5.90, 5.85, 5.70,
      5.45, 5.55, 5.60, 5.40, 5.40, 5.35, 5.45, 5.50, 5.35, 5.25, 5.15, 5.00, 5.85, 5.80, 5.70,
      5.25, 5.20, 5.10, 5.65, 5.55, 5.45, 5.60, 5.35, 5.45, 5.05, 5.00, 4.95, 5.50, 5.50, 5.40,
      5.45, 5.55, 5.50, 5.55, 5.55, 5.35, 5.45, 5.50, 5.55, 5.50, 5.45, 5.25, 5.65, 5.60, 5.40,
      5.70, 5.65, 5.55, 6.30, 6.30, 6.25;
  return y;
}

Eigen::VectorXd vec(const std::vector<double>& v) {
  return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

/// P(χ²(5) ≥ x) in closed form (odd degrees of freedom; Abramowitz & Stegun 26.4.5).
double chi2_5_upper(double x) {
  const double s = std::sqrt(x);
  return std::erfc(s / std::sqrt(2.0)) +
         std::sqrt(2.0 * x / kPi) * std::exp(-x / 2.0) * (1.0 + x / 3.0);
}

/// A² by its definition, in long double with std::erfc (an oracle independent of Boost).
double a2_oracle(std::vector<double> x) {
  std::sort(x.begin(), x.end());
  const auto n = static_cast<long double>(x.size());
  long double mean = 0, ss = 0;
  for (const double v : x) mean += v;
  mean /= n;
  for (const double v : x) ss += (v - mean) * (v - mean);
  const long double s = std::sqrt(ss / (n - 1));
  auto phi = [](long double z) { return 0.5L * std::erfc(-z / std::sqrt(2.0L)); };
  long double sum = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const long double lo = (x[i] - mean) / s, hi = (x[x.size() - 1 - i] - mean) / s;
    sum += (2.0L * static_cast<long double>(i) + 1.0L) * (std::log(phi(lo)) + std::log(phi(-hi)));
  }
  return static_cast<double>(-n - sum / n);
}

/// Eight subjects, two conditions, normal-looking data with a clear effect.
Trials two_condition_trials(int trials_per_cell) {
  Trials t;
  t.metrics = {"T_f", "psi_mean"};
  const std::vector<double> hp{2.31, 2.05, 2.62, 2.44, 1.98, 2.20, 2.51, 2.36};
  const std::vector<double> rp{1.62, 1.51, 1.97, 1.70, 1.35, 1.66, 1.83, 1.58};
  for (int s = 0; s < 8; ++s)
    for (int k = 0; k < trials_per_cell; ++k) {
      const double jitter = 0.01 * double(k - trials_per_cell / 2);
      const std::string subject = "s" + std::to_string(s + 1);
      t.add(subject, "HP", {hp[static_cast<std::size_t>(s)] + jitter, 0.3 + 0.02 * s + jitter});
      t.add(subject, "RP", {rp[static_cast<std::size_t>(s)] - jitter, 0.1 + 0.001 * std::exp(s)});
    }
  return t;
}

}  // namespace

TEST_CASE("rm_anova: sums of squares match NIST StRD's certified one-way values", "[stats]") {
  // https://www.itl.nist.gov/div898/strd/anova/ : SS_between = SS_condition and
  // SS_within = SS_subjects + SS_error for the replicate-as-subject layout (docs/stats.md §3).
  struct Case {
    const char* name;
    std::vector<std::vector<double>> groups;
    double ss_between, ss_within, tolerance;
  };
  std::vector<double> ag1{107.8681568, 107.8681465, 107.8681572, 107.8681785, 107.8681446,
                          107.8681903, 107.8681526, 107.8681494, 107.8681616, 107.8681587,
                          107.8681519, 107.8681486, 107.8681419, 107.8681569, 107.8681508,
                          107.8681672, 107.8681385, 107.8681518, 107.8681662, 107.8681424,
                          107.8681360, 107.8681333, 107.8681610, 107.8681477};
  std::vector<double> ag2{107.8681079, 107.8681344, 107.8681513, 107.8681197, 107.8681604,
                          107.8681385, 107.8681642, 107.8681365, 107.8681151, 107.8681082,
                          107.8681517, 107.8681448, 107.8681198, 107.8681482, 107.8681334,
                          107.8681609, 107.8681101, 107.8681512, 107.8681469, 107.8681360,
                          107.8681254, 107.8681261, 107.8681450, 107.8681368};
  // SmLs07: 9 groups of 21 values 1e12 + {first, then 10 × (low, high)}.
  std::vector<std::vector<double>> smls07;
  const double pattern[9][3] = {{.4, .3, .5}, {.3, .2, .4}, {.5, .4, .6},
                                {.3, .2, .4}, {.5, .4, .6}, {.3, .2, .4},
                                {.5, .4, .6}, {.3, .2, .4}, {.5, .4, .6}};
  for (const auto& p : pattern) {
    std::vector<double> g{1e12 + p[0]};
    for (int r = 0; r < 10; ++r) {
      g.push_back(1e12 + p[1]);
      g.push_back(1e12 + p[2]);
    }
    smls07.push_back(g);
  }
  const std::vector<Case> cases{
      {"SiRstv",
       {{196.3052, 196.1240, 196.1890, 196.2569, 196.3403},
        {196.3042, 196.3825, 196.1669, 196.3257, 196.0422},
        {196.1303, 196.2005, 196.2889, 196.0343, 196.1811},
        {196.2795, 196.1748, 196.1494, 196.1485, 195.9885},
        {196.2119, 196.1051, 196.1850, 196.0052, 196.2090}},
       5.11462616000000e-02,
       2.16636560000000e-01,
       1e-9},
      {"AtmWtAg", {ag1, ag2}, 3.63834187500000e-09, 1.04951729166667e-08, 1e-7},
      // The data themselves are not representable to better than 1.2e-4 near 1e12 in double:
      // the certified digits cannot be reached by any double computation (docs/stats.md §3).
      {"SmLs07", smls07, 1.68000000000000, 1.80000000000000, 2e-3},
  };
  for (const Case& c : cases) {
    INFO(c.name);
    const RmAnova r = rm_anova(as_design(c.groups));
    CHECK(r.ss_condition == Approx(c.ss_between).epsilon(c.tolerance));
    CHECK(r.ss_subjects + r.ss_error == Approx(c.ss_within).epsilon(c.tolerance));
    CHECK(r.df1 == double(c.groups.size() - 1));
  }
}

TEST_CASE("rm_anova: Field's worked example, with Mauchly and Greenhouse-Geisser", "[stats]") {
  // Field (2009) ch. 13, SPSS output: SS_M = 83.125, SS_R = 153.375, F(3, 21) = 3.794,
  // p = .026; Mauchly's W = .136, approx. χ²(5) = 11.406; ε_GG = .533, p_GG = .063.
  const RmAnova r = rm_anova(field_bushtucker());
  CHECK(r.ss_condition == Approx(83.125).epsilon(1e-12));
  CHECK(r.ss_error == Approx(153.375).epsilon(1e-12));
  CHECK(r.df1 == 3);
  CHECK(r.df2 == 21);
  CHECK(r.F == Approx((83.125 / 3) / (153.375 / 21)).epsilon(1e-12));
  CHECK(r.F == Approx(3.794).margin(5e-4));
  CHECK(r.p == Approx(0.026).margin(5e-4));
  CHECK(r.partial_eta2 == Approx(83.125 / (83.125 + 153.375)).epsilon(1e-12));
  REQUIRE(r.sphericity_tested);
  CHECK(r.mauchly_W == Approx(0.136).margin(5e-4));
  CHECK(r.mauchly_df == 5);
  CHECK(r.mauchly_chi2 == Approx(11.406).margin(5e-4));
  CHECK(r.mauchly_p == Approx(chi2_5_upper(r.mauchly_chi2)).epsilon(1e-9));
  CHECK(r.gg_epsilon == Approx(0.533).margin(5e-4));
  CHECK(r.p_gg == Approx(0.063).margin(5e-4));
}

TEST_CASE("rm_anova: Mauchly's W and epsilon for a known contrast covariance", "[stats]") {
  // y = C z with orthonormal contrasts C (not the Helmert set used inside) and z with sample
  // covariance diag(4a²/3, 4b²/3): W = 4 λ1 λ2 / (λ1 + λ2)², ε = (λ1 + λ2)² / (2 (λ1² + λ2²)),
  // χ² = −(n − 1 − 12/12) ln W with 2 df, so p = W (docs/stats.md §3).
  const double a = 1.0, b = 2.5;
  Eigen::MatrixXd z(4, 2);
  z << a, b, -a, b, a, -b, -a, -b;
  Eigen::MatrixXd c(3, 2);
  c.col(0) << 1 / std::sqrt(2.0), -1 / std::sqrt(2.0), 0;
  c.col(1) << 1 / std::sqrt(6.0), 1 / std::sqrt(6.0), -2 / std::sqrt(6.0);
  const Eigen::MatrixXd y = (z * c.transpose()).array() + 10.0;
  const RmAnova r = rm_anova(y);
  const double l1 = 4 * a * a / 3, l2 = 4 * b * b / 3;
  const double w = 4 * l1 * l2 / ((l1 + l2) * (l1 + l2));
  CHECK(r.mauchly_W == Approx(w).epsilon(1e-12));
  CHECK(r.gg_epsilon == Approx((l1 + l2) * (l1 + l2) / (2 * (l1 * l1 + l2 * l2))).epsilon(1e-12));
  CHECK(r.mauchly_chi2 == Approx(-2.0 * std::log(w)).epsilon(1e-12));
  CHECK(r.mauchly_p == Approx(w).epsilon(1e-10));  // exp(−χ²/2) = W for 2 df and factor 2
  // Compound symmetry: W = 1, ε = 1, p_GG = p.
  Eigen::MatrixXd cs(4, 2);
  cs << a, a, -a, a, a, -a, -a, -a;
  const RmAnova s = rm_anova((cs * c.transpose()).array() + 3.0);
  CHECK(s.mauchly_W == Approx(1.0).epsilon(1e-12));
  CHECK(s.gg_epsilon == Approx(1.0).epsilon(1e-12));
  CHECK(s.p_gg == Approx(s.p).epsilon(1e-12));
}

TEST_CASE("rm_anova: two conditions have no sphericity test and F = t²", "[stats]") {
  const Eigen::MatrixXd y = field_bushtucker().leftCols(2);
  const RmAnova r = rm_anova(y);
  CHECK_FALSE(r.sphericity_tested);
  CHECK(std::isnan(r.mauchly_W));
  CHECK(r.gg_epsilon == 1);
  const PairedT t = paired_t(y.col(0), y.col(1));
  CHECK(r.F == Approx(t.t * t.t).epsilon(1e-12));
  CHECK(r.p == Approx(t.p).epsilon(1e-10));
}

TEST_CASE("friedman: Hollander & Wolfe's rounding-first-base example", "[stats]") {
  // Hollander & Wolfe (1973) p. 140 (R's friedman.test example): χ² = 11.143, df = 2,
  // p = 0.003805. Rank sums 53, 47, 32 (with mid-ranks); tie-corrected χ² = 78/7 exactly.
  const Friedman f = friedman(rounding_times());
  CHECK(f.rank_sums == std::vector<double>{53, 47, 32});
  CHECK(f.chi2 == Approx(78.0 / 7.0).epsilon(1e-12));
  CHECK(f.chi2 == Approx(11.143).margin(5e-4));
  CHECK(f.df == 2);
  CHECK(f.p == Approx(std::exp(-f.chi2 / 2)).epsilon(1e-12));  // χ²(2) tail in closed form
  CHECK(f.p == Approx(0.003805).margin(5e-7));
  CHECK(f.kendall_w == Approx(f.chi2 / (22 * 2)).epsilon(1e-12));
}

TEST_CASE("friedman: without ties, the textbook formula", "[stats]") {
  // Ranks are the values themselves: R = (4, 8, 12) for n = 4, χ² = 12/(4·3·4)·224 − 48 = 8,
  // W = 1 (perfect agreement).
  Eigen::MatrixXd y(4, 3);
  y << 1, 2, 3, 1, 2, 3, 1, 2, 3, 1, 2, 3;
  const Friedman f = friedman(y);
  CHECK(f.chi2 == Approx(8.0).epsilon(1e-12));
  CHECK(f.kendall_w == Approx(1.0).epsilon(1e-12));
  CHECK(f.p == Approx(std::exp(-4.0)).epsilon(1e-12));
}

TEST_CASE("wilcoxon: Hollander & Wolfe's depression data, exact", "[stats]") {
  // Hollander & Wolfe (1973) p. 29 (R's wilcox.test example): V = 40, one-sided p = 0.01953
  // = 10/512, so the exact two-sided p is 20/512.
  const Eigen::VectorXd first = vec({1.83, 0.50, 1.62, 2.48, 1.68, 1.88, 1.55, 3.06, 1.30});
  const Eigen::VectorXd second = vec({0.878, 0.647, 0.598, 2.05, 1.06, 1.29, 1.06, 3.14, 1.29});
  const Wilcoxon w = wilcoxon(second, first);  // d = first − second
  CHECK(w.W == 40);
  CHECK(w.exact);
  CHECK(w.p == Approx(20.0 / 512.0).epsilon(1e-12));
  CHECK(w.rank_biserial == Approx((40.0 - 5.0) / 45.0).epsilon(1e-12));
  const Wilcoxon swapped = wilcoxon(first, second);
  CHECK(swapped.W == 5);
  CHECK(swapped.p == Approx(w.p).epsilon(1e-12));
}

TEST_CASE("wilcoxon: zeros dropped, ties exact by mid-ranks, normal beyond 50", "[stats]") {
  // Student's sleep data: d = (1.2, 2.4, 1.3, 1.3, 0, 1.0, 1.8, 0.8, 4.6, 1.4): one zero
  // (dropped), nine positive differences: W = 45, exact p = 2/512.
  const Eigen::VectorXd g1 = vec({0.7, -1.6, -0.2, -1.2, -0.1, 3.4, 3.7, 0.8, 0.0, 2.0});
  const Eigen::VectorXd g2 = vec({1.9, 0.8, 1.1, 0.1, -0.1, 4.4, 5.5, 1.6, 4.6, 3.4});
  const Wilcoxon w = wilcoxon(g1, g2);
  CHECK(w.n == 10);
  CHECK(w.n_nonzero == 9);
  CHECK(w.W == 45);
  CHECK(w.exact);
  CHECK(w.p == Approx(2.0 / 512.0).epsilon(1e-12));
  // Ties: d = (1, 1, 2, 2, −3): mid-ranks 1.5, 1.5, 3.5, 3.5, 5, W⁺ = 10; by enumeration of
  // the 32 sign patterns, P(W⁺ ≤ 10) = 26/32 and P(W⁺ ≥ 10) = 11/32: p = 22/32.
  const Wilcoxon t = wilcoxon(Eigen::VectorXd::Zero(5), vec({1, 1, 2, 2, -3}));
  CHECK(t.W == 10);
  CHECK(t.p == Approx(22.0 / 32.0).epsilon(1e-12));
  // 60 differences: the normal approximation with continuity correction.
  Eigen::VectorXd d(60);
  for (int i = 0; i < 60; ++i) d(i) = (i % 3 == 0 ? -1.0 : 1.0) * (1.0 + i);
  const Wilcoxon big = wilcoxon(Eigen::VectorXd::Zero(60), d);
  CHECK_FALSE(big.exact);
  const double mean = 60.0 * 61.0 / 4.0, sd = std::sqrt(60.0 * 61.0 * 121.0 / 24.0);
  const double z = (big.W - mean - 0.5) / sd;
  CHECK(big.z == Approx(z).epsilon(1e-12));
  CHECK(big.p == Approx(std::erfc(std::abs(z) / std::sqrt(2.0))).epsilon(1e-10));
}

TEST_CASE("paired_t: Student's sleep data and closed-form t tails", "[stats]") {
  // Student (1908), Biometrika 6:1-25 (R's sleep data): t = 4.0621, df = 9, p = 0.002833,
  // mean difference 1.58.
  const Eigen::VectorXd g1 = vec({0.7, -1.6, -0.2, -1.2, -0.1, 3.4, 3.7, 0.8, 0.0, 2.0});
  const Eigen::VectorXd g2 = vec({1.9, 0.8, 1.1, 0.1, -0.1, 4.4, 5.5, 1.6, 4.6, 3.4});
  const PairedT t = paired_t(g1, g2);
  CHECK(t.df == 9);
  CHECK(t.mean_difference == Approx(1.58).epsilon(1e-12));
  CHECK(t.t == Approx(4.0621).margin(5e-5));
  CHECK(t.p == Approx(0.002833).margin(5e-7));
  CHECK(t.cohen_dz == Approx(t.t / std::sqrt(10.0)).epsilon(1e-12));
  // Three pairs (df = 2): P(|T| ≥ t) = 1 − t / √(2 + t²).
  const PairedT s = paired_t(vec({0, 0, 0}), vec({1, 2, 4}));
  CHECK(s.p == Approx(1 - std::abs(s.t) / std::sqrt(2 + s.t * s.t)).epsilon(1e-12));
  // Two pairs (df = 1, Cauchy): P(|T| ≥ t) = 1 − 2 atan(t)/π.
  const PairedT c = paired_t(vec({0, 0}), vec({1, 3}));
  CHECK(c.p == Approx(1 - 2 * std::atan(std::abs(c.t)) / kPi).epsilon(1e-12));
}

TEST_CASE("anderson_darling: A² by definition, the modified A², the p-value's percentage points",
          "[stats]") {
  const std::vector<double> x{2.31, 2.05, 2.62, 2.44, 1.98, 2.20, 2.51, 2.36, 3.9, 2.27};
  const AndersonDarling r = anderson_darling(vec(x));
  CHECK(r.n == 10);
  CHECK(r.A2 == Approx(a2_oracle(x)).epsilon(1e-12));
  CHECK(r.A2_star == Approx(r.A2 * (1 + 0.75 / 10 + 2.25 / 100)).epsilon(1e-15));
  // D'Agostino & Stephens (1986) Table 4.7, case 3: upper-tail points of A²* at 15, 10, 5,
  // 2.5 and 1 %: 0.561, 0.631, 0.752, 0.873, 1.035. Table 4.9's formulas reproduce them to
  // the table's three digits (about 2 % of p).
  const double points[5][2] = {
      {0.561, 0.15}, {0.631, 0.10}, {0.752, 0.05}, {0.873, 0.025}, {1.035, 0.01}};
  for (const auto& pt : points) {
    INFO("A2* = " << pt[0]);
    CHECK(anderson_darling_p(pt[0]) == Approx(pt[1]).epsilon(0.02));
  }
  CHECK(r.p == anderson_darling_p(r.A2_star));
  // Order does not matter; location and scale do not either.
  std::vector<double> shuffled(x.rbegin(), x.rend());
  for (double& v : shuffled) v = 3.0 * v - 7.0;
  const AndersonDarling s = anderson_darling(vec(shuffled));
  CHECK(s.A2 == Approx(r.A2).epsilon(1e-12));
  CHECK(s.p == Approx(r.p).epsilon(1e-12));
}

TEST_CASE("bad input: too few, constant, NaN, unbalanced (every message names the cell)",
          "[stats]") {
  auto reason = [](const auto& f) {
    const auto e = error_of(f);
    REQUIRE(e.has_value());
    return e->field() + ": " + e->reason();
  };
  CHECK(reason([] { (void)anderson_darling(Eigen::VectorXd::LinSpaced(7, 0, 1)); }) ==
        "x: 7 values; the Anderson-Darling test needs at least 8");
  CHECK(reason([] { (void)anderson_darling(Eigen::VectorXd::Constant(8, 1.5)); }) ==
        "x: constant data (every value 1.5)");
  CHECK(reason([] { (void)rm_anova(Eigen::MatrixXd::Constant(8, 3, 2.0)); }) ==
        "y: constant data (every value equal)");
  CHECK(reason([] { (void)rm_anova(Eigen::MatrixXd::Zero(3, 5).array() + 1.0); }) ==
        "y: 3 subjects for 5 conditions; Mauchly's test needs at least as many subjects as "
        "conditions");
  CHECK(reason([] { (void)friedman(Eigen::MatrixXd::Ones(8, 2)); }) ==
        "y: constant data within every subject (all ranks tied); Friedman's statistic is not "
        "defined");
  CHECK(reason([] {
          (void)paired_t(vec({1, 2, 3}), vec({2, 3, 4}));
        }) == "b: constant differences b - a; the paired t-test is not defined");
  CHECK(reason([] {
          (void)wilcoxon(vec({1, 2}), vec({1, 2}));
        }) == "b: every difference b - a is zero; the Wilcoxon test is not defined");

  Trials t = two_condition_trials(1);
  t.values[1][5] = std::nan("");
  t.where[5] = "line 7";
  CHECK(reason([&] { (void)analyse(t); }) ==
        "trials: line 7: psi_mean is NaN (subject 's3', condition 'RP')");

  Trials u = two_condition_trials(2);  // drop both of s4's RP trials
  Trials v;
  v.metrics = u.metrics;
  for (std::size_t k = 0; k < u.size(); ++k)
    if (!(u.subject[k] == "s4" && u.condition[k] == "RP"))
      v.add(u.subject[k], u.condition[k], {u.values[0][k], u.values[1][k]});
  CHECK(reason([&] { (void)analyse(v); }) ==
        "trials: unbalanced design: subject 's4' has no trial in condition 'RP'; the "
        "within-subject tests need every subject in every condition");

  Trials few;
  few.metrics = {"J"};
  for (int s = 0; s < 7; ++s) {
    few.add("p" + std::to_string(s), "HP", {1.0 + s * s});
    few.add("p" + std::to_string(s), "RP", {0.5 + s});
  }
  CHECK(reason([&] { (void)analyse(few); }) ==
        "metrics.J: condition 'HP': Anderson-Darling: 7 values; the Anderson-Darling test needs "
        "at least 8");

  Trials flat = two_condition_trials(1);
  for (std::size_t k = 0; k < flat.size(); ++k)
    if (flat.condition[k] == "RP") flat.values[0][k] = 0.25;
  CHECK(reason([&] { (void)analyse(flat); }) ==
        "metrics.T_f: condition 'RP': Anderson-Darling: constant data (every value 0.25)");
}

TEST_CASE("analyse: the paper's rule, aggregation per cell, n = 8 subjects", "[stats]") {
  const Trials t = two_condition_trials(3);
  const Analysis a = analyse(t);
  REQUIRE(a.metrics.size() == 2);
  const MetricAnalysis& m = a.metrics[0];
  CHECK(m.metric == "T_f");
  CHECK(m.conditions == std::vector<std::string>{"HP", "RP"});
  CHECK(m.n_subjects == 8);
  REQUIRE(m.normality.size() == 2);
  // Three trials per cell with jitter −0.01, 0, +0.01 average to the cell's base value.
  CHECK(m.y(0, 0) == Approx(2.31).epsilon(1e-12));
  CHECK(m.y(7, 1) == Approx(1.58).epsilon(1e-12));
  for (const Normality& n : m.normality) CHECK(n.test.p >= 0.05);
  CHECK(m.test == TestChoice::RmAnova);
  CHECK(m.why == "Anderson-Darling p >= 0.05 in every condition");
  REQUIRE(m.paired_t.has_value());
  REQUIRE(m.wilcoxon.has_value());
  CHECK(m.rm_anova.F == Approx(m.paired_t->t * m.paired_t->t).epsilon(1e-10));
  CHECK(m.wilcoxon->W == 0);  // every subject faster with RP
  CHECK(m.wilcoxon->p == Approx(2.0 / 256.0).epsilon(1e-12));
  CHECK(m.friedman.chi2 == Approx(8.0).epsilon(1e-12));

  // psi_mean in RP grows as exp(s): the A-D p-value falls below 0.05 there → Friedman.
  const MetricAnalysis& p = a.metrics[1];
  CHECK(p.normality[1].test.p < 0.05);
  CHECK(p.test == TestChoice::Friedman);
  CHECK(p.why == "Anderson-Darling p < 0.05 in condition 'RP'");

  // Median aggregation and a stricter level change only what they should.
  AnalysisOptions o;
  o.aggregate = Aggregate::Median;
  o.alpha_normality = 1e-6;
  const Analysis b = analyse(t, o);
  CHECK(b.metrics[0].y(0, 0) == Approx(2.31).epsilon(1e-12));
  CHECK(b.metrics[1].test == TestChoice::RmAnova);

  // Three conditions: Mauchly is there, the paired tests are not.
  Trials three;
  three.metrics = {"J"};
  const Eigen::MatrixXd y = field_bushtucker().leftCols(3);
  for (int s = 0; s < 8; ++s)
    for (int c = 0; c < 3; ++c)
      three.add("s" + std::to_string(s), "c" + std::to_string(c), {y(s, c) + 0.01 * s * c});
  const Analysis a3 = analyse(three);
  const MetricAnalysis& m3 = a3.metrics[0];
  CHECK(m3.rm_anova.sphericity_tested);
  CHECK_FALSE(m3.paired_t.has_value());
  CHECK_FALSE(m3.wilcoxon.has_value());
}
