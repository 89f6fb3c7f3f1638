// Power cells in a periodic cube from CGAL's Periodic_3_regular_triangulation_3 (CGAL 5.5 takes
// cubic domains only; voronoi_periodic.cpp sends other boxes to explicit images).
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Periodic_3_regular_triangulation_3.h>
#include <CGAL/Periodic_3_regular_triangulation_traits_3.h>
#include <CGAL/Triangulation_cell_base_with_info_3.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>

#include <algorithm>
#include <limits>

#include "gk/voronoi_periodic.hpp"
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
using Cb = CGAL::Triangulation_cell_base_with_info_3<Vec3, Gt, Cb0>;  // power centre, cell's frame
using Tds = CGAL::Triangulation_data_structure_3<Vb, Cb>;
using P3RT3 = CGAL::Periodic_3_regular_triangulation_3<Gt, Tds>;

template <class P>
Vec3 vec(const P& p) {
  return {p.x(), p.y(), p.z()};
}

// Power centre of every tetrahedron, in the frame of its own vertex offsets (computed once:
// CGAL's dual() of an edge recomputes it for every cell around the edge).
void store_power_centres(P3RT3& rt) {
  const auto centre = K().construct_weighted_circumcenter_3_object();
  for (auto c = rt.cells_begin(); c != rt.cells_end(); ++c)
    c->info() = vec(centre(rt.point(c, 0), rt.point(c, 1), rt.point(c, 2), rt.point(c, 3)));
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
    const Vec3& x = cc->info();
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
  // ring come in the frame of the edge's cell, so copies across the box line up.
  for (auto e = rt.edges_begin(); e != rt.edges_end(); ++e) {
    const auto c = e->first;
    const uint32_t i = c->vertex(e->second)->info(), j = c->vertex(e->third)->info();
    edge_ring(rt, c, e->second, e->third, side, ring);
    power_face::add_face(out, {vec(rt.point(c, e->second).point()), weight[i], int64_t(i), false},
                         {vec(rt.point(c, e->third).point()), weight[j], int64_t(j), false}, ring);
  }
  for (size_t i = 0; i < n; ++i)
    if (out.flags[i] & kCellHidden) out.volume[i] = std::numeric_limits<double>::quiet_NaN();
  return out;
}

}  // namespace gk
