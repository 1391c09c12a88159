// SPDX-License-Identifier: BSD-3-Clause
/// @file
/// `ergohand metrics`: reads a recorded motion as CSV and reports every metric of
/// motion_metrics.hpp as one JSON object (docs/cli.md, "ergohand metrics"; docs/metrics.md).
///
/// CSV: header `t,q1_deg,...,q8_deg`, optionally followed by `dq1_deg_s,...,dq8_deg_s`, then
/// one sample per line. Every error names its line (`line 7`) or option (`--filter`).
#pragma once

#include <ergohand/impairment.hpp>
#include <ergohand/motion_metrics.hpp>
#include <ergohand/types.hpp>
#include "../failure.hpp"
#include "../help.hpp"
#include "../io.hpp"
#include "../json/write.hpp"
#include "requests.hpp"

#include <array>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace ergohand::cli {

/// Command line of `ergohand metrics`.
struct MetricsCommand {
  std::string input;   ///< empty: stdin
  std::string output;  ///< empty: stdout
  bool help{false};
  MotionMetricsOptions<double> options{};
};

namespace metrics_detail {

/// Splits on `sep`, trimming blanks around every piece.
[[nodiscard]] inline std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t end = s.find(sep, start);
    std::string piece = s.substr(start, end == std::string::npos ? std::string::npos : end - start);
    const std::size_t a = piece.find_first_not_of(" \t\r");
    const std::size_t b = piece.find_last_not_of(" \t\r");
    out.push_back(a == std::string::npos ? std::string() : piece.substr(a, b - a + 1));
    if (end == std::string::npos) return out;
    start = end + 1;
  }
}

/// A finite decimal number, the whole text. @return nullopt otherwise
[[nodiscard]] inline std::optional<double> to_number(const std::string& text) {
  if (text.empty()) return std::nullopt;
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size() || errno == ERANGE || !std::isfinite(v))
    return std::nullopt;
  return v;
}

/// A whole number in [lo, hi]. @throws Error naming `field`
[[nodiscard]] inline int to_integer(const std::string& text, const std::string& field, int lo,
                                    int hi) {
  const std::optional<double> v = to_number(text);
  if (!v || *v != std::floor(*v) || *v < lo || *v > hi)
    throw Failure(field, quote(text) + " is not a whole number in [" + std::to_string(lo) + ", " +
                             std::to_string(hi) + "]");
  return static_cast<int>(*v);
}

/// `none`, `butterworth:HZ[:ORDER]` or `savgol:WINDOW:ORDER`.
[[nodiscard]] inline FilterSpec<double> parse_filter(const std::string& text) {
  const std::vector<std::string> p = split(text, ':');
  FilterSpec<double> f;
  if (p.size() == 1 && p[0] == "none") return f;
  if (p[0] == "butterworth" && (p.size() == 2 || p.size() == 3)) {
    f.kind = FilterKind::Butterworth;
    const std::optional<double> hz = to_number(p[1]);
    if (!hz || *hz <= 0)
      throw Failure("--filter",
                    "butterworth cut-off " + quote(p[1]) + " is not a positive number [Hz]");
    f.cutoff_hz = *hz;
    if (p.size() == 3) f.butterworth_order = to_integer(p[2], "--filter", 1, kMaxButterworthOrder);
    return f;
  }
  if (p[0] == "savgol" && p.size() == 3) {
    f.kind = FilterKind::SavitzkyGolay;
    f.window = to_integer(p[1], "--filter", 3, 100001);
    f.order = to_integer(p[2], "--filter", 0, 100000);
    return f;
  }
  throw Failure("--filter", quote(text) + ": expected none, butterworth:HZ or savgol:WINDOW:ORDER");
}

/// A preset name or 8 comma-separated weights in [0, 1].
[[nodiscard]] inline Impairmentd parse_impairment(const std::string& text) {
  if (text == "none") return impairment_none();
  if (text == "wrist_blocked") return impairment_wrist_blocked();
  if (text == "elbow_blocked") return impairment_elbow_blocked();
  const std::vector<std::string> p = split(text, ',');
  if (p.size() != static_cast<std::size_t>(kNumJoints))
    throw Failure("--impairment", quote(text) +
                                      ": expected none, wrist_blocked, elbow_blocked or 8 "
                                      "comma-separated weights in [0, 1]");
  JointVectord w;
  for (int i = 0; i < kNumJoints; ++i) {
    const std::optional<double> v = to_number(p[static_cast<std::size_t>(i)]);
    if (!v || *v < 0 || *v > 1)
      throw Failure("--impairment", "weight " + std::to_string(i + 1) + " (" + joint_name(i) +
                                        ") " + quote(p[static_cast<std::size_t>(i)]) +
                                        " is not a number in [0, 1]");
    w(i) = *v;
  }
  return make_impairment(w);
}

/// 8 comma-separated angles [deg] → radians.
[[nodiscard]] inline JointVectord parse_joints_deg(const std::string& text,
                                                   const std::string& field) {
  const std::vector<std::string> p = split(text, ',');
  if (p.size() != static_cast<std::size_t>(kNumJoints))
    throw Failure(field,
                  "expected 8 comma-separated angles [deg], got " + std::to_string(p.size()));
  JointVectord q;
  for (int i = 0; i < kNumJoints; ++i) {
    const std::optional<double> v = to_number(p[static_cast<std::size_t>(i)]);
    if (!v)
      throw Failure(field, "angle " + std::to_string(i + 1) + " (" + joint_name(i) + ") " +
                               quote(p[static_cast<std::size_t>(i)]) + " is not a finite number");
    q(i) = deg_to_rad(*v);
  }
  return q;
}

/// Column names of the CSV contract.
[[nodiscard]] inline std::vector<std::string> expected_columns(bool with_velocity) {
  std::vector<std::string> c{"t"};
  for (int i = 1; i <= kNumJoints; ++i) c.push_back("q" + std::to_string(i) + "_deg");
  if (with_velocity)
    for (int i = 1; i <= kNumJoints; ++i) c.push_back("dq" + std::to_string(i) + "_deg_s");
  return c;
}

}  // namespace metrics_detail

/// A recording read from CSV, in SI units, with the input line of every sample.
struct CsvRecording {
  SampleVector<double> t;
  JointSamplesd q, qdot;  ///< qdot has 0 rows when the CSV has no velocity columns
  std::vector<std::size_t> lines;
};

/// Parses the CSV contract. Blank lines are skipped; times must increase and be uniformly
/// spaced (validate_uniform). @throws Error naming `header`, `line N` or `input`
[[nodiscard]] inline CsvRecording read_metrics_csv(std::istream& in,
                                                   double uniform_tolerance = 0.25) {
  using metrics_detail::split;
  CsvRecording r;
  std::vector<double> values;
  std::size_t columns = 0, line_no = 0, samples = 0;
  bool velocity = false;
  for (std::string line; std::getline(in, line);) {
    ++line_no;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const std::vector<std::string> cells = split(line, ',');
    if (columns == 0) {
      velocity = cells.size() == 1 + 2 * static_cast<std::size_t>(kNumJoints);
      const std::vector<std::string> want = metrics_detail::expected_columns(velocity);
      if (cells != want) {
        std::string expected;
        for (const std::string& w : metrics_detail::expected_columns(false)) expected += w + ",";
        expected.pop_back();
        throw Failure("header", "line " + std::to_string(line_no) + ": expected '" + expected +
                                    "', optionally followed by 'dq1_deg_s,...,dq8_deg_s'");
      }
      columns = cells.size();
      continue;
    }
    const std::string where = "line " + std::to_string(line_no);
    if (cells.size() != columns)
      throw Failure(where, "has " + std::to_string(cells.size()) + " columns, the header has " +
                               std::to_string(columns));
    const std::vector<std::string> names = metrics_detail::expected_columns(velocity);
    for (std::size_t c = 0; c < columns; ++c) {
      const std::optional<double> v = metrics_detail::to_number(cells[c]);
      if (!v) throw Failure(where, names[c] + ": " + quote(cells[c]) + " is not a finite number");
      if (c == 0 && samples > 0 && !(*v > values[(samples - 1) * columns])) {
        std::ostringstream os;
        os << "t: " << *v << " s does not come after the previous sample ("
           << values[(samples - 1) * columns] << " s); times must strictly increase";
        throw Failure(where, os.str());
      }
      values.push_back(*v);
    }
    r.lines.push_back(line_no);
    ++samples;
  }
  if (columns == 0) throw Failure("input", "empty: expected the CSV header 't,q1_deg,...,q8_deg'");
  const Eigen::Index n = static_cast<Eigen::Index>(samples);
  r.t.resize(n);
  r.q.resize(n, kNumJoints);
  r.qdot.resize(velocity ? n : 0, kNumJoints);
  for (Eigen::Index k = 0; k < n; ++k) {
    const double* row = values.data() + static_cast<std::size_t>(k) * columns;
    r.t(k) = row[0];
    for (int i = 0; i < kNumJoints; ++i) {
      r.q(k, i) = deg_to_rad(row[1 + i]);
      if (velocity) r.qdot(k, i) = deg_to_rad(row[1 + kNumJoints + i]);
    }
  }
  if (n >= 2) {  // the library checks this too, but only the CLI knows the lines
    const double dt = uniform_period<double>(r.t);
    for (Eigen::Index k = 0; k < n; ++k) {
      const double off = std::abs(r.t(k) - (r.t(0) + double(k) * dt)) / dt;
      if (off > uniform_tolerance) {
        std::ostringstream os;
        os << "t: non-uniform sampling, " << r.t(k) << " s is " << off
           << " sample periods off the uniform grid of period " << dt
           << " s; resample the recording or fill the gaps";
        throw Failure("line " + std::to_string(r.lines[static_cast<std::size_t>(k)]), os.str());
      }
    }
  }
  return r;
}

/// The response object: exactly the fields of docs/cli.md ("ergohand metrics"), in that order.
[[nodiscard]] inline json metrics_to_json(const MotionMetrics<double>& m) {
  auto number = [](double v) { return std::isfinite(v) ? json(v) : json(nullptr); };
  json j;
  j["samples"] = m.samples;
  j["onset_s"] = m.onset_time;
  j["task_duration_s"] = m.task_duration;
  j["psi_mean"] = m.psi_mean;
  j["psi_max"] = m.psi_max;
  j["jerk_integral"] = m.jerk.total;
  j["sparc"] = number(m.sparc);
  j["ldlj"] = number(m.ldlj);
  j["wrist_displacement_max_deg"] = rad_to_deg(m.blocked_excursion_max);
  j["filter"] = m.filter;
  return j;
}

/// Largest recording read [bytes].
inline constexpr std::size_t kMaxRecordingBytes = std::size_t{256} << 20;

/// Runs the command. @return the exit code (0)
/// @throws Failure for invalid input (exit 2), or when the output cannot be written (exit 1)
inline int run_metrics(const MetricsCommand& c) {
  Input in(c.input);
  std::istringstream text(in.read_all(kMaxRecordingBytes));
  const CsvRecording r = read_metrics_csv(text, c.options.uniform_tolerance);
  MotionMetrics<double> m;
  try {
    m = compute_motion_metrics<double>(r.t, r.q, r.qdot, c.options);
  } catch (const Error& e) {
    // Library fields that are command-line options here.
    if (e.field() == "end_time") throw Failure("--end-time", e.reason());
    if (e.field() == "filter") throw Failure("--filter", e.reason());
    throw as_failure(e);
  }
  if (!Output(c.output).write_line(metrics_to_json(m))) throw stopped("the answer was dropped");
  return kExitOk;
}

/// Registers `ergohand metrics`.
inline void register_metrics(CLI::App& app, Runner& runner) {
  CLI::App* command = app.add_subcommand("metrics");
  command->set_help_flag();
  command->allow_extras();
  auto c = std::make_shared<MetricsCommand>();
  auto text = std::make_shared<std::array<std::string, 4>>();  // the typed options, as given
  auto batch = std::make_shared<bool>(false);
  command->add_option("--input", c->input);
  command->add_option("--output", c->output);
  command->add_option("--impairment", (*text)[0]);
  command->add_option("--q-nominal-deg", (*text)[1]);
  command->add_option("--end-time", (*text)[2]);
  command->add_option("--filter", (*text)[3]);
  command->add_flag("--batch", *batch);
  command->add_flag("-h,--help", c->help);
  command->callback([command, c, text, batch, &runner] {
    runner = [command, c, text, batch]() -> int {
      reject_extras(*command);
      if (*batch) throw Failure("--batch", "not supported by metrics (one recording per run)");
      if (c->help) {
        Output(std::string()).write_text(metrics_help());
        return kExitOk;
      }
      // In the order of the command line's documentation; each names its option.
      if (command->count("--impairment"))
        c->options.impairment = metrics_detail::parse_impairment((*text)[0]);
      if (command->count("--q-nominal-deg"))
        c->options.q_nominal = metrics_detail::parse_joints_deg((*text)[1], "--q-nominal-deg");
      if (command->count("--end-time")) {
        const std::optional<double> v = metrics_detail::to_number((*text)[2]);
        if (!v) throw Failure("--end-time", quote((*text)[2]) + " is not a finite number [s]");
        c->options.end_time = *v;
      }
      if (command->count("--filter")) c->options.filter = metrics_detail::parse_filter((*text)[3]);
      return run_metrics(*c);
    };
  });
}

}  // namespace ergohand::cli
