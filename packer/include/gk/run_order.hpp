#pragma once
// Order of a packer snapshot measured with the structure stage's own analysis (gk_structure:
// radical Voronoi phi_V, bond order S6), and the quasi-equilibrium rule of the vibration stage.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "gk/packing.hpp"

namespace gk {

struct SnapshotOrder {
  double mean_s6 = 0;           // interior grains (structure stage defaults); NaN if none
  double sem_s6 = 0;            // its standard error sd / sqrt(n) over those grains; NaN below 2
  double mean_phi_v = 0;
  double fraction_s6_ge_8 = 0;  // interior grains with S6 >= 8
  double ordered_fraction = 0;  // interior grains with S6 >= 10 (StructureOptions::ordered_s6)
  size_t interior = 0;
  double seconds = 0;           // wall time of the analysis
};

// analyse_structure with the default StructureOptions (those of `structure analyse`).
SnapshotOrder snapshot_order(const Snapshot& s);

// Standard error of the mean of v over the masked grains: sample sd / sqrt(n); NaN for n < 2.
double standard_error(const std::vector<double>& v, const std::vector<uint8_t>& mask);
// |now - before| / before; NaN when before is not positive or either is not finite.
double relative_change(double before, double now);
// The stopping rule: the mean S6 changed by less than `tolerance` (relative) between two
// snapshots a doubling of the vibration time apart. Never true for NaN.
bool s6_steady(double before, double now, double tolerance);

}  // namespace gk
