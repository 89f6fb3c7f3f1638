#pragma once
// Configuration of `packer run`: the DEM protocol (insert, settle, compress, vibrate) read from
// TOML and checked completely before LIGGGHTS starts.
#include <string>
#include <vector>

#include "gk/packing.hpp"

namespace gk {

// Mechanical constants of one solid from configs/materials.toml.
struct MaterialProps {
  std::string name;
  double youngs_modulus = 0, poisson_ratio = 0, density = 0, restitution = 0, friction = 0;
  double thermal_conductivity = 0;  // k_s, W/mK (heat reference)
};

// One table of a materials file (configs/materials.toml); config_file names the referring file.
MaterialProps read_material(const std::string& materials_path, const std::string& name, const std::string& config_file);

enum class Stage { Insert = 0, Settle = 1, Compress = 2, Vibrate = 3 };
const char* stage_name(Stage s);

struct RunConfig {
  std::string file;         // config path (for messages)
  std::string text;         // config text (recorded in provenance)
  int64_t seed = 1;
  Stage stop_after = Stage::Vibrate;
  MaterialProps material;

  // container (axis z, bottom plate at z = 0)
  Domain container;               // nominal: cylinder on the z axis or box centred on it, plates at 0 and height
  double height = 0;              // nominal container height

  // grains: number fractions of each radius (mono-disperse: one radius)
  int count = 0;
  std::vector<double> radii, number_fractions;

  // DEM
  double soft_modulus = 5e6;      // fill, settle, vibration
  double stiff_modulus = 20e9;    // final compression of every written snapshot
  double timestep_safety = 0.2;   // fraction of the Rayleigh time
  double insertion_fraction = 0.15;
  double insertion_velocity = 0.5;  // m/s downwards
  int ranks_x = 0;                // processors grid hint; 0 = "* * 1"

  // settle
  double settle_ke_ratio = 1e-6;  // KE / (N m g d) at rest
  double settle_max_time = 3.0;

  // compress
  double target_pressure = 1e6;
  std::vector<double> sweep;      // extra target loads, a snapshot each (from the settled state)
  double pressure_tolerance = 0.01;
  double compress_ke_ratio = 1e-3;  // stiff contacts keep ~1e-4..1e-3 of elastic-wave noise (restitution ~0.9)
  double plate_vel_max = 0.05;
  double servo_kp = 5;
  double compress_max_time = 0.5;

  // vibrate
  double frequency = 50;          // Hz
  double amplitude = 0;           // m (from gamma if not given)
  std::vector<double> durations;  // vibration durations of the snapshots, s
  // Quasi-equilibrium rule (until_steady): durations = first_duration x 2^k <= max_duration; the
  // run stops at the first snapshot whose mean interior S6 differs by less than s6_tolerance
  // (relative) from the previous one, i.e. over the last doubling of the vibration time.
  bool until_steady = false;
  double first_duration = 0, max_duration = 0;
  double s6_tolerance = 0.05;

  // derived
  double r_min() const;
  double r_max() const;
  double mean_grain_volume() const;
  double cross_section() const;
  double period() const { return 1.0 / frequency; }
};

// Reads and validates; throws gk::InputError naming file, field and fix. `overrides`:
// "section.key=value" (packer run --set), applied before the checks.
RunConfig load_run_config(const std::string& path, const std::vector<std::string>& overrides = {});
RunConfig parse_run_config(const std::string& text, const std::string& path, const std::vector<std::string>& overrides = {});

// Rayleigh time pi r sqrt(rho / G) / (0.1631 nu + 0.8766), G = E / (2 (1 + nu)) (LIGGGHTS'
// formula, fix check/timestep/gran), of a grain of this radius.
double rayleigh_time(double radius, double density, double poisson, double youngs_modulus);
// ... of the config's smallest grain for modulus E.
double rayleigh_time(const RunConfig& c, double youngs_modulus);
// first x 2^k for k = 0, 1, ... while <= cap (relative slack 1e-9).
std::vector<double> geometric_durations(double first, double cap);
// Hertz estimate of the largest overlap (fraction of d) at pressure P: F_max ~ 4 P d^2.
double estimated_max_overlap(const RunConfig& c, double pressure, double youngs_modulus);

}  // namespace gk
