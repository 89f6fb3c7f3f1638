#pragma once
// Thermal-stage configuration: TOML file + `--set key=value` overrides, every key validated.
#include <optional>
#include <string>
#include <vector>

#include "gk/overlap.hpp"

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
  double coeff = 0, exponent = 0;     // power (coeff), constant (coeff = k_g)
  std::vector<double> coeffs;         // polynomial_celsius
  double molecular_diameter = 0;      // m
  double molar_mass = 0;              // g/mol
  double t_min = 0, t_max = 0;        // K, range of the correlation
  double conductivity(double temperature_k) const;  // Table 1 correlation; 0 in a vacuum
  // gas.name = "vacuum": no gas at all (k_g = 0, no gap conduction, no Smoluchowski effect).
  bool is_vacuum() const { return name == kVacuumName; }
  static constexpr const char* kVacuumName = "vacuum";
};

// model.chi: how the cylinders' radius ratio chi = r_eff / min(r_i, r_j) is chosen. The value
// as configured; the per-unit chi comes from the ChiProvider it names (gk/chi_provider.hpp).
// Add a rule by one enumerator, one branch in parse_chi_rule and one provider.
struct ChiRule {
  enum class Kind { Paper, Constant, Fem };
  Kind kind = Kind::Paper;
  double constant = 0;               // Kind::Constant
  std::string describe() const;      // "paper (eq. 2-5)" | "0.71" | "fem"
};
// `value` as written in the TOML ("paper", "fem" or a number); throws InputError naming file and key.
ChiRule parse_chi_rule(const std::string& file, const std::optional<std::string>& word,
                       const std::optional<double>& number);

// [boundary] kind: where the temperatures are imposed.
enum class BoundaryKind {
  Plates,       // the container's top and bottom plates (the paper)
  GrainLayers,  // the lowest and highest grain layers themselves (published resistor-network codes)
};
std::string boundary_name(BoundaryKind kind);

struct ThermalConfig {
  Material material;
  Gas gas;
  double pressure = 1e5;       // Pa
  double temperature = 293.15; // K
  std::optional<double> fixed_gas_conductivity;  // W/mK, replaces the correlation
  std::string model = "modified-bob";            // | "liggghts-contact" | "partitioned-bob"
  std::string cylinders = "auto";                // auto | on | off
  double original_bob_above_alpha = 1e4;         // cylinders=auto switches them off above
  bool smoluchowski = true;
  std::string contact_radius = "hertz-rescaled"; // | "overlap" | "lens"
  ChiRule chi;                                   // model.chi
  BoundaryKind boundary = BoundaryKind::Plates;  // boundary.kind
  double gap_cutoff = 0.5;                       // epsilon in h_cutoff = eps r_ij
  std::string chi_table;                         // chi-table HDF5 file, for chi = fem
  std::string unit_table;                        // FEM units for partitioned-bob (default: the database's)
  std::string solver = "auto";                   // cholmod | amg | pcg | auto
  double amg_tolerance = 1e-12;                  // relative residual
  long auto_amg_above = 50000;                   // unknowns: auto picks amg above this
  std::vector<double> sweep_pressures;           // empty = single solve at `pressure`
  bool write_units = false;
  std::string snapshot = "-1";
  OverlapLimit overlap;      // packing.max_overlap, packing.allow_overlap
  std::string source;        // file name the config came from
  std::string resolved_text; // the effective configuration, for provenance
  double k_gas() const;      // k_g at `temperature` (before Smoluchowski); 0 in a vacuum
};

// Loads `path` (empty = defaults), applies overrides "section.key=value", validates.
// Materials and gases come from `database_dir` (materials.toml, gases.toml) unless given inline.
// A `path` that does not exist is an InputError naming it.
ThermalConfig load_thermal_config(const std::string& path, const std::vector<std::string>& overrides,
                                  const std::string& database_dir);
// The gas pressures (Pa) a run solves at: `given` (the caller's list, e.g. --pressures), which
// then replaces the config's sweep.pressures; else sweep.pressures; else gas.pressure. `given`
// must be positive and finite and needs a gas; errors name `option`.
std::vector<double> run_pressures(ThermalConfig& config, const std::vector<double>& given, const std::string& option);
std::string default_database_dir();

}  // namespace gk
