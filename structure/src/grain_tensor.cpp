#include "gk/grain_tensor.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "gk/error.hpp"
#include "gk/h5.hpp"
#include "gk/statistics.hpp"

namespace gk {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::vector<Vec3> rows3(const std::vector<double>& flat) {
  std::vector<Vec3> v(flat.size() / 3);
  for (size_t i = 0; i < v.size(); ++i) v[i] = {flat[3 * i], flat[3 * i + 1], flat[3 * i + 2]};
  return v;
}

double require_attr(hid_t loc, const std::string& file, const std::string& where,
                    const std::string& name) {
  auto v = h5::get_double(loc, name);
  if (!v || !std::isfinite(*v))
    throw InputError(file, where + "@" + name, "missing or non-finite attribute");
  return *v;
}

template <class V>
void require_rows(const V& v, size_t n, const std::string& file, const std::string& field) {
  if (v.size() != n)
    throw InputError(file, field, "has " + std::to_string(v.size()) + " rows, expected " + std::to_string(n));
}

}  // namespace

ThermalResult read_thermal_result(const std::string& path) {
  h5::Handle file = h5::open_input(path, kThermalResultFormat, "thermal result",
                                    "give the RESULT.h5 written by `thermal`");
  const hid_t f = file.id();
  ThermalResult r;
  r.path = path;
  r.id = h5::read_int64(f, "grains/id");
  r.position = rows3(h5::read_doubles(f, "grains/position"));
  r.radius = h5::read_doubles(f, "grains/radius");
  const size_t n = r.id.size();
  require_rows(r.position, n, path, "/grains/position");
  require_rows(r.radius, n, path, "/grains/radius");
  if (!h5::exists(f, "solves")) throw InputError(path, "/solves", "missing: the result holds no solve");
  h5::Handle solves = h5::open_group(f, "solves");
  for (const std::string& name : h5::list_children(solves.id())) {
    ThermalSolve s;
    s.group = "/solves/" + name;
    h5::Handle g = h5::open_group(solves.id(), name);
    const hid_t gi = g.id();
    s.gas_pressure = h5::get_double(gi, "gas_pressure").value_or(kNaN);
    s.k_eff_flux = require_attr(gi, path, s.group, "k_eff_flux");
    s.k_eff_gradient = h5::get_double(gi, "k_eff_gradient").value_or(kNaN);
    s.gradient = require_attr(gi, path, s.group, "gradient");
    if (s.gradient == 0) throw InputError(path, s.group + "@gradient", "is zero: no temperature gradient");
    s.k_s = h5::get_double(gi, "k_s").value_or(kNaN);
    s.alpha_mean = h5::get_double(gi, "alpha_mean").value_or(kNaN);
    s.temperature = h5::read_doubles(gi, "temperature");
    s.H_flow = h5::read_doubles(gi, "H_flow");
    s.heat_moment = rows3(h5::read_doubles(gi, "heat_moment"));
    const auto inc = h5::read_int32(gi, "included");
    s.included.assign(inc.begin(), inc.end());
    require_rows(s.temperature, n, path, s.group + "/temperature");
    require_rows(s.H_flow, n, path, s.group + "/H_flow");
    require_rows(s.heat_moment, n, path, s.group + "/heat_moment");
    require_rows(s.included, n, path, s.group + "/included");
    r.solves.push_back(std::move(s));
  }
  if (r.solves.empty()) throw InputError(path, "/solves", "holds no solve");
  return r;
}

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
