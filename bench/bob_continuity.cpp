// bob_continuity: conductance of one equal-sphere pair (or one sphere-plate unit) through the
// configured model as the gap closes (h / r_ij from 0.5 to 1e-6) and the unit then overlaps
// (d from 1e-12 m to 10 um), at one gas pressure. Columns: the geometry, the unit's alpha, chi
// (inf: no cylinders), beta (contacts), H_BOB = pi k'_g r_ij f and the model's conductance g.
//   bob_continuity [pair|wall] [radius_m] [section.key=value ...]
// The contact radius is Hertz from the overlap as given (model.contact_radius=overlap unless
// overridden with lens); hertz-rescaled only scales r_cont and needs a packing's DEM modulus.
#include <fmt/core.h>

#include <cmath>
#include <string>
#include <vector>

#include "gk/bob_formulas.hpp"
#include "gk/chi_provider.hpp"
#include "gk/conductance_model.hpp"
#include "gk/thermal_config.hpp"

int main(int argc, char** argv) {
  const bool wall = argc > 1 && std::string(argv[1]) == "wall";
  const double r = argc > 2 ? std::stod(argv[2]) : 1.15e-3;
  std::vector<std::string> sets{"model.contact_radius=overlap"};
  for (int a = 3; a < argc; ++a) sets.push_back(argv[a]);
  const auto cfg = gk::load_thermal_config("", sets, gk::default_database_dir());
  const auto model = gk::make_conductance_model(cfg, gk::Snapshot{}, "bob_continuity");
  const auto chi_rule = gk::make_chi_provider(cfg);
  const double r_ij = wall ? 2 * r : r;

  std::vector<gk::ContactUnit> units;
  auto add = [&](double overlap) {
    gk::ContactUnit u;
    u.i = 0;
    u.j = wall ? gk::kBottomPlate : 1;
    u.r_i = r;
    u.r_j = wall ? 0 : r;
    u.overlap = overlap;
    u.kind = wall ? (overlap > 0 ? gk::UnitKind::WallContact : gk::UnitKind::WallGap)
                  : (overlap > 0 ? gk::UnitKind::PairContact : gk::UnitKind::PairGap);
    units.push_back(u);
  };
  for (double h : {0.5, 0.2, 0.1, 0.05, 0.02, 1e-2, 1e-3, 1e-4, 1e-5, 1e-6, 0.0}) add(-h * r_ij);
  for (double d : {1e-12, 1e-10, 1e-9, 1e-8, 1e-7, 1e-6, 2e-6, 5e-6, 1e-5}) add(d);

  gk::ModelStats st;
  const auto g = model->conductances(units, cfg.pressure, st);
  fmt::print("# {} unit, r = {} m, r_ij = {} m, P = {} Pa, k_s = {}, k_g = {:.5g}; {}\n", wall ? "plate" : "pair",
             r, r_ij, cfg.pressure, cfg.material.k_s, cfg.k_gas(), st.note);
  fmt::print("# {:>9} {:>11} {:>9} {:>7} {:>10} {:>11} {:>11}\n", "geometry", "value", "alpha", "chi", "beta",
             "H_BOB W/K", "g W/K");
  for (size_t k = 0; k < units.size(); ++k) {
    const auto& u = units[k];
    const bool c = u.is_contact();
    const double r_cont = c ? (cfg.contact_radius == gk::ContactRadius::Lens
                                   ? (wall ? gk::plane_lens_contact_radius(r, u.overlap)
                                           : gk::lens_contact_radius(r, r, u.overlap))
                                   : gk::hertz_contact_radius(r_ij, u.overlap))
                            : 0.0;
    const double len = wall ? (c ? gk::bob::feature_length_wall_contact(r, r_cont) : gk::bob::feature_length_wall_gap(r, u.gap()))
                            : (c ? gk::bob::feature_length_pair_contact(r, r, r_cont) : gk::bob::feature_length_pair_gap(r, r, u.gap()));
    const double gamma = gk::bob::gamma_coefficient(cfg.material.molar_mass, cfg.gas.molar_mass);
    const double k_gas = cfg.smoluchowski ? gk::bob::smoluchowski_conductivity(
                             cfg.k_gas(), gamma, gk::bob::knudsen(cfg.temperature, cfg.gas.molecular_diameter, cfg.pressure, len))
                                          : cfg.k_gas();
    const double alpha = cfg.material.k_s / k_gas;
    const double beta = c ? gk::bob::contact_beta(alpha, r_cont, r_ij) : NAN;
    const double f = c ? gk::bob::contact_factor(alpha, beta) : gk::bob::gap_factor(alpha, u.gap(), r_ij);
    const double chi = chi_rule->chi(alpha, c, (c ? r_cont : u.gap()) / r_ij);
    fmt::print("  {:>9} {:>11.4e} {:>9.4g} {:>7.4f} {:>10.4g} {:>11.5e} {:>11.5e}\n", c ? "d (m)" : "h/r_ij",
               c ? u.overlap : u.gap() / r_ij, alpha, chi, beta, M_PI * k_gas * r_ij * f, g[k]);
  }
}
