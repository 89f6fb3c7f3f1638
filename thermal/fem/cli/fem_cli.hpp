#pragma once
// What each thermal-fem subcommand file provides (cmd_<id>.cpp), and what they share.
#include <CLI/CLI.hpp>

#include <string>

#include "gk/cli_parse.hpp"  // CommandRun
#include "gk/error.hpp"
#include "gk/path_guard.hpp"  // require_parent_dir: outputs are written at the end
#include "gk/fem_commands.hpp"

namespace gk::fem::cli {

// Runs the subcommand once the command line has parsed; argc/argv as typed (for provenance).
using Run = CommandRun;

// add_<id>(sub) for each line of GK_FEM_COMMANDS: adds the options to `sub` (created with the
// listed name and description) and returns what runs it.
#define GK_FEM_DECLARE_ADD(id, name, description) Run add_##id(CLI::App& sub);
GK_FEM_COMMANDS(GK_FEM_DECLARE_ADD)
#undef GK_FEM_DECLARE_ADD

}  // namespace gk::fem::cli
