#pragma once
// Radical (power) cells of a snapshot and the faces two grains (or a grain and a plate) share:
// the one geometry of the tessellation that the structure stage (volumes, phi_V) and the
// thermal stage (partitioned-bob: the gas a pair owns) both use.
#include "gk/packing.hpp"
#include "gk/voronoi.hpp"

namespace gk {

// Periodic copies along periodic axes, wall images (plates, box sides, cylinder mantle)
// elsewhere; `image_depth_diameters` as in radical_cells. With record_faces the cells carry
// their faces (PowerCells::face_list), positions as used: wrapped into the box on periodic axes.
PowerCells snapshot_radical_cells(const Snapshot& s, double image_depth_diameters = 3.0,
                                  bool record_faces = false);

}  // namespace gk
