// Wall images bound the radical cells of near-wall grains by the container itself.
#include <algorithm>
#include <cmath>

#include "gk/voronoi.hpp"

namespace gk {
namespace {

// A copy or image of site k.
void add_site(PowerSites& s, const Vec3& c, double w, size_t k) {
  if (!s.origin.empty()) s.origin.push_back(s.origin[k]);
  s.centre.push_back(c);
  s.weight.push_back(w);
}

// Mirror of p across the plane x_axis = plane (the radical plane of p and its image).
Vec3 mirror(const Vec3& p, int axis, double plane) {
  Vec3 m = p;
  m[axis] = 2 * plane - p[axis];
  return m;
}

// Point at radial distance 2R - rho on the same azimuth: the radial reflection in the mantle.
Vec3 radial_reflection(const Vec3& p, const Container& c) {
  const double dx = p[0] - c.center_x, dy = p[1] - c.center_y;
  const double rho = std::hypot(dx, dy);
  const double scale = (2 * c.radius - rho) / rho;
  return {c.center_x + dx * scale, c.center_y + dy * scale, p[2]};
}

// An image closer than 1e-9 r to its grain would nearly coincide with it: such a grain
// straddles the wall and is flagged through its cell vertices instead.
bool wants_image(double distance, double r, double image_depth) {
  return distance < image_depth && distance > 1e-9 * r;
}

}  // namespace

void add_mirror_images(PowerSites& s, size_t count, int axis, double plane, int side,
                       double image_depth) {
  for (size_t i = 0; i < count; ++i) {
    const Vec3 p = s.centre[i];
    const double w = s.weight[i];
    if (wants_image(side * (p[axis] - plane), std::sqrt(w), image_depth))
      add_site(s, mirror(p, axis, plane), w, i);
  }
}

PowerSites sites_with_wall_images(const Snapshot& s, double image_depth) {
  PowerSites out;
  out.n_real = s.size();
  out.centre = s.position;
  out.weight.reserve(s.size());
  for (double r : s.radius) out.weight.push_back(r * r);
  out.origin.resize(s.size());
  for (size_t i = 0; i < s.size(); ++i) out.origin[i] = static_cast<uint32_t>(i);
  const Container& c = s.container;
  const size_t n = s.size();
  add_mirror_images(out, n, 2, c.z_bottom, +1, image_depth);
  add_mirror_images(out, n, 2, c.z_top, -1, image_depth);
  if (!c.is_cylinder()) {
    // walls only: a periodic axis has no wall to mirror across (periodic_radical_cells)
    if (!c.periodic(0)) add_mirror_images(out, n, 0, c.x_min, +1, image_depth);
    if (!c.periodic(0)) add_mirror_images(out, n, 0, c.x_max, -1, image_depth);
    if (!c.periodic(1)) add_mirror_images(out, n, 1, c.y_min, +1, image_depth);
    if (!c.periodic(1)) add_mirror_images(out, n, 1, c.y_max, -1, image_depth);
    return out;
  }
  for (size_t i = 0; i < n; ++i)
    if (wants_image(c.lateral_clearance(s.position[i]), s.radius[i], image_depth))
      add_site(out, radial_reflection(s.position[i], c), out.weight[i], i);
  return out;
}

bool inside_container(const Container& c, const Vec3& x, double tolerance) {
  if (x[2] < c.z_bottom - tolerance || x[2] > c.z_top + tolerance) return false;
  return c.lateral_clearance(x) >= -tolerance;
}

PowerCells radical_cells(const Snapshot& s, double image_depth_diameters, bool record_faces) {
  const double r_max = *std::max_element(s.radius.begin(), s.radius.end());
  const PowerSites sites = sites_with_wall_images(s, image_depth_diameters * 2 * r_max);
  // Vertices on a wall come out within round-off of it.
  const double tolerance = 1e-9 * std::max(s.container.height(), 2 * r_max);
  return power_cells(sites, [&](const Vec3& x, double) -> uint8_t {
    return inside_container(s.container, x, tolerance) ? 0 : kCellOutside;
  }, record_faces);
}

}  // namespace gk
