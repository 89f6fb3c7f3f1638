#include "gk/run_checks.hpp"

#include <algorithm>
#include <cmath>

#include "gk/pair.hpp"

namespace gk {

double interior_packing_fraction(const Snapshot& s, double margin) {
  const Domain& c = s.container;
  double solid = 0;
  for (size_t i = 0; i < s.size(); ++i) {
    const Vec3& p = s.position[i];
    if (c.wall_clearance(p) >= margin) solid += sphere_volume(s.radius[i]);
  }
  const double height = c.has_plates() ? std::max(0.0, c.height() - 2 * margin) : c.height();
  const double volume = c.inner_cross_section(margin) * height;
  return volume > 0 ? solid / volume : 0;
}

}  // namespace gk
