// Radical cells in a (partly) periodic box: explicit periodic copies plus wall mirrors in the
// plain triangulation, or on request CGAL's periodic triangulation for a periodic cube.
#include "gk/voronoi_periodic.hpp"

#include "gk/domain.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "gk/error.hpp"

namespace gk {
namespace {

struct Axes {
  Vec3 lo, length;
  std::array<bool, 3> periodic;
};

bool is_periodic_cube(const Axes& a) {
  return a.periodic[0] && a.periodic[1] && a.periodic[2] && a.length[0] == a.length[1] &&
         a.length[1] == a.length[2];
}

// Appends copies of the sites so far, shifted by whole periods along `axis`, that land within
// `depth` of the box; for depth > length more than one period deep.
void add_periodic_copies(PowerSites& s, const Axes& a, int axis, double depth) {
  const double lo = a.lo[axis], hi = lo + a.length[axis];
  const int periods = int(std::ceil(depth / a.length[axis]));
  const size_t count = s.centre.size();
  for (size_t i = 0; i < count; ++i)
    for (int k = -periods; k <= periods; ++k) {
      Vec3 p = s.centre[i];  // copies: push_back may reallocate
      const double w = s.weight[i];
      p[axis] += k * a.length[axis];
      if (k != 0 && p[axis] >= lo - depth && p[axis] < hi + depth) {
        s.origin.push_back(s.origin[i]);
        s.centre.push_back(p);
        s.weight.push_back(w);
      }
    }
}

// Grains, then their periodic copies (every periodic axis in turn, so edge and corner copies
// come too), then mirror images of all of these across the walls of the other axes.
PowerSites sites_with_periodic_images(const std::vector<Vec3>& centre,
                                      const std::vector<double>& weight, const Axes& a,
                                      double depth) {
  PowerSites s;
  s.centre = centre;
  s.weight = weight;
  s.n_real = centre.size();
  s.origin.resize(centre.size());
  for (size_t i = 0; i < centre.size(); ++i) s.origin[i] = static_cast<uint32_t>(i);
  for (int axis = 0; axis < 3; ++axis)
    if (a.periodic[axis]) add_periodic_copies(s, a, axis, depth);
  s.n_periodic = s.centre.size() - s.n_real;
  for (int axis = 0; axis < 3; ++axis)
    if (!a.periodic[axis]) {
      const size_t count = s.centre.size();
      add_mirror_images(s, count, axis, a.lo[axis], +1, depth);
      add_mirror_images(s, count, axis, a.lo[axis] + a.length[axis], -1, depth);
    }
  return s;
}

// Distance from x to the nearest face, on a periodic axis, of the box grown by `depth`: every
// site left out lies at least this far from x.
double reach_of_copies(const Axes& a, const Vec3& x, double depth) {
  double reach = std::numeric_limits<double>::infinity();
  for (int axis = 0; axis < 3; ++axis)
    if (a.periodic[axis])
      reach = std::min({reach, x[axis] - (a.lo[axis] - depth),
                        a.lo[axis] + a.length[axis] + depth - x[axis]});
  return reach;
}

// A cell vertex x with squared orthoradius `power` is a vertex of the full periodic diagram
// when no left-out site j can be nearer in power: |x - p_j|^2 - w_j >= reach^2 - w_max >= power.
bool copies_suffice(double reach, double power, double w_max) {
  return reach > 0 && reach * reach >= power + w_max;
}

bool inside_walls(const Axes& a, const Vec3& x, double tolerance) {
  for (int axis = 0; axis < 3; ++axis)
    if (!a.periodic[axis] && (x[axis] < a.lo[axis] - tolerance ||
                              x[axis] > a.lo[axis] + a.length[axis] + tolerance))
      return false;
  return true;
}

// Copies this deep always suffice: a cell lies within half a period of its grain along a
// periodic axis (the grain's own copies bound it) and within the walls along the others, so
// its vertices have power + w_max <= the squared bound below, and reach >= depth - L/2.
double sure_depth(const Axes& a, double weight_spread) {
  double half_period = 0, bound2 = weight_spread;
  for (int axis = 0; axis < 3; ++axis) {
    const double span = a.periodic[axis] ? a.length[axis] / 2 : a.length[axis];
    bound2 += span * span;
    if (a.periodic[axis]) half_period = std::max(half_period, span);
  }
  return half_period + std::sqrt(bound2);
}

PowerCells cells_by_images(const std::vector<Vec3>& centre, const std::vector<double>& weight,
                           const Axes& a, double depth, bool record_faces) {
  const auto [w_min, w_max] = std::minmax_element(weight.begin(), weight.end());
  const double longest = *std::max_element(a.length.begin(), a.length.end());
  const double tolerance = 1e-9 * std::max(longest, 2 * std::sqrt(*w_max));  // as radical_cells
  const double enough = sure_depth(a, *w_max - *w_min);
  for (depth = std::min(depth, enough);; depth = std::min(2 * depth, enough)) {
    const PowerSites sites = sites_with_periodic_images(centre, weight, a, depth);
    PowerCells cells = power_cells(sites, [&](const Vec3& x, double power) -> uint8_t {
      return (inside_walls(a, x, tolerance) ? 0 : kCellOutside) |
             (copies_suffice(reach_of_copies(a, x, depth), power, *w_max) ? 0 : kCellShallowImages);
    }, record_faces);
    const bool shallow = std::any_of(cells.flags.begin(), cells.flags.end(),
                                     [](uint8_t f) { return f & kCellShallowImages; });
    if (!shallow) return cells;
    if (depth >= enough)  // only round-off or non-finite input gets here
      throw InputError("", "position", "periodic radical cells did not close at the sure depth",
                       "check for non-finite or coincident centres");
  }
}

Axes checked_axes(const PeriodicBox& box) {
  Axes a{box.lo, {}, box.periodic};
  for (int axis = 0; axis < 3; ++axis) {
    a.length[axis] = box.hi[axis] - box.lo[axis];
    if (!(a.length[axis] > 0) || !std::isfinite(a.length[axis]))
      throw InputError("", "box", "axis " + std::to_string(axis) + " has no positive finite length",
                       "give hi > lo on every axis");
  }
  return a;
}

}  // namespace

PowerCells periodic_radical_cells(const std::vector<Vec3>& position,
                                  const std::vector<double>& radius, const PeriodicBox& box,
                                  double image_depth_diameters, PeriodicRoute route,
                                  bool record_faces) {
  const Axes a = checked_axes(box);
  if (position.size() != radius.size() || position.empty())
    throw InputError("", "radius", "needs one radius per position and at least one grain");
  std::vector<Vec3> centre = position;
  for (auto& p : centre)
    for (int axis = 0; axis < 3; ++axis)
      if (a.periodic[axis]) p[axis] = wrap_coordinate(p[axis], a.lo[axis], a.length[axis]);
  std::vector<double> weight(radius.size());
  for (size_t i = 0; i < radius.size(); ++i) weight[i] = radius[i] * radius[i];

  // Auto takes explicit images for every box, periodic cubes included: periodic_cells_bench
  // measures CGAL's Periodic_3_regular_triangulation_3 2.2-2.3 times slower than explicit images
  // on the same periodic cube (55 296 grains, jittered FCC and uniform, one run; at 97 556
  // grains 4.7-5.8 s against 1.4-2.2 s, most of it P3RT3's insertion), and P3RT3 needs a set
  // dense enough for its 1-sheeted covering besides. The Periodic route stays as a cross-check.
  if (route == PeriodicRoute::Periodic) {
    if (record_faces)
      throw InputError("", "route", "faces are recorded on the images route only", "use PeriodicRoute::Auto");
    if (!is_periodic_cube(a))
      throw InputError("", "box", "CGAL's periodic triangulation takes fully periodic cubes only",
                       "use PeriodicRoute::Auto (explicit images)");
    std::vector<Vec3> in_cube = centre;  // CGAL's domain is [0, side)^3
    for (auto& p : in_cube)
      for (int axis = 0; axis < 3; ++axis)
        p[axis] = wrap_coordinate(p[axis] - a.lo[axis], 0, a.length[axis]);
    if (auto cells = periodic_cube_power_cells(in_cube, weight, a.length[0])) return *cells;
    throw InputError("", "position",
                     "CGAL's periodic triangulation needs more grains for this box, or a weight "
                     "spread below side^2/64", "use PeriodicRoute::Auto (explicit images)");
  }
  // At least one radius deep: the doubling in cells_by_images must start above zero.
  const double r_max = *std::max_element(radius.begin(), radius.end());
  return cells_by_images(centre, weight, a, std::max(image_depth_diameters * 2 * r_max, r_max), record_faces);
}

}  // namespace gk
