// Reports of one converged FEM contact unit (thermal unit).
#include <fmt/core.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "gk/fem_unit.hpp"

namespace gk::fem {

namespace {
// JSON has no infinity: an undefined chi (H_FEM == H_BOB) is written as null.
nlohmann::json finite_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }
}  // namespace

std::string unit_json(const ConvergedUnit& c, double tolerance) {
  nlohmann::json j;
  j["alpha"] = c.geometry.alpha;
  j["scenario"] = c.geometry.contacting() ? "contact" : "gap";
  if (c.geometry.contacting()) j["contact_radius"] = c.geometry.contact_radius;
  else j["gap"] = c.geometry.gap;
  j["H_FEM"] = c.h_fem;
  j["H_BOB"] = c.h_bob;
  j["normalisation"] = "H / (Delta T k_s r_c)";
  j["chi"] = finite_or_null(c.chi);
  j["chi_sensitivity"] = std::isfinite(c.chi) ? finite_or_null(c.chi_sensitivity) : nlohmann::json();
  j["converged"] = c.converged;
  j["last_change"] = c.last_change;
  j["tolerance"] = tolerance;
  j["seconds"] = c.seconds;
  nlohmann::json levels = nlohmann::json::array();
  for (const UnitSolve& s : c.levels)
    levels.push_back({{"elements", s.elements}, {"dofs", s.dofs}, {"H_top", s.h_top},
                      {"H_bottom", s.h_bottom}, {"mean_temperature", s.midplane_temperature},
                      {"max_angle_deg", s.quality.max_angle_deg},
                      {"min_jacobian_ratio", s.quality.min_jacobian_ratio},
                      {"mesh_s", s.mesh_s}, {"solve_s", s.solve_s}});
  j["levels"] = levels;
  return j.dump();
}

std::string unit_text(const ConvergedUnit& c, double tolerance) {
  std::string s = fmt::format("unit {} ({})\n", c.geometry.describe(),
                              c.geometry.contacting() ? "contacting" : "separated");
  s += "  level  elements      dofs        H_top     H_bottom  max angle\n";
  for (size_t k = 0; k < c.levels.size(); ++k) {
    const UnitSolve& l = c.levels[k];
    s += fmt::format("  {:5d} {:9d} {:9d} {:12.6e} {:12.6e} {:8.2f}\n", k, l.elements, l.dofs, l.h_top,
                     l.h_bottom, l.quality.max_angle_deg);
  }
  const UnitSolve& f = c.levels.back();
  s += fmt::format("  H_FEM / (dT k_s r_c) = {:.6e}   ({} elements, {} dofs)\n", c.h_fem, f.elements, f.dofs);
  s += fmt::format("  change over the last refinement: {:.3g} % ({}converged to {:g} %)\n",
                   100 * c.last_change, c.converged ? "" : "NOT ", 100 * tolerance);
  s += fmt::format("  H_BOB / (dT k_s r_c) = {:.6e}   (eq. 2-1/2-2)\n", c.h_bob);
  if (std::isfinite(c.chi))
    s += fmt::format("  chi (eq. 2-4)        = {:.4f}   (relative sensitivity to H_FEM: {:.3g})\n", c.chi,
                     c.chi_sensitivity);
  else
    s += "  chi (eq. 2-4)        undefined (H_FEM = H_BOB, or no gas conductance)\n";
  s += fmt::format("  time {:.2f} s\n", c.seconds);
  return s;
}

}  // namespace gk::fem
