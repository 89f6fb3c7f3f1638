#pragma once
// Writing the results of `packer run`: the packing (HDF5 + XDMF), the replayable LIGGGHTS
// script and a JSON sidecar with the per-snapshot facts the packing format has no field for.
#include <string>

#include "gk/run_config.hpp"
#include "gk/run_protocol.hpp"

namespace gk {

struct RunOutputPaths {
  std::string packing;   // X.h5
  std::string script;    // X.in
  std::string sidecar;   // X.run.json
  std::string work_dir;  // X.liggghts/ (plates, data files, screen log)
};
RunOutputPaths run_output_paths(const std::string& packing_path);

// Rank 0 only. Provenance config_text = the config followed by the LIGGGHTS script.
void write_run_outputs(const RunOutputPaths& paths, const RunConfig& c, RunResult& r, int ranks);

// Human-readable table of the snapshots and stage times.
std::string run_summary(const RunResult& r);

}  // namespace gk
