#include "gk/gas_database.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <set>

#include "gk/error.hpp"
#include "gk/thermal_options.hpp"

namespace gk {

namespace {

// Keys each correlation (gas_correlation_choices) needs, beyond the common ones.
const std::map<GasCorrelation, std::set<std::string>> kCorrelationKeys = {
    {GasCorrelation::Power, {"coeff", "exponent"}},
    {GasCorrelation::PolynomialCelsius, {"coeffs"}},
    {GasCorrelation::Constant, {"conductivity"}},
};
const std::set<std::string> kCommonKeys = {"description", "correlation", "molecular_diameter", "molar_mass",
                                           "t_min_K", "t_max_K"};

std::string joined(const std::set<std::string>& keys) {
  std::string out;
  for (const std::string& k : keys) out += (out.empty() ? "" : ", ") + k;
  return out;
}

double number_at(const toml::table& e, const std::string& key, const std::string& file, const std::string& field) {
  const auto v = e[key].value<double>();
  if (!e.contains(key)) throw InputError(file, field, "missing", "give " + key);
  if (!v || !std::isfinite(*v)) throw InputError(file, field, "is not a finite number", "write a plain number (SI units, no suffix)");
  return *v;
}

double positive_at(const toml::table& e, const std::string& key, const std::string& file, const std::string& field,
                   const std::string& unit) {
  const double v = number_at(e, key, file, field);
  if (!(v > 0)) throw InputError(file, field, fmt::format("must be a positive number ({}), got {:g}", unit, v), "give a number > 0 in " + unit);
  return v;
}

Gas parse_gas(const std::string& name, const toml::table& e, const std::string& file) {
  Gas g;
  g.name = name;
  const Choices<GasCorrelation>& correlations = gas_correlation_choices();
  const auto corr = e["correlation"].value<std::string>();
  if (!corr) throw InputError(file, name + ".correlation", "missing or not a string", "use " + correlations.family().listed());
  const Choice<GasCorrelation>* row = correlations.find(*corr);
  if (!row)
    throw InputError(file, name + ".correlation", "unknown correlation '" + *corr + "'", "use " + correlations.family().listed());
  g.correlation = row->value;
  const auto known = kCorrelationKeys.find(g.correlation);
  for (auto&& [k, v] : e) {
    (void)v;
    const std::string key(k.str());
    if (!kCommonKeys.count(key) && !known->second.count(key))
      throw InputError(file, name + "." + key, "unknown key for correlation '" + *corr + "'",
                       "keys: " + joined(kCommonKeys) + " and " + joined(known->second));
  }
  if (g.correlation == GasCorrelation::Power) {
    g.coeff = positive_at(e, "coeff", file, name + ".coeff", "W/mK at 1 K");
    g.exponent = number_at(e, "exponent", file, name + ".exponent");
  } else if (g.correlation == GasCorrelation::PolynomialCelsius) {
    const toml::array* arr = e["coeffs"].as_array();
    if (!arr || arr->empty()) throw InputError(file, name + ".coeffs", "missing or empty", "give a list of numbers");
    for (size_t i = 0; i < arr->size(); ++i) {
      const auto c = (*arr)[i].value<double>();
      if (!c || !std::isfinite(*c)) throw InputError(file, fmt::format("{}.coeffs[{}]", name, i), "is not a finite number",
                                                  "write a plain number");
      g.coeffs.push_back(*c);
    }
  } else {
    g.coeff = positive_at(e, "conductivity", file, name + ".conductivity", "W/mK");
  }
  g.molecular_diameter = positive_at(e, "molecular_diameter", file, name + ".molecular_diameter", "m");
  if (g.molecular_diameter > 1e-8)
    throw InputError(file, name + ".molecular_diameter", fmt::format("{:g} m is larger than any gas molecule", g.molecular_diameter),
                     "units are m, e.g. 2.15e-10");
  g.molar_mass = positive_at(e, "molar_mass", file, name + ".molar_mass", "g/mol");
  g.t_min = positive_at(e, "t_min_K", file, name + ".t_min_K", "K");
  g.t_max = positive_at(e, "t_max_K", file, name + ".t_max_K", "K");
  if (!(g.t_min < g.t_max))
    throw InputError(file, name + ".t_max_K", fmt::format("must exceed t_min_K ({:g} K)", g.t_min),
                     "give the correlation's range in K, t_min_K < t_max_K");
  for (double t : {g.t_min, g.t_max})
    if (!(g.conductivity(t) > 0))
      throw InputError(file, name, fmt::format("the correlation gives k_g = {:g} W/mK at {:g} K", g.conductivity(t), t),
                       "check the coefficients or narrow t_min_K / t_max_K");
  return g;
}

}  // namespace

Gas read_gas(const std::string& db_file, const std::string& name, const std::string& config_file,
             const std::string& field) {
  if (!std::filesystem::is_regular_file(db_file))
    throw InputError(db_file, "", "gases database not found",
                     "point --database to a directory with gases.toml (the project's is configs/)");
  toml::table t;
  try {
    t = toml::parse_file(db_file);
  } catch (const toml::parse_error& e) {
    throw InputError(db_file, fmt::format("line {}", e.source().begin.line), fmt::format("cannot read gases: {}", e.description()),
                     "point --database to a directory with gases.toml or fix its TOML syntax");
  }
  std::string known;
  const Gas* found = nullptr;
  std::vector<Gas> gases;
  gases.reserve(t.size());
  for (auto&& [k, node] : t) {
    const std::string n(k.str());
    const toml::table* e = node.as_table();
    if (!e) throw InputError(db_file, n, "is not a gas table", "write [" + n + "] followed by its properties");
    gases.push_back(parse_gas(n, *e, db_file));
    known += (known.empty() ? "" : ", ") + n;
  }
  for (const Gas& g : gases)
    if (g.name == name) found = &g;
  if (!found) throw InputError(config_file, field, "unknown gas '" + name + "' in " + db_file, "use one of: " + known);
  return *found;
}

void check_gas_temperature(const Gas& gas, double t, const std::string& file, const std::string& field) {
  if (t >= gas.t_min && t <= gas.t_max) return;
  std::string fix = fmt::format("the {} correlation holds from {:g} K to {:g} K", gas.name, gas.t_min, gas.t_max);
  const double kelvin = t + 273.15;  // the number may have been meant in degrees Celsius
  if (kelvin >= gas.t_min && kelvin <= gas.t_max) fix = fmt::format("did you mean {:g} K? ", kelvin) + fix;
  throw InputError(file, field, fmt::format("{:g} K is outside the range of the {} conductivity correlation", t, gas.name),
                   fix);
}

}  // namespace gk
