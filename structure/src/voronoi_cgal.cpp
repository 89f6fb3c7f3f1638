// The only translation unit that includes CGAL: power cells from a 3-D regular triangulation.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Regular_triangulation_3.h>
#include <CGAL/Regular_triangulation_cell_base_3.h>
#include <CGAL/Regular_triangulation_vertex_base_3.h>
#include <CGAL/Triangulation_cell_base_with_info_3.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>

#include <cmath>
#include <limits>

#include "gk/voronoi.hpp"

namespace gk {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using WPoint = K::Weighted_point_3;

// Power centre of a tetrahedron and whether it lies in the container.
struct CellInfo {
  Vec3 centre{0, 0, 0};
  bool inside = true;
};

using Vb0 = CGAL::Regular_triangulation_vertex_base_3<K>;
using Vb = CGAL::Triangulation_vertex_base_with_info_3<uint32_t, K, Vb0>;
using Cb0 = CGAL::Regular_triangulation_cell_base_3<K, CGAL::Triangulation_cell_base_3<K>,
                                                    CGAL::Discard_hidden_points>;
using Cb = CGAL::Triangulation_cell_base_with_info_3<CellInfo, K, Cb0>;
using Tds = CGAL::Triangulation_data_structure_3<Vb, Cb>;
using Regular = CGAL::Regular_triangulation_3<K, Tds>;

Vec3 sub(const Vec3& a, const Vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

// Distance from site i to the radical plane of (i, j) along i->j: (D^2 + w_i - w_j) / (2D).
double radical_plane_offset(double distance, double w_i, double w_j) {
  return (distance * distance + w_i - w_j) / (2 * distance);
}

}  // namespace

PowerCells power_cells(const PowerSites& sites, const std::function<bool(const Vec3&)>& inside) {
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
    c->info().inside = inside(c->info().centre);
  }

  PowerCells out;
  out.volume.assign(n, 0.0);
  out.faces.assign(n, 0);
  out.flags.assign(n, kCellHidden);
  for (auto v = rt.finite_vertices_begin(); v != rt.finite_vertices_end(); ++v)
    if (v->info() < n) out.flags[v->info()] = 0;

  std::vector<Vec3> ring;
  for (auto e = rt.finite_edges_begin(); e != rt.finite_edges_end(); ++e) {
    const auto vi = e->first->vertex(e->second), vj = e->first->vertex(e->third);
    const uint32_t i = vi->info(), j = vj->info();
    if (i >= n && j >= n) continue;  // face between two images
    ring.clear();
    bool unbounded = false, outside = false;
    auto cc = rt.incident_cells(*e), done = cc;
    do {
      if (rt.is_infinite(cc)) {
        unbounded = true;
      } else {
        ring.push_back(cc->info().centre);
        outside |= !cc->info().inside;
      }
    } while (++cc != done);
    const uint8_t bad = (unbounded ? kCellUnbounded : 0) | (outside ? kCellOutside : 0);
    if (i < n) out.flags[i] |= bad;
    if (j < n) out.flags[j] |= bad;
    if (unbounded) continue;

    const Vec3& pi = sites.centre[i];
    const Vec3 d = sub(sites.centre[j], pi);
    const double distance = std::sqrt(dot(d, d));
    const Vec3 u = {d[0] / distance, d[1] / distance, d[2] / distance};
    // Planar convex polygon: its area is the vector area projected on the face normal u.
    Vec3 area_vec{0, 0, 0};
    for (size_t k = 1; k + 1 < ring.size(); ++k) {
      const Vec3 t = cross(sub(ring[k], ring[0]), sub(ring[k + 1], ring[0]));
      for (int a = 0; a < 3; ++a) area_vec[a] += 0.5 * t[a];
    }
    const double area = std::fabs(dot(area_vec, u));
    const double wi = sites.weight[i], wj = sites.weight[j];
    const double significant = 1e-10 * std::max(wi, wj);
    // Pyramid with the face as base and the site as apex: V = h A / 3 (signed h).
    if (i < n) {
      out.volume[i] += radical_plane_offset(distance, wi, wj) * area / 3;
      if (area > significant) {
        ++out.faces[i];
        if (j >= n) out.flags[i] |= kCellCutByWall;
      }
    }
    if (j < n) {
      out.volume[j] += radical_plane_offset(distance, wj, wi) * area / 3;
      if (area > significant) {
        ++out.faces[j];
        if (i >= n) out.flags[j] |= kCellCutByWall;
      }
    }
  }
  for (size_t i = 0; i < n; ++i)
    if (out.flags[i] & (kCellUnbounded | kCellHidden))
      out.volume[i] = std::numeric_limits<double>::quiet_NaN();
  return out;
}

}  // namespace gk
