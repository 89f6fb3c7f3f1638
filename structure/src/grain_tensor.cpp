#include "gk/grain_tensor.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "gk/error.hpp"
#include "gk/statistics.hpp"

namespace gk {
namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}  // namespace

void check_same_grains(const ThermalResult& t, const std::vector<int64_t>& id,
                       const std::string& structure_path) {
  if (t.id != id)
    throw InputError(t.path, "/grains/id",
                     "grains differ from those of " + structure_path + " (count or order)",
                     "run the thermal and structure stages on the same packing snapshot");
}

Vec3 grain_conductivity_z(const Vec3& heat_moment, double volume, double gradient) {
  const double s = -1.0 / (volume * gradient);
  return {heat_moment[0] * s, heat_moment[1] * s, heat_moment[2] * s};
}

double tensor_tilt(const Vec3& k) {
  const double norm = std::sqrt(k[0] * k[0] + k[1] * k[1] + k[2] * k[2]);
  return norm > 0 ? std::acos(std::clamp(k[2] / norm, -1.0, 1.0)) : kNaN;
}

GrainTensor grain_tensor(const ThermalSolve& s, const std::vector<double>& volume) {
  const size_t n = volume.size();
  GrainTensor t{std::vector<double>(n, kNaN), std::vector<double>(n, kNaN),
                std::vector<double>(n, kNaN), std::vector<double>(n, kNaN)};
  for (size_t i = 0; i < n; ++i) {
    if (!s.included[i] || !(volume[i] > 0) || !std::isfinite(volume[i])) continue;
    const Vec3 k = grain_conductivity_z(s.heat_moment[i], volume[i], s.gradient);
    t.k_zx[i] = k[0];
    t.k_zy[i] = k[1];
    t.k_zz[i] = k[2];
    t.theta_z[i] = tensor_tilt(k);
  }
  return t;
}

GrainCorrelation correlate(const GrainStructure& g, const ThermalSolve& s, const GrainTensor& t,
                           const BootstrapOptions& bootstrap) {
  GrainCorrelation c;
  const std::vector<double> s6 = as_doubles(g.s6);
  std::vector<uint8_t> mask(g.interior.size());
  for (size_t i = 0; i < mask.size(); ++i) mask[i] = g.interior[i] && s.included[i];
  c.grains = masked_mean(t.k_zz, mask).count;
  c.ci_s6_kzz = bootstrap_pearson(s6, t.k_zz, mask, bootstrap);
  c.ci_s6_theta = bootstrap_pearson(s6, t.theta_z, mask, bootstrap);
  c.ci_phi_kzz = bootstrap_pearson(g.phi_v, t.k_zz, mask, bootstrap);
  c.ci_s6_hflow = bootstrap_pearson(s6, s.H_flow, mask, bootstrap);
  c.ci_phi_hflow = bootstrap_pearson(g.phi_v, s.H_flow, mask, bootstrap);
  c.pearson_s6_kzz = c.ci_s6_kzz.r;
  c.pearson_s6_theta = c.ci_s6_theta.r;
  c.pearson_phi_kzz = c.ci_phi_kzz.r;
  c.pearson_s6_hflow = c.ci_s6_hflow.r;
  c.pearson_phi_hflow = c.ci_phi_hflow.r;
  c.kzz_volume_mean = weighted_mean(t.k_zz, g.volume, s.included);
  c.kzz_volume_mean_interior = weighted_mean(t.k_zz, g.volume, mask);
  c.mean_theta_z = masked_mean(t.theta_z, mask).mean;
  return c;
}

std::vector<std::pair<std::string, double>> correlation_fields(const GrainCorrelation& c) {
  std::vector<std::pair<std::string, double>> f{{"kzz_volume_mean", c.kzz_volume_mean},
                                                {"kzz_volume_mean_interior", c.kzz_volume_mean_interior},
                                                {"mean_theta_z", c.mean_theta_z}};
  const std::pair<const char*, const PearsonInterval*> coefficients[] = {
      {"pearson_S6_kzz", &c.ci_s6_kzz},   {"pearson_S6_theta_z", &c.ci_s6_theta},
      {"pearson_phiV_kzz", &c.ci_phi_kzz}, {"pearson_S6_Hflow", &c.ci_s6_hflow},
      {"pearson_phiV_Hflow", &c.ci_phi_hflow}};
  for (const auto& [name, ci] : coefficients) {
    f.emplace_back(name, ci->r);
    f.emplace_back(std::string(name) + "_lo", ci->lo);
    f.emplace_back(std::string(name) + "_hi", ci->hi);
  }
  return f;
}

std::vector<std::string> thermal_field_names() {
  return {"temperature", "H_flow", "k_zx", "k_zy", "k_zz", "theta_z", "included"};
}

std::vector<double> thermal_field(const ThermalSolve& s, const GrainTensor& t, const std::string& name) {
  auto masked = [&](const std::vector<double>& v) {
    std::vector<double> out(v);
    for (size_t i = 0; i < out.size(); ++i)
      if (!s.included[i]) out[i] = kNaN;
    return out;
  };
  if (name == "temperature") return masked(s.temperature);
  if (name == "H_flow") return masked(s.H_flow);
  if (name == "k_zx") return t.k_zx;
  if (name == "k_zy") return t.k_zy;
  if (name == "k_zz") return t.k_zz;
  if (name == "theta_z") return t.theta_z;
  if (name == "included") return as_doubles(s.included);
  return {};
}

}  // namespace gk
