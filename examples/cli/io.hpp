// SPDX-License-Identifier: BSD-3-Clause
/// @file
/// Input, output and the stop flag of the `ergohand` command-line tool (docs/cli.md, "Signals"
/// and "Errors and exit codes").
///
/// * Every answer is written whole: serialised first, then written with write(2) in a loop
///   that retries short writes and EINTR, so a line is never split by a signal or a slow reader.
/// * SIGINT and SIGTERM only set a flag (stop_signal()). An answer that has not started to be
///   written when the flag is set is dropped; one being written is finished. The command then
///   exits with 128 + the signal number (130, 143).
/// * Requests are read with read(2), at most kMaxRequestBytes per request (per line in
///   --batch mode); a read error is invalid input (exit 2) naming `input` (stdin) or `--input`.
#pragma once

#include "failure.hpp"
#include "json/parse.hpp"
#include "json/value.hpp"
#include "json/write.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstring>
#include <string>

namespace ergohand::cli {

namespace detail {
/// The signal that asked the tool to stop, 0 while none did.
inline volatile std::sig_atomic_t g_stop_signal = 0;
/// Set by guard_standard_streams() when the tool was started with fd 0 or 1 closed.
inline bool g_stdin_closed = false, g_stdout_closed = false;
}  // namespace detail

/// The signal (SIGINT, SIGTERM) that asked the tool to stop, or 0. Real-time: yes.
[[nodiscard]] inline int stop_signal() noexcept { return detail::g_stop_signal; }

/// The exit code after a stop: 128 + the signal number.
[[nodiscard]] inline int stopped_exit_code() noexcept { return kExitSignalBase + stop_signal(); }

/// The Failure a command throws once it has stopped for a signal: exit 128 + signal, one line
/// `error: signal: stopped by SIGTERM (<what was done>)`.
[[nodiscard]] inline Failure stopped(const std::string& what) {
  const char* name = stop_signal() == SIGINT ? "SIGINT" : "SIGTERM";
  return Failure("signal", std::string("stopped by ") + name + " (" + what + ")",
                 stopped_exit_code());
}

/// SIGINT and SIGTERM set the stop flag; without SA_RESTART, so that a blocked read(2),
/// poll(2) or sleep returns early. SIGPIPE is ignored: a closed pipe is a write error (exit 1).
inline void install_signal_handlers() {
  struct sigaction sa {};
  sa.sa_handler = [](int sig) { detail::g_stop_signal = sig; };
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  std::signal(SIGPIPE, SIG_IGN);
}

/// A process started with fd 0, 1 or 2 closed would hand those numbers to the next open()
/// (an --output file read as stdin, say): they are filled with /dev/null, and reading stdin or
/// writing stdout then fails with a clear message.
inline void guard_standard_streams() {
  for (int fd = 0; fd <= 2; ++fd) {
    if (fcntl(fd, F_GETFD) != -1 || errno != EBADF) continue;
    if (fd == 0) detail::g_stdin_closed = true;
    if (fd == 1) detail::g_stdout_closed = true;
    const int n = ::open("/dev/null", fd == 0 ? O_RDONLY : O_WRONLY);
    if (n >= 0 && n != fd) {
      ::dup2(n, fd);
      ::close(n);
    }
  }
}

/// Writes the one `error: <field>: <reason>` line to stderr and returns `code` (main()'s last
/// resort: a failure to write it cannot be reported anywhere else).
inline int report_error(const std::string& field, const std::string& reason, int code) {
  const std::string line = error_line(field, reason);
  std::size_t done = 0;
  while (done < line.size()) {
    const ssize_t n = ::write(2, line.data() + done, line.size() - done);
    if (n > 0)
      done += static_cast<std::size_t>(n);
    else if (n < 0 && errno != EINTR)
      break;
  }
  return code;
}

/// Where requests come from: stdin, or the --input file, opened at construction.
class Input {
 public:
  /// @param path empty: stdin
  /// @throws Failure("--input", …) when the file cannot be opened or is a directory
  explicit Input(const std::string& path) : field_(path.empty() ? "input" : "--input") {
    if (path.empty()) {
      if (detail::g_stdin_closed) throw Failure("input", "cannot read stdin: it is closed");
      return;
    }
    fd_ = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd_ < 0)
      throw Failure("--input", "cannot open " + quote(path) + ": " + std::strerror(errno));
    struct stat st {};
    if (::fstat(fd_, &st) == 0 && S_ISDIR(st.st_mode)) {
      ::close(fd_);
      fd_ = -1;
      throw Failure("--input", quote(path) + " is a directory");
    }
  }
  ~Input() {
    if (fd_ > 0) ::close(fd_);
  }
  Input(const Input&) = delete;
  Input& operator=(const Input&) = delete;

  /// The whole input: one request, or (metrics) one recording.
  /// @param max_bytes larger inputs are refused
  /// @throws Failure(field, …) for a read error or more than `max_bytes`; a stop
  [[nodiscard]] std::string read_all(std::size_t max_bytes = kMaxRequestBytes) {
    std::string text;
    while (fill()) {
      text.append(buffer_, size_);
      size_ = 0;
      if (text.size() > max_bytes)
        throw Failure(field_, "the input exceeds the maximum of " + std::to_string(max_bytes) +
                                  " bytes (" + std::to_string(max_bytes >> 20) + " MiB)");
    }
    return text;
  }

  /// The next line, without its '\n'. A line longer than kMaxRequestBytes is skipped to its
  /// end and reported through `too_long` (with `line` empty).
  /// @return false at the end of the input
  /// @throws Failure(field, …) for a read error; a stop
  bool next_line(std::string& line, bool& too_long) {
    line.clear();
    too_long = false;
    bool any = false;
    while (true) {
      if (pos_ == size_) {
        pos_ = size_ = 0;
        if (!fill()) return any;
      }
      any = true;
      const char* begin = buffer_ + pos_;
      const void* nl = std::memchr(begin, '\n', size_ - pos_);
      const std::size_t n =
          nl ? static_cast<std::size_t>(static_cast<const char*>(nl) - begin) : size_ - pos_;
      if (!too_long) {
        if (line.size() + n > kMaxRequestBytes) {
          too_long = true;
          line = std::string();
        } else {
          line.append(begin, n);
        }
      }
      pos_ += n;
      if (nl) {
        ++pos_;
        return true;
      }
    }
  }

  /// `input` (stdin) or `--input`: the field of read errors.
  [[nodiscard]] const std::string& field() const noexcept { return field_; }

 private:
  /// Reads more into the empty buffer. @return false at the end of the input
  bool fill() {
    while (true) {
      if (stop_signal() != 0) throw stopped("before the input was read");
      const ssize_t n = ::read(fd_, buffer_, sizeof buffer_);
      if (n >= 0) {
        size_ = static_cast<std::size_t>(n);
        pos_ = 0;
        return n > 0;
      }
      if (errno == EINTR) continue;
      throw Failure(field_, std::string("cannot read: ") + std::strerror(errno));
    }
  }

  std::string field_;
  int fd_{0};
  char buffer_[1 << 16];
  std::size_t pos_{0}, size_{0};
};

/// Where answers go: stdout, or a file opened (truncated) only once there is something to
/// write, so that a rejected request leaves no file behind.
class Output {
 public:
  /// @param path empty: stdout
  explicit Output(std::string path) : path_(std::move(path)) {}
  ~Output() {
    if (fd_ > 1) ::close(fd_);
  }
  Output(const Output&) = delete;
  Output& operator=(const Output&) = delete;

  /// Writes one answer as one line, after require_finite().
  /// @return false when the answer was dropped because a stop was requested
  /// @throws Failure: a non-finite number (exit 1), --output cannot be opened (exit 2), a
  ///         write error (exit 1)
  bool write_line(const json& answer) {
    require_finite(answer);
    // Invalid UTF-8 (only possible inside echoed error text) is replaced rather than thrown.
    return write_text(answer.dump(-1, ' ', false, json::error_handler_t::replace) + "\n");
  }

  /// Writes `text` whole (a JSON line, or plan's CSV).
  /// @return false when it was dropped because a stop was requested before the first byte
  bool write_text(const std::string& text) {
    if (stop_signal() != 0) return false;
    const int fd = descriptor();
    std::size_t done = 0;
    while (done < text.size()) {
      const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
      if (n > 0) {
        done += static_cast<std::size_t>(n);
      } else if (n < 0 && errno != EINTR) {
        throw Failure("output", "cannot write to " + where() + ": " + std::strerror(errno),
                      kExitInternal);
      }
    }
    return true;
  }

 private:
  int descriptor() {
    if (path_.empty()) {
      if (detail::g_stdout_closed)
        throw Failure("output", "cannot write to stdout: it is closed", kExitInternal);
      return 1;
    }
    if (fd_ < 0) {
      fd_ = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
      if (fd_ < 0)
        throw Failure("--output",
                      "cannot open " + quote(path_) + " for writing: " + std::strerror(errno));
    }
    return fd_;
  }
  [[nodiscard]] std::string where() const { return path_.empty() ? "stdout" : quote(path_); }

  std::string path_;
  int fd_{-1};
};

}  // namespace ergohand::cli
