#include "gk/conductance_model.hpp"

#include <array>

#include "gk/bob_formulas.hpp"
#include "gk/error.hpp"

namespace gk {

namespace {

using Factory = std::unique_ptr<ConductanceModel> (*)(const ThermalConfig&, const Snapshot&, const std::string&);
using Validate = void (*)(const ThermalConfig&, const std::string& file);

struct ModelRow {
  Choice<ModelKind> choice;
  Factory make;
  Validate validate;  // the model's checks of the keys it owns
};

// The registry: a model is one file and one row here.
const std::array<ModelRow, 3> kModels = {{
    {{"modified-bob", ModelKind::ModifiedBob, "the paper's modified Batchelor & O'Brien unit with cylinders"},
     make_modified_bob_model, validate_modified_bob_config},
    {{"liggghts-contact", ModelKind::LiggghtsContact, "solid contacts only, as LIGGGHTS heat/gran/conduction"},
     [](const ThermalConfig& c, const Snapshot&, const std::string&) { return make_liggghts_contact_model(c); },
     [](const ThermalConfig& c, const std::string& file) { refuse_cylinder_keys(c, file, "contacts only"); }},
    {{"partitioned-bob", ModelKind::PartitionedBob, "flux tubes over each radical face, calibrated by FEM units"},
     make_partitioned_bob_model, validate_partitioned_bob_config},
}};

const ModelRow& row(ModelKind kind) {
  for (const ModelRow& m : kModels)
    if (m.choice.value == kind) return m;
  return kModels.front();
}

}  // namespace

const Choices<ModelKind>& model_choices() {
  static const Choices<ModelKind> c = choices_of<ModelKind>("model.name", kModels);
  return c;
}

std::unique_ptr<ConductanceModel> make_conductance_model(const ThermalConfig& cfg,
                                                         const Snapshot& snapshot,
                                                         const std::string& packing_file) {
  return row(cfg.model).make(cfg, snapshot, packing_file);
}

void validate_model_config(const ThermalConfig& cfg, const std::string& file) { row(cfg.model).validate(cfg, file); }

void refuse_cylinder_keys(const ThermalConfig& cfg, const std::string& file, const std::string& why) {
  const std::string model = model_choices().name(cfg.model);
  if (cfg.chi.kind != ChiRule::Kind::Paper)
    throw InputError(file, "model.chi", "sets the cylinders of modified-bob; model " + model + " has none",
                     "drop model.chi or use model.name = modified-bob");
  if (cfg.cylinders != Cylinders::Auto)
    throw InputError(file, "model.cylinders", model + " has no cylinders (" + why + ")", "drop model.cylinders");
}

HertzRescaling hertz_rescaling(const ThermalConfig& cfg, const Snapshot& snapshot, const std::string& packing_file) {
  HertzRescaling r;
  r.geometric = snapshot.dem.overlaps == "geometric" && !(snapshot.dem.youngs_modulus > 0);
  if (cfg.contact_radius == ContactRadius::HertzRescaled && !r.geometric) {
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
  return hertz_factor * hertz_contact_radius(c.r_eff(), c.overlap);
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
