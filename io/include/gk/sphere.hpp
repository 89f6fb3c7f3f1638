#pragma once
// Volumes of a grain, once for every stage.
#include <cmath>

namespace gk {

// 4/3 pi r^3, as (4/3 pi) r r r: the form every stage's results were computed with.
inline double sphere_volume(double r) { return 4.0 / 3.0 * M_PI * r * r * r; }

// The cap of a sphere of radius r beyond a plane at distance d from its centre (0 for d >= r):
// pi h^2 (3r - h) / 3 with h = r - d.
inline double sphere_cap_volume(double r, double d) {
  if (d >= r) return 0;
  const double h = r - d;
  return M_PI * h * h * (3 * r - h) / 3;
}

}  // namespace gk
