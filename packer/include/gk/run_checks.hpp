#pragma once
// Geometric checks of a DEM snapshot, done outside LIGGGHTS from positions and radii alone.
#include <functional>

#include "gk/packing.hpp"

namespace gk {

struct OverlapStats {
  double max_pair = 0;    // largest grain-grain overlap / diameter of the smaller grain
  double mean_pair = 0;   // over contacting pairs
  double max_plate = 0;   // largest grain-plate overlap / diameter
  size_t contacts = 0;
};

// Calls visit(i, j, centre distance) once for every pair of rows i < j whose spheres overlap
// (cell-list search, O(N)).
void for_each_overlapping_pair(const Snapshot& s, const std::function<void(size_t, size_t, double)>& visit);

// Cell-list search, O(N).
OverlapStats overlap_stats(const Snapshot& s);

// Packing fraction away from the walls: solid volume of the grains whose centres lie at least
// `margin` from the lateral wall and both plates, over that interior volume. The container
// fraction of a small bed is lowered by the looser layers along every wall; this one is not.
double interior_packing_fraction(const Snapshot& s, double margin);

}  // namespace gk
