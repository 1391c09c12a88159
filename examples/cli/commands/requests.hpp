// SPDX-License-Identifier: BSD-3-Clause
/// @file
/// What `fk`, `solve` and `plan` share: the options --input, --output, --batch and --help,
/// and running one request or a JSON Lines batch (docs/cli.md, "Batches").
#pragma once

#include "../failure.hpp"
#include "../io.hpp"
#include "../json/fields.hpp"
#include "../json/parse.hpp"

#include <CLI/CLI.hpp>

#include <functional>
#include <string>

namespace ergohand::cli {

/// Runs after a successful parse of the command line and returns the exit code.
using Runner = std::function<int()>;

/// The options of a request command.
struct RequestOptions {
  std::string input;   ///< empty: stdin
  std::string output;  ///< empty: stdout
  bool batch{false};
  bool help{false};
};

/// One request in, one answer out.
using Handler = std::function<json(const json&)>;

/// Adds --input, --output, --batch and -h/--help to `command`.
inline void add_request_options(CLI::App& command, RequestOptions& o) {
  command.add_option("--input", o.input);
  command.add_option("--output", o.output);
  command.add_flag("--batch", o.batch);
  command.add_flag("-h,--help", o.help);
}

/// Arguments the command did not declare: the first is an error, `--name` naming the option
/// and any other naming `command`.
/// @throws Failure
inline void reject_extras(const CLI::App& command) {
  const std::vector<std::string> extras = command.remaining();
  if (extras.empty()) return;
  const std::string& a = extras.front();
  if (a.size() > 1 && a[0] == '-')
    throw Failure(excerpt(a.substr(0, a.find('='))),
                  "unknown option (see ergohand " + command.get_name() + " --help)");
  throw Failure("command", "unexpected argument " + quote(a));
}

/// Library errors name library fields; answers name request paths.
[[nodiscard]] inline Failure as_failure(const Error& e) {
  return Failure(request_field(e.field()), e.reason());
}

/// One request in, one answer out; any failure leaves stdout untouched.
/// @return kExitOk
/// @throws Failure, Error for invalid input; a stop
inline int run_single(const Handler& handle, const RequestOptions& o) {
  Input in(o.input);
  json answer;
  try {
    answer = handle(parse_request(in.read_all()));
  } catch (const Error& e) {
    throw as_failure(e);
  }
  Output out(o.output);
  if (!out.write_line(answer)) throw stopped("the answer was dropped");
  if (stop_signal() != 0) throw stopped("after the answer");
  return kExitOk;
}

/// JSON Lines: a bad line is answered in place and the others still run.
/// @return kExitOk, kExitInvalid (a bad line) or kExitInternal (a failed line)
/// @throws Failure when the input cannot be read or the output written; a stop
inline int run_batch(const Handler& handle, const RequestOptions& o) {
  Input in(o.input);
  Output out(o.output);
  int code = kExitOk;
  std::size_t answered = 0;
  std::string line;
  bool too_long = false;
  while (in.next_line(line, too_long)) {
    if (!too_long && line.find_first_not_of(" \t\r") == std::string::npos) continue;
    json answer;
    try {
      if (too_long) throw Failure("input", "the line exceeds the maximum request size of 16 MiB");
      answer = handle(parse_request(line));
      require_finite(answer);
    } catch (const Error& e) {
      const Failure f = as_failure(e);
      answer = {{"status", "invalid_input"},
                {"error", excerpt(f.what(), kMaxErrorLine - 3)},
                {"field", f.field()}};
      if (code == kExitOk) code = kExitInvalid;
    } catch (const Failure& f) {
      const bool invalid = f.exit_code() == kExitInvalid;
      answer = {{"status", invalid ? "invalid_input" : "internal_error"},
                {"error", excerpt(f.what(), kMaxErrorLine - 3)},
                {"field", f.field()}};
      if (!invalid)
        code = kExitInternal;
      else if (code == kExitOk)
        code = kExitInvalid;
    } catch (const std::exception& e) {
      answer = {{"status", "internal_error"},
                {"error", excerpt(std::string("internal: ") + e.what(), kMaxErrorLine - 3)}};
      code = kExitInternal;
    }
    if (!out.write_line(answer))
      throw stopped(std::to_string(answered) + " answers written, the next one dropped");
    ++answered;
    if (stop_signal() != 0) throw stopped(std::to_string(answered) + " answers written");
  }
  return code;
}

/// The whole input as one request, or (--batch) one request per line.
inline int run_requests(const Handler& handle, const RequestOptions& o) {
  return o.batch ? run_batch(handle, o) : run_single(handle, o);
}

/// Registers a request command `name` with the request options. On selection, `runner`
/// prints `help()` for --help, or calls `run` (which builds its handler and calls
/// run_requests()).
/// @return the subcommand, for further options (plan's --csv)
inline CLI::App* add_request_command(CLI::App& app, const std::string& name, std::string (*help)(),
                                     std::function<int(const RequestOptions&)> run,
                                     Runner& runner) {
  CLI::App* command = app.add_subcommand(name);
  command->set_help_flag();
  command->allow_extras();
  auto o = std::make_shared<RequestOptions>();
  add_request_options(*command, *o);
  command->callback([command, o, help, run, &runner] {
    runner = [command, o, help, run]() -> int {
      reject_extras(*command);
      if (o->help) {
        Output(std::string()).write_text(help());
        return kExitOk;
      }
      return run(*o);
    };
  });
  return command;
}

}  // namespace ergohand::cli
