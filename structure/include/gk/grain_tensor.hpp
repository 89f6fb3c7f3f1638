#pragma once
// Joins a thermal result with the structure: grain conductivity tensor column and correlations
// (paper eq. 4-1, 4-2; docs/thermal-model.md).
#include <cstdint>
#include <string>
#include <vector>

#include "gk/packing.hpp"
#include "gk/statistics.hpp"
#include "gk/structure.hpp"
#include "gk/thermal_result.hpp"  // ThermalResult, read_thermal_result (io owns the format)

namespace gk {

// InputError unless the result's grains are those of the structure file (same order).
void check_same_grains(const ThermalResult& t, const std::vector<int64_t>& id,
                       const std::string& structure_path);

struct GrainTensor {
  std::vector<double> k_zx, k_zy, k_zz, theta_z;  // W/mK, rad; NaN where excluded or no volume
};

// z column of k*_i = -heat_moment_i / (V_i * gradient) (eq. 4-2, sign as in docs/thermal-model.md).
Vec3 grain_conductivity_z(const Vec3& heat_moment, double volume, double gradient);
// theta_z = arccos(k_zz / |(k_zx, k_zy, k_zz)|).
double tensor_tilt(const Vec3& k_column);
GrainTensor grain_tensor(const ThermalSolve& s, const std::vector<double>& volume);

struct GrainCorrelation {
  size_t grains = 0;  // interior grains with a thermal solution
  double pearson_s6_kzz = 0, pearson_s6_theta = 0, pearson_phi_kzz = 0;
  // Paper sec. 4.3: H_flow follows the global structure but not the local one (r ~ 0 expected).
  double pearson_s6_hflow = 0, pearson_phi_hflow = 0;
  double kzz_volume_mean = 0;           // over every included grain with a bounded cell
  double kzz_volume_mean_interior = 0;  // over interior grains
  double mean_theta_z = 0;              // interior
  // Bootstrap 95 % intervals of the coefficients above over the same grains (BootstrapOptions).
  PearsonInterval ci_s6_kzz, ci_s6_theta, ci_phi_kzz, ci_s6_hflow, ci_phi_hflow;
};
GrainCorrelation correlate(const GrainStructure& g, const ThermalSolve& s, const GrainTensor& t,
                           const BootstrapOptions& bootstrap = {});
// Named values of a correlation for the result file and JSON summary: the means, every
// coefficient and its interval (NAME_lo, NAME_hi), in a fixed order.
std::vector<std::pair<std::string, double>> correlation_fields(const GrainCorrelation& c);

// Thermal per-grain fields by name: temperature, H_flow, k_zx, k_zy, k_zz, theta_z, included.
std::vector<double> thermal_field(const ThermalSolve& s, const GrainTensor& t, const std::string& name);
std::vector<std::string> thermal_field_names();

}  // namespace gk
