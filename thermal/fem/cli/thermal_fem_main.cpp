// thermal-fem: the finite-element commands of thermal (gmsh meshes, GetFEM assembles). Only
// this executable loads the FEM stack; `thermal unit ...` and `thermal chi-table ...` come here
// by execv with their arguments unchanged (thermal_main.cpp), so both spellings give the same
// output.
//
// A new subcommand (next: `cell`, 3-D FEM of periodic packings) is a file cmd_<id>.cpp with
// add_<id> (fem_cli.hpp) plus its registration line in GK_FEM_COMMANDS (gk/fem_commands.hpp);
// this main registers every line of that list and needs no change.
#include <CLI/CLI.hpp>

#include <vector>

#include "fem_cli.hpp"
#include "gk/cli_main.hpp"
#include "gk/cli_parse.hpp"

int main(int argc, char** argv) {
  return gk::guarded_main([&]() -> int {
    CLI::App app{"thermal-fem: finite-element contact units and the chi table of thermal (also run as thermal unit, "
                 "thermal chi-table)"};
    const std::vector<gk::Subcommand> commands{
#define GK_FEM_REGISTER(id, name, description) {name, description, gk::fem::cli::add_##id},
        GK_FEM_COMMANDS(GK_FEM_REGISTER)
#undef GK_FEM_REGISTER
    };
    return gk::run_subcommands(app, commands, argc, argv);
  });
}
