#include "gk/thermal_config.hpp"
#include "gk/conductance_model.hpp"

#include <fmt/core.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>

#include "gk/bob_formulas.hpp"
#include "gk/error.hpp"
#include "gk/gas_database.hpp"
#include "gk/materials.hpp"
#include "gk/toml_reader.hpp"
#include "gk/view_factors.hpp"

#ifndef GK_CONFIG_DIR
#define GK_CONFIG_DIR "configs"
#endif

namespace gk {

std::string default_database_dir() { return GK_CONFIG_DIR; }

double Gas::conductivity(double t) const {
  if (is_vacuum()) return 0.0;
  switch (correlation) {
    case GasCorrelation::Power: return bob::power_law_conductivity(coeff, exponent, t);
    case GasCorrelation::PolynomialCelsius:
      return bob::polynomial_celsius_conductivity(coeffs.data(), static_cast<int>(coeffs.size()), t);
    case GasCorrelation::Constant: break;
  }
  return coeff;
}

double Gas::mean_conductivity(double a, double b) const {
  if (is_vacuum()) return 0.0;
  switch (correlation) {
    case GasCorrelation::Power: return bob::power_law_mean_conductivity(coeff, exponent, a, b);
    case GasCorrelation::PolynomialCelsius:
      return bob::polynomial_celsius_mean_conductivity(coeffs.data(), static_cast<int>(coeffs.size()), a, b);
    case GasCorrelation::Constant: break;
  }
  return coeff;
}

double Material::k_s_mean(double a, double b) const { return k_s_law ? k_s_law->mean_over(a, b) : k_s; }

double ThermalConfig::k_gas() const {
  return fixed_gas_conductivity ? *fixed_gas_conductivity : gas.conductivity(temperature);
}

bool ThermalConfig::nonlinear() const {
  return hot_temperature || cold_temperature || !sweep_temperatures.empty() || properties == Properties::Temperature ||
         radiation.on() || has_source() || adiabatic != AdiabaticPlate::None;
}

double ThermalConfig::grain_emissivity() const { return radiation.emissivity ? *radiation.emissivity : material.emissivity.value_or(-1); }

namespace {

const std::map<std::string, std::set<std::string>> kSchema = {
    {"material", {"name", "k_s", "molar_mass", "youngs_modulus", "poisson_ratio", "density"}},
    {"gas", {"name", "pressure", "temperature", "conductivity"}},
    {"model", {"name", "cylinders", "original_bob_above_alpha", "smoluchowski", "contact_radius",
               "gap_cutoff", "chi", "chi_table", "unit_table", "properties"}},
    {"boundary", {"kind", "hot_temperature", "cold_temperature", "adiabatic", "plate_emissivity"}},
    {"solver", {"name", "tolerance", "auto_amg_above", "nonlinear_tolerance", "max_iterations", "initial_guess"}},
    {"sweep", {"pressures", "temperatures"}},
    {"radiation", {"model", "rays", "seed", "emissivity", "patches"}},
    {"source", {"power_density", "per_grain"}},
    {"output", {"units"}},
    {"packing", {"snapshot", "max_overlap", "allow_overlap"}},
};

constexpr const char* kKeysFix = "see configs/thermal/default.toml for the keys";
const std::string kAbsolute = "temperatures are absolute, in K";
const Range kEmissivity{0, 1, false, false, "an emissivity"};
const std::string kEmissivityFix = "e.g. 0.8 for an oxide ceramic, 0.1 for polished steel";
constexpr int64_t kLargestInteger = 1'000'000'000'000'000;  // 1e15: exact in a double

Material load_material(const TomlReader& r, const std::string& db) {
  const std::string& file = r.file();
  const std::string name = r.text("material", "name", "SiO2");
  Material m;
  m.name = name;
  const MaterialDatabase mats = read_material_database(db + "/materials.toml");
  if (const MaterialRecord* rec = mats.find(name)) {
    m.k_s = rec->k_s.value_or(0.0);
    m.molar_mass = rec->molar_mass.value_or(0.0);
    m.youngs_modulus = rec->youngs_modulus.value_or(0.0);
    m.poisson_ratio = rec->poisson_ratio.value_or(0.0);
    m.density = rec->density.value_or(0.0);
    m.emissivity = rec->emissivity;
    m.k_s_law = rec->k_s_law;
  } else if (!r.has("material", "k_s")) {
    throw InputError(file, "material.name", "unknown material '" + name + "' in " + mats.path,
                     "use one of: " + mats.names() + ", or give k_s, molar_mass, ... inline");
  }
  // Inline values override the database and pass the same checks.
  m.k_s = r.number("material", "k_s", m.k_s);
  m.molar_mass = r.number("material", "molar_mass", m.molar_mass);
  m.youngs_modulus = r.number("material", "youngs_modulus", m.youngs_modulus);
  m.poisson_ratio = r.number("material", "poisson_ratio", m.poisson_ratio);
  m.density = r.number("material", "density", m.density);
  check_material_value(file, "material.k_s", "k_s", m.k_s);
  check_material_value(file, "material.molar_mass", "molar_mass", m.molar_mass);
  check_material_value(file, "material.poisson_ratio", "poisson_ratio", m.poisson_ratio);
  return m;
}

Gas load_gas(const TomlReader& r, const std::string& db) {
  const std::string name = r.text("gas", "name", "helium");
  if (name == Gas::kVacuumName) {  // not a gas of the database: nothing to look up
    Gas g;
    g.name = name;
    g.correlation = GasCorrelation::Constant;
    return g;
  }
  return read_gas(db + "/gases.toml", name, r.file());
}

ChiRule load_chi_rule(const TomlReader& r) {
  auto node = r.table()["model"]["chi"];
  if (!node) return {};
  return parse_chi_rule(r.file(), node.value_exact<std::string>(), node.is_number() ? node.value<double>() : std::nullopt);
}

// [boundary] temperatures and adiabatic plate, [model] properties, [radiation], [source], the
// nonlinear solver's keys and sweep.temperatures (issue 20).
void load_operating_conditions(const TomlReader& r, ThermalConfig& c) {
  const std::string& file = r.file();
  c.hot_temperature = r.optional_number("boundary", "hot_temperature", Range::positive("K"), kAbsolute);
  c.cold_temperature = r.optional_number("boundary", "cold_temperature", Range::positive("K"), kAbsolute);
  if (c.hot_temperature.has_value() != c.cold_temperature.has_value())
    throw InputError(file, c.hot_temperature ? "boundary.cold_temperature" : "boundary.hot_temperature",
                     "absolute plate temperatures come in pairs", "give both hot_temperature and cold_temperature (K)");
  c.adiabatic = r.choice(adiabatic_choices(), c.adiabatic);
  c.plate_emissivity = r.number("boundary", "plate_emissivity", c.plate_emissivity, kEmissivity, kEmissivityFix);

  c.properties = r.choice(properties_choices(), c.properties);
  c.radiation.model = r.choice(radiation_choices(), c.radiation.model);
  c.radiation.rays = r.integer("radiation", "rays", c.radiation.rays, 1, kLargestInteger, "at least 1 ray per grain; drop the key for the default");
  c.radiation.seed = r.integer("radiation", "seed", c.radiation.seed, -kLargestInteger, kLargestInteger);
  c.radiation.patches = static_cast<int>(r.integer("radiation", "patches", c.radiation.patches, 1, 96, "1, 6, 24, 54 or 96"));
  if (!valid_patch_count(c.radiation.patches))
    throw InputError(file, "radiation.patches", "must be 1, 6, 24, 54 or 96",
                     "6 (default): a radiosity per face of the normal's cube; 6 m^2: each face in m x m cells");
  c.radiation.emissivity = r.optional_number("radiation", "emissivity", kEmissivity, kEmissivityFix);

  c.power_density = r.number("source", "power_density", c.power_density, Range{0, 1e308, false, false, "W/m^3 of grain volume"},
                             "heat sinks are not modelled; 0 means no source");
  c.power_from_packing = r.choice(power_source_choices(), PowerSource::None) == PowerSource::Packing;
  c.nonlinear_tolerance = r.number("solver", "nonlinear_tolerance", c.nonlinear_tolerance,
                                   Range{0, 1e-2, true, true, "largest temperature change / span"}, "the default is 1e-9");
  c.max_iterations = r.integer("solver", "max_iterations", c.max_iterations, 1, 100000, "the default is 200");
  c.initial_guess = r.choice(initial_guess_choices(), c.initial_guess);
  c.sweep_temperatures = r.numbers("sweep", "temperatures", Range::positive("K"), "e.g. temperatures = [300, 600, 900]");
}

// With model.properties = temperature, `t` (K) must lie in the material's k_s(T) range.
void check_law_temperature(const ThermalConfig& c, double t, const std::string& file, const std::string& field) {
  if (c.properties != Properties::Temperature || !c.material.k_s_law || c.material.k_s_law->covers(t)) return;
  const TemperatureLaw& law = *c.material.k_s_law;
  throw InputError(file, field,
                   fmt::format("{:g} K is outside the range of {}'s k_s(T), {:g} .. {:g} K", t, c.material.name,
                               law.t_min, law.t_max),
                   "choose a temperature inside it, or model.properties = constant");
}

// A plate or mean temperature the solve will use: inside the gas correlation's range (unless k_g
// is fixed) and the k_s(T) law's (with model.properties = temperature).
void check_operating_temperature(const ThermalConfig& c, double t, const std::string& file, const std::string& field) {
  if (!c.gas.is_vacuum() && !c.fixed_gas_conductivity) check_gas_temperature(c.gas, t, file, field);
  check_law_temperature(c, t, file, field);
}

// Temperatures, sources and radiation that cannot go together.
void check_operating_combinations(const ThermalConfig& c, const std::string& file) {
  if (c.hot_temperature) {
    if (!c.sweep_temperatures.empty())
      throw InputError(file, "sweep.temperatures", "sweeps the mean temperature, but the plates have absolute temperatures",
                       "drop sweep.temperatures or boundary.hot_temperature / cold_temperature");
    if (!c.has_source() && !(*c.hot_temperature > *c.cold_temperature))
      throw InputError(file, "boundary.hot_temperature",
                       fmt::format("{:g} K is not above cold_temperature {:g} K, and no heat source drives the bed",
                                   *c.hot_temperature, *c.cold_temperature),
                       "make the hot plate hotter, or add [source] power_density (then equal plates are allowed)");
    if (c.has_source() && *c.hot_temperature < *c.cold_temperature)
      throw InputError(file, "boundary.hot_temperature", "is below cold_temperature", "swap them, or make them equal");
  }
  if (c.has_source() && c.boundary != BoundaryKind::Plates)
    throw InputError(file, "source.power_density", "a heat source needs boundary.kind = plates (held grain layers would absorb it)",
                     "set boundary.kind = plates");
  if (c.adiabatic != AdiabaticPlate::None && !c.has_source())
    throw InputError(file, "boundary.adiabatic", "an adiabatic plate leaves only one boundary: without a heat source no heat flows",
                     "add [source] power_density, or drop boundary.adiabatic");
  if (c.adiabatic != AdiabaticPlate::None && c.boundary != BoundaryKind::Plates)
    throw InputError(file, "boundary.adiabatic", "names a plate, but boundary.kind is grain-layers", "set boundary.kind = plates");
  if (c.properties == Properties::Temperature && !c.material.k_s_law)
    throw InputError(file, "model.properties", "temperature-dependent properties need the material's k_s(T); " + c.material.name +
                     " has only a constant k_s",
                     "add k_s_polynomial + k_s_range (or k_s_table) and k_s_source to its materials.toml entry, or use constant");
  if (c.radiation.on() && c.grain_emissivity() < 0)
    throw InputError(file, "radiation.emissivity", "radiation needs the grains' emissivity; material " + c.material.name + " has none",
                     "set radiation.emissivity (e.g. 0.8), or add emissivity to the material");
  if (c.properties == Properties::Temperature && c.fixed_gas_conductivity)
    throw InputError(file, "gas.conductivity", "a fixed k_g cannot follow the temperature (model.properties = temperature)",
                     "drop gas.conductivity or set model.properties = constant");
}

// Combinations of valid values that make no sense together.
void check_combinations(const ThermalConfig& c, const std::string& file) {
  if (c.gas.is_vacuum()) {
    if (c.fixed_gas_conductivity)
      throw InputError(file, "gas.conductivity", "a vacuum has no gas conductivity",
                       "drop gas.conductivity or choose a gas");
    if (!c.sweep_pressures.empty())
      throw InputError(file, "sweep.pressures", "a vacuum has no gas pressure to sweep",
                       "drop sweep.pressures or choose a gas");
  }
  validate_model_config(c, file);
  check_operating_combinations(c, file);
}

}  // namespace

std::string ChiRule::describe() const {
  switch (kind) {
    case Kind::Paper: return "paper (eq. 2-5)";
    case Kind::Fem: return "fem";
    case Kind::Constant: {
      std::ostringstream s;
      s << constant;
      return s.str();
    }
  }
  return "";
}

ChiRule parse_chi_rule(const std::string& file, const std::optional<std::string>& word,
                       const std::optional<double>& number) {
  ChiRule r;
  if (word) {
    r.kind = chi_choices().parse(*word, file);
    return r;
  }
  if (number) {
    // chi = r_eff / r_min: a cylinder of no width, or much wider than the grain, is no cylinder
    if (!std::isfinite(*number) || !(*number > 0) || *number > 2)
      throw InputError(file, "model.chi", "a constant chi must lie in (0, 2]",
                       "the literature uses 0.5 at alpha = 120 and 0.71 at alpha = 10");
    r.kind = ChiRule::Kind::Constant;
    r.constant = *number;
    return r;
  }
  throw InputError(file, "model.chi", "has the wrong type", "use " + chi_choices().family().listed() + ", e.g. 0.71");
}

ThermalConfig load_thermal_config(const std::string& path, const std::vector<std::string>& overrides,
                                  const std::string& db) {
  const std::string file = path.empty() ? "<defaults>" : path;
  TomlReader r = path.empty() ? TomlReader(toml::table{}, file) : TomlReader::from_file(path);
  for (const auto& o : overrides) r.set(o);
  r.check_schema(kSchema, kKeysFix);

  ThermalConfig c;
  c.source = file;
  c.material = load_material(r, db);
  c.gas = load_gas(r, db);
  c.pressure = r.number("gas", "pressure", c.pressure, Range::positive("Pa"));
  c.temperature = r.number("gas", "temperature", c.temperature, Range::positive("K"), kAbsolute);
  c.fixed_gas_conductivity = r.optional_number("gas", "conductivity", Range::positive("W/mK"));
  c.model = r.choice(model_choices(), c.model);
  c.cylinders = r.choice(cylinder_choices(), c.cylinders);
  c.original_bob_above_alpha = r.number("model", "original_bob_above_alpha", c.original_bob_above_alpha, Range::positive("alpha"));
  c.smoluchowski = r.flag("model", "smoluchowski", c.smoluchowski);
  c.contact_radius = r.choice(contact_radius_choices(), c.contact_radius);
  c.gap_cutoff = r.number("model", "gap_cutoff", c.gap_cutoff, Range{0, 10, false, false, "units of r_ij"}, "the paper's is 0.5");
  c.chi = load_chi_rule(r);
  c.boundary = r.choice(boundary_choices(), c.boundary);
  c.chi_table = r.text("model", "chi_table", c.chi_table);
  c.unit_table = r.text("model", "unit_table", db + "/unit_table.h5");
  c.solver = r.choice(solver_choices(), c.solver);
  c.amg_tolerance = r.number("solver", "tolerance", c.amg_tolerance, Range::positive("relative residual"));
  c.auto_amg_above = r.integer("solver", "auto_amg_above", c.auto_amg_above, 1, kLargestInteger, "a number of unknowns; the default is 50000");
  c.write_units = r.flag("output", "units", c.write_units);
  c.overlap.max_share = r.number("packing", "max_overlap", c.overlap.max_share,
                                 Range{0, 1, false, true, "a share of the smaller diameter"}, "the default is 0.05");
  c.overlap.allowed = r.flag("packing", "allow_overlap", c.overlap.allowed);
  if (auto n = r.table()["packing"]["snapshot"]) {
    if (auto s = n.value<std::string>()) c.snapshot = *s;
    else if (auto i = n.value<int64_t>()) c.snapshot = std::to_string(*i);
  }
  c.sweep_pressures = r.numbers("sweep", "pressures", Range::positive("Pa"), "e.g. pressures = [10, 1e3, 1e5]");

  load_operating_conditions(r, c);

  // Validation: values that cannot go together.
  if (!c.gas.is_vacuum()) check_gas_temperature(c.gas, c.temperature, file, "gas.temperature");
  if (c.hot_temperature) {
    check_operating_temperature(c, *c.hot_temperature, file, "boundary.hot_temperature");
    check_operating_temperature(c, *c.cold_temperature, file, "boundary.cold_temperature");
  } else {
    check_law_temperature(c, c.temperature, file, "gas.temperature");  // its gas range is checked above
  }
  for (double T : c.sweep_temperatures) check_operating_temperature(c, T, file, "sweep.temperatures");
  if (!c.gas.is_vacuum() && (!(c.k_gas() > 0) || !std::isfinite(c.k_gas())))
    throw InputError(file, "gas.temperature", "the gas correlation gives a non-positive or infinite k_g here", "check the gas entry's coefficients in gases.toml or give gas.conductivity");
  check_combinations(c, file);

  std::ostringstream s;
  s << r.table();
  c.resolved_text = s.str();
  return c;
}

std::vector<double> run_temperatures(ThermalConfig& c, const std::vector<double>& given, const std::string& option) {
  if (!given.empty()) {
    if (c.hot_temperature)
      throw InputError("", option, "sweeps the mean temperature, but the config fixes absolute plate temperatures",
                       "drop " + option + " or boundary.hot_temperature / cold_temperature");
    for (double T : given) {
      if (!(T > 0) || !std::isfinite(T)) throw InputError("", option, "temperatures must be positive and finite (K)");
      check_operating_temperature(c, T, "", option);
    }
    c.sweep_temperatures = given;
  }
  return c.sweep_temperatures.empty() ? std::vector<double>{c.temperature} : c.sweep_temperatures;
}

std::vector<double> run_pressures(ThermalConfig& c, const std::vector<double>& given, const std::string& option) {
  if (!given.empty()) c.sweep_pressures = given;
  for (double p : c.sweep_pressures)
    if (!(p > 0) || !std::isfinite(p)) throw InputError("", option, "pressures must be positive and finite (Pa)");
  if (!given.empty() && c.gas.is_vacuum())
    throw InputError("", option, "a vacuum has no gas pressure to sweep", "drop " + option + " or choose a gas");
  return c.sweep_pressures.empty() ? std::vector<double>{c.pressure} : c.sweep_pressures;
}

}  // namespace gk
