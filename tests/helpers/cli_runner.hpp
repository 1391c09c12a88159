// SPDX-License-Identifier: BSD-3-Clause
/// @file
/// Runs the built `ergohand` binary as a child process, with temporary files for stdin, stdout
/// and stderr, for the CLI contract tests (docs/cli.md). The test target must define
/// ERGOHAND_CLI_PATH (tests/CMakeLists.txt does, through a generator expression).
#pragma once

#include <catch2/catch.hpp>
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#ifndef ERGOHAND_CLI_PATH
#error "ERGOHAND_CLI_PATH must name the ergohand binary"
#endif

extern char** environ;

namespace ergohand::test {

/// A temporary file, removed on destruction.
class TempFile {
 public:
  explicit TempFile(const std::string& contents = "") {
    char name[] = "/tmp/ergohand_test_cli_XXXXXX";
    const int fd = mkstemp(name);
    REQUIRE(fd >= 0);
    path_ = name;
    const ssize_t n = ::write(fd, contents.data(), contents.size());
    ::close(fd);
    REQUIRE(n == static_cast<ssize_t>(contents.size()));
  }
  ~TempFile() { std::remove(path_.c_str()); }
  TempFile(const TempFile&) = delete;
  TempFile& operator=(const TempFile&) = delete;

  [[nodiscard]] const std::string& path() const noexcept { return path_; }
  [[nodiscard]] std::string read() const {
    std::ifstream in(path_, std::ios::binary);
    std::ostringstream os;
    os << in.rdbuf();
    return os.str();
  }

 private:
  std::string path_;
};

struct Run {
  int exit_code{-1};  ///< 128 + signal when the process was killed
  std::string out, err;
};

/// Where the child's stdin comes from, when not from a file holding the input.
struct Stdin {
  std::string path;    ///< open this path (a directory, say) read-only as stdin
  bool closed{false};  ///< start the child with fd 0 closed
};

/// Starts `ergohand args...` with the file actions `actions` (destroyed here). @return its pid
inline pid_t spawn_cli(const std::vector<std::string>& args, posix_spawn_file_actions_t& actions) {
  std::vector<std::string> storage{ERGOHAND_CLI_PATH};
  storage.insert(storage.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& s : storage) argv.push_back(s.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int spawned = posix_spawn(&pid, ERGOHAND_CLI_PATH, &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  REQUIRE(spawned == 0);
  return pid;
}

/// Runs `ergohand args...` with `input` on stdin, or the stdin `special` describes.
inline Run run_cli_with(const std::vector<std::string>& args, const std::string& input,
                        const Stdin& special) {
  TempFile in(input), out, err;
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  if (special.closed)
    posix_spawn_file_actions_addclose(&actions, 0);
  else
    posix_spawn_file_actions_addopen(
        &actions, 0, special.path.empty() ? in.path().c_str() : special.path.c_str(), O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 1, out.path().c_str(), O_WRONLY | O_TRUNC, 0);
  posix_spawn_file_actions_addopen(&actions, 2, err.path().c_str(), O_WRONLY | O_TRUNC, 0);
  const pid_t pid = spawn_cli(args, actions);
  int status = 0;
  REQUIRE(waitpid(pid, &status, 0) == pid);
  Run r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r.out = out.read();
  r.err = err.read();
  return r;
}

/// Runs `ergohand args...` with `input` on stdin.
inline Run run_cli(const std::vector<std::string>& args, const std::string& input = "") {
  return run_cli_with(args, input, Stdin{});
}

/// Every line of `text` (each terminated by '\n').
inline std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream is(text);
  for (std::string line; std::getline(is, line);) lines.push_back(line);
  return lines;
}

/// Runs `ergohand args...` with `input` on stdin and returns its stdout; fails the test unless
/// it exited 0, wrote nothing on stderr and one line on stdout (the JSON answer).
inline std::string run_ok(const std::vector<std::string>& args, const std::string& input) {
  const Run r = run_cli(args, input);
  INFO("stderr: " << r.err);
  REQUIRE(r.exit_code == 0);
  CHECK(r.err.empty());
  REQUIRE(lines_of(r.out).size() == 1);
  return r.out;
}

/// Checks the contract for a rejected single request: exit 2, nothing on stdout, exactly one
/// stderr line starting with "error: <field>: ".
inline void require_rejected(const Run& r, const std::string& field) {
  INFO("stdout: " << r.out << "\nstderr: " << r.err);
  CHECK(r.exit_code == 2);
  CHECK(r.out.empty());
  const std::vector<std::string> lines = lines_of(r.err);
  REQUIRE(lines.size() == 1);
  CHECK(r.err.back() == '\n');
  const std::string prefix = "error: " + field + ": ";
  CHECK(lines[0].rfind(prefix, 0) == 0);
  CHECK(lines[0].size() > prefix.size());
}

}  // namespace ergohand::test
