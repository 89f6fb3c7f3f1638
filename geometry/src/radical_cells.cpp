// The one path to radical cells: sites for the Domain (periodic copies, plane mirrors, the
// cylinder mantle) built in one place, then CGAL's regular triangulation (voronoi_cgal.cpp).
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "gk/error.hpp"
#include "gk/voronoi.hpp"

namespace gk {
namespace {

// A copy or image of site k.
void add_site(PowerSites& s, const Vec3& c, double w, size_t k) {
  s.origin.push_back(s.origin[k]);
  s.centre.push_back(c);
  s.weight.push_back(w);
}

// Copies of the sites so far, shifted by whole periods along `axis`, that land within `depth`
// of the box; for depth > length more than one period deep.
void add_periodic_copies(PowerSites& s, double lo, double length, int axis, double depth) {
  const double hi = lo + length;
  const int periods = int(std::ceil(depth / length));
  const size_t count = s.centre.size();
  for (size_t i = 0; i < count; ++i)
    for (int k = -periods; k <= periods; ++k) {
      Vec3 p = s.centre[i];  // copies: push_back may reallocate
      const double w = s.weight[i];
      p[axis] += k * length;
      if (k != 0 && p[axis] >= lo - depth && p[axis] < hi + depth) add_site(s, p, w, i);
    }
}

// An image closer than 1e-9 r to its grain would nearly coincide with it: such a grain
// straddles the wall and is flagged through its cell vertices instead.
bool wants_image(double distance, double r, double image_depth) {
  return distance < image_depth && distance > 1e-9 * r;
}

// Mirrors across the plane x_axis = plane (their radical plane with the site) of those of the
// first `count` sites on the side `side` (+1: above, -1: below) closer than `depth`.
void add_mirror_images(PowerSites& s, size_t count, int axis, double plane, int side, double depth) {
  for (size_t i = 0; i < count; ++i) {
    Vec3 m = s.centre[i];
    const double w = s.weight[i];
    if (!wants_image(side * (m[axis] - plane), std::sqrt(w), depth)) continue;
    m[axis] = 2 * plane - m[axis];
    add_site(s, m, w, i);
  }
}

// Point at radial distance 2R - rho on the same azimuth: the radial reflection in the mantle.
Vec3 radial_reflection(const Vec3& p, const Domain& d) {
  const double dx = p[0] - d.center_x, dy = p[1] - d.center_y;
  const double rho = std::hypot(dx, dy);
  const double scale = (2 * d.radius - rho) / rho;
  return {d.center_x + dx * scale, d.center_y + dy * scale, p[2]};
}

// Distance from x to the nearest face, on a periodic axis, of the box grown by `depth`: every
// site left out lies at least this far from x (infinite without periodic axes). `lo` and `len`
// are d.lower() and d.lengths() (asked once: this runs for every cell vertex).
double reach_of_copies(const Domain& d, const Vec3& lo, const Vec3& len, const Vec3& x, double depth) {
  double reach = std::numeric_limits<double>::infinity();
  for (int axis = 0; axis < 3; ++axis)
    if (d.periodic(axis))
      reach = std::min({reach, x[axis] - (lo[axis] - depth), lo[axis] + len[axis] + depth - x[axis]});
  return reach;
}

// A cell vertex x with squared orthoradius `power` is a vertex of the full periodic diagram
// when no left-out site j can be nearer in power: |x - p_j|^2 - w_j >= reach^2 - w_max >= power.
bool copies_suffice(double reach, double power, double w_max) {
  return reach > 0 && reach * reach >= power + w_max;
}

// Copies this deep always suffice: a cell lies within half a period of its grain along a
// periodic axis (the grain's own copies bound it) and within the walls along the others, so
// its vertices have power + w_max <= the squared bound below, and reach >= depth - L/2.
double sure_depth(const Domain& d, double weight_spread) {
  const Vec3 len = d.lengths();
  double half_period = 0, bound2 = weight_spread;
  for (int axis = 0; axis < 3; ++axis) {
    const double span = d.periodic(axis) ? len[axis] / 2 : len[axis];
    bound2 += span * span;
    if (d.periodic(axis)) half_period = std::max(half_period, span);
  }
  return half_period + std::sqrt(bound2);
}

void check_input(const Domain& d, const std::vector<Vec3>& position, const std::vector<double>& radius) {
  if (position.size() != radius.size() || position.empty())
    throw InputError("", "radius", "needs one radius per position and at least one grain");
  const Vec3 len = d.lengths();
  for (int axis = 0; axis < 3; ++axis)
    if (!(len[axis] > 0) || !std::isfinite(len[axis]))
      throw InputError("", "container", "axis " + std::to_string(axis) + " has no positive finite length",
                       "give max > min on every axis");
}

}  // namespace

PowerSites domain_sites(const Domain& d, const std::vector<Vec3>& position, const std::vector<double>& weight,
                        double depth) {
  PowerSites s;
  s.n_real = position.size();
  s.centre.reserve(position.size());
  for (const Vec3& p : position) s.centre.push_back(d.wrap(p));
  s.weight = weight;
  s.origin.resize(position.size());
  for (size_t i = 0; i < position.size(); ++i) s.origin[i] = static_cast<uint32_t>(i);
  // Every periodic axis in turn, so edge and corner copies come too.
  const Vec3 lo = d.lower(), hi = d.upper(), len = d.lengths();
  for (int axis = 0; axis < 3; ++axis)
    if (d.periodic(axis)) add_periodic_copies(s, lo[axis], len[axis], axis, depth);
  s.n_periodic = s.centre.size() - s.n_real;
  // Walls mirror the grains and their copies (a mirror's mirror lies beyond both walls and
  // never bounds a cell inside them): the plates, then the walled sides or the mantle.
  const size_t count = s.centre.size();
  if (d.has_plates()) {
    add_mirror_images(s, count, 2, d.z_bottom, +1, depth);
    add_mirror_images(s, count, 2, d.z_top, -1, depth);
  }
  if (!d.is_cylinder()) {
    for (int axis = 0; axis < 2; ++axis)
      if (!d.periodic(axis)) {
        add_mirror_images(s, count, axis, lo[axis], +1, depth);
        add_mirror_images(s, count, axis, hi[axis], -1, depth);
      }
    return s;
  }
  for (size_t i = 0; i < count; ++i)
    if (wants_image(d.lateral_clearance(s.centre[i]), std::sqrt(s.weight[i]), depth))
      add_site(s, radial_reflection(s.centre[i], d), s.weight[i], i);
  return s;
}

PowerCells radical_cells(const Domain& d, const std::vector<Vec3>& position, const std::vector<double>& radius,
                         double image_depth_diameters, bool record_faces) {
  check_input(d, position, radius);
  std::vector<double> weight(radius.size());
  for (size_t i = 0; i < radius.size(); ++i) weight[i] = radius[i] * radius[i];
  const auto [w_min, w_max] = std::minmax_element(weight.begin(), weight.end());
  const double r_max = *std::max_element(radius.begin(), radius.end());
  // Vertices on a wall come out within round-off of it.
  const Vec3 len = d.lengths();
  const double tolerance = 1e-9 * std::max({len[0], len[1], len[2], 2 * r_max});
  double depth = image_depth_diameters * 2 * r_max;
  // Periodic copies are deepened until every cell provably closes (at least one radius deep,
  // for the doubling to start above zero); walls need no more than the depth asked.
  const double enough = sure_depth(d, *w_max - *w_min);
  if (d.any_periodic()) depth = std::min(std::max(depth, r_max), enough);
  const Vec3 lo = d.lower();
  const bool periodic = d.any_periodic();
  for (;; depth = std::min(2 * depth, enough)) {
    const PowerSites sites = domain_sites(d, position, weight, depth);
    PowerCells cells = power_cells(sites, [&](const Vec3& x, double power) -> uint8_t {
      return (d.contains(x, tolerance) ? 0 : kCellOutside) |
             (!periodic || copies_suffice(reach_of_copies(d, lo, len, x, depth), power, *w_max) ? 0 : kCellShallowImages);
    }, record_faces);
    const bool shallow = std::any_of(cells.flags.begin(), cells.flags.end(),
                                     [](uint8_t f) { return f & kCellShallowImages; });
    if (!shallow) return cells;
    if (depth >= enough)  // only round-off or non-finite input gets here
      throw InputError("", "position", "periodic radical cells did not close at the sure depth",
                       "check for non-finite or coincident centres");
  }
}

PowerCells radical_cells(const Snapshot& s, double image_depth_diameters, bool record_faces) {
  return radical_cells(s.container, s.position, s.radius, image_depth_diameters, record_faces);
}

}  // namespace gk
