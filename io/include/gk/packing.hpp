#pragma once
// The packing format shared by every stage (docs/packing-format.md).
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "gk/domain.hpp"

namespace gk {

// Mechanical facts of the DEM run that the thermal stage needs.
struct DemInfo {
  std::string material = "unknown";
  double youngs_modulus = 0;  // Pa, as used in the DEM (may be softened); 0 = unknown
  double poisson_ratio = 0;
  // Optional facts of the DEM state (packer run); 0 = not recorded (imports, lattices, old files).
  double soft_youngs_modulus = 0;   // Pa, fill / settle / vibration
  double stiff_youngs_modulus = 0;  // Pa, final compression
  double real_youngs_modulus = 0;   // Pa, the material's
  double plate_force = 0;           // N, top plate on the grains at the end
  double plate_pressure = 0;        // Pa, plate_force / cross-section
  double target_pressure = 0;       // Pa
  double max_overlap = 0;           // largest grain-grain overlap / diameter of the smaller grain
  double mean_overlap = 0;          // mean over contacting pairs, / diameter
  // Where the overlaps come from: "dem" (a DEM run at youngs_modulus, possibly softened, or
  // unknown: imports, old files) or "geometric" (placed by a generator, packer lattice: no DEM
  // to undo, so contact_radius = hertz-rescaled needs no modulus and rescales by 1).
  std::string overlaps = "dem";
};

struct Snapshot {
  std::string label;        // e.g. "settled", "compressed", "vibrated_0.50s"
  double sim_time = 0;      // simulated time, s
  std::vector<int64_t> id;
  std::vector<Vec3> position;  // m
  std::vector<double> radius;  // m
  std::vector<int32_t> material;  // optional, empty if single material
  std::vector<double> power;      // optional heat generated in each grain, W (empty: none recorded)
  Domain container;
  DemInfo dem;
  size_t size() const { return radius.size(); }
};

struct Provenance {
  std::string generator;      // e.g. "packer lattice", "packer import"
  std::string config_text;    // full text of the config or the command line
  int64_t seed = 0;
  std::string tool_versions;
  std::string git_revision;
  std::string created;        // ISO 8601 UTC
  int64_t mpi_ranks = 1;
};

struct PackingFile {
  Provenance provenance;
  std::vector<Snapshot> snapshots;
};

// Throws gk::InputError naming file, dataset and problem. Fields are named below `where`
// ("/snapshots/000/radius"), or bare ("radius") when `where` is empty.
void validate(const Snapshot& s, const std::string& file, const std::string& where);
// The container part of validate(): plate heights, the shape's bounds, periodicity, plate roles.
void validate_domain(const Domain& d, const std::string& file, const std::string& where);

// Reading validates every snapshot. `which` selects a snapshot by index ("0", "-1" = last)
// or by label; empty = last.
PackingFile read_packing(const std::string& path);
Snapshot read_snapshot(const std::string& path, const std::string& which = "");
Provenance read_provenance(const std::string& path);
// Atomic write of the HDF5 file plus an XDMF file next to it (same stem, .xdmf).
void write_packing(const std::string& path, const PackingFile& f);

// Packing fraction of the container (solid volume / container volume), no wall correction.
double container_packing_fraction(const Snapshot& s);

}  // namespace gk
