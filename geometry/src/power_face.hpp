#pragma once
// One face of a power diagram and its share of the two cells: the arithmetic shared by the
// plain (voronoi_cgal.cpp) and the periodic (voronoi_periodic_cgal.cpp) triangulations.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "gk/vec3.hpp"
#include "gk/voronoi.hpp"

namespace gk::power_face {

using gk::cross;
using gk::dot;
using gk::sub;

// Power of x with respect to a site: |x - c|^2 - w (the squared orthoradius for a vertex).
inline double power(const Vec3& x, const Vec3& centre, double weight) {
  const Vec3 d = sub(x, centre);
  return dot(d, d) - weight;
}

// Distance from site i to the radical plane of (i, j) along i->j: (D^2 + w_i - w_j) / (2D).
inline double radical_plane_offset(double distance, double w_i, double w_j) {
  return (distance * distance + w_i - w_j) / (2 * distance);
}

// Area of the planar convex polygon `ring` (vertices in order) with unit normal u: its vector
// area projected on u.
inline double polygon_area(const std::vector<Vec3>& ring, const Vec3& u) {
  Vec3 area_vec{0, 0, 0};
  for (size_t k = 1; k + 1 < ring.size(); ++k) {
    const Vec3 t = cross(sub(ring[k], ring[0]), sub(ring[k + 1], ring[0]));
    for (int a = 0; a < 3; ++a) area_vec[a] += 0.5 * t[a];
  }
  return std::fabs(dot(area_vec, u));
}

// One site of a face: `grain` is the cell it bounds in PowerCells (-1: an image, no cell of
// ours); `wall` says the site is a wall image.
struct End {
  Vec3 centre;
  double weight;
  int64_t grain;
  bool wall;
};

// A bounded face between sites a and b (ring = its vertices in order): their distance, its area
// and whether it counts (not a degenerate sliver).
struct Measure {
  double distance;
  double area;
  bool counted;
};

inline Measure measure(const End& a, const End& b, const std::vector<Vec3>& ring) {
  const Vec3 d = sub(b.centre, a.centre);
  const double distance = std::sqrt(dot(d, d));
  const Vec3 u = {d[0] / distance, d[1] / distance, d[2] / distance};
  const double area = polygon_area(ring, u);
  return {distance, area, area > 1e-10 * std::max(a.weight, b.weight)};
}

// Self's share of the face: the pyramid with the face as base and the site as apex, V = h A / 3
// (signed h).
inline double pyramid(const End& self, const End& other, const Measure& f) {
  return radical_plane_offset(f.distance, self.weight, other.weight) * f.area / 3;
}

inline void add_to_cell(PowerCells& out, const End& self, const End& other, const Measure& f) {
  if (self.grain < 0) return;
  out.volume[self.grain] += pyramid(self, other, f);
  if (!f.counted) return;
  ++out.faces[self.grain];
  if (other.wall) out.flags[self.grain] |= kCellCutByWall;
}

// Adds the bounded face between a and b (ring = its vertices in order) to their cells; returns
// its area.
inline double add_face(PowerCells& out, const End& a, const End& b, const std::vector<Vec3>& ring) {
  const Measure f = measure(a, b, ring);
  add_to_cell(out, a, b, f);
  add_to_cell(out, b, a, f);
  return f.area;
}

}  // namespace gk::power_face
