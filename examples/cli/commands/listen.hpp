// SPDX-License-Identifier: BSD-3-Clause
/// @file
/// `ergohand listen`: receives the Xsens MVN real-time network stream and prints q per sample
/// (docs/cli.md, "ergohand listen"; the protocol and the mapping are examples/xsens,
/// docs/xsens.md). Poses are mapped with the euler mapping and the segment vectors of the
/// stream's type-13 T-pose.
#pragma once

#include "../../xsens/mapping.hpp"
#include "../../xsens/protocol.hpp"
#include "../../xsens/reassembler.hpp"
#include "../../xsens/stream.hpp"
#include "../../xsens/udp.hpp"
#include "../failure.hpp"
#include "../help.hpp"
#include "../io.hpp"
#include "../json/value.hpp"
#include "requests.hpp"
#include "stream_options.hpp"

#include <CLI/CLI.hpp>

#include <array>
#include <chrono>
#include <cstdint>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>

namespace ergohand::cli {

/// Options of `ergohand listen`.
struct ListenOptions {
  std::uint16_t port{xsens::kDefaultPort};
  std::string bind{"0.0.0.0"};         ///< IPv4 address to bind; 0.0.0.0: every interface
  std::optional<std::uint64_t> count;  ///< stop after this many samples
  std::optional<double> timeout_s;     ///< give up after this long without a sample
  std::uint8_t character{0};
  Side side{Side::Right};
  std::string output;  ///< empty: stdout
  bool help{false};
};

/// Runs `ergohand listen`: one JSON line per complete pose sample, once a T-pose has arrived.
/// The --output file is opened with the first line. SIGINT/SIGTERM end the wait (exit 0).
/// @return the exit code (0: --count samples printed, or stopped by a signal or the timeout
///         after at least one sample)
/// @throws Failure: --output not writable (exit 2); the port cannot be bound, a write error,
///         or the timeout passes before any (or --count) samples (exit 1)
inline int run_listen(const ListenOptions& o) {
  using Clock = std::chrono::steady_clock;
  if (!o.output.empty()) detail::check_writable(o.output);
  std::unique_ptr<xsens::UdpReceiver> rx;
  try {
    rx = std::make_unique<xsens::UdpReceiver>(o.port, o.bind);
  } catch (const xsens::UdpError& e) {
    throw Failure("--port", e.what(), kExitInternal);
  }
  Output out(o.output);

  xsens::Reassembler stream(o.character);
  std::optional<xsens::PoseMapper> mapper;
  xsens::MvnPose pose;
  std::uint64_t printed = 0, before_tpose = 0, bad_tpose = 0, partial_body = 0;
  std::string tpose_error;
  Clock::time_point last_sample = Clock::now();
  bool timed_out = false;
  while (stop_signal() == 0 && !(o.count && printed >= *o.count)) {
    double wait = -1;
    if (o.timeout_s) {
      wait = *o.timeout_s - std::chrono::duration<double>(Clock::now() - last_sample).count();
      if (wait <= 0) {
        timed_out = true;
        break;
      }
    }
    xsens::ReceiveStatus status{};
    try {
      status = rx->receive(wait);
    } catch (const xsens::UdpError& e) {
      throw Failure("--port", e.what(), kExitInternal);
    }
    if (status != xsens::ReceiveStatus::Datagram) continue;
    const xsens::Message* m = stream.push(rx->data(), rx->size());
    if (m == nullptr) continue;
    if (m->header.type == xsens::MessageType::Scale) {
      try {
        // Built aside, so that a bad T-pose keeps the previous calibration.
        xsens::PoseMapper next(xsens::calibration_from_scale(*m, o.side), xsens::Mapping::Euler);
        mapper = std::move(next);
      } catch (const Error& e) {
        ++bad_tpose;
        tpose_error = e.what();
      }
      continue;
    }
    if (m->header.type != xsens::MessageType::PoseQuaternion) continue;
    if (!mapper) {
      ++before_tpose;
      continue;
    }
    // A header announcing fewer than 23 body segments passes the reassembler's count check.
    if (!xsens::pose_from_message(*m, pose)) {
      ++partial_body;
      continue;
    }
    const xsens::MappedPose mapped = mapper->map(pose);
    json line;
    line["sample"] = m->header.sample_counter;
    line["t_ms"] = m->header.time_ms;
    line["q_deg"] = json::array();
    for (int i = 0; i < kNumJoints; ++i) line["q_deg"].push_back(rad_to_deg(mapped.q(i)));
    if (!out.write_line(line)) break;  // a stop arrived first
    ++printed;
    last_sample = Clock::now();
  }

  std::ostringstream summary;
  summary << printed << " samples; " << detail::datagram_summary(stream);
  if (before_tpose != 0) summary << "; " << before_tpose << " poses before the first T-pose";
  if (partial_body != 0)
    summary << "; " << partial_body << " poses without all " << xsens::kSegmentCount
            << " body segments";
  if (bad_tpose != 0) summary << "; unusable T-pose: " << tpose_error;
  if (timed_out && (printed == 0 || o.count)) {
    std::ostringstream why;
    why << "no complete sample for " << *o.timeout_s << " s after " << summary.str();
    if (!mapper)
      why << "; no T-pose (type 13) yet: enable the pose (quaternion) and scale datagrams "
             "in MVN's network streamer";
    throw Failure("--timeout", why.str(), kExitInternal);
  }
  std::cerr << "listen: " + summary.str() + '\n' << std::flush;
  return kExitOk;
}

/// Registers `ergohand listen`.
inline void register_listen(CLI::App& app, Runner& runner) {
  CLI::App* command = app.add_subcommand("listen");
  command->set_help_flag();
  command->allow_extras();
  auto o = std::make_shared<ListenOptions>();
  // port, count, timeout, character, side, bind: typed options taken as text.
  auto text = std::make_shared<std::array<std::string, 6>>();
  command->add_option("--port", (*text)[0]);
  command->add_option("--count", (*text)[1]);
  command->add_option("--timeout", (*text)[2]);
  command->add_option("--character", (*text)[3]);
  command->add_option("--side", (*text)[4]);
  command->add_option("--bind", (*text)[5]);
  command->add_option("--output", o->output);
  command->add_flag("-h,--help", o->help);
  command->callback([command, o, text, &runner] {
    runner = [command, o, text]() -> int {
      reject_extras(*command);
      const std::array<std::string, 6>& t = *text;
      if (command->count("--port"))
        o->port = static_cast<std::uint16_t>(detail::parse_integer("--port", t[0], 1, 65535));
      if (command->count("--count"))
        o->count = static_cast<std::uint64_t>(detail::parse_integer("--count", t[1], 1, 1LL << 62));
      if (command->count("--timeout"))
        o->timeout_s = detail::parse_positive("--timeout", t[2], 1e6);
      if (command->count("--character"))
        o->character =
            static_cast<std::uint8_t>(detail::parse_integer("--character", t[3], 0, 255));
      if (command->count("--side")) o->side = detail::parse_side(t[4]);
      if (command->count("--bind")) o->bind = detail::parse_ipv4("--bind", t[5]);
      if (command->count("--output") && o->output.empty())
        throw Failure("--output", "needs a value");
      if (o->help) {
        Output(std::string()).write_text(listen_help());
        return kExitOk;
      }
      return run_listen(*o);
    };
  });
}

}  // namespace ergohand::cli
