#include "gk/thermal_config.hpp"
#include "gk/conductance_model.hpp"

#include <fmt/core.h>
#include <toml++/toml.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>

#include "gk/bob_formulas.hpp"
#include "gk/error.hpp"
#include "gk/gas_database.hpp"
#include "gk/materials.hpp"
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

void check_keys(const toml::table& t, const std::string& file) {
  for (auto&& [k, v] : t) {
    const std::string section(k.str());
    auto it = kSchema.find(section);
    if (it == kSchema.end() || !v.is_table())
      throw InputError(file, section, "unknown section",
                       "known sections: material, gas, model, boundary, solver, sweep, radiation, source, output, packing");
    for (auto&& [k2, v2] : *v.as_table()) {
      (void)v2;
      if (!it->second.count(std::string(k2.str())))
        throw InputError(file, section + "." + std::string(k2.str()), "unknown key",
                         "see configs/thermal/default.toml for the keys");
    }
  }
}

// "gas.pressure=1e3" -> table edit, value parsed as TOML (strings may be bare words).
void apply_override(toml::table& t, const std::string& kv) {
  auto eq = kv.find('=');
  if (eq == std::string::npos)
    throw InputError("--set", kv, "expected section.key=value", "e.g. --set gas.pressure=1e3");
  std::string key = kv.substr(0, eq), val = kv.substr(eq + 1);
  auto dot = key.find('.');
  if (dot == std::string::npos) throw InputError("--set", key, "expected section.key", "e.g. --set gas.pressure=1e3");
  const std::string section = key.substr(0, dot), name = key.substr(dot + 1);
  toml::table parsed;
  try {
    parsed = toml::parse("v = " + val);
  } catch (const toml::parse_error&) {
    try {
      parsed = toml::parse("v = \"" + val + "\"");
    } catch (const toml::parse_error& e) {  // e.g. a bare word with a quote or a line break
      throw InputError("--set", key, "value is neither TOML nor a plain word: " + std::string(e.description()),
                       "write strings without quotes and line breaks, e.g. --set gas.name=helium");
    }
  }
  if (!t.contains(section)) t.insert(section, toml::table{});
  auto* sec = t[section].as_table();
  if (!sec) throw InputError("--set", section, "not a section", "sections are material, gas, model, boundary, solver, sweep, radiation, source, output, packing");
  sec->insert_or_assign(name, *parsed["v"].node());
}

template <class T>
T get(const toml::table& t, const std::string& section, const std::string& key, T dflt,
      const std::string& file) {
  auto node = t[section][key];
  if (!node) return dflt;
  if constexpr (std::is_same_v<T, std::string>) {
    if (auto v = node.value<std::string>()) return *v;
  } else if constexpr (std::is_same_v<T, bool>) {
    if (auto v = node.value<bool>()) return *v;
  } else {
    if (auto v = node.value<double>()) {
      // A huge or NaN value cast to an integer is undefined behaviour: refuse it first.
      if (std::is_integral_v<T> && !(std::abs(*v) < 1e15))
        throw InputError(file, section + "." + key, "is not an integer in range", "see configs/thermal/default.toml for the key");
      return static_cast<T>(*v);
    }
  }
  throw InputError(file, section + "." + key, "has the wrong type", "see configs/thermal/default.toml for the key's type and unit");
}

// A named value of one family: the key is the family's ("model.cylinders").
template <class E>
E choice(const toml::table& t, const Choices<E>& c, E dflt, const std::string& file) {
  const std::string key = c.key(), section = key.substr(0, key.find('.')), name = key.substr(key.find('.') + 1);
  if (!t[section][name]) return dflt;
  return c.parse(get<std::string>(t, section, name, "", file), file);
}

toml::table parse_file(const std::string& path) {
  try {
    return toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    throw InputError(path, "line " + std::to_string(e.source().begin.line), std::string(e.description()),
                     "fix the TOML syntax");
  }
}

void require_positive(double v, const std::string& file, const std::string& field,
                      const std::string& unit, const std::string& fix = "") {
  if (!std::isfinite(v) || !(v > 0))
    throw InputError(file, field, "must be a positive number (" + unit + ")",
                     fix.empty() ? "give a number > 0 in " + unit + ", without a unit suffix" : fix);
}

Material load_material(const toml::table& cfg, const std::string& file, const std::string& db) {
  const std::string name = get<std::string>(cfg, "material", "name", "SiO2", file);
  Material m;
  m.name = name;
  const MaterialDatabase mats = read_material_database(db + "/materials.toml");
  if (const MaterialRecord* r = mats.find(name)) {
    m.k_s = r->k_s.value_or(0.0);
    m.molar_mass = r->molar_mass.value_or(0.0);
    m.youngs_modulus = r->youngs_modulus.value_or(0.0);
    m.poisson_ratio = r->poisson_ratio.value_or(0.0);
    m.density = r->density.value_or(0.0);
    m.emissivity = r->emissivity;
    m.k_s_law = r->k_s_law;
  } else if (!cfg["material"]["k_s"]) {
    throw InputError(file, "material.name", "unknown material '" + name + "' in " + mats.path,
                     "use one of: " + mats.names() + ", or give k_s, molar_mass, ... inline");
  }
  // Inline values override the database and pass the same checks.
  m.k_s = get<double>(cfg, "material", "k_s", m.k_s, file);
  m.molar_mass = get<double>(cfg, "material", "molar_mass", m.molar_mass, file);
  m.youngs_modulus = get<double>(cfg, "material", "youngs_modulus", m.youngs_modulus, file);
  m.poisson_ratio = get<double>(cfg, "material", "poisson_ratio", m.poisson_ratio, file);
  m.density = get<double>(cfg, "material", "density", m.density, file);
  check_material_value(file, "material.k_s", "k_s", m.k_s);
  check_material_value(file, "material.molar_mass", "molar_mass", m.molar_mass);
  check_material_value(file, "material.poisson_ratio", "poisson_ratio", m.poisson_ratio);
  return m;
}

Gas load_gas(const toml::table& cfg, const std::string& file, const std::string& db) {
  const std::string name = get<std::string>(cfg, "gas", "name", "helium", file);
  if (name == Gas::kVacuumName) {  // not a gas of the database: nothing to look up
    Gas g;
    g.name = name;
    g.correlation = GasCorrelation::Constant;
    return g;
  }
  return read_gas(db + "/gases.toml", name, file);
}

ChiRule load_chi_rule(const toml::table& t, const std::string& file) {
  auto node = t["model"]["chi"];
  if (!node) return {};
  return parse_chi_rule(file, node.value_exact<std::string>(), node.is_number() ? node.value<double>() : std::nullopt);
}

std::vector<double> number_list(const toml::table& t, const std::string& section, const std::string& key,
                                const std::string& file, const std::string& unit, const std::string& example) {
  std::vector<double> out;
  auto node = t[section][key];
  if (!node) return out;
  auto* arr = node.as_array();
  if (!arr) throw InputError(file, section + "." + key, "must be a list of numbers (" + unit + ")", example);
  for (auto&& p : *arr) {
    auto v = p.value<double>();
    if (!v) throw InputError(file, section + "." + key, "must be a list of numbers (" + unit + ")", example);
    out.push_back(*v);
  }
  if (out.empty()) throw InputError(file, section + "." + key, "is empty", "list at least one value in " + unit + ", or drop the key");
  return out;
}

void check_emissivity(double e, const std::string& file, const std::string& field) {
  if (!(e >= 0 && e <= 1))
    throw InputError(file, field, "an emissivity must lie in [0, 1]", "e.g. 0.8 for an oxide ceramic, 0.1 for polished steel");
}

// [boundary] temperatures and adiabatic plate, [model] properties, [radiation], [source], the
// nonlinear solver's keys and sweep.temperatures (issue 20).
void load_operating_conditions(const toml::table& t, const std::string& file, ThermalConfig& c) {
  if (t["boundary"]["hot_temperature"]) c.hot_temperature = get<double>(t, "boundary", "hot_temperature", 0.0, file);
  if (t["boundary"]["cold_temperature"]) c.cold_temperature = get<double>(t, "boundary", "cold_temperature", 0.0, file);
  if (c.hot_temperature.has_value() != c.cold_temperature.has_value())
    throw InputError(file, c.hot_temperature ? "boundary.cold_temperature" : "boundary.hot_temperature",
                     "absolute plate temperatures come in pairs", "give both hot_temperature and cold_temperature (K)");
  if (c.hot_temperature) {
    require_positive(*c.hot_temperature, file, "boundary.hot_temperature", "K", "temperatures are absolute, in K");
    require_positive(*c.cold_temperature, file, "boundary.cold_temperature", "K", "temperatures are absolute, in K");
  }
  c.adiabatic = choice(t, adiabatic_choices(), c.adiabatic, file);
  c.plate_emissivity = get<double>(t, "boundary", "plate_emissivity", c.plate_emissivity, file);
  check_emissivity(c.plate_emissivity, file, "boundary.plate_emissivity");

  c.properties = choice(t, properties_choices(), c.properties, file);
  c.radiation.model = choice(t, radiation_choices(), c.radiation.model, file);
  if (t["radiation"]["rays"]) {
    c.radiation.rays = get<long>(t, "radiation", "rays", 0, file);
    if (c.radiation.rays < 1)
      throw InputError(file, "radiation.rays", "must be at least 1 ray per grain", "drop the key for the default");
  }
  c.radiation.seed = get<int64_t>(t, "radiation", "seed", c.radiation.seed, file);
  c.radiation.patches = get<int>(t, "radiation", "patches", c.radiation.patches, file);
  if (!valid_patch_count(c.radiation.patches))
    throw InputError(file, "radiation.patches", "must be 1, 6, 24, 54 or 96",
                     "6 (default): a radiosity per face of the normal's cube; 6 m^2: each face in m x m cells");
  if (t["radiation"]["emissivity"]) {
    c.radiation.emissivity = get<double>(t, "radiation", "emissivity", 0.0, file);
    check_emissivity(*c.radiation.emissivity, file, "radiation.emissivity");
  }

  c.power_density = get<double>(t, "source", "power_density", c.power_density, file);
  if (!std::isfinite(c.power_density) || c.power_density < 0)
    throw InputError(file, "source.power_density", "must be a number >= 0 (W/m^3 of grain volume)",
                     "heat sinks are not modelled; 0 means no source");
  c.power_from_packing = choice(t, power_source_choices(), PowerSource::None, file) == PowerSource::Packing;
  c.nonlinear_tolerance = get<double>(t, "solver", "nonlinear_tolerance", c.nonlinear_tolerance, file);
  if (!(c.nonlinear_tolerance > 0 && c.nonlinear_tolerance < 1e-2))
    throw InputError(file, "solver.nonlinear_tolerance", "must lie in (0, 1e-2) (largest temperature change / span)",
                     "the default is 1e-9");
  c.max_iterations = get<long>(t, "solver", "max_iterations", c.max_iterations, file);
  if (c.max_iterations < 1 || c.max_iterations > 100000)
    throw InputError(file, "solver.max_iterations", "must lie in [1, 100000]", "the default is 200");
  c.initial_guess = choice(t, initial_guess_choices(), c.initial_guess, file);
  c.sweep_temperatures = number_list(t, "sweep", "temperatures", file, "K", "e.g. temperatures = [300, 600, 900]");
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
  if (!path.empty() && !std::filesystem::exists(path))
    throw InputError(path, "", "config file does not exist", "check the path");
  toml::table t = path.empty() ? toml::table{} : parse_file(path);
  const std::string file = path.empty() ? "<defaults>" : path;
  for (const auto& o : overrides) apply_override(t, o);
  check_keys(t, file);

  ThermalConfig c;
  c.source = file;
  c.material = load_material(t, file, db);
  c.gas = load_gas(t, file, db);
  c.pressure = get<double>(t, "gas", "pressure", c.pressure, file);
  c.temperature = get<double>(t, "gas", "temperature", c.temperature, file);
  if (t["gas"]["conductivity"]) c.fixed_gas_conductivity = get<double>(t, "gas", "conductivity", 0.0, file);
  c.model = choice(t, model_choices(), c.model, file);
  c.cylinders = choice(t, cylinder_choices(), c.cylinders, file);
  c.original_bob_above_alpha = get<double>(t, "model", "original_bob_above_alpha", c.original_bob_above_alpha, file);
  c.smoluchowski = get<bool>(t, "model", "smoluchowski", c.smoluchowski, file);
  c.contact_radius = choice(t, contact_radius_choices(), c.contact_radius, file);
  c.gap_cutoff = get<double>(t, "model", "gap_cutoff", c.gap_cutoff, file);
  c.chi = load_chi_rule(t, file);
  c.boundary = choice(t, boundary_choices(), c.boundary, file);
  c.chi_table = get<std::string>(t, "model", "chi_table", c.chi_table, file);
  c.unit_table = get<std::string>(t, "model", "unit_table", db + "/unit_table.h5", file);
  c.solver = choice(t, solver_choices(), c.solver, file);
  c.amg_tolerance = get<double>(t, "solver", "tolerance", c.amg_tolerance, file);
  c.auto_amg_above = get<long>(t, "solver", "auto_amg_above", c.auto_amg_above, file);
  c.write_units = get<bool>(t, "output", "units", c.write_units, file);
  c.overlap.max_share = get<double>(t, "packing", "max_overlap", c.overlap.max_share, file);
  c.overlap.allowed = get<bool>(t, "packing", "allow_overlap", c.overlap.allowed, file);
  if (!(c.overlap.max_share >= 0 && c.overlap.max_share < 1))
    throw InputError(file, "packing.max_overlap", "must lie in [0, 1) (a share of the smaller diameter)",
                     "the default is 0.05");
  if (auto n = t["packing"]["snapshot"]) {
    if (auto s = n.value<std::string>()) c.snapshot = *s;
    else if (auto i = n.value<int64_t>()) c.snapshot = std::to_string(*i);
  }
  if (auto* arr = t["sweep"]["pressures"].as_array()) {
    for (auto&& p : *arr) {
      auto v = p.value<double>();
      if (!v) throw InputError(file, "sweep.pressures", "must be a list of numbers (Pa)", "e.g. pressures = [10, 1e3, 1e5]");
      c.sweep_pressures.push_back(*v);
    }
    if (c.sweep_pressures.empty()) throw InputError(file, "sweep.pressures", "is empty", "list at least one pressure in Pa, or drop the key");
  }

  load_operating_conditions(t, file, c);

  // Validation: values and units that cannot be right.
  require_positive(c.pressure, file, "gas.pressure", "Pa");
  for (double p : c.sweep_pressures) require_positive(p, file, "sweep.pressures", "Pa");
  require_positive(c.temperature, file, "gas.temperature", "K", "temperatures are absolute, in K");
  if (!c.gas.is_vacuum()) check_gas_temperature(c.gas, c.temperature, file, "gas.temperature");
  if (c.hot_temperature) {
    check_operating_temperature(c, *c.hot_temperature, file, "boundary.hot_temperature");
    check_operating_temperature(c, *c.cold_temperature, file, "boundary.cold_temperature");
  } else {
    check_law_temperature(c, c.temperature, file, "gas.temperature");  // its gas range is checked above
  }
  for (double T : c.sweep_temperatures) {
    require_positive(T, file, "sweep.temperatures", "K", "temperatures are absolute, in K");
    check_operating_temperature(c, T, file, "sweep.temperatures");
  }
  if (c.fixed_gas_conductivity) require_positive(*c.fixed_gas_conductivity, file, "gas.conductivity", "W/mK");
  if (!c.gas.is_vacuum() && (!(c.k_gas() > 0) || !std::isfinite(c.k_gas())))
    throw InputError(file, "gas.temperature", "the gas correlation gives a non-positive or infinite k_g here", "check the gas entry's coefficients in gases.toml or give gas.conductivity");
  require_positive(c.original_bob_above_alpha, file, "model.original_bob_above_alpha", "alpha");
  if (c.auto_amg_above <= 0) throw InputError(file, "solver.auto_amg_above", "must be a positive number of unknowns", "the default is 50000");
  if (!(c.gap_cutoff >= 0) || c.gap_cutoff > 10)
    throw InputError(file, "model.gap_cutoff", "must lie in [0, 10] (units of r_ij)", "the paper's is 0.5");
  require_positive(c.amg_tolerance, file, "solver.tolerance", "relative residual");
  check_combinations(c, file);

  std::ostringstream s;
  s << t;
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
