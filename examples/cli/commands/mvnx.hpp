// SPDX-License-Identifier: BSD-3-Clause
/// @file
/// `ergohand mvnx FILE`: the person's segment vectors and carrying angle from an Xsens MVNX
/// recording, then q and the residuals of every normal frame (docs/cli.md, "ergohand mvnx").
/// The reader and the mappings are examples/xsens (docs/xsens.md).
#pragma once

#include "../../xsens/mapping.hpp"
#include "../../xsens/mvnx.hpp"
#include "../failure.hpp"
#include "../help.hpp"
#include "../io.hpp"
#include "../json/write.hpp"
#include "requests.hpp"

#include <sys/stat.h>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

namespace ergohand::cli {

/// Options of `ergohand mvnx`.
struct MvnxCommand {
  std::string file;
  std::string output;  ///< empty: stdout
  Side side{Side::Right};
  xsens::Mapping mapping{xsens::Mapping::Euler};
  bool csv{false};
  bool help{false};
};

namespace detail {

/// A finite number as JSON writes it (shortest round trip).
/// @throws Failure naming `field` (exit 2: the recording cannot be mapped there)
inline std::string csv_number(double x, const std::string& field) {
  if (!std::isfinite(x)) throw Failure(field, "the frame cannot be mapped (a non-finite value)");
  return json(x).dump();
}

/// `--side`: right or left.
[[nodiscard]] inline Side parse_side_option(const std::string& text) {
  if (text == "right") return Side::Right;
  if (text == "left") return Side::Left;
  throw Failure("--side", "must be 'right' or 'left', got " + quote(text));
}

}  // namespace detail

/// Runs `ergohand mvnx`. The whole file is read, calibrated and mapped before anything is
/// written, so bad input leaves stdout empty.
/// @return the exit code (0)
/// @throws Failure / Error for a file that cannot be read or parsed, an implausible
///         calibration or a frame that cannot be mapped (exit 2); Failure when the output
///         cannot be written (exit 1)
inline int run_mvnx(const MvnxCommand& c) {
  struct stat st {};
  if (::stat(c.file.c_str(), &st) == 0 && S_ISDIR(st.st_mode))
    throw Failure("file", quote(c.file) + " is a directory, not an MVNX file");
  const xsens::MvnxFile file = xsens::read_mvnx(c.file);
  const xsens::MvnCalibration calibration = xsens::calibrate(file, c.side);
  xsens::PoseMapper mapper(calibration, c.mapping);
  const std::vector<std::size_t> normal = file.frames_of_type("normal");

  const Anthropometryd& a = calibration.anthropometry;
  const json head = {{"segments",
                      {{"shoulder_from_l5", to_json(a.shoulder_from_l5)},
                       {"elbow_from_shoulder", to_json(a.elbow_from_shoulder)},
                       {"wrist_from_elbow", to_json(a.wrist_from_elbow)},
                       {"hand_length", a.hand_length},
                       {"carrying_angle_deg", rad_to_deg(a.carrying_angle)}}},
                     {"frame_rate_hz", file.frame_rate_hz},
                     {"frames", normal.size()},
                     {"mvnx_version", file.version},
                     {"side", to_string(c.side)},
                     {"mapping", xsens::to_string(c.mapping)}};
  require_finite(head);
  std::string out = head.dump() + "\n";
  if (c.csv) {
    out += "t_s";
    for (int i = 1; i <= kNumJoints; ++i) out += ",q" + std::to_string(i) + "_deg";
    out += ",residual_m,trunk_residual_m\n";
  }
  for (const std::size_t i : normal) {
    const xsens::MvnxFrame& f = file.frames[i];
    const xsens::MappedPose m = mapper.map(f.pose);
    const JointVectord q_deg = rad_to_deg(m.q);
    const std::string field = "mvnx.subject.frames.frame[" + std::to_string(i) + "]";
    if (c.csv) {
      out += detail::csv_number(f.time_s, field);
      for (int k = 0; k < kNumJoints; ++k) out += ',' + detail::csv_number(q_deg(k), field);
      out += ',' + detail::csv_number(m.arm_residual, field) + ',' +
             detail::csv_number(m.trunk_residual, field) + '\n';
    } else {
      const json line = {{"t_s", f.time_s},
                         {"q_deg", to_json(q_deg)},
                         {"residual_m", m.arm_residual},
                         {"trunk_residual_m", m.trunk_residual}};
      if (!detail::first_non_finite(line, "").empty())
        throw Failure(field, "the frame cannot be mapped (a non-finite value)");
      out += line.dump() + '\n';
    }
  }
  if (!Output(c.output).write_text(out)) throw stopped("the output was dropped");
  return kExitOk;
}

/// Registers `ergohand mvnx FILE`.
inline void register_mvnx(CLI::App& app, Runner& runner) {
  CLI::App* command = app.add_subcommand("mvnx");
  command->set_help_flag();
  command->allow_extras();
  auto c = std::make_shared<MvnxCommand>();
  auto text = std::make_shared<std::array<std::string, 3>>();  // side, mapping, format
  command->add_option("file", c->file);
  command->add_option("--side", (*text)[0]);
  command->add_option("--mapping", (*text)[1]);
  command->add_option("--format", (*text)[2]);
  command->add_option("--output", c->output);
  command->add_flag("-h,--help", c->help);
  command->callback([command, c, text, &runner] {
    runner = [command, c, text]() -> int {
      reject_extras(*command);
      if (command->count("--side")) c->side = detail::parse_side_option((*text)[0]);
      if (command->count("--mapping")) {
        const std::optional<xsens::Mapping> m = xsens::mapping_from_string((*text)[1]);
        if (!m) throw Failure("--mapping", "must be 'euler' or 'fit', got " + quote((*text)[1]));
        c->mapping = *m;
      }
      if (command->count("--format")) {
        const std::string& f = (*text)[2];
        if (f != "jsonl" && f != "csv")
          throw Failure("--format", "must be 'jsonl' or 'csv', got " + quote(f));
        c->csv = f == "csv";
      }
      if (c->help) {
        Output(std::string()).write_text(mvnx_help());
        return kExitOk;
      }
      if (c->file.empty())
        throw Failure("file",
                      "missing: ergohand mvnx FILE.mvnx [--side S] [--mapping M] [--format F]");
      return run_mvnx(*c);
    };
  });
}

}  // namespace ergohand::cli
