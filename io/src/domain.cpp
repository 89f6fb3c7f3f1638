#include "gk/domain.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace gk {

double minimum_image(double delta, double length) { return delta - length * std::round(delta / length); }

double wrap_coordinate(double x, double lo, double length) {
  const double w = x - length * std::floor((x - lo) / length);
  // Rounding can land a point a hair below lo on lo + length (lo's image) or just under lo.
  // NaN stays NaN, for the caller's check to see.
  return w >= lo + length || w < lo ? lo : w;
}

const char* plate_name(Plate p) { return p == Plate::Top ? "top" : "bottom"; }

std::optional<Plate> plate_from_name(const std::string& name) {
  if (name == "top") return Plate::Top;
  if (name == "bottom") return Plate::Bottom;
  return std::nullopt;
}

Domain Domain::cylinder(double cx, double cy, double r, double zb, double zt) {
  Domain d;
  d.shape = Shape::Cylinder;
  d.center_x = cx, d.center_y = cy, d.radius = r;
  d.z_bottom = zb, d.z_top = zt;
  return d;
}

Domain Domain::box(double x0, double x1, double y0, double y1, double zb, double zt) {
  Domain d;
  d.x_min = x0, d.x_max = x1, d.y_min = y0, d.y_max = y1;
  d.z_bottom = zb, d.z_top = zt;
  return d;
}

Domain Domain::laterally_periodic_box(double x0, double x1, double y0, double y1, double zb, double zt) {
  Domain d = box(x0, x1, y0, y1, zb, zt);
  d.periodic_axes = {true, true, false};
  return d;
}

Domain Domain::periodic_box(double x0, double x1, double y0, double y1, double z0, double z1) {
  Domain d = box(x0, x1, y0, y1, z0, z1);
  d.periodic_axes = {true, true, true};
  return d;
}

Vec3 Domain::lower() const {
  if (is_cylinder()) return {center_x - radius, center_y - radius, z_bottom};
  return {x_min, y_min, z_bottom};
}

Vec3 Domain::upper() const {
  if (is_cylinder()) return {center_x + radius, center_y + radius, z_top};
  return {x_max, y_max, z_top};
}

Vec3 Domain::lengths() const {
  const Vec3 lo = lower(), hi = upper();
  return {hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]};
}

double Domain::axis_x() const { return is_cylinder() ? center_x : 0.5 * (x_min + x_max); }
double Domain::axis_y() const { return is_cylinder() ? center_y : 0.5 * (y_min + y_max); }

double Domain::cross_section() const {
  if (is_cylinder()) return M_PI * radius * radius;
  return (x_max - x_min) * (y_max - y_min);
}

double Domain::inner_cross_section(double margin) const {
  if (is_cylinder()) return radius > margin ? M_PI * std::pow(radius - margin, 2) : 0;
  auto inner = [&](int axis, double length) { return periodic(axis) ? length : std::max(0.0, length - 2 * margin); };
  return inner(0, x_max - x_min) * inner(1, y_max - y_min);
}

double Domain::lateral_clearance(const Vec3& p) const {
  if (is_cylinder()) return radius - std::hypot(p[0] - center_x, p[1] - center_y);
  double c = std::numeric_limits<double>::infinity();
  if (!periodic(0)) c = std::min({c, p[0] - x_min, x_max - p[0]});
  if (!periodic(1)) c = std::min({c, p[1] - y_min, y_max - p[1]});
  return c;
}

double Domain::wall_clearance(const Vec3& p) const {
  const double lateral = lateral_clearance(p);
  return has_plates() ? std::min({p[2] - z_bottom, z_top - p[2], lateral}) : lateral;
}

bool Domain::contains(const Vec3& x, double tolerance) const {
  if (has_plates() && (x[2] < z_bottom - tolerance || x[2] > z_top + tolerance)) return false;
  return lateral_clearance(x) >= -tolerance;
}

double Domain::lateral_circumradius() const {
  return is_cylinder() ? radius : 0.5 * std::hypot(x_max - x_min, y_max - y_min);
}

double Domain::distance(const Vec3& p_i, const Vec3& p_j) const {
  const Vec3 d = displacement(p_i, p_j);
  return std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
}

Vec3 Domain::wrap(const Vec3& p) const {
  if (!any_periodic()) return p;
  const Vec3 lo = lower(), len = lengths();
  Vec3 w = p;
  for (int k = 0; k < 3; ++k)
    if (periodic(k)) w[k] = wrap_coordinate(p[k], lo[k], len[k]);
  return w;
}

std::string Domain::kind_name() const {
  if (is_cylinder()) return "cylinder";
  return any_periodic() ? "periodic-box" : "box";
}

std::string Domain::describe() const {
  char buf[128];
  const Vec3 len = lengths();
  if (is_cylinder()) {
    std::snprintf(buf, sizeof buf, "cylinder R=%.4g mm", radius * 1e3);
  } else if (!any_periodic()) {
    std::snprintf(buf, sizeof buf, "box %.4gx%.4g mm", len[0] * 1e3, len[1] * 1e3);
  } else {
    std::string axes;
    for (int k = 0; k < 3; ++k)
      if (periodic(k)) axes += "xyz"[k];
    std::snprintf(buf, sizeof buf, "periodic-box %.4gx%.4gx%.4g mm (%s)", len[0] * 1e3, len[1] * 1e3, len[2] * 1e3,
                  axes.c_str());
  }
  return buf;
}

}  // namespace gk
