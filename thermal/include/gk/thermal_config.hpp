#pragma once
// Thermal-stage configuration: TOML file + `--set key=value` overrides, every key validated.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "gk/materials.hpp"
#include "gk/overlap.hpp"
#include "gk/thermal_options.hpp"

namespace gk {

struct Material {
  std::string name;
  double k_s = 0;             // W/mK
  double molar_mass = 0;      // g/mol
  double youngs_modulus = 0;  // Pa (real)
  double poisson_ratio = 0;
  double density = 0;         // kg/m^3
  std::optional<double> emissivity;  // total hemispherical, for radiation
  std::optional<TemperatureLaw> k_s_law;  // k_s(T) from the database, for model.properties = temperature
  // Mean of k_s over [a, b] K (a == b: its value): the material's k_s(T) law, or k_s.
  double k_s_mean(double a, double b) const;
};

struct Gas {
  std::string name;
  GasCorrelation correlation = GasCorrelation::Constant;
  double coeff = 0, exponent = 0;     // power (coeff), constant (coeff = k_g)
  std::vector<double> coeffs;         // polynomial_celsius
  double molecular_diameter = 0;      // m
  double molar_mass = 0;              // g/mol
  double t_min = 0, t_max = 0;        // K, range of the correlation
  double conductivity(double temperature_k) const;  // Table 1 correlation; 0 in a vacuum
  // Mean of the correlation over [a, b] (a == b: its value): the Kirchhoff mean of a unit
  // whose ends sit at a and b.
  double mean_conductivity(double a, double b) const;
  // gas.name = "vacuum": no gas at all (k_g = 0, no gap conduction, no Smoluchowski effect).
  bool is_vacuum() const { return name == kVacuumName; }
  static constexpr const char* kVacuumName = "vacuum";
};

// model.chi: how the cylinders' radius ratio chi = r_eff / min(r_i, r_j) is chosen. The value
// as configured; the per-unit chi comes from the ChiProvider it names (gk/chi_provider.hpp).
// Add a rule by one enumerator, one row in chi_choices and one provider.
struct ChiRule {
  using Kind = ChiKind;
  Kind kind = Kind::Paper;
  double constant = 0;               // Kind::Constant
  std::string describe() const;      // "paper (eq. 2-5)" | "0.71" | "fem"
};
// `value` as written in the TOML ("paper", "fem" or a number); throws InputError naming file and key.
ChiRule parse_chi_rule(const std::string& file, const std::optional<std::string>& word,
                       const std::optional<double>& number);

// [radiation]: grey diffuse exchange between grains and plates (docs/thermal-model.md, "Radiation").
struct RadiationConfig {
  using Model = RadiationModel;
  Model model = Model::None;
  long rays = 0;                     // per grain; 0: the view-factor default
  int64_t seed = 1;
  int patches = 6;                   // radiosity patches per grey grain: 6 or 1
  std::optional<double> emissivity;  // grains; default the material's
  bool on() const { return model != Model::None; }
};

struct ThermalConfig {
  Material material;
  Gas gas;
  double pressure = 1e5;       // Pa
  double temperature = 293.15; // K
  std::optional<double> fixed_gas_conductivity;  // W/mK, replaces the correlation
  ModelKind model = ModelKind::ModifiedBob;      // model.name
  Cylinders cylinders = Cylinders::Auto;
  double original_bob_above_alpha = 1e4;         // cylinders=auto switches them off above
  bool smoluchowski = true;
  ContactRadius contact_radius = ContactRadius::HertzRescaled;
  ChiRule chi;                                   // model.chi
  BoundaryKind boundary = BoundaryKind::Plates;  // boundary.kind
  double gap_cutoff = 0.5;                       // epsilon in h_cutoff = eps r_ij
  std::string chi_table;                         // chi-table HDF5 file, for chi = fem
  std::string unit_table;                        // FEM units for partitioned-bob (default: the database's)
  SolverKind solver = SolverKind::Auto;          // solver.name
  double amg_tolerance = 1e-12;                  // relative residual
  long auto_amg_above = 50000;                   // unknowns: auto picks amg above this
  std::vector<double> sweep_pressures;           // empty = single solve at `pressure`
  std::vector<double> sweep_temperatures;        // K, empty = single solve at `temperature`
  // Absolute plate temperatures (K); without them a 1 K difference about the mean temperature.
  std::optional<double> hot_temperature, cold_temperature;
  AdiabaticPlate adiabatic = AdiabaticPlate::None;
  double plate_emissivity = 1.0;                 // boundary.plate_emissivity (radiation)
  Properties properties = Properties::Constant;  // model.properties
  RadiationConfig radiation;
  double power_density = 0;                      // source.power_density, W/m^3 of grain volume
  bool power_from_packing = false;               // source.per_grain = "packing": the snapshot's power (W)
  double nonlinear_tolerance = 1e-9;             // solver.nonlinear_tolerance: max |dT| / temperature span
  long max_iterations = 200;                     // solver.max_iterations (nonlinear)
  InitialGuess initial_guess = InitialGuess::Linear;
  bool write_units = false;
  std::string snapshot = "-1";
  OverlapLimit overlap;      // packing.max_overlap, packing.allow_overlap
  std::string source;        // file name the config came from
  std::string resolved_text; // the effective configuration, for provenance
  double k_gas() const;      // k_g at `temperature` (before Smoluchowski); 0 in a vacuum
  // Anything beyond one linear solve at one temperature: absolute plate temperatures, a
  // temperature sweep, k(T), radiation or a heat source. False keeps today's solve bit for bit.
  bool nonlinear() const;
  bool has_source() const { return power_density > 0 || power_from_packing; }
  // Grain emissivity for radiation (radiation.emissivity, else the material's).
  double grain_emissivity() const;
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
// The mean temperatures (K) a run solves at: `given` (--temperatures), else sweep.temperatures,
// else gas.temperature. `given` is refused with absolute plate temperatures; every value must lie
// in the gas correlation's and (with model.properties = temperature) the k_s law's range.
std::vector<double> run_temperatures(ThermalConfig& config, const std::vector<double>& given, const std::string& option);
std::string default_database_dir();

}  // namespace gk
