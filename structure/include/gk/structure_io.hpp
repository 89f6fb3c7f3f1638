#pragma once
// STRUCTURE.h5: per-grain structure fields next to copies of the grains (for ParaView via XDMF).
#include <string>
#include <variant>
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

// Where a per-grain field's values live: the grains' own radius, or a GrainStructure member.
struct GrainRadius {};
using FloatColumn = std::vector<double> GrainStructure::*;
using CountColumn = std::vector<int32_t> GrainStructure::*;  // every Int32 field is a count
struct ByteColumn {
  std::vector<uint8_t> GrainStructure::*member;
  int max;  // 1: a yes/no flag; 255: a bit set
};
struct StructureField {
  const char* name;  // /grains/<name>, the XDMF attribute, `structure map --field`, Python
  const char* unit;  // the dataset's "unit" attribute; "" when dimensionless
  std::variant<GrainRadius, FloatColumn, CountColumn, ByteColumn> column;
  const char* description;
};
// The per-grain fields of STRUCTURE.h5 in file order: the one list the writer, the reader, the
// XDMF file, `structure map --field` and the Python module follow.
inline const StructureField kStructureFields[] = {
    {"radius", "m", GrainRadius{}, "Grain radius, m."},
    {"volume", "m^3", &GrainStructure::volume, "Radical cell volume per grain, m^3 (NaN: unbounded or hidden)."},
    {"phi_V", "", &GrainStructure::phi_v, "Local packing fraction (4/3 pi r^3) / V per grain."},
    {"faces", "", &GrainStructure::faces, "Cell faces per grain (Voronoi neighbours and walls)."},
    {"cell_flags", "", ByteColumn{&GrainStructure::cell_flags, 255}, "CellFlag bits per grain (0: a clean cell)."},
    {"near_wall", "", ByteColumn{&GrainStructure::near_wall, 1},
     "Per grain: centre within wall_exclusion diameters of a wall."},
    {"interior", "", ByteColumn{&GrainStructure::interior, 1},
     "Per grain: used in the means (clean cell, away from walls)."},
    {"S6", "", &GrainStructure::s6, "Ordered bonds per grain (d6 above the threshold)."},
    {"q6", "", &GrainStructure::q6, "Bond-orientational order q6 per grain."},
    {"contacts", "", &GrainStructure::contacts, "Overlapping neighbours per grain."},
    {"gap_neighbours", "", &GrainStructure::gap_neighbours, "Neighbours with 0 < h <= gap_epsilon r_ij per grain."},
};

// A per-grain field of kStructureFields by name, as doubles; empty when unknown.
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
