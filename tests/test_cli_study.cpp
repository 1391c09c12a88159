// SPDX-License-Identifier: BSD-3-Clause
// `ergohand study` against docs/cli.md: the answer's fields, the trials CSV (the shape of
// `ergohand stats` and the report's study view, and equal to the library's write_trials_csv),
// determinism for a seed, `ergohand stats` on the written CSV giving the answer's statistics,
// the sensitivity run, and one rejection (exit 2, the request field named) per bad field.
#include <ergohand/study/study.hpp>
#include "helpers/cli_runner.hpp"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

using namespace ergohand;
using ergohand::test::require_rejected;
using ergohand::test::Run;
using ergohand::test::run_cli;
using ergohand::test::TempFile;
using json = nlohmann::ordered_json;

// The end-to-end runs below are Release-only (see the comments at each); the bad-field and
// --help tests run in both suites.
#ifndef ERGOHAND_SANITIZED
namespace {

json run_ok(const std::string& request) { return json::parse(test::run_ok({"study"}, request)); }

constexpr int kRepetitions = 5;

std::string small(const std::string& extra = "") {
  return R"({"repetitions": )" + std::to_string(kRepetitions) + extra + "}";
}

}  // namespace
#endif

// Not in the sanitizer suite (Clang, Debug): there the program (-O1) and this test (-O0) solve
// to optima that differ at 1e-9 in a few RP trials, and two participants are too few for the
// statistics blocks; the Release suite checks the agreement.
#ifndef ERGOHAND_SANITIZED
TEST_CASE("study: the answer, the CSV and the library agree", "[cli][study]") {
  const TempFile csv;
  const json j = run_ok(small(R"(, "seed": 7, "csv": ")" + csv.path() + "\""));
  std::vector<std::string> keys;
  for (const auto& item : j.items()) keys.push_back(item.key());
  CHECK(keys == std::vector<std::string>{"trials", "scored", "grasp", "onset_flags", "unscored",
                                         "means", "csv", "statistics", "conclusions"});
  CHECK(j.at("trials") == 2 * 3 * 2 * kRepetitions);
  CHECK(j.at("scored").get<int>() + static_cast<int>(j.at("unscored").size()) == j.at("trials"));
  // The CSV is the library's, byte for byte.
  StudyConfig c;
  c.repetitions = kRepetitions;
  c.seed = 7;
  std::ostringstream expected;
  write_trials_csv(expected, run_study(c));
  CHECK(csv.read() == expected.str());
  CHECK(csv.read().rfind(
            "subject,condition,y_task,T_f,psi_mean,psi_interaction,J,wrist_displacement_deg\n",
            0) == 0);
  // Statistics: one block per metric, the stats command's shape.
  for (const char* m : {"T_f", "psi_mean", "psi_interaction", "J", "wrist_displacement_deg"}) {
    INFO(m);
    const json& b = j.at("statistics").at("metrics").at(m);
    CHECK(b.at("n_subjects") == 2 * kRepetitions);
    CHECK(b.at("conditions") == json::array({"HP", "RP"}));
    CHECK(b.contains("paired_t"));
    const std::string verdict = j.at("conclusions").at(m).at("verdict");
    CHECK(
        (verdict == "lower_with_rp" || verdict == "higher_with_rp" || verdict == "no_difference"));
  }
  // Deterministic for a seed, different for another.
  CHECK(run_cli({"study"}, small(R"(, "seed": 7)")).out ==
        run_cli({"study"}, small(R"(, "seed": 7)")).out);
  CHECK(run_cli({"study"}, small(R"(, "seed": 8)")).out !=
        run_cli({"study"}, small(R"(, "seed": 7)")).out);
}
#endif

#ifndef ERGOHAND_SANITIZED
TEST_CASE("study: ergohand stats on the written CSV gives the answer's statistics",
          "[cli][study]") {
  const TempFile csv;
  const json j = run_ok(small(R"(, "csv": ")" + csv.path() + "\""));
  // The CSV's subject column is the virtual participant: stats aggregates its y_task.
  const json request = {{"csv", csv.path()},
                        {"subject", "subject"},
                        {"factor", "condition"},
                        {"metrics", {"T_f", "psi_mean", "J"}}};
  const Run s = run_cli({"stats"}, request.dump());
  INFO(s.err);
  REQUIRE(s.exit_code == 0);
  const json st = json::parse(s.out);
  for (const char* m : {"T_f", "psi_mean", "J"}) {
    INFO(m);
    CHECK(st.at("metrics").at(m).at("test") == j.at("statistics").at("metrics").at(m).at("test"));
    CHECK(st.at("metrics").at(m).at("rm_anova").at("p").get<double>() ==
          Approx(j.at("statistics").at("metrics").at(m).at("rm_anova").at("p").get<double>())
              .epsilon(1e-6));
  }
}

TEST_CASE("study: the sensitivity run", "[cli][study]") {
  const json j = run_ok(R"({"repetitions": 3, "sensitivity": true})");
  const json& s = j.at("sensitivity");
  CHECK(s.at("runs").size() == 17);
  for (const char* m : {"T_f", "psi_mean", "psi_interaction", "J", "wrist_displacement_deg"}) {
    const json& b = s.at("summary").at(m);
    CHECK(b.at("verdict") == j.at("conclusions").at(m).at("verdict"));
    CHECK(b.at("survives").get<bool>() == b.at("changed_by").empty());
  }
}
#endif

// Not in the sanitizer suite either: its Clang Debug build reproduces the shipped CSV (made by
// the Release build) only to about 1e-5 in some trials (docs/study.md: to be investigated).
#ifndef ERGOHAND_SANITIZED
TEST_CASE("study: the shipped synthetic data is the default study's CSV", "[cli][study]") {
  // docs/data/study_trials.csv (docs/study.md §4); regenerate it with
  // echo '{"csv": "docs/data/study_trials.csv"}' | ergohand study
  std::ifstream in(std::string(ERGOHAND_SOURCE_DIR) + "/docs/data/study_trials.csv");
  REQUIRE(in);
  std::ostringstream shipped;
  shipped << in.rdbuf();
  const StudyConfig c;
  std::ostringstream now;
  write_trials_csv(now, run_study(c));
  // Numbers compared to 1e-6 relative: the CSV has 10 digits, compilers may round differently.
  std::istringstream a(shipped.str()), b(now.str());
  std::string la, lb;
  std::getline(a, la);
  std::getline(b, lb);
  CHECK(la == lb);
  int lines = 0;
  while (std::getline(b, lb)) {
    REQUIRE(std::getline(a, la));
    ++lines;
    INFO("line " << lines + 1 << ": " << la << " vs " << lb);
    std::istringstream ca(la), cb(lb);
    std::string xa, xb;
    for (int col = 0; std::getline(ca, xa, ',') && std::getline(cb, xb, ','); ++col) {
      if (col < 2) {
        CHECK(xa == xb);
      } else {
        CHECK(std::stod(xa) == Approx(std::stod(xb)).epsilon(1e-6).margin(1e-9));
      }
    }
  }
  CHECK(lines == 3 * 2 * c.repetitions * static_cast<int>(c.statures.size()));
}
#endif

TEST_CASE("study: every bad request field is named", "[cli][study][errors]") {
  const std::vector<std::pair<std::string, std::string>> cases{
      {"[]", "input"},
      {R"({"csv": ""})", "csv"},
      {R"({"csv": 3})", "csv"},
      {R"({"csv": "/nonexistent-dir/t.csv", "repetitions": 1, "statures_m": [1.7],
           "y_tasks_m": [0.0]})",
       "csv"},
      {R"({"seed": -1})", "seed"},
      {R"({"seed": 1.5})", "seed"},
      {R"({"repetitions": 0})", "repetitions"},
      {R"({"repetitions": "5"})", "repetitions"},
      {R"({"statures_m": []})", "statures_m"},
      {R"({"statures_m": [1.8, 3.0]})", "statures_m[1]"},
      {R"({"statures_m": 1.8})", "statures_m"},
      {R"({"y_tasks_m": [0.0, "a"]})", "y_tasks_m[1]"},
      {R"({"y_tasks_m": [0.0, 0.1, 5]})", "y_tasks_m[2]"},
      {R"({"side": "up"})", "side"},
      {R"({"impairment": "none"})", "impairment"},
      {R"({"filter": "butterworth:40"})", "filter"},
      {R"({"filter": "fancy"})", "filter"},
      {R"({"rest_posture_deg": [0, 0, 0]})", "rest_posture_deg"},
      {R"({"rest_sigma_deg": -1})", "rest_sigma_deg"},
      {R"({"prosthesis_sigma_deg": 90})", "prosthesis_sigma_deg"},
      {R"({"robot_position_sigma_m": 1})", "robot_position_sigma_m"},
      {R"({"passer": 3})", "passer"},
      {R"({"passer": {"interpersonal_distance_m": 0.1}})", "passer.interpersonal_distance_m"},
      {R"({"passer": {"distance_fraction": 1}})", "passer.distance_fraction"},
      {R"({"passer": {"height_ratio": 0.1}})", "passer.height_ratio"},
      {R"({"passer": {"tilt_deg": 100}})", "passer.tilt_deg"},
      {R"({"passer": {"position_sigma_m": "x"}})", "passer.position_sigma_m"},
      {R"({"passer": {"axis_sigma_deg": 60}})", "passer.axis_sigma_deg"},
      {R"({"grasp": {"axis_tolerance_deg": 100}})", "grasp.axis_tolerance_deg"},
      {R"({"grasp": {"zeta_deg": -1}})", "grasp.zeta_deg"},
      {R"({"grasp": {"blocked_weight": 0}})", "grasp.blocked_weight"},
      {R"({"timing": {"fitts_a_s": -1}})", "timing.fitts_a_s"},
      {R"({"timing": {"fitts_b_s": 0}})", "timing.fitts_b_s"},
      {R"({"timing": {"object_width_m": 0}})", "timing.object_width_m"},
      {R"({"timing": {"stabilisation_base_s": -1}})", "timing.stabilisation_base_s"},
      {R"({"timing": {"stabilisation_per_psi_s": -1}})", "timing.stabilisation_per_psi_s"},
      {R"({"timing": {"stabilisation_per_violation_s_per_deg": -1}})",
       "timing.stabilisation_per_violation_s_per_deg"},
      {R"({"timing": {"time_log_sigma": 2}})", "timing.time_log_sigma"},
      {R"({"noise": {"angle_sigma_deg": -1}})", "noise.angle_sigma_deg"},
      {R"({"noise": {"velocity_sigma_deg_s": 500}})", "noise.velocity_sigma_deg_s"},
      {R"({"noise": {"drift_sigma_deg_sqrt_s": 50}})", "noise.drift_sigma_deg_sqrt_s"},
      {R"({"rate_hz": 5})", "rate_hz"},
      {R"({"sensitivity": 1})", "sensitivity"},
  };
  for (const auto& [request, field] : cases) {
    INFO(request);
    require_rejected(run_cli({"study"}, request), field);
  }
}

TEST_CASE("study: --help describes every request field", "[cli][study]") {
  const Run r = run_cli({"study", "--help"});
  CHECK(r.exit_code == 0);
  for (const char* f : {"csv",
                        "seed",
                        "repetitions",
                        "statures_m",
                        "y_tasks_m",
                        "side",
                        "impairment",
                        "filter",
                        "rest_posture_deg",
                        "rest_sigma_deg",
                        "prosthesis_sigma_deg",
                        "robot_position_sigma_m",
                        "rate_hz",
                        "passer",
                        "interpersonal_distance_m",
                        "height_ratio",
                        "tilt_deg",
                        "grasp",
                        "axis_tolerance_deg",
                        "timing",
                        "fitts_b_s",
                        "noise",
                        "sensitivity",
                        "statistics",
                        "conclusions"})
    CHECK(r.out.find(f) != std::string::npos);
  CHECK(run_cli({"--help"}).out.find("  study ") != std::string::npos);
}
