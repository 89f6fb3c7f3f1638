// Power cells in a periodic cube from CGAL's Periodic_3_regular_triangulation_3 (CGAL 5.5 takes
// cubic domains only): the cross-check of radical_cells' explicit periodic copies.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Periodic_3_regular_triangulation_3.h>
#include <CGAL/Periodic_3_regular_triangulation_traits_3.h>
#include <CGAL/Triangulation_cell_base_with_info_3.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>

#include <algorithm>
#include <limits>

#include "gk/voronoi_periodic.hpp"

#include "gk/error.hpp"
#include "power_face.hpp"

namespace gk {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Gt = CGAL::Periodic_3_regular_triangulation_traits_3<K>;
using DsVb = CGAL::Periodic_3_triangulation_ds_vertex_base_3<>;
using Vb0 = CGAL::Regular_triangulation_vertex_base_3<Gt, DsVb>;
using Vb = CGAL::Triangulation_vertex_base_with_info_3<uint32_t, Gt, Vb0>;
using DsCb = CGAL::Periodic_3_triangulation_ds_cell_base_3<>;
using Cb0 = CGAL::Regular_triangulation_cell_base_3<Gt, DsCb>;
// Power centre (in the cell's frame) and the cell's position in storage order.
struct CellInfo {
  Vec3 centre{0, 0, 0};
  size_t index = 0;
};
using Cb = CGAL::Triangulation_cell_base_with_info_3<CellInfo, Gt, Cb0>;
using Tds = CGAL::Triangulation_data_structure_3<Vb, Cb>;
using P3RT3 = CGAL::Periodic_3_regular_triangulation_3<Gt, Tds>;

template <class P>
Vec3 vec(const P& p) {
  return {p.x(), p.y(), p.z()};
}

// Power centre of every tetrahedron, in the frame of its own vertex offsets (computed once:
// CGAL's dual() of an edge recomputes it for every cell around the edge), and its index.
void store_power_centres(P3RT3& rt) {
  const auto centre = K().construct_weighted_circumcenter_3_object();
  size_t index = 0;
  for (auto c = rt.cells_begin(); c != rt.cells_end(); ++c)
    c->info() = {vec(centre(rt.point(c, 0), rt.point(c, 1), rt.point(c, 2), rt.point(c, 3))), index++};
}

// Whether the edge (c, i, j) is taken at c: no cell around it comes earlier in storage. (CGAL's
// edges_begin() decides by address, which follows the heap: another order in a Python process.)
bool first_at(const P3RT3& rt, P3RT3::Cell_handle c, int i, int j) {
  auto cc = rt.incident_cells(c, i, j), done = cc;
  do {
    if (cc->info().index < c->info().index) return false;
  } while (++cc != done);
  return true;
}

// The ring of power centres around the edge (c, i, j), in the frame of c.
void edge_ring(const P3RT3& rt, P3RT3::Cell_handle c, int i, int j, double side,
               std::vector<Vec3>& ring) {
  const auto v = c->vertex(i);
  const auto home = rt.periodic_point(c, i).second;
  ring.clear();
  auto cc = rt.incident_cells(c, i, j), done = cc;
  do {
    const auto shift = home - rt.periodic_point(cc, cc->index(v)).second;
    const Vec3& x = cc->info().centre;
    ring.push_back({x[0] + shift.x() * side, x[1] + shift.y() * side, x[2] + shift.z() * side});
  } while (++cc != done);
}

// Gives every vertex the index of its grain (CGAL's range insert takes bare weighted points)
// and returns the flags: kCellHidden for grains without a vertex. Empty if a vertex is no
// grain (a dummy point CGAL kept).
std::optional<std::vector<uint8_t>> attach_grains(P3RT3& rt, const std::vector<Vec3>& centre) {
  std::vector<std::pair<Vec3, uint32_t>> order(centre.size());
  for (size_t i = 0; i < centre.size(); ++i) order[i] = {centre[i], uint32_t(i)};
  std::sort(order.begin(), order.end());
  std::vector<uint8_t> flags(centre.size(), kCellHidden);
  for (auto v = rt.vertices_begin(); v != rt.vertices_end(); ++v) {
    const Vec3 p = vec(v->point().point());  // the inserted coordinates, unchanged
    const auto it = std::lower_bound(order.begin(), order.end(), std::make_pair(p, uint32_t(0)));
    if (it == order.end() || it->first != p) return std::nullopt;
    v->info() = it->second;
    flags[it->second] = 0;
  }
  return flags;
}

}  // namespace

std::optional<PowerCells> periodic_cube_power_cells(const std::vector<Vec3>& centre,
                                                    const std::vector<double>& weight,
                                                    double side) {
  const size_t n = centre.size();
  if (n == 0) return std::nullopt;
  const auto [w_min, w_max] = std::minmax_element(weight.begin(), weight.end());
  // Power cells do not change when all weights change by one amount: the smallest weight
  // becomes 0, which gives CGAL's precondition 0 <= w < side^2/64 the widest room.
  if (!(*w_max - *w_min < side * side / 64)) return std::nullopt;
  std::vector<Gt::Weighted_point_3> points;
  points.reserve(n);
  for (size_t i = 0; i < n; ++i)
    points.emplace_back(Gt::Point_3(centre[i][0], centre[i][1], centre[i][2]), weight[i] - *w_min);
  // Large-set insertion: CGAL starts from dummy points in the 1-sheeted covering and removes
  // them at the end (0.05 s at 500 grains, 1.2 s filling the 27-sheeted covering first; but
  // 3-12 s when the set is too sparse to keep that covering).
  P3RT3 rt(points.begin(), points.end(), Gt::Iso_cuboid_3(0, 0, 0, side, side, side), Gt(), true);
  points.clear();
  points.shrink_to_fit();
  // Still in the 27-sheeted covering: too few grains for the box.
  if (!rt.is_1_cover()) return std::nullopt;

  auto flags = attach_grains(rt, centre);
  if (!flags) return std::nullopt;
  PowerCells out;
  out.flags = std::move(*flags);
  out.volume.assign(n, 0.0);
  out.faces.assign(n, 0);
  store_power_centres(rt);
  std::vector<Vec3> ring;
  // In the 1-sheeted covering every edge of the flat torus is stored once; its end points and
  // ring come in the frame of the edge's cell, so copies across the box line up. The edges in
  // the order of CGAL's edges_begin(): cells in storage order, edges (0,1) (0,2) ... (2,3).
  for (auto c = rt.cells_begin(); c != rt.cells_end(); ++c)
    for (int a = 0; a < 3; ++a)
      for (int b = a + 1; b < 4; ++b) {
        if (!first_at(rt, c, a, b)) continue;
        const uint32_t i = c->vertex(a)->info(), j = c->vertex(b)->info();
        edge_ring(rt, c, a, b, side, ring);
        power_face::add_face(out, {vec(rt.point(c, a).point()), weight[i], int64_t(i), false},
                             {vec(rt.point(c, b).point()), weight[j], int64_t(j), false}, ring);
      }
  for (size_t i = 0; i < n; ++i)
    if (out.flags[i] & kCellHidden) out.volume[i] = std::numeric_limits<double>::quiet_NaN();
  return out;
}

PowerCells periodic_cube_radical_cells(const Domain& d, const std::vector<Vec3>& position,
                                       const std::vector<double>& radius) {
  const Vec3 lo = d.lower(), len = d.lengths();
  if (!(d.periodic(0) && d.periodic(1) && d.periodic(2) && len[0] == len[1] && len[1] == len[2] && len[0] > 0))
    throw InputError("", "container", "CGAL's periodic triangulation takes fully periodic cubes only",
                     "use radical_cells (explicit copies)");
  if (position.size() != radius.size() || position.empty())
    throw InputError("", "radius", "needs one radius per position and at least one grain");
  std::vector<Vec3> in_cube(position.size());  // CGAL's domain is [0, side)^3
  std::vector<double> weight(radius.size());
  for (size_t i = 0; i < position.size(); ++i) {
    for (int axis = 0; axis < 3; ++axis)
      in_cube[i][axis] = wrap_coordinate(wrap_coordinate(position[i][axis], lo[axis], len[axis]) - lo[axis], 0, len[axis]);
    weight[i] = radius[i] * radius[i];
  }
  if (auto cells = periodic_cube_power_cells(in_cube, weight, len[0])) return *cells;
  throw InputError("", "position",
                   "CGAL's periodic triangulation needs more grains for this box, or a weight spread below side^2/64",
                   "use radical_cells (explicit copies)");
}

}  // namespace gk
