#pragma once
// A packing a conforming FEM mesh can resolve: every pair either meets in a neck of at least
// neck_ratio r_ij (lens radius of the undeformed spheres) or is separated by a gas gap of at least
// gap_ratio r_ij. DEM packings have contacts of every size down to zero and near-contacts at any
// gap; their tiny necks and films would need elements far below the grain size. Grain radii are
// moved by the least amount that takes each such pair to the nearer side (a neck or a gap at the
// limit, with a 5 % margin), repeated until no pair is left; centres stay. The FEM and the
// network then see the same slightly changed packing.
#include <cstddef>

#include "gk/packing.hpp"

namespace gk {

struct MeshableLimits {
  double neck_ratio = 0.03;  // smallest neck a / r_ij
  double gap_ratio = 0.01;   // smallest surface gap h / r_ij
  // Necks below 0.4 r_ij (beyond, the lens is no longer a neck), gaps below half r_ij.
  bool valid() const { return neck_ratio > 0 && neck_ratio < 0.4 && gap_ratio > 0 && gap_ratio < 0.5; }
};

struct MeshableReport {
  size_t pairs_moved = 0;        // pair adjustments over all sweeps
  size_t grains_changed = 0;
  double max_radius_change = 0;  // |r' / r - 1|, largest over grains
  int sweeps = 0;
};

// Changes s.radius in place. Throws std::invalid_argument for limits that are not valid(), and
// std::runtime_error if 200 sweeps leave a pair in between (the limits are too wide for the packing).
MeshableReport make_meshable(Snapshot& s, const MeshableLimits& limits);

// Pairs of s that are neither a neck >= neck_ratio r_ij nor a gap >= gap_ratio r_ij.
size_t unmeshable_pairs(const Snapshot& s, const MeshableLimits& limits);

}  // namespace gk
