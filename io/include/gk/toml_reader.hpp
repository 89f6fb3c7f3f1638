#pragma once
// The one reader of TOML inputs (thermal and packer configs, materials.toml, gases.toml):
// schema-checked keys, typed getters with ranges, `--set section.key=value` overrides, and one
// wording of each error, always naming the file, the field and the fix (gk::InputError).
#include <toml++/toml.h>

#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "gk/choices.hpp"

namespace gk {

// An interval for a number; the unit goes into the message.
struct Range {
  double lo = -1e308, hi = 1e308;
  bool lo_open = false, hi_open = false;
  std::string unit;
  static Range positive(std::string unit) { return {0, 1e308, true, false, std::move(unit)}; }
  bool contains(double v) const;
  std::string describe() const;  // "[0, 1) (W/mK)" or "> 0 (Pa)"
};

// Refuses a non-finite `v` or one outside `r`: "FIELD: must lie in [a, b] (unit), got v (fix: ...)".
void check_range(const std::string& file, const std::string& field, double v, const Range& r, const std::string& fix = "");

class TomlReader {
 public:
  // Reads `path`: a missing file and a syntax error are InputErrors naming it (and the line).
  static TomlReader from_file(const std::string& path);
  static TomlReader from_text(const std::string& text, const std::string& path);
  TomlReader(toml::table t, std::string file) : t_(std::move(t)), file_(std::move(file)) {}

  // "section.key=value": the value as TOML, else as a bare word (a string). Errors name --set.
  void set(const std::string& assignment);
  // Every section and key must be in `schema`; `fix` says where the keys are documented.
  void check_schema(const std::map<std::string, std::set<std::string>>& schema, const std::string& fix) const;
  // Every key of `section` (a table) must be in `keys`.
  void check_keys(const std::string& section, const std::set<std::string>& keys, const std::string& fix) const;

  bool has(const std::string& section, const std::string& key) const { return static_cast<bool>(t_[section][key]); }
  // Typed getters: the default when the key is absent, an InputError when it has another type
  // or lies outside `range`.
  double number(const std::string& section, const std::string& key, double dflt, const Range& range = {},
                const std::string& fix = "") const;
  std::optional<double> optional_number(const std::string& section, const std::string& key, const Range& range = {},
                                        const std::string& fix = "") const;
  double required_number(const std::string& section, const std::string& key, const Range& range = {},
                         const std::string& fix = "") const;
  int64_t integer(const std::string& section, const std::string& key, int64_t dflt, int64_t lo, int64_t hi,
                  const std::string& fix = "") const;
  std::string text(const std::string& section, const std::string& key, const std::string& dflt) const;
  bool flag(const std::string& section, const std::string& key, bool dflt) const;
  // An array of numbers (empty when absent; an empty array is refused), each inside `range`.
  std::vector<double> numbers(const std::string& section, const std::string& key, const Range& range = {},
                              const std::string& example = "") const;
  // A named value of a family whose key is "section.key".
  template <class E>
  E choice(const Choices<E>& c, E dflt) const {
    const std::string key = c.key(), section = key.substr(0, key.find('.')), name = key.substr(key.find('.') + 1);
    return has(section, name) ? c.parse(text(section, name, ""), file_) : dflt;
  }

  const toml::table& table() const { return t_; }
  const std::string& file() const { return file_; }
  static std::string field(const std::string& section, const std::string& key) { return section + "." + key; }

 private:
  toml::node_view<const toml::node> node(const std::string& section, const std::string& key) const {
    return t_[section][key];
  }
  toml::table t_;
  std::string file_;
};

// "a, b, c": the keys of a schema entry, for messages.
std::string joined(const std::set<std::string>& names);

}  // namespace gk
