#include "gk/thermal_output.hpp"

#include <HYPRE_config.h>
#include <cholmod.h>
#include <fmt/core.h>

#include <nlohmann/json.hpp>

#include <cmath>

#include "gk/atomic_file.hpp"
#include "gk/h5.hpp"
#include "gk/linear_solver.hpp"
#include "gk/number_text.hpp"
#include "gk/provenance.hpp"
#include "gk/thermal_result.hpp"
#include "gk/xdmf.hpp"

namespace gk {

std::string thermal_tool_versions() {
  return tool_versions() + fmt::format("; CHOLMOD {}.{}.{}; hypre {}", CHOLMOD_MAIN_VERSION,
                                       CHOLMOD_SUB_VERSION, CHOLMOD_SUBSUB_VERSION, HYPRE_RELEASE_VERSION);
}

namespace {

// NaN (an adiabatic plate's temperature, an undefined value) as JSON null.
nlohmann::json number_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

// The operating point of a nonlinear solve: temperatures, iterations, the source's results.
void write_operating_point(hid_t g, const ThermalProblem& p, const SolveResult& r) {
  h5::set_attr(g, "mean_temperature", r.mean_temperature);
  if (std::isfinite(r.t_bottom)) h5::set_attr(g, "t_bottom", r.t_bottom);
  if (std::isfinite(r.t_top)) h5::set_attr(g, "t_top", r.t_top);
  h5::set_attr(g, "nonlinear_iterations", static_cast<int64_t>(r.iterations));
  h5::set_attr(g, "temperature_change", r.temperature_change);
  if (std::isfinite(r.radiative_share)) h5::set_attr(g, "radiative_share", r.radiative_share);
  if (r.radiation_rays > 0) {
    h5::set_attr(g, "radiation_rays", static_cast<int64_t>(r.radiation_rays));
    h5::set_attr(g, "radiation_error", r.radiation_error);
  }
  if (!r.grain_radiative_share.empty()) {
    h5::write(g, "radiative_share", r.grain_radiative_share);
    h5::write_unit(g, "radiative_share", "share of each grain's outflow carried by radiation");
  }
  if (r.heated) {
    h5::set_attr(g, "heat_out_bottom", r.heat_out_bottom);
    h5::set_attr(g, "heat_out_top", r.heat_out_top);
    h5::set_attr(g, "T_max", r.t_max);
    h5::set_attr(g, "T_max_grain_id", p.snapshot().id[static_cast<size_t>(r.t_max_grain)]);
    if (std::isfinite(r.k_slab)) h5::set_attr(g, "k_slab", r.k_slab);
    h5::set_attr(g, "power_density", p.config().power_density);
  }
}

// The JSON of an operating point (absent from today's linear solves, which stay as they were).
void add_operating_point(nlohmann::json& j, const ThermalProblem& p, const SolveResult& r) {
  j["mean_temperature"] = r.mean_temperature;
  j["t_bottom"] = number_or_null(r.t_bottom);
  j["t_top"] = number_or_null(r.t_top);
  j["solver_iterations"] = r.timings.iterations;
  j["iterations"] = r.iterations;  // nonlinear (Picard)
  j["temperature_change"] = r.temperature_change;
  j["radiative_share"] = number_or_null(r.radiative_share);
  if (r.radiation_rays > 0) {
    j["radiation_rays"] = r.radiation_rays;
    j["radiation_error"] = number_or_null(r.radiation_error);  // relative statistical error of the summed exchange
  }
  if (!r.heated) return;
  const size_t i = static_cast<size_t>(r.t_max_grain);
  const Vec3& x = p.snapshot().position[i];
  j["k_eff_flux"] = nullptr;
  j["k_eff_gradient"] = nullptr;
  j["power_generated"] = r.power_generated;
  j["heat_out_bottom"] = r.heat_out_bottom;
  j["heat_out_top"] = r.heat_out_top;
  j["T_max"] = r.t_max;
  j["T_max_grain_id"] = p.snapshot().id[i];
  j["T_max_position"] = {x[0], x[1], x[2]};
  j["k_slab"] = number_or_null(r.k_slab);
}

void write_solve(hid_t file, const ThermalProblem& p, const SolveResult& r, size_t k, bool units) {
  // The fields structure reads back go through io's layout; the rest are this stage's own.
  // alpha is not written in a vacuum (NaN: io leaves it out).
  const ThermalSolve fields{"", r.pressure, r.k_eff_flux, r.k_eff_gradient, r.gradient, p.config().material.k_s,
                            r.model.has_gas ? r.model.mean_alpha : std::nan(""), r.temperature,
                            r.heat_flow, r.heat_moment, r.included, r.absolute, r.heated ? r.power_generated : 0.0};
  h5::Handle g = write_thermal_solve(file, k, fields);
  if (r.absolute) write_operating_point(g.id(), p, r);
  h5::set_attr(g.id(), "delta_t", r.delta_t);
  h5::set_attr(g.id(), "heat_in", r.heat_in);
  h5::set_attr(g.id(), "heat_out", r.heat_out);
  h5::set_attr(g.id(), "heat_balance", r.heat_balance);
  h5::set_attr(g.id(), "residual", r.residual);
  h5::set_attr(g.id(), "k_gas", p.config().k_gas());
  h5::set_attr(g.id(), "boundary", boundary_choices().name(p.config().boundary));
  h5::set_attr(g.id(), "length", r.length);
  h5::set_attr(g.id(), "chi_mean", r.model.mean_chi);
  h5::set_attr(g.id(), "units_with_cylinders", static_cast<int64_t>(r.model.units_with_cylinders));
  h5::set_attr(g.id(), "contact_radius_factor", r.model.contact_radius_factor);
  h5::set_attr(g.id(), "model_note", r.model.note);
  h5::set_attr(g.id(), "solver", r.solver);
  h5::set_attr(g.id(), "pair_contacts", static_cast<int64_t>(r.units.pair_contact));
  h5::set_attr(g.id(), "pair_gaps", static_cast<int64_t>(r.units.pair_gap));
  h5::set_attr(g.id(), "wall_contacts", static_cast<int64_t>(r.units.wall_contact));
  h5::set_attr(g.id(), "wall_gaps", static_cast<int64_t>(r.units.wall_gap));
  h5::set_attr(g.id(), "excluded_grains", static_cast<int64_t>(r.excluded_grains));
  h5::set_attr(g.id(), "excluded_clusters", static_cast<int64_t>(r.excluded_clusters));
  if (units) {
    const auto& us = p.units();
    const auto& ids = p.snapshot().id;
    std::vector<int64_t> a(us.size()), b(us.size());
    std::vector<int32_t> kind(us.size());
    std::vector<double> overlap(us.size());
    for (size_t u = 0; u < us.size(); ++u) {
      a[u] = ids[us[u].i];
      b[u] = us[u].j >= 0 ? ids[us[u].j] : us[u].j;
      kind[u] = static_cast<int32_t>(us[u].kind);
      overlap[u] = us[u].overlap;
    }
    h5::Handle ug = h5::create_group(g.id(), "units");
    h5::set_attr(ug.id(), "endpoints", "grain ids; -1 = bottom plate, -2 = top plate");
    h5::set_attr(ug.id(), "kind", "0 pair contact, 1 pair gap, 2 wall contact, 3 wall gap");
    h5::write(ug.id(), "grain_i", a);
    h5::write(ug.id(), "grain_j", b);
    h5::write(ug.id(), "kind", kind);
    h5::write(ug.id(), "overlap", overlap);
    h5::write(ug.id(), "conductance", r.unit_conductance);
    h5::write_unit(ug.id(), "conductance", "W/K");
    h5::write(ug.id(), "heat_flow", r.unit_heat_flow);
    h5::write_unit(ug.id(), "heat_flow", "W, from grain_i to grain_j");
  }
}

// Operating-point solves: temperatures, iterations, radiation's share; for a heated bed T_max and
// where the heat leaves.
std::string operating_point_table(const ThermalProblem& p, const std::vector<SolveResult>& results) {
  std::string s;
  const bool heated = results.front().heated;
  if (heated) {
    s += fmt::format("{:>10} {:>9} {:>9} {:>10} {:>10} {:>10} {:>11} {:>11} {:>11} {:>10} {:>6} {:>10}\n", "P/Pa",
                     "T_bot/K", "T_top/K", "T_max/K", "grain id", "k_slab", "P_gen/W", "out_bot/W", "out_top/W",
                     "rad.share", "iter", "balance");
    for (const auto& r : results)
      s += fmt::format("{:>10} {:>9} {:>9} {:>10.6g} {:>10} {:>10} {:>11.5g} {:>11.5g} {:>11.5g} {:>10} {:>6} {:>10.2e}\n",
                       r.model.has_gas ? fmt::format("{:.4g}", r.pressure) : std::string("-"),
                       number_or_dash(r.t_bottom, "{:.2f}"), number_or_dash(r.t_top, "{:.2f}"), r.t_max,
                       p.snapshot().id[static_cast<size_t>(r.t_max_grain)], number_or_dash(r.k_slab, "{:.5g}"),
                       r.power_generated, r.heat_out_bottom, r.heat_out_top, number_or_dash(r.radiative_share, "{:.4f}"),
                       r.iterations, r.heat_balance);
    return s;
  }
  s += fmt::format("{:>9} {:>9} {:>9} {:>10} {:>12} {:>12} {:>10} {:>6} {:>10} {:>10}\n", "T_mean/K", "T_bot/K", "T_top/K",
                   "P/Pa", "k_eff(2-13)", "k_eff(2-14)", "rad.share", "iter", "balance", "residual");
  for (const auto& r : results)
    s += fmt::format("{:>9.2f} {:>9.2f} {:>9.2f} {:>10} {:>12.6g} {:>12} {:>10} {:>6} {:>10.2e} {:>10.2e}\n",
                     r.mean_temperature, r.t_bottom, r.t_top,
                     r.model.has_gas ? fmt::format("{:.4g}", r.pressure) : std::string("-"), r.k_eff_flux,
                     number_or_dash(r.k_eff_gradient, "{:.6g}"), number_or_dash(r.radiative_share, "{:.4f}"),
                     r.iterations, r.heat_balance, r.residual);
  return s;
}

}  // namespace

void write_result_provenance(hid_t file, const ThermalConfig& config, const ResultProvenance& prov) {
  h5::Handle pg = h5::create_group(file, "provenance");
  h5::set_attr(pg.id(), "config_text", config.resolved_text);
  h5::set_attr(pg.id(), "config_file", config.source);
  h5::set_attr(pg.id(), "command_line", prov.command_line);
  h5::set_attr(pg.id(), "packing_file", prov.packing_file);
  h5::set_attr(pg.id(), "packing_snapshot", prov.packing_snapshot);
  h5::set_attr(pg.id(), "packing_generator", prov.packing_generator);
  h5::set_attr(pg.id(), "packing_git_revision", prov.packing_git_revision);
  h5::set_attr(pg.id(), "packing_created", prov.packing_created);
  h5::set_attr(pg.id(), "packing_config_text", prov.packing_config_text);
  h5::set_attr(pg.id(), "tool_versions", thermal_tool_versions());
  h5::set_attr(pg.id(), "git_revision", git_revision());
  h5::set_attr(pg.id(), "mpi_ranks", static_cast<int64_t>(job_ranks()));  // the AMG solves' ranks
  h5::set_attr(pg.id(), "created", now_utc_iso());
}

void write_thermal_result(const std::string& path, const ThermalProblem& p,
                          const std::vector<SolveResult>& results, const ResultProvenance& prov) {
  AtomicOutput out(path);
  {
    h5::Handle file = create_thermal_result(out.temp_path(), p.snapshot(), results.size());
    write_result_provenance(file.id(), p.config(), prov);
    if (p.config().boundary == BoundaryKind::GrainLayers) {
      const Snapshot& s = p.snapshot();
      h5::Handle gg = h5::open_group(file.id(), "grains");
      std::vector<uint8_t> layer(s.size());
      for (size_t i = 0; i < s.size(); ++i) layer[i] = static_cast<uint8_t>(p.layers().held[i]);
      h5::write(gg.id(), "boundary_layer", layer);
      h5::set_attr(gg.id(), "boundary_layer", "0 free (solved for), 1 held in the bottom layer, 2 held in the top layer");
    }
    for (size_t k = 0; k < results.size(); ++k) write_solve(file.id(), p, results[k], k, p.config().write_units);
  }
  std::vector<XdmfGrid> grids;
  for (size_t k = 0; k < results.size(); ++k) {
    const std::string base = thermal_solve_group(k);
    XdmfGrid g{fmt::format("P={:g}Pa", results[k].pressure), p.snapshot().size(), "/grains/position",
               static_cast<double>(k), {}};
    g.fields = {{"radius", "/grains/radius"},
                {"temperature", base + "/temperature"},
                {"H_flow", base + "/H_flow"},
                {"heat_moment", base + "/heat_moment", 3},
                {"included", base + "/included", 1, "UChar", 1}};
    if (!results[k].grain_radiative_share.empty()) g.fields.push_back({"radiative_share", base + "/radiative_share"});
    grids.push_back(g);
  }
  out.commit();  // the data first: an XDMF never points at a missing file
  write_xdmf(xdmf_path_for(path), file_name_of(path), grids);
}

std::string summary_json(const ThermalProblem& p, const std::vector<SolveResult>& results) {
  nlohmann::json j;
  j["grains"] = p.snapshot().size();
  j["material"] = p.config().material.name;
  j["gas"] = p.config().gas.name;
  j["model"] = model_choices().name(p.config().model);
  j["boundary"] = boundary_choices().name(p.config().boundary);
  if (p.config().boundary == BoundaryKind::GrainLayers)
    j["held_grains"] = {{"bottom", p.layers().bottom}, {"top", p.layers().top}};
  j["git_revision"] = git_revision();
  j["mpi_ranks"] = job_ranks();
  for (const auto& r : results) {
    j["solves"].push_back({{"pressure", r.pressure},
                           {"k_eff_flux", r.k_eff_flux},
                           {"k_eff_gradient", std::isfinite(r.k_eff_gradient) ? nlohmann::json(r.k_eff_gradient) : nlohmann::json()},
                           {"heat_in", r.heat_in},
                           {"heat_out", r.heat_out},
                           {"heat_balance", r.heat_balance},
                           {"residual", r.residual},
                           {"alpha_mean", r.model.has_gas ? nlohmann::json(r.model.mean_alpha) : nlohmann::json()},
                           {"length", r.length},
                           {"chi_mean", r.model.mean_chi},
                           {"pair_contacts", r.units.pair_contact},
                           {"pair_gaps", r.units.pair_gap},
                           {"wall_units", r.units.wall_contact + r.units.wall_gap},
                           {"excluded_grains", r.excluded_grains},
                           {"solver", r.solver},
                           {"iterations", r.timings.iterations},
                           {"time_s", r.build_s + r.timings.analyse_s + r.timings.factorize_s + r.timings.solve_s}});
    if (r.absolute) add_operating_point(j["solves"].back(), p, r);
  }
  return j.dump();
}

std::string summary_table(const ThermalProblem& p, const std::vector<SolveResult>& results) {
  const auto& c = p.config();
  std::string s = fmt::format("{} grains, {} in {} at {:g} K, model {} ({})\n", p.snapshot().size(),
                              c.material.name, c.gas.name, c.temperature, model_choices().name(c.model),
                              results.empty() ? "" : results.front().model.note);
  if (!results.empty()) {
    const auto& r = results.front();
    s += fmt::format("units: {} pair contacts, {} pair gaps, {} plate contacts, {} plate gaps; "
                     "excluded {} grains in {} clusters\n",
                     r.units.pair_contact, r.units.pair_gap, r.units.wall_contact, r.units.wall_gap,
                     r.excluded_grains, r.excluded_clusters);
    if (c.boundary == BoundaryKind::GrainLayers)
      s += fmt::format("boundary: grain layers, {} grains held at the bottom, {} at the top; L = {:.6g} m between "
                       "their mean heights\n",
                       p.layers().bottom, p.layers().top, r.length);
  }
  if (!results.empty() && results.front().absolute) return s + operating_point_table(p, results);
  s += fmt::format("{:>10} {:>10} {:>8} {:>12} {:>12} {:>11} {:>10} {:>10} {:>8} {:>9}\n", "P/Pa",
                   "alpha", "chi", "k_eff(2-13)", "k_eff(2-14)", "H_in/W", "balance", "residual",
                   "solver", "time/ms");
  for (const auto& r : results)
    s += fmt::format("{:>10} {:>10} {:>8.4f} {:>12.6g} {:>12} {:>11.5g} {:>10.2e} {:>10.2e} {:>8} {:>9.2f}\n",
                     r.model.has_gas ? fmt::format("{:.4g}", r.pressure) : std::string("-"),  // no gas, no pressure
                     r.model.has_gas ? fmt::format("{:.4g}", r.model.mean_alpha) : std::string("vacuum"),
                     r.model.mean_chi, r.k_eff_flux,
                     // too few bins for eq. 2-14: say so rather than print nan
                     number_or_dash(r.k_eff_gradient, "{:.6g}"),
                     r.heat_in, r.heat_balance, r.residual, r.solver,
                     1e3 * (r.build_s + r.timings.analyse_s + r.timings.factorize_s + r.timings.solve_s));
  return s;
}

}  // namespace gk
