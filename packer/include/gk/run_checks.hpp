#pragma once
// Geometric checks of a DEM snapshot, done outside LIGGGHTS from positions and radii alone.
#include "gk/overlap.hpp"  // overlap_stats, for_each_overlapping_pair
#include "gk/packing.hpp"

namespace gk {

// Packing fraction away from the walls: solid volume of the grains whose centres lie at least
// `margin` from the lateral wall and both plates, over that interior volume. The container
// fraction of a small bed is lowered by the looser layers along every wall; this one is not.
double interior_packing_fraction(const Snapshot& s, double margin);

}  // namespace gk
