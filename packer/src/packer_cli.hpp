#pragma once
// What each packer subcommand file provides (cmd_<id>.cpp), and what they share.
#include <CLI/CLI.hpp>

#include <string>

#include "gk/cli_parse.hpp"
#include "gk/overlap.hpp"
#include "gk/packing.hpp"

namespace gk::packer {

// The DEM facts recorded with a lattice or an import, and its overlap limit.
struct DemOptions {
  std::string material = "unknown";
  double youngs = 0, poisson = 0;
  OverlapLimit overlap;
  DemInfo info() const { return {material, youngs, poisson}; }
};
// --material, --youngs-modulus, --poisson, --max-overlap, --allow-overlap.
void add_dem_options(CLI::App& c, DemOptions& o);

// One row per snapshot; the DEM columns are shown when the file records them (packer run).
void print_summary(const std::string& path, const PackingFile& f);

// MPI_Init, this rank and the rank count; rank 0 makes work_dir before any rank goes on.
struct MpiRanks {
  int rank = 0, ranks = 1;
};
MpiRanks start_mpi(const std::string& work_dir);

CommandRun add_lattice(CLI::App& sub);
CommandRun add_import(CLI::App& sub);
CommandRun add_info(CLI::App& sub);
CommandRun add_run(CLI::App& sub);
CommandRun add_cell(CLI::App& sub);
CommandRun add_tile(CLI::App& sub);
CommandRun add_heat_reference(CLI::App& sub);

}  // namespace gk::packer
