#include "gk/gas_database.hpp"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <set>

#include "gk/error.hpp"
#include "gk/thermal_options.hpp"
#include "gk/toml_reader.hpp"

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

Gas parse_gas(const TomlReader& r, const std::string& name) {
  const std::string& file = r.file();
  const toml::table& e = *r.table()[name].as_table();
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
  std::set<std::string> keys = kCommonKeys;
  keys.insert(known->second.begin(), known->second.end());
  r.check_keys(name, keys, "for correlation '" + *corr + "'");
  if (g.correlation == GasCorrelation::Power) {
    g.coeff = r.required_number(name, "coeff", Range::positive("W/mK at 1 K"));
    g.exponent = r.required_number(name, "exponent");
  } else if (g.correlation == GasCorrelation::PolynomialCelsius) {
    if (!r.has(name, "coeffs")) throw InputError(file, name + ".coeffs", "is missing", "give coeffs = [c0, c1, ...]");
    g.coeffs = r.numbers(name, "coeffs", {}, "write coeffs = [c0, c1, ...]");
  } else {
    g.coeff = r.required_number(name, "conductivity", Range::positive("W/mK"));
  }
  g.molecular_diameter = r.required_number(name, "molecular_diameter", Range::positive("m"));
  if (g.molecular_diameter > 1e-8)
    throw InputError(file, name + ".molecular_diameter", fmt::format("{:g} m is larger than any gas molecule", g.molecular_diameter),
                     "units are m, e.g. 2.15e-10");
  g.molar_mass = r.required_number(name, "molar_mass", Range::positive("g/mol"));
  g.t_min = r.required_number(name, "t_min_K", Range::positive("K"));
  g.t_max = r.required_number(name, "t_max_K", Range::positive("K"));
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
  const TomlReader r = TomlReader::from_file(db_file);
  const toml::table& t = r.table();
  std::string known;
  const Gas* found = nullptr;
  std::vector<Gas> gases;
  gases.reserve(t.size());
  for (auto&& [k, node] : t) {
    const std::string n(k.str());
    const toml::table* e = node.as_table();
    if (!e) throw InputError(db_file, n, "is not a gas table", "write [" + n + "] followed by its properties");
    gases.push_back(parse_gas(r, n));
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
