// The paper's modified Batchelor & O'Brien unit: BOB gap/contact conductance with the
// Smoluchowski-corrected gas, in series with the grains' cylinder resistors (sec. 2.1-2.3).
#include <cmath>

#include "gk/bob_formulas.hpp"
#include "gk/chi_provider.hpp"
#include "gk/conductance_model.hpp"
#include "gk/error.hpp"

namespace gk {

namespace {

class ModifiedBobModel : public ConductanceModel {
 public:
  ModifiedBobModel(const ThermalConfig& cfg, double contact_radius_factor)
      : cfg_(cfg), factor_(contact_radius_factor), chi_(make_chi_provider(cfg)),
        gamma_(bob::gamma_coefficient(cfg.material.molar_mass, cfg.gas.molar_mass)) {}

  std::string name() const override { return "modified-bob"; }

  std::vector<double> conductances(const std::vector<ContactUnit>& units, double pressure,
                                   ModelStats& stats) const override {
    const double k_s = cfg_.material.k_s, k_g = cfg_.k_gas();
    std::vector<double> g(units.size());
    double sum_alpha = 0, sum_chi = 0;
    size_t n_cyl = 0;
#pragma omp parallel for reduction(+ : sum_alpha, sum_chi, n_cyl) schedule(static)
    for (size_t u = 0; u < units.size(); ++u) {
      const ContactUnit& c = units[u];
      const double r_cont =
          c.is_contact() ? factor_ * bob::hertz_contact_radius(c.r_eff, c.overlap) : 0.0;
      const double h = c.gap();
      double length;  // L_f, eq. 2-9 ... 2-12
      if (c.is_wall())
        length = c.is_contact() ? bob::feature_length_wall_contact(c.r_i, r_cont)
                                : bob::feature_length_wall_gap(c.r_i, h);
      else
        length = c.is_contact() ? bob::feature_length_pair_contact(c.r_i, c.r_j, r_cont)
                                : bob::feature_length_pair_gap(c.r_i, c.r_j, h);
      const double k_gas =
          cfg_.smoluchowski
              ? bob::smoluchowski_conductivity(
                    k_g, gamma_, bob::knudsen(cfg_.temperature, cfg_.gas.molecular_diameter, pressure, length))
              : k_g;
      const double alpha = k_s / k_gas;
      const double f = c.is_contact()
                           ? bob::contact_factor(alpha, bob::contact_beta(alpha, r_cont, c.r_eff))
                           : bob::gap_factor(alpha, h, c.r_eff);
      const double h_bob = M_PI * k_gas * c.r_eff * f;  // eq. 2-1 / 2-2
      double resistance = 1.0 / h_bob;
      const double chi = use_cylinders(alpha)
                             ? chi_->chi(alpha, c.is_contact(), (c.is_contact() ? r_cont : h) / c.r_eff)
                             : INFINITY;
      if (std::isfinite(chi)) {  // infinite: no cylinders (off, or the FEM table says none fit)
        const double r_min = c.is_wall() ? c.r_i : std::min(c.r_i, c.r_j);
        resistance += bob::cylinder_resistance(c.r_i, k_s, chi * r_min);
        if (!c.is_wall()) resistance += bob::cylinder_resistance(c.r_j, k_s, chi * r_min);
        sum_chi += chi;
        ++n_cyl;
      }
      g[u] = 1.0 / resistance;
      sum_alpha += alpha;
    }
    stats.mean_alpha = units.empty() ? 0 : sum_alpha / units.size();
    stats.mean_chi = n_cyl ? sum_chi / n_cyl : 0;
    stats.units_with_cylinders = n_cyl;
    stats.contact_radius_factor = factor_;
    stats.note = "cylinders=" + cfg_.cylinders + ", chi=" + chi_->name() + (cfg_.smoluchowski ? ", smoluchowski on" : ", smoluchowski off") +
                 ", contact_radius=" + cfg_.contact_radius;
    return g;
  }

 private:
  bool use_cylinders(double alpha) const {
    if (cfg_.cylinders == "on") return true;
    if (cfg_.cylinders == "off") return false;
    return alpha <= cfg_.original_bob_above_alpha;  // paper: original BOB preferable above 1e4
  }

  const ThermalConfig& cfg_;
  double factor_;
  std::unique_ptr<ChiProvider> chi_;
  double gamma_;
};

}  // namespace

std::unique_ptr<ConductanceModel> make_modified_bob_model(const ThermalConfig& cfg,
                                                          const Snapshot& snapshot,
                                                          const std::string& packing_file) {
  double factor = 1.0;
  if (cfg.contact_radius == "hertz-rescaled") {
    if (!(snapshot.dem.youngs_modulus > 0))
      throw InputError(packing_file, "dem/youngs_modulus",
                       "unknown DEM modulus, needed by contact_radius = hertz-rescaled",
                       "record it (packer import --youngs-modulus) or set model.contact_radius=overlap");
    if (!(cfg.material.youngs_modulus > 0))
      throw InputError(cfg.source, "material.youngs_modulus", "needed by hertz-rescaled");
    const double nu_dem = snapshot.dem.poisson_ratio > 0 ? snapshot.dem.poisson_ratio
                                                         : cfg.material.poisson_ratio;
    factor = bob::hertz_rescale_factor(snapshot.dem.youngs_modulus, nu_dem,
                                       cfg.material.youngs_modulus, cfg.material.poisson_ratio);
  }
  return std::make_unique<ModifiedBobModel>(cfg, factor);
}

}  // namespace gk
