#include "gk/toml_reader.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "gk/error.hpp"

namespace gk {

namespace {

std::string number_text(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

InputError syntax_error(const std::string& file, const toml::parse_error& e) {
  return InputError(file, "line " + std::to_string(e.source().begin.line), std::string(e.description()),
                    "fix the TOML syntax");
}

}  // namespace

std::string joined(const std::set<std::string>& names) {
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

bool Range::contains(double v) const {
  return std::isfinite(v) && (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
}

std::string Range::describe() const {
  const std::string u = unit.empty() ? "" : " (" + unit + ")";
  if (hi >= 1e308) return (lo_open ? "> " : ">= ") + number_text(lo) + u;
  return (lo_open ? "(" : "[") + number_text(lo) + ", " + number_text(hi) + (hi_open ? ")" : "]") + u;
}

void check_range(const std::string& file, const std::string& field, double v, const Range& r, const std::string& fix) {
  if (r.contains(v)) return;
  if (r.lo <= -1e308 && r.hi >= 1e308)
    throw InputError(file, field, "must be a finite number, got " + number_text(v), fix.empty() ? "write a plain number" : fix);
  const bool positive = r.lo == 0 && r.lo_open && r.hi >= 1e308;
  const std::string u = r.unit.empty() ? "" : " (" + r.unit + ")";
  throw InputError(file, field,
                   (positive ? "must be a positive number" + u : "must lie in " + r.describe()) + ", got " + number_text(v),
                   fix.empty() ? (r.unit.empty() ? "give a number " + r.describe()
                                                 : "give a number " + r.describe() + ", without a unit suffix")
                               : fix);
}

TomlReader TomlReader::from_file(const std::string& path) {
  if (!std::filesystem::is_regular_file(path)) throw InputError(path, "", "file does not exist", "check the path");
  try {
    return TomlReader(toml::parse_file(path), path);
  } catch (const toml::parse_error& e) {
    throw syntax_error(path, e);
  }
}

TomlReader TomlReader::from_text(const std::string& text, const std::string& path) {
  try {
    return TomlReader(toml::parse(text, path), path);
  } catch (const toml::parse_error& e) {
    throw syntax_error(path, e);
  }
}

void TomlReader::set(const std::string& kv) {
  const std::string example = "e.g. --set section.key=value";
  const auto eq = kv.find('=');
  if (eq == std::string::npos) throw InputError("--set", kv, "expected section.key=value", example);
  const std::string key = kv.substr(0, eq), val = kv.substr(eq + 1);
  const auto dot = key.find('.');
  if (dot == std::string::npos || dot == 0 || dot + 1 == key.size())
    throw InputError("--set", key, "expected section.key", example);
  const std::string section = key.substr(0, dot), name = key.substr(dot + 1);
  toml::table parsed;
  try {
    parsed = toml::parse("v = " + val);
  } catch (const toml::parse_error&) {
    try {
      parsed = toml::parse("v = \"" + val + "\"");
    } catch (const toml::parse_error& e) {  // e.g. a bare word with a quote or a line break
      throw InputError("--set", key, "value is neither TOML nor a plain word: " + std::string(e.description()),
                       "write strings without quotes and line breaks, e.g. --set section.key=word");
    }
  }
  if (!t_.contains(section)) t_.insert(section, toml::table{});
  auto* sec = t_[section].as_table();
  if (!sec) throw InputError("--set", section, "not a section", "set a key of a [section], e.g. --set section.key=value");
  sec->insert_or_assign(name, *parsed["v"].node());
}

void TomlReader::check_schema(const std::map<std::string, std::set<std::string>>& schema, const std::string& fix) const {
  std::set<std::string> sections;
  for (const auto& s : schema) sections.insert(s.first);
  for (auto&& [k, v] : t_) {
    const std::string section(k.str());
    const auto it = schema.find(section);
    if (it == schema.end() || !v.is_table())
      throw InputError(file_, section, it == schema.end() ? "unknown section" : "must be a section ([" + section + "])",
                       "known sections: " + joined(sections));
    check_keys(section, it->second, fix);
  }
}

void TomlReader::check_keys(const std::string& section, const std::set<std::string>& keys, const std::string& fix) const {
  const toml::table* sec = t_[section].as_table();
  if (!sec) return;
  for (auto&& [k, v] : *sec) {
    (void)v;
    const std::string key(k.str());
    if (!keys.count(key))
      throw InputError(file_, field(section, key), "unknown key",
                       "known keys of [" + section + "]: " + joined(keys) + (fix.empty() ? "" : "; " + fix));
  }
}

std::optional<double> TomlReader::optional_number(const std::string& section, const std::string& key, const Range& range,
                                                  const std::string& fix) const {
  const auto n = node(section, key);
  if (!n) return std::nullopt;
  const auto v = n.value<double>();
  if (!v || n.is_boolean())
    throw InputError(file_, field(section, key), "must be a number", "write a plain number (SI units, no suffix)");
  check_range(file_, field(section, key), *v, range, fix);
  return v;
}

double TomlReader::number(const std::string& section, const std::string& key, double dflt, const Range& range,
                          const std::string& fix) const {
  return optional_number(section, key, range, fix).value_or(dflt);
}

double TomlReader::required_number(const std::string& section, const std::string& key, const Range& range,
                                   const std::string& fix) const {
  if (!has(section, key)) throw InputError(file_, field(section, key), "is missing", "give " + key + " = NUMBER");
  return *optional_number(section, key, range, fix);
}

int64_t TomlReader::integer(const std::string& section, const std::string& key, int64_t dflt, int64_t lo, int64_t hi,
                            const std::string& fix) const {
  const auto n = node(section, key);
  if (!n) return dflt;
  const auto v = n.value<double>();
  const std::string f = field(section, key), in = "[" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  if (!v || n.is_boolean()) throw InputError(file_, f, "must be a whole number", "write a whole number in " + in);
  // Checked as a double first: a huge or NaN value cast to an integer is undefined behaviour.
  if (!(*v >= static_cast<double>(lo) && *v <= static_cast<double>(hi)) || *v != std::floor(*v))
    throw InputError(file_, f, "must be a whole number in " + in + ", got " + number_text(*v),
                     fix.empty() ? "write a whole number in " + in : fix);
  return static_cast<int64_t>(*v);
}

std::string TomlReader::text(const std::string& section, const std::string& key, const std::string& dflt) const {
  const auto n = node(section, key);
  if (!n) return dflt;
  if (const auto v = n.value_exact<std::string>()) return *v;
  throw InputError(file_, field(section, key), "must be a string", "write " + key + " = \"...\"");
}

bool TomlReader::flag(const std::string& section, const std::string& key, bool dflt) const {
  const auto n = node(section, key);
  if (!n) return dflt;
  if (const auto v = n.value_exact<bool>()) return *v;
  throw InputError(file_, field(section, key), "must be true or false", "write " + key + " = true or false");
}

std::vector<double> TomlReader::numbers(const std::string& section, const std::string& key, const Range& range,
                                        const std::string& example) const {
  std::vector<double> out;
  const auto n = node(section, key);
  if (!n) return out;
  const std::string f = field(section, key);
  const std::string fix = example.empty() ? "write " + key + " = [1.0, 2.0]" : example;
  const toml::array* a = n.as_array();
  if (!a) throw InputError(file_, f, "must be a list of numbers" + (range.unit.empty() ? "" : " (" + range.unit + ")"), fix);
  for (auto&& e : *a) {
    const auto v = e.value<double>();
    if (!v || e.is_boolean())
      throw InputError(file_, f, "must be a list of numbers" + (range.unit.empty() ? "" : " (" + range.unit + ")"), fix);
    check_range(file_, f, *v, range);
    out.push_back(*v);
  }
  if (out.empty()) throw InputError(file_, f, "is empty", "list at least one value, or drop the key");
  return out;
}

}  // namespace gk
