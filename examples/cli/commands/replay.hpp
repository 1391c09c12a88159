// SPDX-License-Identifier: BSD-3-Clause
/// @file
/// `ergohand replay`: sends an MVNX recording as an Xsens MVN real-time network stream
/// (docs/cli.md, "ergohand replay"; docs/xsens.md, "What replay sends").
#pragma once

#include "../../xsens/mvnx.hpp"
#include "../../xsens/protocol.hpp"
#include "../../xsens/protocol_writer.hpp"
#include "../../xsens/stream.hpp"
#include "../../xsens/udp.hpp"
#include "../failure.hpp"
#include "../help.hpp"
#include "../io.hpp"
#include "../json/value.hpp"
#include "requests.hpp"
#include "stream_options.hpp"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <memory>
#include <string>
#include <thread>
#include <vector>

namespace ergohand::cli {

/// Slowest and fastest `--speed`.
inline constexpr double kMinReplaySpeed = 1e-3, kMaxReplaySpeed = 1e3;
/// Latest frame time replay can send [s]: the type-02 header's time code is a uint32 of ms.
inline constexpr double kMaxReplayTime = 4294967.295;
/// Longest single sleep [s] between two checks of the stop flag while replay waits.
inline constexpr double kReplayWaitSlice = 0.05;

/// Options of `ergohand replay`.
struct ReplayOptions {
  std::string file;
  std::string host{"127.0.0.1"};
  std::uint16_t port{xsens::kDefaultPort};
  double speed{1.0};  ///< playback rate in [kMinReplaySpeed, kMaxReplaySpeed]; 2 = twice as fast
  std::uint8_t character{0};
  bool help{false};
};

namespace detail {

/// The normal frames' times, checked: finite, in [0, kMaxReplayTime], never decreasing.
/// @throws Failure naming the frame's `time` (exit 2)
inline void check_replay_times(const xsens::MvnxFile& f, const std::vector<std::size_t>& normal) {
  double previous = 0;
  for (const std::size_t i : normal) {
    const double t = f.frames[i].time_s;
    const std::string field = "mvnx.subject.frames.frame[" + std::to_string(i) + "]@time";
    if (!std::isfinite(t) || t < 0 || t > kMaxReplayTime)
      throw Failure(field, "must be in [0, 4294967295] ms to be sent (the stream's time code)");
    if (t < previous) throw Failure(field, "is earlier than the frame before it");
    previous = t;
  }
}

/// Sleeps until `due_s` seconds after `start`, in slices of at most kReplayWaitSlice.
/// @return false when a stop was requested
inline bool wait_until(std::chrono::steady_clock::time_point start, double due_s) {
  using Clock = std::chrono::steady_clock;
  for (;;) {
    if (stop_signal() != 0) return false;
    const double left = due_s - std::chrono::duration<double>(Clock::now() - start).count();
    if (!(left > 0)) return true;
    std::this_thread::sleep_for(std::chrono::duration<double>(std::min(left, kReplayWaitSlice)));
  }
}

}  // namespace detail

/// Runs `ergohand replay`: sends the recording as an MVN stream (type 13 T-pose, then one type
/// 02 pose per normal frame, the T-pose again every second), paced by the frame times divided
/// by --speed. SIGINT/SIGTERM stop it between two frames; the summary line then counts the
/// frames sent so far (exit 0).
/// @return the exit code (0)
/// @throws Failure / Error for a bad file or host (exit 2); Failure when sending fails (exit 1)
inline int run_replay(const ReplayOptions& o) {
  using namespace xsens;
  using Clock = std::chrono::steady_clock;
  const MvnxFile f = read_mvnx(o.file);
  const std::vector<std::size_t> normal = f.frames_of_type("normal");
  detail::check_replay_times(f, normal);
  const std::vector<std::vector<std::uint8_t>> tpose =
      encode_message(scale_message(f, o.character));
  const std::array<Eigen::Quaterniond, kSegmentCount> turn = stream_frame_turns(f.convention());

  std::unique_ptr<UdpSender> tx;
  try {
    tx = std::make_unique<UdpSender>(o.host, o.port);
  } catch (const UdpError& e) {
    throw Failure("--host", e.what());
  }
  std::uint64_t datagrams = 0, bytes = 0;
  const auto send = [&](const std::vector<std::vector<std::uint8_t>>& ds) {
    for (const auto& d : ds) {
      try {
        tx->send(d);
      } catch (const UdpError& e) {
        throw Failure("--host", e.what(), kExitInternal);
      }
      ++datagrams;
      bytes += d.size();
    }
  };

  send(tpose);
  const Clock::time_point start = Clock::now();
  const double t0 = normal.empty() ? 0.0 : f.frames[normal.front()].time_s;
  double last_tpose = t0;
  Message pose;
  pose.header.type = MessageType::PoseQuaternion;
  pose.header.character_id = o.character;
  std::size_t sent = 0;
  for (std::size_t n = 0; n < normal.size(); ++n) {
    const MvnxFrame& frame = f.frames[normal[n]];
    if (!detail::wait_until(start, (frame.time_s - t0) / o.speed)) break;
    if (frame.time_s - last_tpose >= 1.0) {  // for listeners started late
      send(tpose);
      last_tpose = frame.time_s;
    }
    pose.header.sample_counter =
        static_cast<std::uint32_t>(frame.index >= 0 ? frame.index : static_cast<long>(n));
    pose.header.time_ms = static_cast<std::uint32_t>(std::llround(frame.time_s * 1000.0));
    set_pose_items(frame.pose, turn, pose);
    send(encode_message(pose));
    ++sent;
  }
  json summary;
  summary["frames"] = sent;
  summary["datagrams"] = datagrams;
  summary["bytes"] = bytes;
  summary["duration_s"] = std::chrono::duration<double>(Clock::now() - start).count();
  // Written also after a stop: it says how far the replay got.
  std::cout << summary.dump() << '\n' << std::flush;
  if (!std::cout) throw Failure("output", "cannot write the summary line", kExitInternal);
  return kExitOk;
}

/// Registers `ergohand replay FILE`.
inline void register_replay(CLI::App& app, Runner& runner) {
  CLI::App* command = app.add_subcommand("replay");
  command->set_help_flag();
  command->allow_extras();
  auto o = std::make_shared<ReplayOptions>();
  auto text = std::make_shared<std::array<std::string, 3>>();  // port, speed, character
  command->add_option("file", o->file);
  command->add_option("--host", o->host);
  command->add_option("--port", (*text)[0]);
  command->add_option("--speed", (*text)[1]);
  command->add_option("--character", (*text)[2]);
  command->add_flag("-h,--help", o->help);
  command->callback([command, o, text, &runner] {
    runner = [command, o, text]() -> int {
      reject_extras(*command);
      const std::array<std::string, 3>& t = *text;
      if (command->count("--host") && o->host.empty()) throw Failure("--host", "needs a value");
      if (command->count("--port"))
        o->port = static_cast<std::uint16_t>(detail::parse_integer("--port", t[0], 1, 65535));
      if (command->count("--speed"))
        o->speed = detail::parse_positive("--speed", t[1], kMaxReplaySpeed, kMinReplaySpeed);
      if (command->count("--character"))
        o->character =
            static_cast<std::uint8_t>(detail::parse_integer("--character", t[2], 0, 255));
      if (o->help) {
        Output(std::string()).write_text(replay_help());
        return kExitOk;
      }
      if (o->file.empty())
        throw Failure("file",
                      "missing: ergohand replay FILE.mvnx [--host H] [--port P] [--speed S]");
      return run_replay(*o);
    };
  });
}

}  // namespace ergohand::cli
