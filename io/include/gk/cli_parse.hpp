#pragma once
// Command-line parsing shared by the stage CLIs. A malformed option ("--pressures 10,1bar", an
// unknown flag, a value out of range) is a usage error: CLI11 prints it and the command exits 2,
// like every other bad input; --help exits 0.
#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <functional>
#include <optional>
#include <utility>
#include <vector>

namespace gk {

// Option checks with messages a user can act on (CLI11's own print the whole double range).
// A number with a unit suffix ("1mm", "1bar") is not a number: values are in SI units.
// Empty when `text` is a finite number (stored in v), else the message.
inline std::string finite_or_message(const std::string& text, double& v, const char* unit) {
  if (!CLI::detail::lexical_cast(text, v) || !std::isfinite(v))
    return "'" + text + "' is not a number (values are in " + unit + ", without a unit suffix)";
  return "";
}

inline CLI::Validator number_at_least(double lo, bool strict, const char* unit) {
  return CLI::Validator(
      [=](std::string& text) -> std::string {
        double v = 0;
        if (auto m = finite_or_message(text, v, unit); !m.empty()) return m;
        if (strict ? !(v > lo) : !(v >= lo))
          return "'" + text + "' must be " + (strict ? "> " : ">= ") + CLI::detail::to_string(lo) + " " + unit;
        return "";
      },
      strict ? "POSITIVE" : "NONNEGATIVE");
}

// Any finite number, e.g. a coordinate: "nan" and "inf" are refused like "1mm".
inline CLI::Validator finite_number(const char* unit) {
  return CLI::Validator(
      [=](std::string& text) -> std::string {
        double v = 0;
        return finite_or_message(text, v, unit);
      },
      "FINITE");
}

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

// A stage's subcommands, one file each (cmd_<id>.cpp): `add` adds the options to `sub` and
// returns what runs the command once the line has parsed (argc/argv as typed, for provenance).
// A null `add` lists a command that runs elsewhere (thermal's FEM commands) in --help only.
using CommandRun = std::function<int(int argc, char** argv)>;
struct Subcommand {
  const char* name;
  const char* description;
  CommandRun (*add)(CLI::App& sub);
};

// Registers `commands` in order (exactly one required), parses and runs the one given.
inline int run_subcommands(CLI::App& app, const std::vector<Subcommand>& commands, int argc, char** argv) {
  app.require_subcommand(1);
  std::vector<std::pair<CLI::App*, CommandRun>> added;
  for (const Subcommand& c : commands) {
    CLI::App* sub = app.add_subcommand(c.name, c.description);
    added.emplace_back(sub, c.add ? c.add(*sub) : nullptr);
  }
  if (auto code = parse_command_line(app, argc, argv)) return *code;
  for (const auto& [sub, run] : added)
    if (*sub && run) return run(argc, argv);
  return 2;  // unreachable: require_subcommand(1), and listed-only commands never get here
}

}  // namespace gk
