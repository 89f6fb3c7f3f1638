#pragma once
// The solid-materials database (configs/materials.toml), read by every stage through this one
// reader: the packer takes the elastic and contact constants, the thermal stage k_s and the
// molar mass. Unknown keys, non-numbers and values that cannot be right are refused here.
#include <optional>
#include <string>
#include <vector>

namespace gk {

struct MaterialRecord {
  std::string name, description;
  std::optional<double> k_s;             // W/mK
  std::optional<double> molar_mass;      // g/mol
  std::optional<double> youngs_modulus;  // Pa (real)
  std::optional<double> poisson_ratio;
  std::optional<double> density;         // kg/m^3
  std::optional<double> restitution;     // normal coefficient of restitution
  std::optional<double> friction;        // Coulomb coefficient
};

struct MaterialDatabase {
  std::string path;
  std::vector<MaterialRecord> records;  // in file order
  const MaterialRecord* find(const std::string& name) const;
  std::string names() const;  // "SiO2, glass, ..." for error messages
};

// Throws InputError (file, field, fix) for an unreadable file, an entry that is not a table,
// an unknown key, a non-number, or a value outside its physical range.
MaterialDatabase read_material_database(const std::string& path);

// Range checks shared with inline overrides; `field` names the value in messages.
void check_material_value(const std::string& file, const std::string& field, const std::string& key, double v);

}  // namespace gk
