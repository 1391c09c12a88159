// SPDX-License-Identifier: BSD-3-Clause
/// @file
/// The one exception type of the `ergohand` command-line tool, its exit codes and the error
/// line of the contract (docs/cli.md, "Errors and exit codes").
///
/// Invalid input from the library arrives as ergohand::Error (exit code 2); everything the CLI
/// itself detects is a cli::Failure, which carries its exit code.
#pragma once

#include <ergohand/types.hpp>

#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>

namespace ergohand::cli {

/// Exit codes of docs/cli.md.
inline constexpr int kExitOk = 0;        ///< success (an "infeasible" solve is a success)
inline constexpr int kExitInternal = 1;  ///< internal or run-time failure (I/O, socket)
inline constexpr int kExitInvalid = 2;   ///< invalid input or command line
/// Stopped by SIGINT / SIGTERM before the work was done: 128 + the signal number (130, 143).
inline constexpr int kExitSignalBase = 128;

/// Longest excerpt of a user-supplied value quoted in an error message [bytes].
inline constexpr std::size_t kMaxQuoted = 100;
/// Longest error line the tool writes (the field and the reason) [bytes].
inline constexpr std::size_t kMaxErrorLine = 1000;

/// A failure detected by the CLI: `error: <field>: <reason>` and the exit code.
class Failure : public std::runtime_error {
 public:
  /// @param exit_code kExitInvalid for bad input or command line, kExitInternal otherwise
  Failure(std::string field, std::string reason, int exit_code = kExitInvalid)
      : std::runtime_error(field + ": " + reason),
        field_(std::move(field)),
        reason_(std::move(reason)),
        exit_code_(exit_code) {}
  [[nodiscard]] const std::string& field() const noexcept { return field_; }
  [[nodiscard]] const std::string& reason() const noexcept { return reason_; }
  [[nodiscard]] int exit_code() const noexcept { return exit_code_; }

 private:
  std::string field_, reason_;
  int exit_code_;
};

/// At most `max` bytes of `text`, cut before a UTF-8 continuation byte and marked with "..."
/// when shortened.
[[nodiscard]] inline std::string excerpt(std::string_view text, std::size_t max = kMaxQuoted) {
  if (text.size() <= max) return std::string(text);
  std::size_t n = max;
  while (n > 0 && (static_cast<unsigned char>(text[n]) & 0xC0) == 0x80) --n;
  return std::string(text.substr(0, n)) + "...";
}

/// `'text'`, shortened by excerpt(): how every message quotes a user's value.
[[nodiscard]] inline std::string quote(std::string_view text) { return "'" + excerpt(text) + "'"; }

/// The contract's error line, "error: <field>: <reason>\n": one line (line breaks become
/// spaces), at most kMaxErrorLine bytes before the newline.
[[nodiscard]] inline std::string error_line(const std::string& field, const std::string& reason) {
  std::string line = excerpt("error: " + field + ": " + reason, kMaxErrorLine - 3);
  for (char& c : line)
    if (c == '\n' || c == '\r') c = ' ';
  return line + "\n";
}

}  // namespace ergohand::cli
