// SPDX-License-Identifier: BSD-3-Clause
// The `ergohand` command-line tool (docs/cli.md): one CLI11 subcommand per command, each
// registered by its file in commands/; errors become one `error: <field>: <reason>` line and
// the documented exit code.
#include <ergohand/version.hpp>
#include "commands/fk.hpp"
#include "commands/listen.hpp"
#include "commands/metrics.hpp"
#include "commands/mvnx.hpp"
#include "commands/plan.hpp"
#include "commands/replay.hpp"
#include "commands/report.hpp"
#include "commands/requests.hpp"
#include "commands/solve.hpp"
#include "commands/stats.hpp"
#include "commands/study.hpp"
#include "failure.hpp"
#include "help.hpp"
#include "io.hpp"

#include <CLI/CLI.hpp>

#include <exception>
#include <new>
#include <string>
#include <vector>

namespace {

using namespace ergohand::cli;

/// Parses the command line and runs the selected command. @return the exit code
int run(int argc, char** argv) {
  CLI::App app{"ergohand"};
  app.set_help_flag();
  app.allow_extras();
  app.require_subcommand(0, 1);
  bool help = false, version = false;
  app.add_flag("-h,--help", help);
  app.add_flag("--version", version);

  Runner runner;
  register_fk(app, runner);
  register_solve(app, runner);
  register_plan(app, runner);
  register_metrics(app, runner);
  register_mvnx(app, runner);
  register_listen(app, runner);
  register_replay(app, runner);
  register_stats(app, runner);
  register_study(app, runner);
  register_report(app, runner);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ArgumentMismatch& e) {
    // CLI11 writes "<option>: 1 required TEXT missing" for an option without its value.
    const std::string what = e.what();
    const std::size_t colon = what.find(':');
    if (what.rfind("-", 0) == 0 && colon != std::string::npos)
      throw Failure(excerpt(what.substr(0, colon)), "needs a value");
    throw Failure("command", excerpt(what, kMaxErrorLine));
  } catch (const CLI::ParseError& e) {
    throw Failure("command", excerpt(e.what(), kMaxErrorLine));
  }
  if (runner) return runner();
  const std::vector<std::string> extras = app.remaining();
  if (!extras.empty()) {
    const std::string& a = extras.front();
    if (a.size() > 1 && a[0] == '-')
      throw Failure(excerpt(a.substr(0, a.find('='))), "unknown option (see ergohand --help)");
    throw Failure("command", "unknown command " + quote(a) + " (see ergohand --help)");
  }
  if (help) {
    Output(std::string()).write_text(kMainHelp);
    return kExitOk;
  }
  if (version) {
    Output(std::string()).write_text(std::string("ergohand ") + ergohand::kVersion + "\n");
    return kExitOk;
  }
  throw Failure("command", "missing (see ergohand --help)");
}

}  // namespace

int main(int argc, char** argv) {
  guard_standard_streams();
  install_signal_handlers();
  try {
    return run(argc, argv);
  } catch (const Failure& e) {
    return report_error(e.field(), e.reason(), e.exit_code());
  } catch (const ergohand::Error& e) {
    const Failure f = as_failure(e);
    return report_error(f.field(), f.reason(), kExitInvalid);
  } catch (const std::bad_alloc&) {
    return report_error("internal", "out of memory", kExitInternal);
  } catch (const std::exception& e) {
    return report_error("internal", e.what(), kExitInternal);
  } catch (...) {
    return report_error("internal", "unknown failure", kExitInternal);
  }
}
