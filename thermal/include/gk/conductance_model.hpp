#pragma once
// Physics: conductance of each unit from its geometry and the materials. Models are chosen
// by model.name (one model per file, one row in conductance_model.cpp).
#include <memory>
#include <string>
#include <vector>

#include "gk/contact_units.hpp"
#include "gk/packing.hpp"
#include "gk/thermal_config.hpp"

namespace gk {

struct ModelStats {
  bool has_gas = true;          // false in a vacuum: alpha is infinite, mean_alpha not reported
  double mean_alpha = 0;        // over units with gas (k_s / k'_g)
  double mean_chi = 0;          // over units that used cylinders
  size_t units_with_cylinders = 0;
  double contact_radius_factor = 1;  // hertz-rescaled factor (1 = overlap as dumped)
  std::string note;                  // what the model chose (cylinders, rescaling)
};

// Per-unit material state of a temperature-dependent solve: k_s and k_g (before Smoluchowski) as
// their means over each unit's temperature interval (the Kirchhoff transform: exact for a unit
// whose conductance is proportional to one conductivity), and the unit's mean temperature for
// the Knudsen number. Without it a model takes k_s, k_g and T of the configuration.
struct UnitProperties {
  std::vector<double> k_s, k_g, temperature;  // W/mK, W/mK, K; one per unit
};

class ConductanceModel {
 public:
  virtual ~ConductanceModel() = default;
  virtual std::string name() const = 0;
  // Conductance (W/K) of every unit at gas pressure `pressure`; 0 means no thermal link.
  // `properties` (optional): each unit's own k_s, k_g and temperature.
  virtual std::vector<double> conductances(const std::vector<ContactUnit>& units, double pressure,
                                           ModelStats& stats, const UnitProperties* properties = nullptr) const = 0;
  // Widest gap (in units of r_ij) the model can give a conductance to: geometry need not look
  // further. Models with gas conduction use the configured model.gap_cutoff.
  virtual double gap_reach(double configured_cutoff) const { return configured_cutoff; }
};

std::unique_ptr<ConductanceModel> make_conductance_model(const ThermalConfig& cfg,
                                                         const Snapshot& snapshot,
                                                         const std::string& packing_file);
// The model's own checks of the config (its row in conductance_model.cpp): keys it owns, and
// keys of other models it has no use for.
void validate_model_config(const ThermalConfig& cfg, const std::string& file);
// For a model without cylinders: refuses model.chi and model.cylinders, saying `why`.
void refuse_cylinder_keys(const ThermalConfig& cfg, const std::string& file, const std::string& why);

// contact_radius = hertz-rescaled: the factor (E*_DEM / E*_real)^(1/3) on the dumped overlap's
// Hertz radius; 1 otherwise and for geometric overlaps (a generated lattice without a recorded
// modulus: no DEM softening to undo). Throws when the moduli it needs are unknown.
struct HertzRescaling {
  double factor = 1.0;
  bool geometric = false;  // the snapshot's overlaps are geometric, not a DEM's
};
HertzRescaling hertz_rescaling(const ThermalConfig& cfg, const Snapshot& snapshot, const std::string& packing_file);

// r_cont of a contacting unit (0 for a gap): with `lens` the circle in which the undeformed
// spheres (or sphere and plate) intersect, else the Hertz radius of the overlap (sec. 2.1)
// times `hertz_factor` (hertz_rescaling's factor, 1 for contact_radius = overlap).
double unit_contact_radius(const ContactUnit& c, bool lens, double hertz_factor);

// k'_g of a unit: k_g Smoluchowski-reduced over the unit's feature length L_f (eq. 2-6 ... 2-12),
// or k_g itself with model.smoluchowski = false. r_cont: the unit's contact radius (0: a gap).
// `k_g` and `temperature`: the unit's gas conductivity and temperature (cfg.k_gas() and
// cfg.temperature unless the solve follows the temperature).
double unit_gas_conductivity(const ThermalConfig& cfg, double gamma, const ContactUnit& c,
                             double r_cont, double pressure, double k_g, double temperature);

// Implementations (one per file).
std::unique_ptr<ConductanceModel> make_modified_bob_model(const ThermalConfig& cfg,
                                                          const Snapshot& snapshot,
                                                          const std::string& packing_file);
std::unique_ptr<ConductanceModel> make_liggghts_contact_model(const ThermalConfig& cfg);
std::unique_ptr<ConductanceModel> make_partitioned_bob_model(const ThermalConfig& cfg,
                                                             const Snapshot& snapshot,
                                                             const std::string& packing_file);
void validate_modified_bob_config(const ThermalConfig& cfg, const std::string& file);
void validate_partitioned_bob_config(const ThermalConfig& cfg, const std::string& file);

}  // namespace gk
