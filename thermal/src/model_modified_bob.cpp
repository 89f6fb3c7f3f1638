// The paper's modified Batchelor & O'Brien unit: BOB gap/contact conductance with the
// Smoluchowski-corrected gas, in series with the grains' cylinder resistors (sec. 2.1-2.3).
#include <cmath>
#include <limits>

#include "gk/bob_formulas.hpp"
#include "gk/chi_provider.hpp"
#include "gk/conductance_model.hpp"
#include "gk/error.hpp"

namespace gk {

namespace {

class ModifiedBobModel : public ConductanceModel {
 public:
  ModifiedBobModel(const ThermalConfig& cfg, double contact_radius_factor, bool geometric_overlaps)
      : cfg_(cfg), factor_(contact_radius_factor), geometric_(geometric_overlaps), vacuum_(cfg.gas.is_vacuum()),
        lens_(cfg.contact_radius == ContactRadius::Lens), chi_(make_chi_provider(cfg)),
        gamma_(vacuum_ ? 0.0 : bob::gamma_coefficient(cfg.material.molar_mass, cfg.gas.molar_mass)) {}

  std::string name() const override { return model_choices().name(ModelKind::ModifiedBob); }
  // In a vacuum gaps carry nothing: only touching and overlapping pairs need to be found.
  double gap_reach(double configured_cutoff) const override { return vacuum_ ? 0.0 : configured_cutoff; }

  std::vector<double> conductances(const std::vector<ContactUnit>& units, double pressure, ModelStats& stats,
                                   const UnitProperties* props) const override {
    const double k_s_config = cfg_.material.k_s, k_g_config = cfg_.k_gas();
    std::vector<double> g(units.size());
    double sum_alpha = 0, sum_chi = 0;
    size_t n_cyl = 0;
#pragma omp parallel for reduction(+ : sum_alpha, sum_chi, n_cyl) schedule(static) if (units_in_parallel(units.size()))
    for (size_t u = 0; u < units.size(); ++u) {
      const ContactUnit& c = units[u];
      const double k_s = props ? props->k_s[u] : k_s_config;
      const double r_cont = unit_contact_radius(c, lens_, factor_);
      double resistance, alpha;
      if (vacuum_) {
        g[u] = 0;  // a gap carries nothing
        if (!(r_cont > 0)) continue;
        alpha = std::numeric_limits<double>::infinity();
        resistance = 1.0 / bob::vacuum_contact_conductance(k_s, r_cont);
      } else {
        const double k_gas = unit_gas_conductivity(cfg_, gamma_, c, r_cont, pressure, props ? props->k_g[u] : k_g_config,
                                                   props ? props->temperature[u] : cfg_.temperature);
        alpha = k_s / k_gas;
        const double f = c.is_contact()
                             ? bob::contact_factor(alpha, bob::contact_beta(alpha, r_cont, c.r_eff()))
                             : bob::gap_factor(alpha, c.gap(), c.r_eff());
        resistance = 1.0 / (M_PI * k_gas * c.r_eff() * f);  // eq. 2-1 / 2-2
        sum_alpha += alpha;
      }
      // The unit's geometry in units of r_ij, for chi = fem.
      const double chi = use_cylinders(alpha)
                             ? chi_->chi(alpha, c.is_contact(), (c.is_contact() ? r_cont : c.gap()) / c.r_eff())
                             : INFINITY;
      if (std::isfinite(chi)) {  // infinite: no cylinders (off, or the FEM table says none fit)
        const double r_min = c.is_wall() ? c.r_i : std::min(c.r_i, c.r_j);
        resistance += bob::cylinder_resistance(c.r_i, k_s, chi * r_min);
        if (!c.is_wall()) resistance += bob::cylinder_resistance(c.r_j, k_s, chi * r_min);
        sum_chi += chi;
        ++n_cyl;
      }
      g[u] = 1.0 / resistance;
    }
    stats.has_gas = !vacuum_;
    stats.mean_alpha = vacuum_ || units.empty() ? 0 : sum_alpha / units.size();
    // a constant chi is reported as given, not as a sum's round-off
    stats.mean_chi = !n_cyl ? 0 : cfg_.chi.kind == ChiRule::Kind::Constant ? cfg_.chi.constant : sum_chi / n_cyl;
    stats.units_with_cylinders = n_cyl;
    stats.contact_radius_factor = factor_;
    stats.note = std::string("cylinders=") + cylinder_choices().name(cfg_.cylinders) + ", chi=" + cfg_.chi.describe() +
                 (vacuum_ ? ", vacuum" : cfg_.smoluchowski ? ", smoluchowski on" : ", smoluchowski off") +
                 ", contact_radius=" + contact_radius_choices().name(cfg_.contact_radius) + (geometric_ ? " (geometric overlaps: factor 1)" : "");
    return g;
  }

 private:
  bool use_cylinders(double alpha) const {
    if (cfg_.cylinders == Cylinders::On) return true;
    if (cfg_.cylinders == Cylinders::Off) return false;
    // auto: a constant chi is a request for cylinders; with eq. 2-5 the paper prefers the
    // original BOB above alpha = 1e4 (always so in a vacuum, alpha infinite).
    if (cfg_.chi.kind == ChiRule::Kind::Constant) return true;
    return alpha <= cfg_.original_bob_above_alpha;
  }

  const ThermalConfig& cfg_;
  double factor_;
  bool geometric_;  // hertz-rescaled on geometric overlaps (a lattice): factor 1
  bool vacuum_;
  bool lens_;  // contact_radius = lens
  std::unique_ptr<ChiProvider> chi_;
  double gamma_;
};

}  // namespace

std::unique_ptr<ConductanceModel> make_modified_bob_model(const ThermalConfig& cfg,
                                                          const Snapshot& snapshot,
                                                          const std::string& packing_file) {
  const HertzRescaling rescaling = hertz_rescaling(cfg, snapshot, packing_file);
  return std::make_unique<ModifiedBobModel>(cfg, rescaling.factor, cfg.contact_radius == ContactRadius::HertzRescaled && rescaling.geometric);
}

void validate_modified_bob_config(const ThermalConfig& c, const std::string& file) {
  const bool constant_chi = c.chi.kind == ChiRule::Kind::Constant;
  if (c.gas.is_vacuum() && c.cylinders == Cylinders::On && !constant_chi)
    throw InputError(file, "model.chi", "chi = 1.3121 alpha^-0.19 (eq. 2-5) is 0 in a vacuum (alpha infinite), "
                     "so cylinders = on would block every contact",
                     "give a constant, e.g. model.chi = 0.71, or model.cylinders = auto");
  if (constant_chi && c.cylinders == Cylinders::Off)
    throw InputError(file, "model.chi", "a constant chi sets the cylinders' radius, but model.cylinders = off",
                     "drop model.chi or set model.cylinders = auto or on");
  if (c.chi.kind == ChiRule::Kind::Fem && c.chi_table.empty())
    throw InputError(file, "model.chi_table", "model.chi = \"fem\" needs the table of `thermal chi-table`",
                     "set model.chi_table = \"FILE.h5\" (make chi writes runs/chi/chi_table.h5)");
}

}  // namespace gk
