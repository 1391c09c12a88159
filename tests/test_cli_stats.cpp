// SPDX-License-Identifier: BSD-3-Clause
// `ergohand stats` against docs/cli.md: a CSV of trials (8 subjects, several trials per cell)
// round trip compared with the library's analyse() on the same trials, the exact field lists
// for two and three conditions, the aggregate option, and every bad input of issue 15 (exit 2,
// one line naming the field and the cell).
#include <ergohand/stats/stats.hpp>
#include "helpers/cli_runner.hpp"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <sstream>
#include <string>
#include <vector>

using namespace ergohand;
using ergohand::test::require_rejected;
using ergohand::test::Run;
using ergohand::test::run_cli;
using ergohand::test::TempFile;
using json = nlohmann::ordered_json;

namespace {

/// One trial of the synthetic study.
struct Row {
  std::string subject, condition;
  double y_task, T_f, psi_mean;
};

/// 8 subjects × the given conditions × 3 y_task; T_f falls by condition, psi_mean is skewed in
/// the last condition (exp of the subject index), so that the rule picks Friedman there.
std::vector<Row> rows(const std::vector<std::string>& conditions) {
  const double base[8] = {2.31, 2.05, 2.62, 2.44, 1.98, 2.20, 2.51, 2.36};
  std::vector<Row> out;
  for (int s = 0; s < 8; ++s)
    for (std::size_t c = 0; c < conditions.size(); ++c)
      for (int y = 0; y < 3; ++y) {
        const double ytask = -0.2 + 0.2 * y;
        const double tf = base[s] - 0.3 * double(c) + 0.05 * y + 0.01 * double(s % 3) * double(c);
        const double psi = c + 1 == conditions.size() ? 0.1 + 0.001 * std::exp(double(s)) + 0.01 * y
                                                      : 0.3 + 0.02 * s + 0.01 * y;
        out.push_back({"s" + std::to_string(s + 1), conditions[c], ytask, tf, psi});
      }
  return out;
}

std::string csv_of(const std::vector<Row>& r) {
  std::ostringstream os;
  os.precision(17);
  os << "subject,condition,y_task,T_f,psi_mean\n";
  for (const Row& x : r)
    os << x.subject << ',' << x.condition << ',' << x.y_task << ',' << x.T_f << ',' << x.psi_mean
       << '\n';
  return os.str();
}

/// The library's trials of the same rows.
stats::Trials trials_of(const std::vector<Row>& r) {
  stats::Trials t;
  t.metrics = {"T_f", "psi_mean"};
  for (const Row& x : r) t.add(x.subject, x.condition, {x.T_f, x.psi_mean});
  return t;
}

std::string request(const TempFile& csv, const std::string& extra = "") {
  return R"({"csv": ")" + csv.path() +
         R"(", "subject": "subject", "factor": "condition", "metrics": ["T_f", "psi_mean"])" +
         extra + "}";
}

json run_ok(const std::string& input) { return json::parse(test::run_ok({"stats"}, input)); }

std::vector<std::string> keys(const json& j) {
  std::vector<std::string> k;
  for (auto it = j.begin(); it != j.end(); ++it) k.push_back(it.key());
  return k;
}

void check_same(const json& j, const stats::MetricAnalysis& m) {
  CHECK(j.at("conditions").get<std::vector<std::string>>() == m.conditions);
  CHECK(j.at("n_subjects").get<int>() == m.n_subjects);
  REQUIRE(j.at("normality").size() == m.normality.size());
  for (std::size_t c = 0; c < m.normality.size(); ++c) {
    const json& n = j.at("normality")[c];
    CHECK(keys(n) == std::vector<std::string>{"condition", "A2", "A2_star", "p"});
    CHECK(n.at("condition") == m.normality[c].condition);
    CHECK(n.at("A2").get<double>() == Approx(m.normality[c].test.A2).epsilon(1e-12));
    CHECK(n.at("A2_star").get<double>() == Approx(m.normality[c].test.A2_star).epsilon(1e-12));
    CHECK(n.at("p").get<double>() == Approx(m.normality[c].test.p).epsilon(1e-12));
  }
  CHECK(j.at("test") == stats::to_string(m.test));
  CHECK(j.at("why") == m.why);
  const json& r = j.at("rm_anova");
  CHECK(r.at("F").get<double>() == Approx(m.rm_anova.F).epsilon(1e-12));
  CHECK(r.at("p").get<double>() == Approx(m.rm_anova.p).epsilon(1e-12));
  CHECK(r.at("partial_eta2").get<double>() == Approx(m.rm_anova.partial_eta2).epsilon(1e-12));
  CHECK(r.at("p_gg").get<double>() == Approx(m.rm_anova.p_gg).epsilon(1e-12));
  const json& f = j.at("friedman");
  CHECK(keys(f) == std::vector<std::string>{"chi2", "df", "p", "kendall_w"});
  CHECK(f.at("chi2").get<double>() == Approx(m.friedman.chi2).epsilon(1e-12));
  CHECK(f.at("p").get<double>() == Approx(m.friedman.p).epsilon(1e-12));
}

}  // namespace

TEST_CASE("two conditions: the library's answer, the documented fields", "[cli][stats]") {
  const std::vector<Row> r = rows({"HP", "RP"});
  const TempFile csv(csv_of(r));
  const json j = run_ok(request(csv, R"(, "aggregate": "mean")"));
  const stats::Analysis lib = stats::analyse(trials_of(r));
  REQUIRE(keys(j) == std::vector<std::string>{"metrics"});
  REQUIRE(keys(j.at("metrics")) == std::vector<std::string>{"T_f", "psi_mean"});
  for (std::size_t m = 0; m < 2; ++m) {
    const json& block = j.at("metrics").at(lib.metrics[m].metric);
    INFO(lib.metrics[m].metric);
    CHECK(keys(block) == std::vector<std::string>{"conditions", "n_subjects", "normality", "test",
                                                  "why", "rm_anova", "friedman", "paired_t",
                                                  "wilcoxon"});
    CHECK(keys(block.at("rm_anova")) ==
          std::vector<std::string>{"F", "df1", "df2", "p", "partial_eta2", "gg_epsilon", "p_gg"});
    CHECK(keys(block.at("paired_t")) == std::vector<std::string>{"t", "df", "p", "cohen_dz"});
    CHECK(keys(block.at("wilcoxon")) == std::vector<std::string>{"W", "p", "exact"});
    check_same(block, lib.metrics[m]);
    CHECK(block.at("paired_t").at("t").get<double>() ==
          Approx(lib.metrics[m].paired_t->t).epsilon(1e-12));
    CHECK(block.at("wilcoxon").at("W").get<double>() == lib.metrics[m].wilcoxon->W);
    CHECK(block.at("wilcoxon").at("exact") == true);
  }
  CHECK(j.at("metrics").at("T_f").at("test") == "rm_anova");
  CHECK(j.at("metrics").at("psi_mean").at("test") == "friedman");
  CHECK(j.at("metrics").at("psi_mean").at("why") == "Anderson-Darling p < 0.05 in condition 'RP'");
  // Every subject is faster in RP: W⁺ = 0 and the exact p is 2/2⁸.
  CHECK(j.at("metrics").at("T_f").at("wilcoxon").at("W") == 0);
  CHECK(j.at("metrics").at("T_f").at("wilcoxon").at("p").get<double>() ==
        Approx(2.0 / 256).epsilon(1e-12));

  // The defaults (subject, factor, aggregate) give the same answer.
  const json d = run_ok(R"({"csv": ")" + csv.path() + R"(", "metrics": ["T_f", "psi_mean"]})");
  CHECK(d == j);
}

TEST_CASE("three conditions: Mauchly is reported, the paired tests are not", "[cli][stats]") {
  const std::vector<Row> r = rows({"HP", "RP", "RP_slow"});
  const TempFile csv(csv_of(r));
  const json j = run_ok(request(csv));
  const stats::Analysis lib = stats::analyse(trials_of(r));
  const json& block = j.at("metrics").at("T_f");
  CHECK(keys(block) == std::vector<std::string>{"conditions", "n_subjects", "normality", "test",
                                                "why", "rm_anova", "friedman"});
  CHECK(keys(block.at("rm_anova")) == std::vector<std::string>{"F", "df1", "df2", "p",
                                                               "partial_eta2", "mauchly_W",
                                                               "mauchly_p", "gg_epsilon", "p_gg"});
  check_same(block, lib.metrics[0]);
  CHECK(block.at("rm_anova").at("mauchly_W").get<double>() ==
        Approx(lib.metrics[0].rm_anova.mauchly_W).epsilon(1e-12));
  CHECK(block.at("conditions") == json({"HP", "RP", "RP_slow"}));
}

TEST_CASE("aggregate: median of a cell's trials", "[cli][stats]") {
  std::vector<Row> r = rows({"HP", "RP"});
  r[0].T_f += 5.0;  // one outlier trial of s1 in HP: moves the mean, not the median
  const TempFile csv(csv_of(r));
  stats::AnalysisOptions o;
  o.aggregate = stats::Aggregate::Median;
  const stats::Analysis median = stats::analyse(trials_of(r), o);
  const json j = run_ok(request(csv, R"(, "aggregate": "median")"));
  check_same(j.at("metrics").at("T_f"), median.metrics[0]);
  const json mean = run_ok(request(csv));
  CHECK(mean.at("metrics").at("T_f").at("rm_anova").at("F") !=
        j.at("metrics").at("T_f").at("rm_anova").at("F"));
}

TEST_CASE("bad input: exit 2 with the field and the cell named", "[cli][stats]") {
  auto rejected = [](const std::string& input, const std::string& field,
                     const std::string& reason) {
    const Run r = run_cli({"stats"}, input);
    require_rejected(r, field);
    CHECK(r.err == "error: " + field + ": " + reason + "\n");
  };
  const std::vector<Row> good = rows({"HP", "RP"});

  // Unbalanced: s4 has no RP trial.
  std::vector<Row> unbalanced;
  for (const Row& x : good)
    if (!(x.subject == "s4" && x.condition == "RP")) unbalanced.push_back(x);
  const TempFile u(csv_of(unbalanced));
  rejected(request(u), "csv",
           "unbalanced design: subject 's4' has no trial in condition 'RP'; the within-subject "
           "tests need every subject in every condition");

  // NaN: the line, the column, the cell.
  std::string text = csv_of(good);
  const std::size_t line3 = text.find('\n', text.find('\n', text.find('\n') + 1) + 1) + 1;
  const std::string nan_text = text.substr(0, line3) + "s2,RP,0,nan,0.3\n" + text.substr(line3);
  const TempFile n(nan_text);
  rejected(request(n), "csv", "line 4: T_f is NaN (subject 's2', condition 'RP')");

  // Fewer subjects than Anderson-Darling's minimum.
  std::vector<Row> seven;
  for (const Row& x : good)
    if (x.subject != "s8") seven.push_back(x);
  const TempFile f(csv_of(seven));
  rejected(request(f), "metrics[0]",
           "T_f, condition 'HP': Anderson-Darling: 7 values; the Anderson-Darling test needs at "
           "least 8");

  // Constant data in one condition.
  std::vector<Row> flat = good;
  for (Row& x : flat)
    if (x.condition == "RP") x.psi_mean = 0.25;
  const TempFile c(csv_of(flat));
  rejected(request(c), "metrics[1]",
           "psi_mean, condition 'RP': Anderson-Darling: constant data (every value 0.25)");

  // CSV and request errors.
  const TempFile bad("subject,condition,T_f,psi_mean\ns1,HP,abc,0.2\n");
  rejected(request(bad), "csv", "line 2: T_f: 'abc' is not a number");
  const TempFile ragged("subject,condition,T_f,psi_mean\ns1,HP,0.1\n");
  rejected(request(ragged), "csv", "line 2: has 3 columns, the header has 4");
  const TempFile nocol("subject,condition,T_f\ns1,HP,0.1\n");
  rejected(request(nocol), "metrics[1]", "column 'psi_mean' is not in the CSV header (line 1)");
  const TempFile empty("");
  rejected(request(empty), "csv", "empty: expected a header naming the columns");
  rejected(R"({"csv": "/nonexistent/trials.csv", "metrics": ["T_f"]})", "csv",
           "cannot open '/nonexistent/trials.csv'");
  rejected(R"({"metrics": ["T_f"]})", "csv", "is required");
  rejected(R"({"csv": "x.csv", "metrics": []})", "metrics",
           "expected a non-empty array of column names");
  rejected(R"({"csv": "x.csv", "metrics": ["T_f", "T_f"]})", "metrics[1]", "'T_f' is listed twice");
  rejected(R"({"csv": "x.csv", "metrics": ["T_f"], "aggregate": "max"})", "aggregate",
           "unknown aggregate 'max' (expected mean or median)");
  rejected(R"({"csv": "x.csv", "metrics": ["subject"]})", "metrics[0]",
           "'subject' is the subject or the factor column");
  rejected(R"({"csv": ")" + u.path() + R"(", "factor": "arm", "metrics": ["T_f"]})", "factor",
           "column 'arm' is not in the CSV header (line 1)");
}
