// `thermal tensor` results: HDF5 file (format "granular-keff/thermal-tensor"), JSON line, table.
#include <fmt/core.h>

#include <nlohmann/json.hpp>

#include <cmath>

#include "gk/atomic_file.hpp"
#include "gk/h5.hpp"
#include "gk/provenance.hpp"
#include "gk/thermal_tensor.hpp"

namespace gk {

namespace {

constexpr const char* kConvention =
    "T_i = G . x_i + theta_i (theta periodic); <q> = sum_bonds q_ij d_ij / V = -K G; column a of K from G = e_a";

// Row-major 3 x 3 (HDF5 rows are the matrix rows).
std::vector<double> rows_of(const Eigen::Matrix3d& m) {
  std::vector<double> v(9);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) v[3 * i + j] = m(i, j);
  return v;
}

nlohmann::json json_matrix(const Eigen::Matrix3d& m) {
  nlohmann::json j = nlohmann::json::array();
  for (int i = 0; i < 3; ++i) j.push_back({m(i, 0), m(i, 1), m(i, 2)});
  return j;
}

}  // namespace

void write_tensor_result(const std::string& path, const ThermalProblem& p, const TensorResult& r,
                         const ResultProvenance& prov) {
  const Snapshot& s = p.snapshot();
  AtomicOutput out(path);
  {
    h5::Handle file = h5::create_file(out.temp_path());
    h5::set_attr(file.id(), "format", "granular-keff/thermal-tensor");
    h5::set_attr(file.id(), "format_version", int64_t{1});
    write_result_provenance(file.id(), p.config(), prov);
    {
      h5::Handle t = h5::create_group(file.id(), "tensor");
      h5::set_attr(t.id(), "convention", kConvention);
      h5::set_attr(t.id(), "pressure", r.pressure);
      h5::set_attr(t.id(), "volume", s.container.volume());
      h5::set_attr(t.id(), "asymmetry", r.asymmetry);
      h5::set_attr(t.id(), "anisotropy", r.anisotropy);
      h5::set_attr(t.id(), "solver", r.solver);
      h5::set_attr(t.id(), "model", p.config().model);
      h5::set_attr(t.id(), "model_note", r.model.note);
      h5::set_attr(t.id(), "bonds", static_cast<int64_t>(r.bonds));
      h5::set_attr(t.id(), "excluded_grains", static_cast<int64_t>(r.excluded_grains));
      h5::set_attr(t.id(), "excluded_clusters", static_cast<int64_t>(r.excluded_clusters));
      h5::write(t.id(), "K", rows_of(r.k), 3);
      h5::write_unit(t.id(), "K", "W/mK");
      h5::write(t.id(), "K_grain_moment", rows_of(r.k_grain_moment), 3);
      h5::write_unit(t.id(), "K_grain_moment", "W/mK");
      h5::write(t.id(), "eigenvalues", std::vector<double>(r.eigenvalues.data(), r.eigenvalues.data() + 3));
      h5::write_unit(t.id(), "eigenvalues", "W/mK, of (K + K^T)/2, ascending");
      h5::write(t.id(), "principal_directions", rows_of(r.principal), 3);
      h5::write_unit(t.id(), "principal_directions", "columns: unit vectors, in eigenvalue order");
      std::vector<double> flux, balance, residual;
      for (const TensorAxisSolve& a : r.axes) {
        flux.insert(flux.end(), a.mean_flux.begin(), a.mean_flux.end());
        balance.push_back(a.heat_balance);
        residual.push_back(a.residual);
      }
      h5::write(t.id(), "mean_flux", flux, 3);
      h5::write_unit(t.id(), "mean_flux", "W/m^2; row a: <q> for G = e_a (1 K/m)");
      h5::write(t.id(), "heat_balance", balance);
      h5::write(t.id(), "residual", residual);
    }
    {
      h5::Handle g = h5::create_group(file.id(), "grains");
      h5::write(g.id(), "id", s.id);
      std::vector<double> position, theta;
      for (size_t i = 0; i < s.size(); ++i) {
        position.insert(position.end(), s.position[i].begin(), s.position[i].end());
        theta.insert(theta.end(), r.theta[i].begin(), r.theta[i].end());
      }
      h5::write(g.id(), "position", position, 3);
      h5::write_unit(g.id(), "position", "m");
      h5::write(g.id(), "radius", s.radius);
      h5::write_unit(g.id(), "radius", "m");
      h5::write(g.id(), "theta", theta, 3);
      h5::write_unit(g.id(), "theta", "K m (per 1 K/m); columns G = e_x, e_y, e_z; NaN where excluded");
      h5::write(g.id(), "included", r.included);
    }
  }
  out.commit();
}

std::string tensor_json(const ThermalProblem& p, const TensorResult& r) {
  nlohmann::json j;
  j["grains"] = p.snapshot().size();
  j["material"] = p.config().material.name;
  j["gas"] = p.config().gas.name;
  j["model"] = p.config().model;
  j["pressure"] = r.pressure;
  j["K"] = json_matrix(r.k);
  j["K_grain_moment"] = json_matrix(r.k_grain_moment);
  j["eigenvalues"] = {r.eigenvalues[0], r.eigenvalues[1], r.eigenvalues[2]};
  j["principal_directions"] = json_matrix(r.principal);
  j["asymmetry"] = r.asymmetry;
  j["anisotropy"] = r.anisotropy;
  for (const TensorAxisSolve& a : r.axes) {
    j["heat_balance"].push_back(a.heat_balance);
    j["residual"].push_back(a.residual);
  }
  j["bonds"] = r.bonds;
  j["excluded_grains"] = r.excluded_grains;
  j["solver"] = r.solver;
  j["factorizations"] = r.factorizations;
  j["git_revision"] = git_revision();
  return j.dump();
}

std::string tensor_table(const ThermalProblem& p, const TensorResult& r) {
  const auto& c = p.config();
  std::string s = fmt::format("{} grains in {}, {} in {} at {:g} K, model {} ({})\n", p.snapshot().size(),
                              p.snapshot().container.describe(), c.material.name, c.gas.name, c.temperature, c.model,
                              r.model.note);
  s += fmt::format("{} bonds ({} pair contacts, {} pair gaps); excluded {} grains in {} finite clusters\n", r.bonds,
                   r.units.pair_contact, r.units.pair_gap, r.excluded_grains, r.excluded_clusters);
  auto matrix = [&](const char* name, const Eigen::Matrix3d& m) {
    s += fmt::format("{} / (W/mK):\n", name);
    for (int i = 0; i < 3; ++i) s += fmt::format("  {:>14.8g} {:>14.8g} {:>14.8g}\n", m(i, 0), m(i, 1), m(i, 2));
  };
  matrix("K (network flux)", r.k);
  matrix("K (grain moments, eq. 4-2; equals K only for touching grains)", r.k_grain_moment);
  s += fmt::format("eigenvalues {:.8g} {:.8g} {:.8g} W/mK; anisotropy {:.6g}; asymmetry {:.2e}\n", r.eigenvalues[0],
                   r.eigenvalues[1], r.eigenvalues[2], r.anisotropy, r.asymmetry);
  for (int k = 0; k < 3; ++k)
    s += fmt::format("  principal direction {}: ({:.6f}, {:.6f}, {:.6f})\n", k + 1, r.principal(0, k),
                     r.principal(1, k), r.principal(2, k));
  // Equal eigenvalues leave their directions free: any basis of the eigenspace is as good.
  const double e = r.eigenvalues[2];
  if (r.eigenvalues[1] - r.eigenvalues[0] < 1e-9 * e || r.eigenvalues[2] - r.eigenvalues[1] < 1e-9 * e)
    s += "  (eigenvalues equal to 1e-9: within their eigenspace the directions are arbitrary)\n";
  for (int a = 0; a < 3; ++a)
    s += fmt::format("G along {}: heat balance {:.2e}, residual {:.2e}\n", "xyz"[a], r.axes[a].heat_balance,
                     r.axes[a].residual);
  s += fmt::format("solver {}: {} factorisation, {:.3f} s\n", r.solver, r.factorizations,
                   r.timings.analyse_s + r.timings.factorize_s + r.timings.solve_s);
  return s;
}

}  // namespace gk
