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
  kCellShallowImages = 16,  // periodic copies may miss a neighbour (never returned: deepened)
};

// Sites of a power diagram: the first n_real are grains, the next n_periodic periodic copies of
// grains (their faces are no walls), the rest wall images of grains.
struct PowerSites {
  std::vector<Vec3> centre;
  std::vector<double> weight;  // r^2
  size_t n_real = 0;
  size_t n_periodic = 0;
};

// Per real site. Volume is NaN when the cell is unbounded or hidden.
struct PowerCells {
  std::vector<double> volume;
  std::vector<int32_t> faces;  // faces of non-negligible area, wall faces included
  std::vector<uint8_t> flags;  // CellFlag bits
};

// CellFlag bits that a cell vertex (power centre x of a tetrahedron, power = its squared
// orthoradius) sets on every grain whose cell it is a vertex of; e.g. kCellOutside.
using VertexFlags = std::function<uint8_t(const Vec3& x, double power)>;

// The CGAL part: regular triangulation of the sites and the volumes of the dual cells.
PowerCells power_cells(const PowerSites& sites, const VertexFlags& vertex_flags);

// Appends the mirror images across the plane x_axis = plane of those of the first `count` sites
// that lie on the side `side` (+1: above the plane, -1: below) closer than `image_depth`.
void add_mirror_images(PowerSites& s, size_t count, int axis, double plane, int side,
                       double image_depth);

// Grains plus their mirror images across every wall closer than `image_depth` to the centre:
// exact planes for the plates and box sides, a radial reflection for a cylinder mantle (whose
// cells are then cut by the tangent plane, slightly outside the mantle, and flagged anyway).
PowerSites sites_with_wall_images(const Snapshot& s, double image_depth);

// Whether x is inside the container, allowing `tolerance` (m) beyond the walls.
bool inside_container(const Container& c, const Vec3& x, double tolerance);

// Radical cells of a snapshot; images reach `image_depth_diameters` largest diameters deep.
PowerCells radical_cells(const Snapshot& s, double image_depth_diameters = 3.0);

}  // namespace gk
