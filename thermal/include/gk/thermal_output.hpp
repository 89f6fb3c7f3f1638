#pragma once
// Thermal results: HDF5 file (+ XDMF), one-line JSON summary, readable table.
#include <hdf5.h>

#include <string>
#include <vector>

#include "gk/packing.hpp"
#include "gk/thermal_solve.hpp"

namespace gk {

struct ResultProvenance {
  std::string packing_file, packing_snapshot, packing_generator, packing_git_revision,
      packing_created, packing_config_text, command_line;
};

// The /provenance group of a result file (solve or tensor): config, command, packing, tools.
void write_result_provenance(hid_t file, const ThermalConfig& config, const ResultProvenance& prov);
// Atomic write of RESULT.h5 and RESULT.xdmf (format "granular-keff/thermal-result").
void write_thermal_result(const std::string& path, const ThermalProblem& problem,
                          const std::vector<SolveResult>& results, const ResultProvenance& prov);
std::string summary_json(const ThermalProblem& problem, const std::vector<SolveResult>& results);
std::string summary_table(const ThermalProblem& problem, const std::vector<SolveResult>& results);
std::string thermal_tool_versions();  // project, HDF5, CHOLMOD, hypre

}  // namespace gk
