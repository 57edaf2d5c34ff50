// The command line of the orchestrator and of the processes it starts: a bad one (an unknown option, a missing
// value, a value out of range or not allowed) is a usage error, exit status 2, as a bad scenario is; CLI11's
// message names the flag and the value. --help prints the help and exits 0. docs/bad_inputs.md lists them.
#pragma once

#include <CLI/CLI.hpp>

#include <optional>

namespace neuroloco {

constexpr int kUsageError = 2;

// Parses argv into `app`; the exit status to leave with when the process must not go on (a usage error, or
// --help), nothing when it parsed.
inline std::optional<int> parse_command_line(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : kUsageError;  // app.exit prints the help, or the error and a hint
  }
  return std::nullopt;
}

}  // namespace neuroloco
