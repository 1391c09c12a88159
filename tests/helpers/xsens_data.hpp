// SPDX-License-Identifier: BSD-3-Clause
/// @file
/// The real Xsens recordings (test_mocap.mvnx, Meri-020.mvnx) for the tests that need them, and
/// a ctest "skipped" for those tests when the recordings are absent.
///
/// The recordings are kept outside the repository for licence reasons. CMake's cache variable
/// ERGOHAND_XSENS_DATA_DIR names their folder and is compiled in as the macro of the same name
/// (empty: no data). Catch2 v2 has no skip, so a test case that finds no data calls
/// skip_test_case() and returns; when every test case of the run was skipped that way (ctest
/// runs one test case per process), the process exits with kSkipReturnCode, which
/// tests/CMakeLists.txt declares as the tests' SKIP_RETURN_CODE. A run with failed assertions
/// never exits with kSkipReturnCode (4 failures exit with 1 instead), so a failure is never
/// reported as a skip.
///
/// Include this header in exactly one translation unit of a test executable: it registers a
/// Catch2 listener.
#pragma once

#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <string>

#ifndef CATCH_CONFIG_EXTERNAL_INTERFACES
#error \
    "define CATCH_CONFIG_EXTERNAL_INTERFACES for the whole translation unit (link ergohand_xsens_data)"
#endif
#ifndef ERGOHAND_XSENS_DATA_DIR
#error "ERGOHAND_XSENS_DATA_DIR must name the Xsens data folder, or be empty (tests/CMakeLists.txt)"
#endif

namespace ergohand::test {

/// The exit code of a test process whose test cases were all skipped (ctest SKIP_RETURN_CODE).
inline constexpr int kSkipReturnCode = 4;

namespace detail {

struct SkipState {
  bool current_skipped{false};
  int skipped{0};  ///< test cases that called skip_test_case() and failed nothing
  int ran{0};      ///< the others
  int exit_code{0};
};
inline SkipState& skip_state() {
  static SkipState s;
  return s;
}

/// Counts skipped and run test cases; at the end of a run where every case was skipped, or
/// where Catch2's own exit code would be kSkipReturnCode, sets the process' exit code.
class SkipListener : public Catch::TestEventListenerBase {
 public:
  using Catch::TestEventListenerBase::TestEventListenerBase;

  void testCaseStarting(const Catch::TestCaseInfo& info) override {
    Catch::TestEventListenerBase::testCaseStarting(info);
    skip_state().current_skipped = false;
  }
  void testCaseEnded(const Catch::TestCaseStats& stats) override {
    Catch::TestEventListenerBase::testCaseEnded(stats);
    SkipState& s = skip_state();
    if (s.current_skipped && stats.totals.assertions.failed == 0)
      ++s.skipped;
    else
      ++s.ran;
    s.current_skipped = false;
  }
  void testRunEnded(const Catch::TestRunStats& stats) override {
    Catch::TestEventListenerBase::testRunEnded(stats);
    SkipState& s = skip_state();
    // Catch2 v2's main returns min(255, max(error, failed assertions)).
    const auto failed = static_cast<long long>(stats.totals.assertions.failed);
    const long long catch_code = std::min(255LL, std::max<long long>(stats.totals.error, failed));
    if (catch_code == kSkipReturnCode)
      s.exit_code = 1;
    else if (catch_code == 0 && s.skipped > 0 && s.ran == 0)
      s.exit_code = kSkipReturnCode;
    else
      return;
    // The reporter writes its summary after the listeners: exit once main has returned.
    std::atexit([] {
      std::cout.flush();
      std::cerr.flush();
      std::fflush(nullptr);
      std::_Exit(skip_state().exit_code);
    });
  }
};

CATCH_REGISTER_LISTENER(SkipListener)

}  // namespace detail

/// Marks the running test case as skipped, with `why` on the report; the test case should
/// return right after.
inline void skip_test_case(const std::string& why) {
  detail::skip_state().current_skipped = true;
  WARN("SKIPPED: " << why);
}

/// The data folder (ERGOHAND_XSENS_DATA_DIR), or empty when none was configured.
[[nodiscard]] inline std::string xsens_data_dir() { return ERGOHAND_XSENS_DATA_DIR; }

/// Path of the recording `name` in the data folder, or empty (and the test case marked
/// skipped) when the folder is not configured or has no such file.
[[nodiscard]] inline std::string xsens_data_file(const std::string& name) {
  const std::string dir = xsens_data_dir();
  if (dir.empty()) {
    skip_test_case(name + " needs the Xsens recordings: ERGOHAND_XSENS_DATA_DIR is empty");
    return {};
  }
  const std::filesystem::path path = std::filesystem::path(dir) / name;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    skip_test_case(path.string() + " not found (ERGOHAND_XSENS_DATA_DIR)");
    return {};
  }
  return path.string();
}

}  // namespace ergohand::test
