#pragma once
// What each thermal subcommand file provides (cmd_<id>.cpp), and what the network commands
// (solve, tensor) share. The FEM commands are not here: they run in thermal-fem.
#include <CLI/CLI.hpp>

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "gk/cli_parse.hpp"
#include "gk/packing.hpp"
#include "gk/path_guard.hpp"
#include "gk/thermal_config.hpp"
#include "gk/thermal_output.hpp"

namespace gk::thermal_cli {

struct NetworkArgs {
  std::string packing, config, out, snapshot, solver, json_path, database = default_database_dir();
  std::vector<std::string> sets;
  std::vector<double> pressures, temperatures;
  bool units = false, quiet = false, progress = false, allow_overlap = false;
};
// The options both network commands read the same way, then --out (help `out_help`); the
// command adds its own (--units, --progress) after them.
std::shared_ptr<NetworkArgs> add_network_options(CLI::App& c, const char* out_help);

// What both commands read before their own work: config, snapshot, provenance, sweep.
struct NetworkInput {
  ThermalConfig cfg;
  Snapshot snap;
  ResultProvenance prov;
  std::vector<double> pressures, temperatures;
};
// Checks the paths (`outputs`: --out and what goes beside it), loads the config with the
// options as --set overrides and reads the snapshot. Fills in the default --json.
NetworkInput read_network_input(NetworkArgs& a, bool xdmf_output, int argc, char** argv);

// The JSON line to its file and stdout, the table before it unless --quiet.
int finish(const NetworkArgs& a, const std::string& json, const std::string& table);
// Stage lines on stderr ("[tag] ..."), for long runs; null when off.
std::function<void(const std::string&)> progress_lines(const char* tag, bool on);

CommandRun add_solve(CLI::App& sub);
CommandRun add_tensor(CLI::App& sub);

}  // namespace gk::thermal_cli
