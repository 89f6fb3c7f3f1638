#pragma once
// The subcommands of thermal-fem, the one list both executables read. Header only, no FEM
// dependency: the light `thermal` includes it to list these commands in its --help and to hand
// them (by execv) to the thermal-fem beside it; thermal-fem registers them from it.
//
// Adding a subcommand: one line here, X(id, "name", "description"), and a file
// thermal/fem/cli/cmd_<id>.cpp that defines gk::fem::cli::Run add_<id>(CLI::App& sub) (see
// fem_cli.hpp); the build picks up every cli/cmd_*.cpp. Nothing else changes: thermal-fem
// registers it, and `thermal cell ...` forwards to it and is listed by `thermal --help`.
#define GK_FEM_COMMANDS(X)                                                                 \
  X(unit, "unit", "FEM contact unit of sec. 2.2: H_FEM, H_BOB and chi (eq. 2-4)")          \
  X(chi_table, "chi-table", "FEM units over the paper's grid; fit chi = a alpha^b (Fig. 3)")   \
  X(cell, "cell", "continuum FEM of a periodic packing: homogenised K / k_s per alpha, HS bounds")

namespace gk::fem {

struct CommandInfo {
  const char* name;
  const char* description;
};

inline constexpr CommandInfo kCommands[] = {
#define GK_FEM_COMMAND_INFO(id, name, description) {name, description},
    GK_FEM_COMMANDS(GK_FEM_COMMAND_INFO)
#undef GK_FEM_COMMAND_INFO
};

// The executable that runs them, beside `thermal`.
inline constexpr const char* kExecutable = "thermal-fem";

}  // namespace gk::fem
