#pragma once
// Radical (Laguerre / power) cells of the grains, weights r_i^2, bounded by wall images.
#include <cstdint>
#include <functional>
#include <vector>

#include "gk/packing.hpp"

namespace gk {

// Why a grain's cell is not a full, interior cell (bit flags; 0 = full cell inside the container).
enum CellFlag : uint8_t {
  kCellUnbounded = 1,  // on the convex hull of all sites: the cell reaches infinity
  kCellCutByWall = 2,  // shares a face with a wall image: the container cuts the cell
  kCellOutside = 4,    // a cell vertex lies outside the container
  kCellHidden = 8,     // no cell at all (power diagram hides the site)
};

// Sites of a power diagram: the first n_real are grains, the rest wall images of grains.
struct PowerSites {
  std::vector<Vec3> centre;
  std::vector<double> weight;  // r^2
  size_t n_real = 0;
};

// Per real site. Volume is NaN when the cell is unbounded or hidden.
struct PowerCells {
  std::vector<double> volume;
  std::vector<int32_t> faces;  // faces of non-negligible area, wall faces included
  std::vector<uint8_t> flags;  // CellFlag bits
};

// The CGAL part: regular triangulation of the sites and the volumes of the dual cells.
// `inside(x)` says whether a cell vertex x lies in the container.
PowerCells power_cells(const PowerSites& sites, const std::function<bool(const Vec3&)>& inside);

// Grains plus their mirror images across every wall closer than `image_depth` to the centre:
// exact planes for the plates and box sides, a radial reflection for a cylinder mantle (whose
// cells are then cut by the tangent plane, slightly outside the mantle, and flagged anyway).
PowerSites sites_with_wall_images(const Snapshot& s, double image_depth);

// Whether x is inside the container, allowing `tolerance` (m) beyond the walls.
bool inside_container(const Container& c, const Vec3& x, double tolerance);

// Radical cells of a snapshot; images reach `image_depth_diameters` largest diameters deep.
PowerCells radical_cells(const Snapshot& s, double image_depth_diameters = 3.0);

}  // namespace gk
