#pragma once
// Radical (power) cells of grains in a box that is periodic along some axes: on those axes
// periodic copies of the grains take the place of walls, so no cell is cut there (issue 13).
#include <array>
#include <optional>
#include <vector>

#include "gk/voronoi.hpp"

namespace gk {

// Axis-aligned box [lo, hi); a non-periodic axis has walls (mirror planes) at lo and hi.
struct PeriodicBox {
  Vec3 lo{0, 0, 0}, hi{0, 0, 0};
  std::array<bool, 3> periodic{true, true, true};
};

enum class PeriodicRoute {
  Auto,      // Images for every box: periodic_cells_bench measures P3RT3 ~2.2x slower
  Periodic,  // Periodic_3_regular_triangulation_3 only; throws InputError where it cannot run
  Images,    // periodic copies (and wall mirrors) in a plain Regular_triangulation_3
};

// Per-grain cells, as radical_cells returns them (volume, faces, flags). Periodic axes give no
// wall faces and no kCellOutside; walls on the other axes act as in radical_cells (mirror
// images `image_depth_diameters` largest diameters deep, at least one radius). On periodic axes
// the copies reach that deep too and are deepened until every cell is provably complete. A
// centre outside [lo, hi) on a periodic axis is wrapped into the box. Positions and radii must
// be finite and r > 0 (analyse_structure checks this). Throws InputError for an empty box,
// sizes that differ, or a route that cannot take the box.
PowerCells periodic_radical_cells(const std::vector<Vec3>& position,
                                  const std::vector<double>& radius, const PeriodicBox& box,
                                  double image_depth_diameters = 3.0,
                                  PeriodicRoute route = PeriodicRoute::Auto,
                                  bool record_faces = false);

// The CGAL route: a fully periodic cube [0, side)^3, centres inside it. Empty when P3RT3
// cannot take the set: a weight spread of side^2/64 or more, or too few grains for CGAL's
// 1-sheeted covering (it needs every empty orthosphere smaller than side/8).
std::optional<PowerCells> periodic_cube_power_cells(const std::vector<Vec3>& centre,
                                                    const std::vector<double>& weight,
                                                    double side);

}  // namespace gk
