#pragma once
// Test helper: a RESULT.h5 written through io's thermal-result primitives, without a solve.
#include <string>
#include <vector>

#include "gk/grain_tensor.hpp"
#include "gk/h5.hpp"
#include "gk/packing.hpp"

namespace gk::test {

inline void write_thermal_result(const std::string& path, const Snapshot& s,
                                 const std::vector<ThermalSolve>& solves) {
  h5::Handle f = create_thermal_result(path, s, solves.size());
  for (size_t k = 0; k < solves.size(); ++k) write_thermal_solve(f.id(), k, solves[k]);
}

// A perfect SC column network between plates at z_bottom (cold, 0 K) and z_top (hot, 1 K):
// every column carries H; grain-grain units have resistance R, grain-plate units wall_ratio R.
// Grain k of a column (k = 0 at the bottom) sits at T = H (wall_ratio R + k R).
inline ThermalSolve sc_column_solve(const Snapshot& s, int nz, double wall_ratio, double k_s) {
  const double r = s.radius[0];
  const double R = 1.0 / (2 * wall_ratio + (nz - 1));  // with H = 1 W: total drop 1 K
  const double H = 1.0;
  ThermalSolve t;
  t.gas_pressure = 1e5;
  t.k_s = k_s;
  t.alpha_mean = 10;
  const size_t n = s.size();
  const double columns = double(n) / nz;
  t.gradient = H * R / (2 * r);  // one grain step per diameter
  t.k_eff_flux = columns * H * s.container.height() / s.container.cross_section();  // eq. 2-13
  t.k_eff_gradient = columns * H / s.container.cross_section() / t.gradient;      // eq. 2-14
  for (size_t i = 0; i < n; ++i) {
    const double k = std::round((s.position[i][2] - s.container.z_bottom - r) / (2 * r));
    t.temperature.push_back(H * (wall_ratio * R + k * R));
    t.H_flow.push_back(H);
    // +H leaves through the bottom contact at -r z, -H through the top contact at +r z.
    t.heat_moment.push_back({0, 0, -r * H + r * -H});
    t.included.push_back(1);
  }
  return t;
}

}  // namespace gk::test
