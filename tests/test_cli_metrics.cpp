// SPDX-License-Identifier: BSD-3-Clause
// `ergohand metrics` against docs/cli.md: a synthetic recording round trip compared with
// the library's own compute_motion_metrics, every option, the exact field list, and the
// error contract for bad CSV and bad options (exit 2, one line naming the field or line).
#include <ergohand/motion_metrics.hpp>
#include "helpers/cli_runner.hpp"
#include "helpers/motion_samples.hpp"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <string>
#include <vector>

using namespace ergohand;
using ergohand::test::require_rejected;
using ergohand::test::Run;
using ergohand::test::run_cli;
using ergohand::test::TempFile;
using json = nlohmann::ordered_json;

namespace {

JointVectord deltas() {
  JointVectord d;
  d << 0.2, 0.3, -0.6, 0.15, -0.5, 0.3, 0.06, -0.08;
  return d;
}

/// A noisy minimum-jerk recording at 100 Hz: 0.5 s rest, 1 s movement, 0.5 s rest.
test::Recording recording() {
  test::Recording r = test::min_jerk_recording(nominal_posture(), deltas(), 1.0, 100.0, 0.5, 0.5);
  test::add_velocity_noise(r, 0.002, 23);
  return r;
}

/// The CLI's output parsed; fails the test unless it exited 0 with one JSON line.
json run_ok(const std::vector<std::string>& args, const std::string& input) {
  return json::parse(test::run_ok(args, input));
}

/// The library's answer on the same data, after the CSV's degree round trip.
MotionMetrics<double> library(const test::Recording& r, bool with_velocity,
                              const MotionMetricsOptions<double>& o) {
  return compute_motion_metrics<double>(r.t, r.q,
                                        with_velocity ? r.qdot : JointSamplesd(0, kNumJoints), o);
}

void check_same(const json& j, const MotionMetrics<double>& m) {
  CHECK(j.at("samples").get<long>() == m.samples);
  CHECK(j.at("onset_s").get<double>() == Approx(m.onset_time).epsilon(1e-12));
  CHECK(j.at("task_duration_s").get<double>() == Approx(m.task_duration).epsilon(1e-9));
  CHECK(j.at("psi_mean").get<double>() == Approx(m.psi_mean).epsilon(1e-9));
  CHECK(j.at("psi_max").get<double>() == Approx(m.psi_max).epsilon(1e-9));
  CHECK(j.at("jerk_integral").get<double>() == Approx(m.jerk.total).epsilon(1e-7));
  CHECK(j.at("sparc").get<double>() == Approx(m.sparc).epsilon(1e-9));
  CHECK(j.at("ldlj").get<double>() == Approx(m.ldlj).epsilon(1e-9));
  CHECK(j.at("wrist_displacement_max_deg").get<double>() ==
        Approx(rad_to_deg(m.blocked_excursion_max)).epsilon(1e-9));
  CHECK(j.at("filter").get<std::string>() == m.filter);
}

}  // namespace

TEST_CASE("metrics: round trip of a synthetic recording matches the library", "[cli][metrics]") {
  const test::Recording r = recording();
  for (bool with_velocity : {true, false}) {
    INFO("velocity columns " << with_velocity);
    const json j = run_ok({"metrics"}, test::to_csv(r, with_velocity));
    // Exactly the contract's fields, in its order.
    std::vector<std::string> keys;
    for (const auto& item : j.items()) keys.push_back(item.key());
    CHECK(keys == std::vector<std::string>{"samples", "onset_s", "task_duration_s", "psi_mean",
                                           "psi_max", "jerk_integral", "sparc", "ldlj",
                                           "wrist_displacement_max_deg", "filter"});
    check_same(j, library(r, with_velocity, {}));
    CHECK(j.at("filter") == "none");
    CHECK(j.at("samples") == 201);
    CHECK(std::abs(j.at("onset_s").get<double>() - 0.5) <= 0.02 + 1e-9);
    CHECK(j.at("wrist_displacement_max_deg").get<double>() == Approx(5.73).margin(0.05));
  }
}

TEST_CASE("metrics: every option changes what it should", "[cli][metrics]") {
  const test::Recording r = recording();
  const std::string csv = test::to_csv(r, true);

  SECTION("--end-time") {
    MotionMetricsOptions<double> o;
    o.end_time = 1.5;
    const json j = run_ok({"metrics", "--end-time", "1.5"}, csv);
    check_same(j, library(r, true, o));
    CHECK(j.at("task_duration_s").get<double>() == Approx(1.0).margin(0.021));
    check_same(run_ok({"metrics", "--end-time=1.5"}, csv), library(r, true, o));
  }
  SECTION("--impairment presets and weights") {
    MotionMetricsOptions<double> o;
    o.impairment = impairment_none();
    const json none = run_ok({"metrics", "--impairment", "none"}, csv);
    check_same(none, library(r, true, o));
    CHECK(none.at("wrist_displacement_max_deg") == 0.0);
    o.impairment = impairment_elbow_blocked();
    check_same(run_ok({"metrics", "--impairment", "elbow_blocked"}, csv), library(r, true, o));
    o.impairment.w << 0, 0.5, 0, 0, 0, 0, 1, 0.25;
    check_same(run_ok({"metrics", "--impairment", "0,0.5,0,0,0,0,1,0.25"}, csv),
               library(r, true, o));
    o.impairment = impairment_wrist_blocked();
    check_same(run_ok({"metrics", "--impairment", "wrist_blocked"}, csv), library(r, true, o));
  }
  SECTION("--q-nominal-deg") {
    MotionMetricsOptions<double> o;
    o.q_nominal << 0, 10, 20, 0, 45, 0, 0, 0;
    o.q_nominal = deg_to_rad(o.q_nominal);
    const json j = run_ok({"metrics", "--q-nominal-deg", "0,10,20,0,45,0,0,0"}, csv);
    check_same(j, library(r, true, o));
    CHECK(j.at("psi_mean").get<double>() != Approx(run_ok({"metrics"}, csv).at("psi_mean")));
  }
  SECTION("--filter") {
    MotionMetricsOptions<double> o;
    o.filter = {FilterKind::Butterworth, 6.0, 2, 0, 0};
    json j = run_ok({"metrics", "--filter", "butterworth:6"}, csv);
    check_same(j, library(r, true, o));
    CHECK(j.at("filter") == "butterworth:6");
    o.filter = {FilterKind::Butterworth, 7.5, 4, 0, 0};
    j = run_ok({"metrics", "--filter", "butterworth:7.5:4"}, csv);
    check_same(j, library(r, true, o));
    CHECK(j.at("filter") == "butterworth:7.5:4");
    o.filter = {FilterKind::SavitzkyGolay, 0, 2, 21, 4};
    j = run_ok({"metrics", "--filter=savgol:21:4"}, csv);
    check_same(j, library(r, true, o));
    CHECK(j.at("filter") == "savgol:21:4");
    o.filter = {};
    check_same(run_ok({"metrics", "--filter", "none"}, csv), library(r, true, o));
    // Filtering the noisy velocities lowers the jerk integral.
    CHECK(j.at("jerk_integral").get<double>() <
          run_ok({"metrics"}, csv).at("jerk_integral").get<double>());
  }
  SECTION("--input and --output files") {
    const TempFile in(csv), out;
    const Run run = run_cli({"metrics", "--input", in.path(), "--output", out.path()});
    CHECK(run.exit_code == 0);
    CHECK(run.out.empty());
    check_same(json::parse(out.read()), library(r, true, {}));
  }
  SECTION("--help describes every field") {
    const Run h = run_cli({"metrics", "--help"});
    CHECK(h.exit_code == 0);
    for (const char* word :
         {"samples", "onset_s", "task_duration_s", "psi_mean", "psi_max", "jerk_integral", "sparc",
          "ldlj", "wrist_displacement_max_deg", "filter", "--impairment", "--q-nominal-deg",
          "--end-time", "--filter", "butterworth:HZ", "savgol:WINDOW:ORDER", "dq1_deg_s"})
      CHECK_THAT(h.out, Catch::Contains(word));
    CHECK_THAT(run_cli({"--help"}).out, Catch::Contains("metrics"));
  }
}

TEST_CASE("metrics: bad CSV exits 2 naming the line or field", "[cli][metrics][errors]") {
  const test::Recording r = recording();
  const std::string csv = test::to_csv(r, false);
  const std::vector<std::string> lines = test::lines_of(csv);
  auto with_line = [&](std::size_t index, const std::string& text) {
    std::string s;
    for (std::size_t i = 0; i < lines.size(); ++i) s += (i == index ? text : lines[i]) + "\n";
    return s;
  };
  // Lines are 1-based: the header is line 1, sample k is line k + 2.
  require_rejected(run_cli({"metrics"}, ""), "input");
  require_rejected(run_cli({"metrics"}, "\n  \n"), "input");
  require_rejected(run_cli({"metrics"}, with_line(0, "t,q1,q2")), "header");
  require_rejected(run_cli({"metrics"}, with_line(0,
                                                  "time,q1_deg,q2_deg,q3_deg,q4_deg,q5_deg,"
                                                  "q6_deg,q7_deg,q8_deg")),
                   "header");
  Run bad = run_cli({"metrics"}, with_line(4, "0.03,1,2,3"));  // mismatched columns
  require_rejected(bad, "line 5");
  CHECK_THAT(bad.err, Catch::Contains("has 4 columns, the header has 9"));
  bad = run_cli({"metrics"}, with_line(6, "0.05,1,2,abc,4,5,6,7,8"));
  require_rejected(bad, "line 7");
  CHECK_THAT(bad.err, Catch::Contains("q3_deg: 'abc' is not a finite number"));
  bad = run_cli({"metrics"}, with_line(6, "0.05,1,2,nan,4,5,6,7,8"));  // NaN
  require_rejected(bad, "line 7");
  bad = run_cli({"metrics"}, with_line(6, "0.05,1,2,3,4,5,6,7,"));  // empty cell
  require_rejected(bad, "line 7");
  CHECK_THAT(bad.err, Catch::Contains("q8_deg"));
  bad = run_cli({"metrics"}, with_line(9, "0.01,1,2,3,4,5,6,7,8"));  // time goes back
  require_rejected(bad, "line 10");
  CHECK_THAT(bad.err, Catch::Contains("does not come after the previous sample"));
  bad = run_cli({"metrics"}, with_line(9, "0.083,1,2,3,4,5,6,7,8"));  // 0.3 periods off
  require_rejected(bad, "line 10");
  CHECK_THAT(bad.err, Catch::Contains("non-uniform sampling"));
  // Too few samples: the header and three rows.
  bad = run_cli({"metrics"}, lines[0] + "\n" + lines[1] + "\n" + lines[2] + "\n" + lines[3] + "\n");
  require_rejected(bad, "t");
  CHECK_THAT(bad.err, Catch::Contains("3 samples, at least 5 needed"));
  // No movement at all.
  std::string still = lines[0] + "\n";
  for (int k = 0; k < 50; ++k) still += std::to_string(0.01 * k) + ",0,0,0,0,90,0,0,0\n";
  require_rejected(run_cli({"metrics"}, still), "q");
}

TEST_CASE("metrics: bad options exit 2 naming the option", "[cli][metrics][errors]") {
  const std::string csv = test::to_csv(recording(), true);
  require_rejected(run_cli({"metrics", "--filter", "median:5"}, csv), "--filter");
  require_rejected(run_cli({"metrics", "--filter", "butterworth:abc"}, csv), "--filter");
  require_rejected(run_cli({"metrics", "--filter", "butterworth:80"}, csv), "--filter");  // Nyquist
  require_rejected(run_cli({"metrics", "--filter", "savgol:20:3"}, csv), "--filter");
  require_rejected(run_cli({"metrics", "--filter", "savgol:21:2"}, csv), "--filter");
  require_rejected(run_cli({"metrics", "--filter"}, csv), "--filter");
  require_rejected(run_cli({"metrics", "--impairment", "wrist"}, csv), "--impairment");
  require_rejected(run_cli({"metrics", "--impairment", "0,0,0,0,0,0,1,2"}, csv), "--impairment");
  require_rejected(run_cli({"metrics", "--q-nominal-deg", "0,0,0,0,90,0,0"}, csv),
                   "--q-nominal-deg");
  require_rejected(run_cli({"metrics", "--q-nominal-deg", "0,0,0,0,x,0,0,0"}, csv),
                   "--q-nominal-deg");
  require_rejected(run_cli({"metrics", "--end-time", "soon"}, csv), "--end-time");
  const Run late = run_cli({"metrics", "--end-time", "9"}, csv);
  require_rejected(late, "--end-time");
  CHECK_THAT(late.err, Catch::Contains("outside the recording"));
  // An end event before the movement (on noise-free data; with noise, the noise before the
  // end event would be analysed as the movement).
  const test::Recording clean =
      test::min_jerk_recording(nominal_posture(), deltas(), 1.0, 100.0, 0.5, 0.5);
  const Run early = run_cli({"metrics", "--end-time", "0.2"}, test::to_csv(clean, true));
  require_rejected(early, "--end-time");
  CHECK_THAT(early.err, Catch::Contains("no movement before the end event"));
  require_rejected(run_cli({"metrics", "--bogus"}, csv), "--bogus");
  require_rejected(run_cli({"metrics", "--batch"}, csv), "--batch");
  require_rejected(run_cli({"metrics", "extra"}, csv), "command");
  require_rejected(run_cli({"metrics", "--input", "/nonexistent/ergohand/rec.csv"}), "--input");
}
