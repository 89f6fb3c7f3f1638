#pragma once
// Structure stage: per-grain radical-cell volume, phi_V, S6, q6, contacts; global means.
#include <cstdint>
#include <string>
#include <vector>

#include "gk/overlap.hpp"
#include "gk/packing.hpp"

namespace gk {

struct StructureOptions {
  double s6_threshold = 0.7;            // d6 above this counts as an ordered bond
  double gap_epsilon = 0.5;             // gap neighbours: h <= eps * r_ij (thermal cutoff)
  double wall_exclusion_diameters = 1;  // grains this close (own diameters) to a wall are not interior
  double image_depth_diameters = 3;     // wall images of grains this close (largest diameters)
  int ordered_s6 = 10;                  // S6 >= this counts as ordered
  OverlapLimit overlap;                 // pair / plate overlaps beyond it are refused
};

struct GrainStructure {
  std::vector<double> volume;          // radical cell volume V_i, m^3 (NaN: unbounded/hidden)
  std::vector<double> phi_v;           // (4/3 pi r^3) / V_i
  std::vector<int32_t> faces;          // cell faces (Voronoi neighbours incl. walls)
  std::vector<uint8_t> cell_flags;     // CellFlag bits (gk/voronoi.hpp)
  std::vector<uint8_t> near_wall;      // centre within wall_exclusion_diameters of a wall
  std::vector<uint8_t> interior;       // neither flagged nor near a wall: used in global means
  std::vector<int32_t> s6;
  std::vector<double> q6;
  std::vector<int32_t> contacts;       // overlap > 0
  std::vector<int32_t> gap_neighbours; // 0 < h <= eps r_ij
};

// Why grains are excluded from the global means (a grain may count under several reasons).
struct ExclusionCounts {
  size_t unbounded = 0, cut_by_wall = 0, outside = 0, hidden = 0, near_wall = 0;
  size_t excluded = 0, interior = 0;
};

struct StructureGlobals {
  size_t grains = 0;
  double container_packing_fraction = 0;  // solid volume / container volume
  double mean_phi_v = 0, mean_s6 = 0, mean_q6 = 0;  // over interior grains
  double ordered_fraction = 0;            // interior grains with S6 >= ordered_s6
  double mean_coordination = 0;           // contacts per interior grain
  double mean_gap_neighbours = 0;
  ExclusionCounts counts;
};

struct StructureResult {
  StructureOptions options;
  GrainStructure grains;
  StructureGlobals globals;
};

// Wall seconds of the phases of analyse_structure, in the order they run; `total` is the whole call.
struct StructurePhases {
  double neighbours = 0;  // the one neighbour query (12 nearest + thermal links)
  double checks = 0;      // coincident centres, pair and plate overlaps
  double cells = 0;       // wall images or periodic copies + CGAL regular triangulation + volumes
  double bond_order = 0;  // q6, S6
  double per_grain = 0;   // phi_V, contacts, exclusions and global means
  double total = 0;
};

// Throws gk::InputError (naming `source` and the field) for fewer than 13 grains, non-finite
// positions or radii, coincident centres, and overlaps beyond `o.overlap`. `phases`, when
// given, receives the phase times.
StructureResult analyse_structure(const Snapshot& s, const StructureOptions& o = {},
                                  const std::string& source = "",
                                  StructurePhases* phases = nullptr);

// How a caller spells the options in its messages: the CLI's "--gap-epsilon", Python's "gap_epsilon".
enum class OptionSpelling { Cli, Python };

// Options that cannot mean anything are refused before any work: InputError naming the option.
void check_structure_options(const StructureOptions& o, OptionSpelling spelling = OptionSpelling::Cli);
// An analysis whose wall exclusion leaves no interior grain for the means is refused (InputError
// naming `source` and the wall-exclusion option).
void check_interior_left(const StructureResult& r, const std::string& source,
                         OptionSpelling spelling = OptionSpelling::Cli);

// Centre distance to the nearest wall: plates and lateral wall.
double wall_distance(const Domain& c, const Vec3& p);
// phi_V,i = (4/3 pi r_i^3) / V_i (radical cell when radii differ).
double voronoi_packing_fraction(double radius, double cell_volume);

}  // namespace gk
