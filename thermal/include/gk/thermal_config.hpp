#pragma once
// Thermal-stage configuration: TOML file + `--set key=value` overrides, every key validated.
#include <optional>
#include <string>
#include <vector>

namespace gk {

struct Material {
  std::string name;
  double k_s = 0;             // W/mK
  double molar_mass = 0;      // g/mol
  double youngs_modulus = 0;  // Pa (real)
  double poisson_ratio = 0;
  double density = 0;         // kg/m^3
};

struct Gas {
  std::string name;
  std::string correlation;            // "power" | "polynomial_celsius" | "constant"
  double coeff = 0, exponent = 0;     // power
  std::vector<double> coeffs;         // polynomial_celsius
  double molecular_diameter = 0;      // m
  double molar_mass = 0;              // g/mol
  double conductivity(double temperature_k) const;  // Table 1 correlation
};

struct ThermalConfig {
  Material material;
  Gas gas;
  double pressure = 1e5;       // Pa
  double temperature = 293.15; // K
  std::optional<double> fixed_gas_conductivity;  // W/mK, replaces the correlation
  std::string model = "modified-bob";            // | "liggghts-contact"
  std::string cylinders = "auto";                // auto | on | off
  double original_bob_above_alpha = 1e4;         // cylinders=auto switches them off above
  bool smoluchowski = true;
  std::string contact_radius = "hertz-rescaled"; // | "overlap"
  double gap_cutoff = 0.5;                       // epsilon in h_cutoff = eps r_ij
  std::string chi = "paper";                     // cylinder radius ratio: paper (eq. 2-5) | fem
  std::string chi_table;                         // chi-table HDF5 file, for chi = fem
  std::string solver = "auto";                   // cholmod | amg | pcg | auto
  double amg_tolerance = 1e-12;                  // relative residual
  long auto_amg_above = 50000;                   // unknowns: auto picks amg above this
  std::vector<double> sweep_pressures;           // empty = single solve at `pressure`
  bool write_units = false;
  std::string snapshot = "-1";
  std::string source;        // file name the config came from
  std::string resolved_text; // the effective configuration, for provenance
  double k_gas() const;      // k_g at `temperature` (before Smoluchowski)
};

// Loads `path` (empty = defaults), applies overrides "section.key=value", validates.
// Materials and gases come from `database_dir` (materials.toml, gases.toml) unless given inline.
ThermalConfig load_thermal_config(const std::string& path, const std::vector<std::string>& overrides,
                                  const std::string& database_dir);
std::string default_database_dir();

}  // namespace gk
