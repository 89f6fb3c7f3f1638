#pragma once
// Configs and the grain radius the `thermal tensor` tests share.
#include <string>
#include <vector>

#include "gk/thermal_config.hpp"

namespace gk::test {

constexpr double kR = 1e-3;

// Overlap contact radii (no DEM modulus needed) and the direct solver.
inline gk::ThermalConfig config(const std::vector<std::string>& sets = {}) {
  std::vector<std::string> all = {"model.contact_radius=overlap", "solver.name=cholmod"};
  all.insert(all.end(), sets.begin(), sets.end());
  return gk::load_thermal_config("", all, gk::default_database_dir());
}

// Vacuum, lens contact circles, k_s = 1, no cylinders: a pair contact conducts 2 k_s r_cont, a gap nothing.
inline gk::ThermalConfig vacuum_config() {
  return config({"gas.name=vacuum", "model.contact_radius=lens", "material.k_s=1"});
}

}  // namespace gk::test
