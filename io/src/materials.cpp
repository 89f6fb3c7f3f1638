#include "gk/materials.hpp"

#include <algorithm>
#include <cmath>
#include <toml++/toml.h>

#include "gk/error.hpp"

namespace gk {

namespace {

struct Key {
  const char* name;
  std::optional<double> MaterialRecord::*field;
};
constexpr Key kKeys[] = {{"k_s", &MaterialRecord::k_s},
                         {"molar_mass", &MaterialRecord::molar_mass},
                         {"youngs_modulus", &MaterialRecord::youngs_modulus},
                         {"poisson_ratio", &MaterialRecord::poisson_ratio},
                         {"density", &MaterialRecord::density},
                         {"restitution", &MaterialRecord::restitution},
                         {"friction", &MaterialRecord::friction}};

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

}  // namespace

void check_material_value(const std::string& file, const std::string& field, const std::string& key, double v) {
  auto positive = [&](const std::string& unit, const std::string& fix = "") {
    if (!std::isfinite(v) || !(v > 0))
      throw InputError(file, field, "must be a positive number (" + unit + "), got " + number(v), fix);
  };
  auto range = [&](double lo, double hi, bool hi_open) {
    if (!(v >= lo && (hi_open ? v < hi : v <= hi)))
      throw InputError(file, field, "must lie in [" + number(lo) + ", " + number(hi) + (hi_open ? ")" : "]") + ", got " +
                                        number(v));
  };
  if (key == "k_s") {
    positive("W/mK");
    if (v > 5000) throw InputError(file, field, "above any solid's conductivity", "units are W/mK");
  } else if (key == "molar_mass") {
    positive("g/mol");
  } else if (key == "youngs_modulus") {
    positive("Pa");
    if (v < 1e3) throw InputError(file, field, "below any solid's modulus (" + number(v) + " Pa)", "units are Pa, e.g. 72e9");
  } else if (key == "density") {
    positive("kg/m^3");
  } else if (key == "poisson_ratio") {
    range(0.0, 0.5, true);
  } else if (key == "restitution") {
    range(0.05, 1.0, false);
  } else if (key == "friction") {
    range(0.0, 10.0, false);
  }
}

const MaterialRecord* MaterialDatabase::find(const std::string& name) const {
  for (const auto& r : records)
    if (r.name == name) return &r;
  return nullptr;
}

std::string MaterialDatabase::names() const {
  std::string out;
  for (const auto& r : records) out += (out.empty() ? "" : ", ") + r.name;
  return out;
}

MaterialDatabase read_material_database(const std::string& path) {
  toml::table t;
  try {
    t = toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    throw InputError(path, "line " + std::to_string(e.source().begin.line),
                     std::string("cannot read materials: ") + std::string(e.description()),
                     "point to configs/materials.toml or fix its TOML syntax");
  }
  MaterialDatabase db;
  db.path = path;
  std::vector<std::pair<toml::source_index, MaterialRecord>> by_line;  // toml++ keeps keys sorted
  for (auto&& [name, node] : t) {
    const std::string n(name.str());
    const toml::table* entry = node.as_table();
    if (!entry) throw InputError(path, n, "is not a material table", "write [" + n + "] followed by its properties");
    MaterialRecord r;
    r.name = n;
    for (auto&& [key, value] : *entry) {
      const std::string k(key.str());
      if (k == "description") {
        r.description = value.value<std::string>().value_or("");
        continue;
      }
      const Key* known = nullptr;
      for (const Key& c : kKeys)
        if (k == c.name) known = &c;
      if (!known)
        throw InputError(path, n + "." + k, "unknown key",
                         "use description, k_s, molar_mass, youngs_modulus, poisson_ratio, density, restitution, friction");
      const auto v = value.value<double>();
      if (!v) throw InputError(path, n + "." + k, "is not a number", "write a plain number, e.g. k_s = 1.4");
      check_material_value(path, n + "." + k, k, *v);
      r.*(known->field) = *v;
    }
    by_line.emplace_back(node.source().begin.line, std::move(r));
  }
  std::stable_sort(by_line.begin(), by_line.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  for (auto& [line, r] : by_line) db.records.push_back(std::move(r));
  return db;
}

}  // namespace gk
