#pragma once
// Command-line parsing shared by the stage CLIs. A malformed option ("--pressures 10,1bar", an
// unknown flag, a value out of range) is a usage error: CLI11 prints it and the command exits 2,
// like every other bad input; --help exits 0.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <optional>

namespace gk {

// The exit code when parsing ended the command (help or an error), nothing when it may go on.
inline std::optional<int> parse_command_line(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help
    std::fprintf(stderr, "error: %s (fix: see %s --help)\n", e.what(), app.get_name().c_str());
    return 2;
  }
  return std::nullopt;
}

}  // namespace gk
