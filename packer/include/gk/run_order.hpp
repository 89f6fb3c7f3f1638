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

// Mean S6 of a bed that has ordered: half of its range 0 .. 12 (the paper's "ordered" grains
// have S6 >= 8; a random bed has ~0.6 compressed, ~1 after 1 s of vibration).
constexpr double kOrderedMeanS6 = 6.0;

// The quasi-equilibrium rule (issue 23) on the mean S6 after first_duration x 2^k s of vibration,
// k = 0 .. n (`series`, n >= 1): the bed is steady at the last entry when its last doubling
// changed S6 by less than `tolerance` (s6_steady) and either the bed has ordered (S6 >=
// kOrderedMeanS6) or the doubling before was below the tolerance too. One flat doubling of a
// random bed is an induction period, not a plateau: periodic D40 beds went +4.5 % and +3.0 %
// from 1 to 2 s, then +33 % and +30 % from 2 to 4 s.
enum class SteadyBy { NotYet, Ordered, TwoDoublings };
SteadyBy s6_quasi_equilibrium(const std::vector<double>& series, double tolerance);

}  // namespace gk
