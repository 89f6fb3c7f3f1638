// Reports of one converged cell FEM (thermal-fem cell): a JSON document and a table.
#include <fmt/core.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "gk/composite_bounds.hpp"
#include "gk/fem_cell.hpp"
#include "gk/provenance.hpp"

namespace gk::fem {

namespace {

nlohmann::json alpha_json(double alpha) { return alpha == kVacuum ? nlohmann::json("vacuum") : nlohmann::json(alpha); }

std::string alpha_text(double alpha) { return alpha == kVacuum ? "vacuum" : fmt::format("{:g}", alpha); }

double gas_ratio(double alpha) { return alpha == kVacuum ? 0.0 : 1.0 / alpha; }

}  // namespace

CellPairSummary summarise_pairs(const CellGeometry& g, double gap_range) {
  CellPairSummary s;
  for (const CellPair& p : cell_pairs(g, gap_range)) {
    if (p.overlap > 0) {
      ++s.necks;
      s.neck_min = std::min(s.neck_min, p.neck_radius / p.r_ij);
      s.neck_max = std::max(s.neck_max, p.neck_radius / p.r_ij);
    } else {
      ++s.gaps;
      s.gap_min = std::min(s.gap_min, -p.overlap / p.r_ij);
      s.gap_max = std::max(s.gap_max, -p.overlap / p.r_ij);
    }
  }
  return s;
}

std::string cell_json(const ConvergedCell& c, const CellGeometry& g, const CellReportContext& ctx) {
  const CellSolve& f = c.finest();
  const CellPairSummary pairs = summarise_pairs(g, ctx.gap_range);
  nlohmann::json j;
  j["packing"] = ctx.packing;
  j["snapshot"] = ctx.snapshot;
  j["grains"] = g.grains.size();
  j["method"] = f.mirror ? "mirror" : "periodic";
  j["box"] = {{"lower", g.lower}, {"upper", g.upper}, {"length_unit_m", g.length_unit}};  // the primitive cell
  j["solid_fraction"] = f.solid_fraction;
  j["geometric_solid_fraction"] = geometric_solid_fraction(g);  // the spheres less their lenses
  j["pairs"] = {{"necks", pairs.necks}, {"gaps", pairs.gaps}};
  if (pairs.necks) j["pairs"]["neck_over_r_ij"] = {pairs.neck_min, pairs.neck_max};
  if (pairs.gaps) j["pairs"]["gap_over_r_ij"] = {pairs.gap_min, pairs.gap_max};
  j["normalisation"] = "K / k_s (k_s = 1, k_g = 1 / alpha)";
  j["tolerance"] = ctx.tolerance;
  j["converged"] = c.converged;
  j["last_change"] = c.last_change;
  j["seconds"] = c.seconds;
  nlohmann::json results = nlohmann::json::array();
  for (const CellConductivity& r : f.results) {
    const double kg = gas_ratio(r.alpha);
    nlohmann::json e;
    e["alpha"] = alpha_json(r.alpha);
    e["axes"] = r.axes;
    e["K"] = r.K;
    e["mean_diagonal"] = r.mean_diagonal();
    e["anisotropy"] = r.anisotropy();
    e["hashin_shtrikman_lower"] = hashin_shtrikman_lower(1.0, kg, f.solid_fraction);
    e["hashin_shtrikman_upper"] = hashin_shtrikman_upper(1.0, kg, f.solid_fraction);
    results.push_back(e);
  }
  j["results"] = results;
  nlohmann::json levels = nlohmann::json::array();
  for (const CellSolve& s : c.levels) {
    nlohmann::json diag = nlohmann::json::array();
    for (const CellConductivity& r : s.results) diag.push_back(r.mean_diagonal());
    levels.push_back({{"scale", s.scale}, {"tetrahedra", s.tetrahedra}, {"dofs", s.dofs},
                      {"min_jacobian_ratio", s.min_jacobian_ratio}, {"solid_fraction", s.solid_fraction},
                      {"mean_diagonal", diag}, {"mesh_s", s.mesh_s}, {"solve_s", s.solve_s}});
  }
  j["levels"] = levels;
  j["provenance"] = {{"command", ctx.command}, {"git_revision", git_revision()}, {"tool_versions", tool_versions()},
                     {"created", now_utc_iso()}};
  return j.dump();
}

std::string cell_text(const ConvergedCell& c, const CellGeometry& g, const CellReportContext& ctx) {
  const CellSolve& f = c.finest();
  const CellPairSummary pairs = summarise_pairs(g, ctx.gap_range);
  std::string s = fmt::format("cell FEM of {} grains, {} ({}), solid fraction {:.5f} (spheres less their lenses "
                              "{:.5f})\n",
                              g.grains.size(), f.mirror ? "mirror cell" : "periodic fluctuation", ctx.packing,
                              f.solid_fraction, geometric_solid_fraction(g));
  if (pairs.necks) s += fmt::format("  {} necks, a/r_ij {:.4g} ... {:.4g}\n", pairs.necks, pairs.neck_min, pairs.neck_max);
  if (pairs.gaps) s += fmt::format("  {} gaps, h/r_ij {:.4g} ... {:.4g}\n", pairs.gaps, pairs.gap_min, pairs.gap_max);
  s += "  level     scale  tetrahedra       dofs   mesh/s  solve/s   mean diagonal K / k_s per alpha\n";
  for (size_t k = 0; k < c.levels.size(); ++k) {
    const CellSolve& l = c.levels[k];
    s += fmt::format("  {:5d} {:9.4f} {:11d} {:10d} {:8.1f} {:8.1f}  ", k, l.scale, l.tetrahedra, l.dofs, l.mesh_s, l.solve_s);
    for (const CellConductivity& r : l.results) s += fmt::format(" {:.6g}", r.mean_diagonal());
    s += "\n";
  }
  if (c.levels.size() < 2)  // one mesh: no change to measure, so no claim of convergence
    s += fmt::format("  one mesh only: convergence to {:g} % not checked (--max-levels 2 or more)\n", 100 * ctx.tolerance);
  else
    s += fmt::format("  change over the last refinement: {:.3g} % ({}converged to {:g} %)\n", 100 * c.last_change,
                     c.converged ? "" : "NOT ", 100 * ctx.tolerance);
  s += "     alpha       K/k_s        K/k_g   HS lower/k_s  HS upper/k_s  anisotropy\n";
  for (const CellConductivity& r : f.results) {
    const double kg = gas_ratio(r.alpha);
    const double lo = hashin_shtrikman_lower(1.0, kg, f.solid_fraction), hi = hashin_shtrikman_upper(1.0, kg, f.solid_fraction);
    s += fmt::format("  {:>8s} {:11.6g} {:>12s} {:14.6g} {:13.6g}  {:>10s}\n", alpha_text(r.alpha), r.mean_diagonal(),
                     r.alpha == kVacuum ? std::string("-") : fmt::format("{:.6g}", r.mean_diagonal() / kg), lo, hi,
                     r.axes.size() > 1 ? fmt::format("{:.2e}", r.anisotropy()) : std::string("-"));
  }
  return s;
}

}  // namespace gk::fem
