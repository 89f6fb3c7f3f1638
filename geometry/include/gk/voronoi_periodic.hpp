#pragma once
// CGAL's Periodic_3_regular_triangulation_3: a cross-check of radical_cells on a fully periodic
// cube, and the bench's comparison (periodic_cells_bench measures it 2.2-2.3 times slower than
// radical_cells' explicit copies on the same cube, and it needs a set dense enough for its
// 1-sheeted covering besides), so no stage calls it.
#include <optional>
#include <vector>

#include "gk/voronoi.hpp"

namespace gk {

// A fully periodic cube [0, side)^3, centres inside it. Empty when P3RT3 cannot take the set: a
// weight spread of side^2/64 or more, or too few grains for CGAL's 1-sheeted covering (it needs
// every empty orthosphere smaller than side/8).
std::optional<PowerCells> periodic_cube_power_cells(const std::vector<Vec3>& centre,
                                                    const std::vector<double>& weight,
                                                    double side);

// The same for grains in a Domain (centres wrapped into it); throws InputError unless the
// domain is a fully periodic cube that P3RT3 can take with these grains.
PowerCells periodic_cube_radical_cells(const Domain& d, const std::vector<Vec3>& position,
                                       const std::vector<double>& radius);

}  // namespace gk
