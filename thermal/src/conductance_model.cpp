#include "gk/conductance_model.hpp"

#include <array>

#include "gk/bob_formulas.hpp"
#include "gk/error.hpp"

namespace gk {

namespace {

using Factory = std::unique_ptr<ConductanceModel> (*)(const ThermalConfig&, const Snapshot&, const std::string&);

// The registry: a model is one file and one line here.
const std::array<std::pair<const char*, Factory>, 3> kModels = {{
    {"modified-bob", make_modified_bob_model},
    {"liggghts-contact", [](const ThermalConfig& c, const Snapshot&, const std::string&) { return make_liggghts_contact_model(c); }},
    {"partitioned-bob", make_partitioned_bob_model},
}};

}  // namespace

bool is_conductance_model(const std::string& name) {
  for (const auto& m : kModels)
    if (name == m.first) return true;
  return false;
}

std::string conductance_model_names() {
  std::string out;
  for (size_t k = 0; k < kModels.size(); ++k)
    out += (k == 0 ? "" : k + 1 == kModels.size() ? " or " : ", ") + std::string(kModels[k].first);
  return out;
}

std::unique_ptr<ConductanceModel> make_conductance_model(const ThermalConfig& cfg,
                                                         const Snapshot& snapshot,
                                                         const std::string& packing_file) {
  for (const auto& m : kModels)
    if (cfg.model == m.first) return m.second(cfg, snapshot, packing_file);
  throw InputError(cfg.source, "model.name", "unknown model '" + cfg.model + "'", "use " + conductance_model_names());
}

HertzRescaling hertz_rescaling(const ThermalConfig& cfg, const Snapshot& snapshot, const std::string& packing_file) {
  HertzRescaling r;
  r.geometric = snapshot.dem.overlaps == "geometric" && !(snapshot.dem.youngs_modulus > 0);
  if (cfg.contact_radius == "hertz-rescaled" && !r.geometric) {
    if (!(snapshot.dem.youngs_modulus > 0))
      throw InputError(packing_file, "dem/youngs_modulus",
                       "unknown DEM modulus, needed by contact_radius = hertz-rescaled",
                       "record it (packer import --youngs-modulus) or set model.contact_radius=overlap");
    if (!(cfg.material.youngs_modulus > 0))
      throw InputError(cfg.source, "material.youngs_modulus", "needed by hertz-rescaled");
    const double nu_dem = snapshot.dem.poisson_ratio > 0 ? snapshot.dem.poisson_ratio
                                                         : cfg.material.poisson_ratio;
    r.factor = bob::hertz_rescale_factor(snapshot.dem.youngs_modulus, nu_dem,
                                         cfg.material.youngs_modulus, cfg.material.poisson_ratio);
  }
  return r;
}

double unit_contact_radius(const ContactUnit& c, bool lens, double hertz_factor) {
  if (!c.is_contact()) return 0.0;
  if (lens) return c.is_wall() ? plane_lens_contact_radius(c.r_i, c.overlap) : lens_contact_radius(c.r_i, c.r_j, c.overlap);
  return hertz_factor * hertz_contact_radius(c.r_eff, c.overlap);
}

double unit_gas_conductivity(const ThermalConfig& cfg, double gamma, const ContactUnit& c,
                             double r_cont, double pressure, double k_g, double temperature) {
  if (!cfg.smoluchowski) return k_g;
  const double h = c.gap();
  double length;
  if (c.is_wall())
    length = c.is_contact() ? bob::feature_length_wall_contact(c.r_i, r_cont)
                            : bob::feature_length_wall_gap(c.r_i, h);
  else
    length = c.is_contact() ? bob::feature_length_pair_contact(c.r_i, c.r_j, r_cont)
                            : bob::feature_length_pair_gap(c.r_i, c.r_j, h);
  return bob::smoluchowski_conductivity(
      k_g, gamma, bob::knudsen(temperature, cfg.gas.molecular_diameter, pressure, length));
}

}  // namespace gk
