#pragma once
// Radical (Laguerre / power) cells of the grains, weights r_i^2, closed by periodic copies and
// bounded by wall images.
#include <cstdint>
#include <functional>
#include <vector>

#include "gk/packing.hpp"

namespace gk {

// Why a grain's cell is not a full, interior cell (bit flags; 0 = full cell inside the domain).
enum CellFlag : uint8_t {
  kCellUnbounded = 1,  // on the convex hull of all sites: the cell reaches infinity
  kCellCutByWall = 2,  // shares a face with a wall image: a wall cuts the cell
  kCellOutside = 4,    // a cell vertex lies outside the domain
  kCellHidden = 8,     // no cell at all (power diagram hides the site)
  kCellShallowImages = 16,  // periodic copies may miss a neighbour (never returned: deepened)
};

// Sites of a power diagram: the first n_real are grains, the next n_periodic periodic copies of
// grains (their faces are no walls), the rest wall images of grains.
struct PowerSites {
  std::vector<Vec3> centre;
  std::vector<double> weight;  // r^2
  std::vector<uint32_t> origin;  // the grain each site is (a copy or an image of); may be empty
  size_t n_real = 0;
  size_t n_periodic = 0;
};

// A face of grain `grain`'s cell, recorded on request (power_cells(..., record_faces)). The
// other site is a grain (`other`, real when !other_copy), a periodic copy of grain `other`, or a
// wall image of grain `other` (other_wall). A face between two real grains is recorded once,
// from either of them; a face across a periodic boundary twice, once from each side, each time
// against the other grain's copy. So the faces of grain g are those with grain == g and those
// with other == g, !other_copy, !other_wall.
struct CellFace {
  uint32_t grain = 0;
  uint32_t other = 0;
  bool other_copy = false;
  bool other_wall = false;
  Vec3 grain_centre{0, 0, 0};  // the grain's centre as the triangulation had it (wrapped)
  Vec3 other_centre{0, 0, 0};  // the other site's centre (a copy's or an image's own position)
  double area = 0;
  uint32_t first_vertex = 0, n_vertices = 0;  // its polygon in PowerCells::face_vertices, in order
};

// Per real site. Volume is NaN when the cell is unbounded or hidden.
struct PowerCells {
  std::vector<double> volume;
  std::vector<int32_t> faces;  // faces of non-negligible area, wall faces included
  std::vector<uint8_t> flags;  // CellFlag bits
  std::vector<CellFace> face_list;  // only with record_faces: bounded faces of real grains
  std::vector<Vec3> face_vertices;
};

// CellFlag bits that a cell vertex (power centre x of a tetrahedron, power = its squared
// orthoradius) sets on every grain whose cell it is a vertex of; e.g. kCellOutside.
using VertexFlags = std::function<uint8_t(const Vec3& x, double power)>;

// The CGAL part: regular triangulation of the sites and the volumes of the dual cells.
// With `record_faces` (needs sites.origin) also the faces themselves.
PowerCells power_cells(const PowerSites& sites, const VertexFlags& vertex_flags, bool record_faces = false);

// The one place the sites of a domain are built: the grains (wrapped into the box on periodic
// axes), their periodic copies `depth` deep, then mirror images of both across every wall closer
// than `depth`: exact planes for the plates and walled box sides, a radial reflection for a
// cylinder mantle (whose cells are then cut by the tangent plane, slightly outside the mantle,
// and flagged anyway). `weight` = r^2.
PowerSites domain_sites(const Domain& d, const std::vector<Vec3>& position, const std::vector<double>& weight,
                        double depth);

// Radical cells of grains in a domain (walled, periodic along some axes, or a cylinder), the one
// path of every stage. Wall images reach `image_depth_diameters` largest diameters deep; periodic
// copies that deep too (at least one radius), deepened until every cell provably closes, so
// periodic axes give no wall faces and no kCellOutside. With record_faces the cells carry their
// faces (PowerCells::face_list), positions as used: wrapped into the box on periodic axes.
// Positions and radii must be finite and r > 0 (analyse_structure checks this). Throws
// InputError for no grains, sizes that differ or an axis without a positive length.
PowerCells radical_cells(const Domain& d, const std::vector<Vec3>& position, const std::vector<double>& radius,
                         double image_depth_diameters = 3.0, bool record_faces = false);
PowerCells radical_cells(const Snapshot& s, double image_depth_diameters = 3.0, bool record_faces = false);

}  // namespace gk
