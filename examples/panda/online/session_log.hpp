// SPDX-License-Identifier: BSD-3-Clause
/// @file
/// The --log of `ergohand_panda handover` (docs/cli.md, "ergohand_panda handover"; docs/online.md
/// §4): JSON Lines, one line per posture sample the session used and one per event. The control,
/// solver and receiver threads push fixed-size records into lock-free SPSC rings (no I/O, no
/// allocation on their side); a writer thread drains them into the file with stdio.
///
/// Sample line (pushed by the control cycle that first used the sample's target):
///   {"t_s", "cycle_s", "q_m_deg": [8], "q_star_deg": [8] | null, "psi_measured", "psi",
///    "target": pose | null, "robot": pose, "state", "verdict", "latency_us"}
/// Posture line (pushed by the receiver for every sample it delivers):
///   {"t_s", "event": "posture", "sample", "stream_t_s", "q_deg": [8]} (not "q_m_deg": readers
///   of the sample lines, `ergohand report`, take every line with q_m_deg)
/// Event line: {"t_s", "event": name, ...} with the members of EventRecord that are set
/// ("detail", "from", a named value, "pose", "message"). Poses are {"position": [3],
/// "quaternion_wxyz": [4]} of the TCP G in R; angles in degrees; a non-finite number is null.
#pragma once

#include "../json_lines.hpp"
#include "spsc_ring.hpp"

#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstring>
#include <string>
#include <thread>

namespace ergohand::panda::online {

/// One sample line.
struct SampleRecord {
  double t_s{0};      ///< the sample's arrival on the session clock [s]
  double cycle_s{0};  ///< the control cycle that first used it, session clock [s]
  std::array<double, kNumJoints> q_m{};     ///< [rad]
  std::array<double, kNumJoints> q_star{};  ///< [rad]
  bool has_q_star{false};
  double psi_measured{0}, psi{0};
  PoseArray target{};
  bool has_target{false};
  PoseArray robot{};
  const char* state{"idle"};     ///< a string literal
  const char* verdict{"valid"};  ///< the target's verdict (TargetVerdict)
  double latency_us{0};
};

/// One `posture` line: a sample as the receiver delivered it.
struct PostureRecord {
  double t_s{0};                       ///< arrival on the session clock [s]
  double stream_t_s{0};                ///< MVN's time stamp [s]
  std::uint32_t sample{0};             ///< MVN's sample counter
  std::array<double, kNumJoints> q{};  ///< [rad]
};

/// One event line. `event` and `detail` point to string literals; `text` is copied.
struct EventRecord {
  double t_s{0};
  const char* event{""};
  const char* detail{nullptr};
  const char* from{nullptr};  ///< state changes: the state before
  bool has_value{false};
  double value{0};
  const char* value_name{"value"};  ///< the member name of `value`
  bool has_pose{false};
  PoseArray pose{};
  char text[256]{};  ///< optional free text ("message", truncated), empty: none
};

/// Copies `s` into the record's text (truncated). Real-time: yes.
inline void set_text(EventRecord& e, const char* s) noexcept {
  std::strncpy(e.text, s, sizeof e.text - 1);
  e.text[sizeof e.text - 1] = '\0';
}

/// The log: the rings and the writer.
class SessionLog {
 public:
  /// Opens the file. @return "" or why it cannot be opened
  std::string open(const std::string& path) { return file_.open(path); }
  SessionLog() = default;
  SessionLog(const SessionLog&) = delete;
  SessionLog& operator=(const SessionLog&) = delete;

  /// Control thread. Real-time: yes.
  void push(const SampleRecord& r) noexcept { count(samples_.push(r)); }
  void push_control(const EventRecord& e) noexcept { count(control_.push(e)); }
  /// Solver thread. Real-time: yes.
  void push_solver(const EventRecord& e) noexcept { count(solver_.push(e)); }
  /// Receiver thread. Real-time: yes.
  void push_receiver(const EventRecord& e) noexcept { count(receiver_.push(e)); }
  void push_posture(const PostureRecord& p) noexcept { count(postures_.push(p)); }

  /// The writer thread's body: drains the rings until `stop`, then once more.
  void run(const std::atomic<bool>& stop) noexcept {
    while (!stop.load(std::memory_order_acquire))
      if (!drain()) std::this_thread::sleep_for(std::chrono::milliseconds(2));
    while (drain()) {
    }
  }
  /// Records dropped because a ring was full.
  [[nodiscard]] long dropped() const noexcept { return dropped_.load(); }
  /// Writes one already formatted line (after the writer thread has ended).
  void write_line(const std::string& line) { file_.line(line); }
  /// Flushes and closes. @return false on a write error
  bool close() { return file_.close(); }

 private:
  void count(bool pushed) noexcept {
    if (!pushed) dropped_.fetch_add(1, std::memory_order_relaxed);
  }
  bool drain() {
    bool any = false;
    SampleRecord s;
    EventRecord e;
    PostureRecord p;
    while (postures_.pop(p)) any = write(p) || any;
    while (receiver_.pop(e)) any = write(e) || any;
    while (solver_.pop(e)) any = write(e) || any;
    while (control_.pop(e)) any = write(e) || any;
    while (samples_.pop(s)) any = write(s) || any;
    return any;
  }
  bool write(const SampleRecord& r) {
    if (!file_.is_open()) return false;
    constexpr double kDeg = 180.0 / 3.14159265358979323846;
    file_.text("{\"t_s\":");
    file_.number(r.t_s);
    file_.text(",\"cycle_s\":");
    file_.number(r.cycle_s);
    file_.text(",\"q_m_deg\":");
    file_.array(r.q_m, kDeg);
    file_.text(",\"q_star_deg\":");
    if (r.has_q_star)
      file_.array(r.q_star, kDeg);
    else
      file_.text("null");
    file_.text(",\"psi_measured\":");
    file_.number(r.psi_measured);
    file_.text(",\"psi\":");
    file_.number(r.psi);
    file_.text(",\"target\":");
    if (r.has_target)
      file_.pose(r.target);
    else
      file_.text("null");
    file_.text(",\"robot\":");
    file_.pose(r.robot);
    file_.text(",\"state\":");
    file_.string(r.state);
    file_.text(",\"verdict\":");
    file_.string(r.verdict);
    file_.text(",\"latency_us\":");
    file_.number(r.latency_us);
    file_.text("}\n");
    return true;
  }
  bool write(const PostureRecord& p) {
    if (!file_.is_open()) return false;
    constexpr double kDeg = 180.0 / 3.14159265358979323846;
    file_.text("{\"t_s\":");
    file_.number(p.t_s);
    file_.text(",\"event\":\"posture\",\"sample\":");
    file_.number(p.sample);
    file_.text(",\"stream_t_s\":");
    file_.number(p.stream_t_s);
    file_.text(",\"q_deg\":");
    file_.array(p.q, kDeg);
    file_.text("}\n");
    return true;
  }
  bool write(const EventRecord& e) {
    if (!file_.is_open()) return false;
    file_.text("{\"t_s\":");
    file_.number(e.t_s);
    file_.text(",\"event\":");
    file_.string(e.event);
    if (e.detail) {
      file_.text(",\"detail\":");
      file_.string(e.detail);
    }
    if (e.from) {
      file_.text(",\"from\":");
      file_.string(e.from);
    }
    if (e.has_value) {
      file_.text(",");
      file_.string(e.value_name);
      file_.text(":");
      file_.number(e.value);
    }
    if (e.has_pose) {
      file_.text(",\"pose\":");
      file_.pose(e.pose);
    }
    if (e.text[0] != '\0') {
      file_.text(",\"message\":");
      file_.string(e.text);
    }
    file_.text("}\n");
    return true;
  }

  JsonLinesFile file_;
  SpscRing<SampleRecord, 4096> samples_;
  SpscRing<EventRecord, 1024> control_, solver_, receiver_;
  SpscRing<PostureRecord, 4096> postures_;
  std::atomic<long> dropped_{0};
};

}  // namespace ergohand::panda::online
