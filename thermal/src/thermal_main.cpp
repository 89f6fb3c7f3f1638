// thermal: steady heat conduction through a packing by the modified BOB network. One file per
// subcommand, cmd_<id>.cpp (thermal_cli.hpp); a new one is that file and its line here.
#include <CLI/CLI.hpp>
#include <fmt/core.h>

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <vector>

#include "gk/cli_main.hpp"
#include "gk/fem_commands.hpp"
#include "gk/linear_solver.hpp"
#include "gk/thermal_options.hpp"
#include "thermal_cli.hpp"

namespace fs = std::filesystem;

namespace {

// `thermal unit ...` and `thermal chi-table ...` run in thermal-fem, the executable beside this
// one (the FEM stack loads only there): execv with the arguments unchanged, so the output, the
// messages and the provenance are those of thermal. Returns only when thermal-fem is missing.
int forward_to_fem(int argc, char** argv) {
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  const fs::path fem = (ec ? fs::path(argv[0]) : self).parent_path() / gk::fem::kExecutable;
  std::vector<char*> args(argv, argv + argc);
  args.push_back(nullptr);
  execv(fem.c_str(), args.data());
  const std::string why = std::strerror(errno);
  fmt::print(stderr, "error: thermal {} runs in {}, expected beside thermal at {}: {} (fix: build it with make build, or "
                     "install it next to thermal)\n",
             argv[1], gk::fem::kExecutable, fem.string(), why);
  return 2;
}

// The config keys whose values are names, from their tables (gk/thermal_options.hpp).
std::string named_values_help() {
  std::string s = "Config keys with named values (--set KEY=VALUE):\n";
  for (const gk::ChoiceFamily& f : gk::thermal_choice_families()) s += fmt::format("  {:<22} {}\n", f.key, f.help());
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc > 1)
    for (const gk::fem::CommandInfo& c : gk::fem::kCommands)
      if (std::strcmp(argv[1], c.name) == 0) return gk::extra_rank() ? 0 : forward_to_fem(argc, argv);  // FEM: one rank
  return gk::guarded_main([&]() -> int {
    // under mpirun, ranks 1.. serve rank 0's AMG solves and stop here
    if (const int solver_rank_status = gk::join_solver_ranks(); solver_rank_status >= 0) return solver_rank_status;
    CLI::App app{"thermal: effective conductivity of a packing (modified Batchelor & O'Brien network)"};
    app.footer(named_values_help());
    std::vector<gk::Subcommand> commands{
        {"solve", "solve the steady network of one packing snapshot", gk::thermal_cli::add_solve},
        {"tensor",
         "effective conductivity tensor K of a fully periodic cell or a laterally periodic bed between plates "
         "(homogenisation)",
         gk::thermal_cli::add_tensor}};
    // The FEM commands run in thermal-fem (forwarded above); listed here for --help.
    for (const gk::fem::CommandInfo& c : gk::fem::kCommands) commands.push_back({c.name, c.description, nullptr});
    return gk::run_subcommands(app, commands, argc, argv);
  });
}
