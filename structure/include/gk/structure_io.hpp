#pragma once
// STRUCTURE.h5: per-grain structure fields next to copies of the grains (for ParaView via XDMF).
#include <string>
#include <vector>

#include "gk/packing.hpp"
#include "gk/structure.hpp"

namespace gk {

inline constexpr const char* kStructureFormat = "granular-keff/structure";

struct StructureFile {
  std::string path;
  std::string source_packing;  // absolute path of the packing analysed
  std::string snapshot;        // the snapshot's index in that file ("0", "1", ...)
  std::string label;
  double sim_time = 0;
  std::vector<int64_t> id;
  std::vector<Vec3> position;
  std::vector<double> radius;
  StructureResult result;      // options, per-grain fields and globals as written
};

// Atomic HDF5 write plus STRUCTURE.xdmf; provenance as in the packing format.
void write_structure(const std::string& path, const Snapshot& s, const StructureResult& r,
                     const Provenance& prov, const std::string& source_packing,
                     const std::string& snapshot_index);
StructureFile read_structure(const std::string& path);
// The analysed snapshot (container included), re-read from its packing file; `packing`
// overrides the recorded path. Throws InputError when the grains do not match.
Snapshot structure_snapshot(const StructureFile& f, const std::string& packing = "");

// A per-grain field by name (phi_V, volume, S6, q6, faces, contacts, gap_neighbours,
// interior, near_wall, cell_flags, radius); empty when unknown.
std::vector<double> structure_field(const StructureFile& f, const std::string& name);
std::vector<std::string> structure_field_names();

// The global means and the exclusion counts by the names the file, the JSON line and the Python
// module give them ("mean_phi_V", "grains_interior", ...), in output order.
std::vector<std::pair<const char*, double>> structure_global_values(const StructureGlobals& g);
std::vector<std::pair<const char*, size_t*>> structure_count_fields(ExclusionCounts& c);

// Readable multi-line summary and a one-line JSON summary of an analysis.
std::string structure_summary_text(const StructureResult& r);
std::string structure_summary_json(const StructureResult& r, const std::string& out_path);

}  // namespace gk
