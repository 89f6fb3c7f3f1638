#include "gk/thermal_output.hpp"

#include <HYPRE_config.h>
#include <cholmod.h>
#include <fmt/core.h>

#include <nlohmann/json.hpp>

#include <cmath>

#include "gk/atomic_file.hpp"
#include "gk/h5.hpp"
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

void write_solve(hid_t file, const ThermalProblem& p, const SolveResult& r, size_t k, bool units) {
  // The fields structure reads back go through io's layout; the rest are this stage's own.
  // alpha is not written in a vacuum (NaN: io leaves it out).
  const ThermalSolve fields{"", r.pressure, r.k_eff_flux, r.k_eff_gradient, r.gradient, p.config().material.k_s,
                            r.model.has_gas ? r.model.mean_alpha : std::nan(""), r.temperature,
                            r.heat_flow, r.heat_moment, r.included};
  h5::Handle g = write_thermal_solve(file, k, fields);
  h5::set_attr(g.id(), "delta_t", r.delta_t);
  h5::set_attr(g.id(), "heat_in", r.heat_in);
  h5::set_attr(g.id(), "heat_out", r.heat_out);
  h5::set_attr(g.id(), "heat_balance", r.heat_balance);
  h5::set_attr(g.id(), "residual", r.residual);
  h5::set_attr(g.id(), "k_gas", p.config().k_gas());
  h5::set_attr(g.id(), "boundary", boundary_name(p.config().boundary));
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
  j["model"] = p.config().model;
  j["boundary"] = boundary_name(p.config().boundary);
  if (p.config().boundary == BoundaryKind::GrainLayers)
    j["held_grains"] = {{"bottom", p.layers().bottom}, {"top", p.layers().top}};
  j["git_revision"] = git_revision();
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
  }
  return j.dump();
}

std::string summary_table(const ThermalProblem& p, const std::vector<SolveResult>& results) {
  const auto& c = p.config();
  std::string s = fmt::format("{} grains, {} in {} at {:g} K, model {} ({})\n", p.snapshot().size(),
                              c.material.name, c.gas.name, c.temperature, c.model,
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
