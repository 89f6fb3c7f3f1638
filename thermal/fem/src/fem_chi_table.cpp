// chi(alpha) table from FEM contact units, its power-law fit and its HDF5 file.
#include "gk/chi_table.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "gk/atomic_file.hpp"
#include "gk/elapsed.hpp"
#include "gk/h5.hpp"
#include "gk/provenance.hpp"

namespace gk::fem {

bool keep_for_fit(const ConvergedUnit& u, double max_sensitivity) {
  return u.geometry.alpha <= kFitMaxAlpha && std::isfinite(u.chi) && u.chi > 0 &&
         u.chi_sensitivity <= max_sensitivity;
}

double PowerFit::at(double alpha) const { return a * std::pow(alpha, b); }

PowerFit fit_chi(const std::vector<ConvergedUnit>& units, const std::string& rule, double max_sensitivity,
                 bool with_gaps) {
  PowerFit f;
  f.rule = rule;
  f.max_sensitivity = max_sensitivity;
  std::vector<double> alphas;
  for (const auto& u : units)
    if (std::find(alphas.begin(), alphas.end(), u.geometry.alpha) == alphas.end()) alphas.push_back(u.geometry.alpha);
  std::sort(alphas.begin(), alphas.end());
  for (double al : alphas) {
    double sc = 0, sg = 0;
    int nc = 0, ng = 0;
    for (const auto& u : units) {
      if (u.geometry.alpha != al || !keep_for_fit(u, max_sensitivity)) continue;
      if (!with_gaps && !u.geometry.contacting()) continue;
      if (u.geometry.contacting()) sc += u.chi, ++nc;
      else sg += u.chi, ++ng;
    }
    if (nc + ng == 0) continue;
    const double mc = nc ? sc / nc : 0, mg = ng ? sg / ng : 0;
    f.alpha.push_back(al);
    f.chi_contact.push_back(mc);
    f.chi_gap.push_back(mg);
    f.kept_contact.push_back(nc);
    f.kept_gap.push_back(ng);
    f.chi_mean.push_back(nc && ng ? (mc + mg) / 2 : (nc ? mc : mg));
  }
  const size_t n = f.alpha.size();
  if (n < 3) throw std::runtime_error(fmt::format("chi fit ({}): {} alphas with kept units, need 3", rule, n));
  // ordinary least squares, y = ln chi, x = ln alpha
  double mx = 0, my = 0;
  for (size_t k = 0; k < n; ++k) mx += std::log(f.alpha[k]), my += std::log(f.chi_mean[k]);
  mx /= n, my /= n;
  double sxx = 0, sxy = 0;
  for (size_t k = 0; k < n; ++k) {
    const double dx = std::log(f.alpha[k]) - mx;
    sxx += dx * dx;
    sxy += dx * (std::log(f.chi_mean[k]) - my);
  }
  f.b = sxy / sxx;
  const double ln_a = my - f.b * mx;
  f.a = std::exp(ln_a);
  double ss = 0;
  for (size_t k = 0; k < n; ++k) {
    f.residual.push_back(std::log(f.chi_mean[k]) - (ln_a + f.b * std::log(f.alpha[k])));
    ss += f.residual.back() * f.residual.back();
  }
  const double s2 = ss / (n - 2);
  f.b_err = std::sqrt(s2 / sxx);
  f.a_err = f.a * std::sqrt(s2 * (1.0 / n + mx * mx / sxx));  // delta method on ln a
  return f;
}

std::vector<ConvergedUnit> compute_chi_table(const ChiGrid& grid, const Progress& progress) {
  std::vector<UnitGeometry> todo;
  for (double al : grid.alphas) {
    for (double rc : grid.contact_radii) todo.push_back({al, rc, 0});
    for (double h : grid.gaps) todo.push_back({al, 0, h});
  }
  for (const auto& g : todo) validate(g, "chi-table grid");
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<ConvergedUnit> out;
  for (const auto& g : todo) {
    out.push_back(solve_unit_converged(g, grid.tolerance, grid.max_refinements));
    if (progress) progress(out.size(), todo.size(), out.back(), seconds_since(t0));
  }
  return out;
}

namespace {

void write_scenario(hid_t file, const std::string& name, const std::vector<ConvergedUnit>& units, bool contact) {
  std::vector<double> alpha, geom, h_fem, h_bob, chi, sens, change, seconds;
  std::vector<int64_t> elements, dofs;
  std::vector<uint8_t> converged, finite_chi;
  for (const auto& u : units) {
    if (u.geometry.contacting() != contact) continue;
    alpha.push_back(u.geometry.alpha);
    geom.push_back(contact ? u.geometry.contact_radius : u.geometry.gap);
    h_fem.push_back(u.h_fem);
    h_bob.push_back(u.h_bob);
    finite_chi.push_back(std::isfinite(u.chi));
    chi.push_back(std::isfinite(u.chi) ? u.chi : 0.0);
    sens.push_back(std::isfinite(u.chi_sensitivity) ? u.chi_sensitivity : 0.0);
    change.push_back(u.last_change);
    converged.push_back(u.converged);
    elements.push_back(static_cast<int64_t>(u.levels.back().elements));
    dofs.push_back(static_cast<int64_t>(u.levels.back().dofs));
    seconds.push_back(u.seconds);
  }
  h5::Handle g = h5::create_group(file, name);
  h5::write(g.id(), "alpha", alpha);
  h5::write(g.id(), contact ? "contact_radius" : "gap", geom);
  h5::write_unit(g.id(), contact ? "contact_radius" : "gap", "r_c");
  h5::write(g.id(), "H_FEM", h_fem);
  h5::write_unit(g.id(), "H_FEM", "Delta T k_s r_c");
  h5::write(g.id(), "H_BOB", h_bob);
  h5::write_unit(g.id(), "H_BOB", "Delta T k_s r_c");
  h5::write(g.id(), "chi", chi);
  h5::write(g.id(), "chi_defined", finite_chi);
  h5::write(g.id(), "chi_sensitivity", sens);
  h5::write(g.id(), "last_change", change);
  h5::write(g.id(), "converged", converged);
  h5::write(g.id(), "elements", elements);
  h5::write(g.id(), "dofs", dofs);
  h5::write(g.id(), "seconds", seconds);
}

}  // namespace

void write_chi_table(const std::string& path, const ChiGrid& grid, const std::vector<ConvergedUnit>& units,
                     const std::vector<PowerFit>& fits, const std::string& command_line, double seconds) {
  AtomicOutput out(path);
  {
    h5::Handle file = h5::create_file(out.temp_path());
    h5::set_attr(file.id(), "format", "granular-keff/chi-table");
    h5::set_attr(file.id(), "format_version", int64_t{1});
    {
      h5::Handle pg = h5::create_group(file.id(), "provenance");
      h5::set_attr(pg.id(), "command_line", command_line);
      h5::set_attr(pg.id(), "tool_versions", tool_versions() + "; gmsh + GetFEM + CHOLMOD (FEM units)");
      h5::set_attr(pg.id(), "git_revision", git_revision());
      h5::set_attr(pg.id(), "created", now_utc_iso());
      h5::set_attr(pg.id(), "tolerance", grid.tolerance);
      h5::set_attr(pg.id(), "max_refinements", static_cast<int64_t>(grid.max_refinements));
      h5::set_attr(pg.id(), "seconds", seconds);
    }
    write_scenario(file.id(), "contact", units, true);
    write_scenario(file.id(), "gap", units, false);
    h5::Handle fg = h5::create_group(file.id(), "fit");
    for (const PowerFit& f : fits) {
      h5::Handle g = h5::create_group(fg.id(), f.rule);
      h5::set_attr(g.id(), "a", f.a);
      h5::set_attr(g.id(), "b", f.b);
      h5::set_attr(g.id(), "a_err", f.a_err);
      h5::set_attr(g.id(), "b_err", f.b_err);
      h5::set_attr(g.id(), "max_alpha", kFitMaxAlpha);
      h5::set_attr(g.id(), "max_chi_sensitivity", f.max_sensitivity);
      h5::write(g.id(), "alpha", f.alpha);
      h5::write(g.id(), "chi_mean", f.chi_mean);
      h5::write(g.id(), "chi_contact_mean", f.chi_contact);
      h5::write(g.id(), "chi_gap_mean", f.chi_gap);
      h5::write(g.id(), "kept_contact", f.kept_contact);
      h5::write(g.id(), "kept_gap", f.kept_gap);
      h5::write(g.id(), "residual", f.residual);
      h5::write_unit(g.id(), "residual", "ln chi_mean - ln(a alpha^b)");
    }
  }
  out.commit();
}

std::string chi_units_tsv(const std::vector<ConvergedUnit>& units) {
  std::string t = "scenario\talpha\tgeometry\tH_FEM\tH_BOB\tchi\tchi_sensitivity\tlast_change\tconverged\telements\tdofs\tseconds\n";
  for (const auto& u : units)
    t += fmt::format("{}\t{:g}\t{:g}\t{:.8e}\t{:.8e}\t{}\t{}\t{:.3e}\t{}\t{}\t{}\t{:.2f}\n",
                     u.geometry.contacting() ? "contact" : "gap", u.geometry.alpha,
                     u.geometry.contacting() ? u.geometry.contact_radius : u.geometry.gap, u.h_fem, u.h_bob,
                     std::isfinite(u.chi) ? fmt::format("{:.6f}", u.chi) : "nan",
                     std::isfinite(u.chi_sensitivity) ? fmt::format("{:.4g}", u.chi_sensitivity) : "nan",
                     u.last_change, u.converged ? 1 : 0, u.levels.back().elements, u.levels.back().dofs, u.seconds);
  return t;
}

std::string chi_fit_tsv(const std::vector<PowerFit>& fits) {
  std::string t = "rule\tmax_sensitivity\ta\ta_err\tb\tb_err\talpha\tchi_mean\tchi_contact_mean\tkept_contact\tchi_gap_mean\tkept_gap\tfit\tresidual\n";
  for (const PowerFit& f : fits)
    for (size_t k = 0; k < f.alpha.size(); ++k)
      t += fmt::format("{}\t{:g}\t{:.6f}\t{:.6f}\t{:.6f}\t{:.6f}\t{:g}\t{:.6f}\t{}\t{}\t{}\t{}\t{:.6f}\t{:+.6f}\n", f.rule,
                       f.max_sensitivity, f.a, f.a_err, f.b, f.b_err, f.alpha[k], f.chi_mean[k],
                       f.kept_contact[k] ? fmt::format("{:.6f}", f.chi_contact[k]) : "nan", f.kept_contact[k],
                       f.kept_gap[k] ? fmt::format("{:.6f}", f.chi_gap[k]) : "nan", f.kept_gap[k],
                       f.at(f.alpha[k]), f.residual[k]);
  return t;
}

std::vector<PowerFit> standard_fits(const std::vector<ConvergedUnit>& units) {
  std::vector<PowerFit> fits = {fit_chi(units, "paper", INFINITY), fit_chi(units, "conditioned", kMaxChiSensitivity)};
  for (double s : {2.0, 5.0, 20.0, 50.0, 100.0})
    fits.push_back(fit_chi(units, fmt::format("sensitivity<={:g}", s), s));
  fits.push_back(fit_chi(units, "contact-only", kMaxChiSensitivity, false));
  return fits;
}

}  // namespace gk::fem
