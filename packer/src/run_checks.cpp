#include "gk/run_checks.hpp"

#include <algorithm>
#include <cmath>

namespace gk {

double interior_packing_fraction(const Snapshot& s, double margin) {
  const Container& c = s.container;
  double solid = 0;
  for (size_t i = 0; i < s.size(); ++i) {
    const Vec3& p = s.position[i];
    if (c.lateral_clearance(p) >= margin && p[2] >= c.z_bottom + margin && p[2] <= c.z_top - margin)
      solid += 4.0 / 3.0 * M_PI * std::pow(s.radius[i], 3);
  }
  double area = 0;
  if (c.kind == Container::Kind::Cylinder)
    area = c.radius > margin ? M_PI * std::pow(c.radius - margin, 2) : 0;
  else
    area = std::max(0.0, c.x_max - c.x_min - 2 * margin) * std::max(0.0, c.y_max - c.y_min - 2 * margin);
  const double volume = area * std::max(0.0, c.height() - 2 * margin);
  return volume > 0 ? solid / volume : 0;
}

}  // namespace gk
