// Power cells from a 3-D regular triangulation (CGAL; the periodic one: voronoi_periodic_cgal.cpp).
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Regular_triangulation_3.h>
#include <CGAL/Regular_triangulation_cell_base_3.h>
#include <CGAL/Regular_triangulation_vertex_base_3.h>
#include <CGAL/Triangulation_cell_base_with_info_3.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "gk/voronoi.hpp"
#include "power_face.hpp"

namespace gk {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using WPoint = K::Weighted_point_3;

// Power centre of a tetrahedron and the CellFlag bits it sets on the cells it is a vertex of.
struct CellInfo {
  Vec3 centre{0, 0, 0};
  uint8_t flags = 0;
  size_t index = 0;  // position in storage order
};

using Vb0 = CGAL::Regular_triangulation_vertex_base_3<K>;
using Vb = CGAL::Triangulation_vertex_base_with_info_3<uint32_t, K, Vb0>;
using Cb0 = CGAL::Regular_triangulation_cell_base_3<K, CGAL::Triangulation_cell_base_3<K>,
                                                    CGAL::Discard_hidden_points>;
using Cb = CGAL::Triangulation_cell_base_with_info_3<CellInfo, K, Cb0>;
using Tds = CGAL::Triangulation_data_structure_3<Vb, Cb>;
using Regular = CGAL::Regular_triangulation_3<K, Tds>;

// The face between sites i and j (one of them real), of area `area`, in out.face_list, seen
// from a real grain.
void record_face(PowerCells& out, const PowerSites& sites, uint32_t i, uint32_t j,
                 const std::vector<Vec3>& ring, double area) {
  if (sites.origin.size() != sites.centre.size())
    throw std::logic_error("power_cells: record_faces needs PowerSites::origin");
  const size_t n = sites.n_real, first_wall = n + sites.n_periodic;
  if (i >= n) std::swap(i, j);
  CellFace f;
  f.grain = i;
  f.other = sites.origin[j];
  f.other_copy = j >= n && j < first_wall;
  f.other_wall = j >= first_wall;
  f.grain_centre = sites.centre[i];
  f.other_centre = sites.centre[j];
  f.area = area;
  f.first_vertex = static_cast<uint32_t>(out.face_vertices.size());
  f.n_vertices = static_cast<uint32_t>(ring.size());
  out.face_vertices.insert(out.face_vertices.end(), ring.begin(), ring.end());
  out.face_list.push_back(f);
}

}  // namespace

PowerCells power_cells(const PowerSites& sites, const VertexFlags& vertex_flags, bool record_faces) {
  const size_t n_all = sites.centre.size(), n = sites.n_real;
  std::vector<std::pair<WPoint, uint32_t>> points;
  points.reserve(n_all);
  for (size_t i = 0; i < n_all; ++i) {
    const auto& p = sites.centre[i];
    points.emplace_back(WPoint(K::Point_3(p[0], p[1], p[2]), sites.weight[i]),
                        static_cast<uint32_t>(i));
  }
  Regular rt(points.begin(), points.end());  // spatially sorted insertion
  points.clear();
  points.shrink_to_fit();

  for (auto c = rt.finite_cells_begin(); c != rt.finite_cells_end(); ++c) {
    const auto w = rt.geom_traits().construct_weighted_circumcenter_3_object()(
        c->vertex(0)->point(), c->vertex(1)->point(), c->vertex(2)->point(),
        c->vertex(3)->point());
    c->info().centre = {w.x(), w.y(), w.z()};
    const auto& p0 = c->vertex(0)->point();
    const double power = power_face::power(c->info().centre, {p0.x(), p0.y(), p0.z()}, p0.weight());
    c->info().flags = vertex_flags(c->info().centre, power);
  }

  PowerCells out;
  out.volume.assign(n, 0.0);
  out.faces.assign(n, 0);
  out.flags.assign(n, kCellHidden);
  for (auto v = rt.finite_vertices_begin(); v != rt.finite_vertices_end(); ++v)
    if (v->info() < n) out.flags[v->info()] = 0;

  const size_t first_wall = n + sites.n_periodic;
  auto end = [&](uint32_t k) -> power_face::End {
    return {sites.centre[k], sites.weight[k], k < n ? int64_t(k) : -1, k >= first_wall};
  };
  std::vector<Vec3> ring;
  // Every finite edge once with the ring of cells around it, in the order of CGAL's
  // finite_edges() (so the volumes add up in the same order, bit for bit): cells in storage
  // order, edges (0,1) (0,2) (0,3) (1,2) (1,3) (2,3) of each, an edge taken at the incident
  // cell first in storage. finite_edges() circulates around every edge of every cell to find
  // that cell, and the ring needed a second circulation; here one circulation does both.
  // "First" goes by storage index, not by address as Cell_handle's < does: the addresses of
  // CGAL's blocks follow the heap (another order in a Python process than in the CLI's).
  size_t next_index = 0;
  for (auto c = rt.all_cells_begin(); c != rt.all_cells_end(); ++c) c->info().index = next_index++;
  for (auto c = rt.all_cells_begin(); c != rt.all_cells_end(); ++c)
    for (int a = 0; a < 3; ++a)
      for (int b = a + 1; b < 4; ++b) {
        const auto vi = c->vertex(a), vj = c->vertex(b);
        if (rt.is_infinite(vi) || rt.is_infinite(vj)) continue;
        const uint32_t i = vi->info(), j = vj->info();
        if (i >= n && j >= n) continue;  // face between two images
        ring.clear();
        bool unbounded = false, first_cell = true;
        uint8_t bad = 0;
        auto cc = rt.incident_cells(c, a, b), done = cc;
        do {
          const Regular::Cell_handle h = cc;
          if (h->info().index < c->info().index) {  // taken at that cell
            first_cell = false;
            break;
          }
          if (rt.is_infinite(h)) {
            unbounded = true;
          } else {
            ring.push_back(h->info().centre);
            bad |= h->info().flags;
          }
        } while (++cc != done);
        if (!first_cell) continue;
        if (unbounded) bad |= kCellUnbounded;
        if (i < n) out.flags[i] |= bad;
        if (j < n) out.flags[j] |= bad;
        if (unbounded) continue;
        const double area = power_face::add_face(out, end(i), end(j), ring);
        if (record_faces) record_face(out, sites, i, j, ring, area);
      }
  for (size_t i = 0; i < n; ++i)
    if (out.flags[i] & (kCellUnbounded | kCellHidden))
      out.volume[i] = std::numeric_limits<double>::quiet_NaN();
  return out;
}

}  // namespace gk
