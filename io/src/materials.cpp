#include "gk/materials.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>

#include "gk/error.hpp"
#include "gk/toml_reader.hpp"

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

std::string TemperatureLaw::field() const {
  return material + (kind == Kind::Polynomial ? ".k_s_polynomial" : ".k_s_table");
}

namespace {

void require_in_range(const TemperatureLaw& law, double T) {
  if (!law.covers(T))
    throw InputError(law.file, law.field(),
                     "holds over [" + number(law.t_min) + ", " + number(law.t_max) + "] K, asked at " + number(T) + " K",
                     "keep the temperatures inside the law's range or extend it with a source");
}

double polynomial(const std::vector<double>& c, double T) {
  double v = 0;
  for (size_t n = c.size(); n-- > 0;) v = v * T + c[n];  // Horner
  return v;
}

// (P(b) - P(a)) / (b - a) for the antiderivative P of sum c_n T^n, written as
// sum c_n/(n+1) sum_j a^j b^(n-j): no division by b - a, so a -> b is as exact as a == b.
double polynomial_mean(const std::vector<double>& c, double a, double b) {
  double sum = 0;
  for (size_t n = 0; n < c.size(); ++n) {
    double inner = 0, ap = 1;
    for (size_t j = 0; j <= n; ++j, ap *= a) inner += ap * std::pow(b, static_cast<double>(n - j));
    sum += c[n] / static_cast<double>(n + 1) * inner;
  }
  return sum;
}

double table_at(const std::vector<double>& t, const std::vector<double>& k, double T) {
  const size_t i = std::min<size_t>(std::upper_bound(t.begin(), t.end(), T) - t.begin(), t.size() - 1);
  const size_t lo = i == 0 ? 0 : i - 1;
  const double w = (T - t[lo]) / (t[lo + 1] - t[lo]);
  return k[lo] + w * (k[lo + 1] - k[lo]);
}

// Mean of the piecewise linear k over [a, b], a < b: the length-weighted mean of the pieces'
// midpoint values (each piece is linear, so its mean is its midpoint value).
double table_mean(const std::vector<double>& t, const std::vector<double>& k, double a, double b) {
  double weighted = 0, length = 0;
  for (size_t i = 0; i + 1 < t.size(); ++i) {
    const double lo = std::max(a, t[i]), hi = std::min(b, t[i + 1]);
    if (!(hi > lo)) continue;
    weighted += (hi - lo) * table_at(t, k, 0.5 * (lo + hi));
    length += hi - lo;
  }
  return weighted / length;
}

}  // namespace

double TemperatureLaw::at(double T) const {
  require_in_range(*this, T);
  return kind == Kind::Polynomial ? polynomial(coeffs, T) : table_at(t, k, T);
}

double TemperatureLaw::mean_over(double a, double b) const {
  require_in_range(*this, a);
  require_in_range(*this, b);
  if (a == b) return at(a);
  if (a > b) std::swap(a, b);
  return kind == Kind::Polynomial ? polynomial_mean(coeffs, a, b) : table_mean(t, k, a, b);
}

void check_temperature_law(const TemperatureLaw& law) {
  const std::string field = law.field();
  const std::string range_field = law.material + (law.kind == TemperatureLaw::Kind::Polynomial ? ".k_s_range" : ".k_s_table");
  if (law.source.empty())
    throw InputError(law.file, law.material + ".k_s_source", "is missing or empty: a k_s law needs its source",
                     "write k_s_source = \"publication, page/equation\"");
  if (law.kind == TemperatureLaw::Kind::Polynomial) {
    if (law.coeffs.empty()) throw InputError(law.file, field, "has no coefficients", "write k_s_polynomial = [c0, c1, ...]");
    for (size_t n = 0; n < law.coeffs.size(); ++n)
      if (!std::isfinite(law.coeffs[n]))
        throw InputError(law.file, field, "coefficient " + std::to_string(n) + " is not finite");
  } else {
    if (law.t.size() < 2 || law.t.size() != law.k.size())
      throw InputError(law.file, field, "needs at least two [T, k] points", "write k_s_table = [[T1, k1], [T2, k2], ...]");
    for (size_t i = 0; i < law.t.size(); ++i) {
      if (!std::isfinite(law.t[i]) || !(law.t[i] > 0))
        throw InputError(law.file, field, "point " + std::to_string(i) + ": T must be a positive number of K, got " +
                                              number(law.t[i]));
      if (!std::isfinite(law.k[i]) || !(law.k[i] > 0))
        throw InputError(law.file, field, "point " + std::to_string(i) + ": k must be a positive number (W/mK), got " +
                                              number(law.k[i]));
      if (i > 0 && !(law.t[i] > law.t[i - 1]))
        throw InputError(law.file, field, "T must be strictly ascending (point " + std::to_string(i) + ": " +
                                              number(law.t[i]) + " K after " + number(law.t[i - 1]) + " K)");
    }
  }
  if (!std::isfinite(law.t_min) || !std::isfinite(law.t_max) || !(law.t_min > 0) || !(law.t_min < law.t_max))
    throw InputError(law.file, range_field,
                     "needs 0 < Tmin < Tmax (K), got [" + number(law.t_min) + ", " + number(law.t_max) + "]",
                     "write k_s_range = [Tmin, Tmax] in K");
  if (law.kind == TemperatureLaw::Kind::Polynomial) {
    // A polynomial can dip below zero between any two sample points; 200 interior points catch
    // every realistic fit without pretending to be a proof.
    constexpr int kSamples = 200;
    for (int i = 0; i <= kSamples + 1; ++i) {
      const double T = law.t_min + (law.t_max - law.t_min) * i / (kSamples + 1);
      const double v = polynomial(law.coeffs, T);
      if (!std::isfinite(v) || !(v > 0))
        throw InputError(law.file, field, "k = " + number(v) + " W/mK at " + number(T) + " K inside its range [" +
                                              number(law.t_min) + ", " + number(law.t_max) + "] K",
                         "k must stay positive over the whole k_s_range");
      if (v > 5000) throw InputError(law.file, field, "above any solid's conductivity at " + number(T) + " K", "units are W/mK");
    }
  }
}

namespace {

std::vector<double> numbers(const toml::array& a, const std::string& file, const std::string& field) {
  std::vector<double> out;
  for (auto&& e : a) {
    const auto v = e.value<double>();
    if (!v) throw InputError(file, field, "holds an entry that is not a number", "write plain numbers, e.g. [1.0, 2e-3]");
    out.push_back(*v);
  }
  return out;
}

const toml::array& array_of(const toml::node& value, const std::string& file, const std::string& field,
                            const std::string& fix) {
  const toml::array* a = value.as_array();
  if (!a) throw InputError(file, field, "is not an array", fix);
  return *a;
}

std::string string_of(const toml::node& value, const std::string& file, const std::string& field) {
  const auto v = value.value<std::string>();
  if (!v) throw InputError(file, field, "is not a string", "write " + field.substr(field.find('.') + 1) + " = \"...\"");
  return *v;
}

// The k_s law and emissivity keys of one entry, gathered while reading and checked together.
constexpr const char* kLawKeys[] = {"k_s_polynomial", "k_s_range", "k_s_table", "k_s_source", "emissivity",
                                    "emissivity_source"};

// Every key an entry may hold.
std::set<std::string> entry_keys() {
  std::set<std::string> keys(std::begin(kLawKeys), std::end(kLawKeys));
  keys.insert("description");
  for (const Key& k : kKeys) keys.insert(k.name);
  return keys;
}

struct LawKeys {
  const toml::node *polynomial = nullptr, *range = nullptr, *table = nullptr, *source = nullptr;
  const toml::node *emissivity = nullptr, *emissivity_source = nullptr;
  bool take(const std::string& k, const toml::node& v) {
    const toml::node** slot = k == "k_s_polynomial" ? &polynomial : k == "k_s_range" ? &range : k == "k_s_table" ? &table
                            : k == "k_s_source"     ? &source     : k == "emissivity" ? &emissivity
                            : k == "emissivity_source" ? &emissivity_source : nullptr;
    if (slot) *slot = &v;
    return slot != nullptr;
  }
};

void read_law(const LawKeys& keys, const std::string& path, MaterialRecord& r) {
  const std::string& n = r.name;
  if (keys.polynomial && keys.table)
    throw InputError(path, n + ".k_s_table", "given together with k_s_polynomial", "keep one k_s law");
  if (keys.range && !keys.polynomial)
    throw InputError(path, n + ".k_s_range", "without k_s_polynomial",
                     keys.table ? "a table's range is its first and last T: drop k_s_range" : "add k_s_polynomial");
  if (keys.polynomial && !keys.range)
    throw InputError(path, n + ".k_s_polynomial", "needs k_s_range = [Tmin, Tmax] (K), where it holds");
  if (keys.source && !keys.polynomial && !keys.table)
    throw InputError(path, n + ".k_s_source", "without a k_s law", "add k_s_polynomial or k_s_table, or drop it");
  if (keys.polynomial || keys.table) {
    TemperatureLaw law;
    law.file = path;
    law.material = n;
    if (keys.polynomial) {
      law.kind = TemperatureLaw::Kind::Polynomial;
      law.coeffs = numbers(array_of(*keys.polynomial, path, n + ".k_s_polynomial", "write k_s_polynomial = [c0, c1, ...]"),
                           path, n + ".k_s_polynomial");
      const std::vector<double> range =
          numbers(array_of(*keys.range, path, n + ".k_s_range", "write k_s_range = [Tmin, Tmax]"), path, n + ".k_s_range");
      if (range.size() != 2) throw InputError(path, n + ".k_s_range", "needs two numbers", "write k_s_range = [Tmin, Tmax]");
      law.t_min = range[0];
      law.t_max = range[1];
    } else {
      law.kind = TemperatureLaw::Kind::Table;
      const std::string field = n + ".k_s_table";
      const std::string fix = "write k_s_table = [[T1, k1], [T2, k2], ...]";
      for (auto&& row : array_of(*keys.table, path, field, fix)) {
        const toml::array* pair = row.as_array();
        if (!pair) throw InputError(path, field, "holds an entry that is not a [T, k] pair", fix);
        const std::vector<double> tk = numbers(*pair, path, field);
        if (tk.size() != 2) throw InputError(path, field, "holds an entry that is not a [T, k] pair", fix);
        law.t.push_back(tk[0]);
        law.k.push_back(tk[1]);
      }
      if (!law.t.empty()) {
        law.t_min = law.t.front();
        law.t_max = law.t.back();
      }
    }
    if (keys.source) law.source = string_of(*keys.source, path, n + ".k_s_source");
    check_temperature_law(law);
    r.k_s_law = std::move(law);
  }
  if (keys.emissivity_source && !keys.emissivity)
    throw InputError(path, n + ".emissivity_source", "without emissivity", "add emissivity or drop it");
  if (keys.emissivity) {
    const auto v = keys.emissivity->value<double>();
    if (!v) throw InputError(path, n + ".emissivity", "is not a number", "write a plain number, e.g. emissivity = 0.8");
    if (!(*v >= 0 && *v <= 1))
      throw InputError(path, n + ".emissivity", "must lie in [0, 1], got " + number(*v), "total hemispherical emissivity");
    if (keys.emissivity_source) r.emissivity_source = string_of(*keys.emissivity_source, path, n + ".emissivity_source");
    if (r.emissivity_source.empty())
      throw InputError(path, n + ".emissivity_source", "is missing or empty: an emissivity needs its source",
                       "write emissivity_source = \"publication, page/table\"");
    r.emissivity = *v;
  }
}

}  // namespace

MaterialDatabase read_material_database(const std::string& path) {
  const TomlReader reader = TomlReader::from_file(path);
  const toml::table& t = reader.table();
  MaterialDatabase db;
  db.path = path;
  std::vector<std::pair<toml::source_index, MaterialRecord>> by_line;  // toml++ keeps keys sorted
  for (auto&& [name, node] : t) {
    const std::string n(name.str());
    const toml::table* entry = node.as_table();
    if (!entry) throw InputError(path, n, "is not a material table", "write [" + n + "] followed by its properties");
    MaterialRecord r;
    r.name = n;
    reader.check_keys(n, entry_keys(), "");
    LawKeys law_keys;
    for (auto&& [key, value] : *entry) law_keys.take(std::string(key.str()), value);
    r.description = reader.text(n, "description", "");
    for (const Key& k : kKeys) {
      r.*(k.field) = reader.optional_number(n, k.name);
      if (r.*(k.field)) check_material_value(path, n + "." + k.name, k.name, *(r.*(k.field)));
    }
    read_law(law_keys, path, r);
    by_line.emplace_back(node.source().begin.line, std::move(r));
  }
  std::stable_sort(by_line.begin(), by_line.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  for (auto& [line, r] : by_line) db.records.push_back(std::move(r));
  return db;
}

}  // namespace gk
