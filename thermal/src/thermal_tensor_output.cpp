// `thermal tensor` results: HDF5 file (format "granular-keff/thermal-tensor"), JSON line, table.
#include <fmt/core.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>

#include "gk/atomic_file.hpp"
#include "gk/h5.hpp"
#include "gk/linear_solver.hpp"
#include "gk/number_text.hpp"
#include "gk/provenance.hpp"
#include "gk/thermal_tensor.hpp"

namespace gk {

namespace {

constexpr const char* kConvention =
    "T_i = G . x_i + theta_i (theta periodic); <q> = sum_bonds q_ij d_ij / V = -K G; column a of K from G = e_a";
constexpr const char* kLateralConvention =
    "x, y: T_i = G . x_i + theta_i (theta periodic in x, y), adiabatic plates; z: plates at fixed temperatures, "
    "G_z = (T_top - T_bottom) / H; <q> = sum_units q_u d_u / V (grain-plate units: d from the centre to the "
    "plate) = -K G; column a of K from G along e_a";

const char* cell_name(TensorCell c) { return c == TensorCell::FullyPeriodic ? "fully-periodic" : "laterally-periodic"; }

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


// One pressure's tensor: group /tensors/NNN.
void write_tensor_group(hid_t file, const Snapshot& s, const ThermalConfig& cfg, const TensorResult& r, size_t k) {
  h5::Handle t = h5::create_group(file, fmt::format("tensors/{:03d}", k));
  const bool lateral = r.cell == TensorCell::LaterallyPeriodic;
  h5::set_attr(t.id(), "convention", lateral ? kLateralConvention : kConvention);
  h5::set_attr(t.id(), "cell", cell_name(r.cell));
  h5::set_attr(t.id(), "pressure", r.pressure);
  h5::set_attr(t.id(), "volume", s.container.volume());
  h5::set_attr(t.id(), "asymmetry", r.asymmetry);
  h5::set_attr(t.id(), "anisotropy", r.anisotropy);
  h5::set_attr(t.id(), "solver", r.solver);
  h5::set_attr(t.id(), "model", std::string(model_choices().name(cfg.model)));
  h5::set_attr(t.id(), "model_note", r.model.note);
  h5::set_attr(t.id(), "bonds", static_cast<int64_t>(r.bonds));
  h5::set_attr(t.id(), "excluded_grains", static_cast<int64_t>(r.excluded_grains));
  h5::set_attr(t.id(), "excluded_clusters", static_cast<int64_t>(r.excluded_clusters));
  h5::set_attr(t.id(), "factorizations", static_cast<int64_t>(r.factorizations));
  if (lateral) {
    h5::set_attr(t.id(), "k_eff_flux", r.plate.k_eff_flux);
    h5::set_attr(t.id(), "k_eff_gradient", r.plate.k_eff_gradient);
    h5::set_attr(t.id(), "kzz_vs_k_eff_gradient", r.plate.gradient_gap);
    h5::set_attr(t.id(), "kzz_vs_k_eff_flux", r.plate.flux_gap);
    h5::set_attr(t.id(), "plate_heat_balance", r.plate.plate_heat_balance);
    h5::set_attr(t.id(), "nominal_gradient", r.plate.nominal_gradient);
    h5::set_attr(t.id(), "plate_excluded_grains", static_cast<int64_t>(r.plate.excluded_grains));
    h5::set_attr(t.id(), "bulk_valid", static_cast<int64_t>(r.bulk.valid));
    h5::set_attr(t.id(), "slab_z_a", r.bulk.slab.z_a);
    h5::set_attr(t.id(), "slab_z_b", r.bulk.slab.z_b);
    if (r.bulk.valid) {
      h5::set_attr(t.id(), "bulk_asymmetry", r.bulk.asymmetry);
      h5::set_attr(t.id(), "bulk_anisotropy", r.bulk.anisotropy);
      h5::write(t.id(), "K_bulk", rows_of(r.bulk.k), 3);
      h5::write_unit(t.id(), "K_bulk", "W/mK; over the interior slab slab_z_a..slab_z_b: K = -F G^-1");
      h5::write(t.id(), "bulk_eigenvalues",
                std::vector<double>(r.bulk.eigenvalues.data(), r.bulk.eigenvalues.data() + 3));
      h5::write_unit(t.id(), "bulk_eigenvalues", "W/mK, of (K_bulk + K_bulk^T)/2, ascending");
      h5::write(t.id(), "bulk_principal_directions", rows_of(r.bulk.principal), 3);
      h5::write_unit(t.id(), "bulk_principal_directions", "columns: unit vectors, in eigenvalue order");
      h5::write(t.id(), "bulk_mean_flux", rows_of(r.bulk.flux), 3);
      h5::write_unit(t.id(), "bulk_mean_flux", "W/m^2; column a: slab mean flux of problem a (x, y per 1 K/m)");
      h5::write(t.id(), "bulk_mean_gradient", rows_of(r.bulk.gradient), 3);
      h5::write_unit(t.id(), "bulk_mean_gradient", "K/m; column a: slab mean gradient of problem a");
    }
  }
  h5::write(t.id(), "K", rows_of(r.k), 3);
  h5::write_unit(t.id(), "K", "W/mK");
  h5::write(t.id(), "K_grain_moment", rows_of(r.k_grain_moment), 3);
  h5::write_unit(t.id(), "K_grain_moment", "W/mK");
  h5::write(t.id(), "eigenvalues", std::vector<double>(r.eigenvalues.data(), r.eigenvalues.data() + 3));
  h5::write_unit(t.id(), "eigenvalues", "W/mK, of (K + K^T)/2, ascending");
  h5::write(t.id(), "principal_directions", rows_of(r.principal), 3);
  h5::write_unit(t.id(), "principal_directions", "columns: unit vectors, in eigenvalue order");
  std::vector<double> flux, balance, residual, theta;
  for (const TensorAxisSolve& a : r.axes) {
    flux.insert(flux.end(), a.mean_flux.begin(), a.mean_flux.end());
    balance.push_back(a.heat_balance);
    residual.push_back(a.residual);
  }
  h5::write(t.id(), "mean_flux", flux, 3);
  h5::write_unit(t.id(), "mean_flux", "W/m^2; row a: <q> for G = e_a (1 K/m)");
  h5::write(t.id(), "heat_balance", balance);
  h5::write(t.id(), "residual", residual);
  for (const Vec3& v : r.theta) theta.insert(theta.end(), v.begin(), v.end());
  h5::write(t.id(), "theta", theta, 3);
  h5::write_unit(t.id(), "theta", "K m (per 1 K/m); columns G along x, y, z; NaN where excluded");
  h5::write(t.id(), "included", r.included);
}

}  // namespace

void write_tensor_result(const std::string& path, const ThermalProblem& p, const std::vector<TensorResult>& results,
                         const ResultProvenance& prov) {
  const Snapshot& s = p.snapshot();
  AtomicOutput out(path);
  {
    h5::Handle file = h5::create_file(out.temp_path());
    h5::set_attr(file.id(), "format", "granular-keff/thermal-tensor");
    h5::set_attr(file.id(), "format_version", int64_t{2});
    write_result_provenance(file.id(), p.config(), prov);
    {
      h5::Handle g = h5::create_group(file.id(), "grains");
      h5::write(g.id(), "id", s.id);
      std::vector<double> position;
      for (const Vec3& x : s.position) position.insert(position.end(), x.begin(), x.end());
      h5::write(g.id(), "position", position, 3);
      h5::write_unit(g.id(), "position", "m");
      h5::write(g.id(), "radius", s.radius);
      h5::write_unit(g.id(), "radius", "m");
    }
    {
      h5::Handle t = h5::create_group(file.id(), "tensors");
      h5::set_attr(t.id(), "count", static_cast<int64_t>(results.size()));
    }
    for (size_t k = 0; k < results.size(); ++k) write_tensor_group(file.id(), s, p.config(), results[k], k);
  }
  out.commit();
}

std::string tensor_json(const ThermalProblem& p, const std::vector<TensorResult>& results) {
  nlohmann::json j;
  j["grains"] = p.snapshot().size();
  j["material"] = p.config().material.name;
  j["gas"] = p.config().gas.name;
  j["model"] = model_choices().name(p.config().model);
  j["git_revision"] = git_revision();
  j["mpi_ranks"] = job_ranks();
  for (const TensorResult& r : results) {
    nlohmann::json t;
    t["cell"] = cell_name(r.cell);
    t["pressure"] = r.pressure;
    t["K"] = json_matrix(r.k);
    t["K_grain_moment"] = json_matrix(r.k_grain_moment);
    t["eigenvalues"] = {r.eigenvalues[0], r.eigenvalues[1], r.eigenvalues[2]};
    t["principal_directions"] = json_matrix(r.principal);
    t["asymmetry"] = r.asymmetry;
    t["anisotropy"] = r.anisotropy;
    for (const TensorAxisSolve& a : r.axes) {
      t["heat_balance"].push_back(a.heat_balance);
      t["residual"].push_back(a.residual);
    }
    t["bonds"] = r.bonds;
    t["excluded_grains"] = r.excluded_grains;
    t["solver"] = r.solver;
    t["factorizations"] = r.factorizations;
    if (r.cell == TensorCell::LaterallyPeriodic) {
      t["k_eff_flux"] = r.plate.k_eff_flux;
      t["k_eff_gradient"] = r.plate.k_eff_gradient;  // NaN (null) on a bed too thin for the fit
      t["kzz_vs_k_eff_gradient"] = r.plate.gradient_gap;
      t["kzz_vs_k_eff_flux"] = r.plate.flux_gap;
      t["plate_heat_balance"] = r.plate.plate_heat_balance;
      t["slab"] = {r.bulk.slab.z_a, r.bulk.slab.z_b};
      if (r.bulk.valid) {  // else absent: a bed too thin for an interior slab
        t["K_bulk"] = json_matrix(r.bulk.k);
        t["bulk_eigenvalues"] = {r.bulk.eigenvalues[0], r.bulk.eigenvalues[1], r.bulk.eigenvalues[2]};
        t["bulk_principal_directions"] = json_matrix(r.bulk.principal);
        t["bulk_asymmetry"] = r.bulk.asymmetry;
        t["bulk_anisotropy"] = r.bulk.anisotropy;
      }
    }
    j["tensors"].push_back(t);
  }
  return j.dump();
}

namespace {

// One pressure's block: K, eigen-analysis, and every solve's balance.
std::string tensor_block(const TensorResult& r) {
  std::string s;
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
  const bool lateral = r.cell == TensorCell::LaterallyPeriodic;
  for (int a = 0; a < 3; ++a)
    s += fmt::format("{}: heat balance {:.2e}, residual {:.2e}\n",
                     lateral && a == 2 ? std::string("plate problem along z")
                                       : fmt::format("G along {}", "xyz"[a]),
                     r.axes[a].heat_balance, r.axes[a].residual);
  if (lateral && r.bulk.valid) {
    matrix(fmt::format("K_bulk (interior slab z = {:.6g} .. {:.6g} m, plate layers left out)", r.bulk.slab.z_a,
                       r.bulk.slab.z_b)
               .c_str(),
           r.bulk.k);
    s += fmt::format("bulk eigenvalues {:.8g} {:.8g} {:.8g} W/mK; anisotropy {:.6g}; asymmetry {:.2e}\n",
                     r.bulk.eigenvalues[0], r.bulk.eigenvalues[1], r.bulk.eigenvalues[2], r.bulk.anisotropy,
                     r.bulk.asymmetry);
  } else if (lateral) {
    s += "K_bulk: none (" + r.bulk.absent_reason + ")\n";
  }
  if (lateral)
    s += fmt::format("K_zz {:.8g} W/mK; k_eff(2-13) {:.8g} (K_zz / k_eff - 1 = {:.2e}); k_eff(2-14) {} "
                     "(K_zz / k_eff - 1 = {}); plate heat balance {:.2e}\n",
                     r.k(2, 2), r.plate.k_eff_flux, r.plate.flux_gap, number_or_dash(r.plate.k_eff_gradient, "{:.8g}"),
                     number_or_dash(r.plate.gradient_gap, "{:.2e}"), r.plate.plate_heat_balance);
  s += fmt::format("solver {}: {} factorisation{}, {:.3f} s\n", r.solver, r.factorizations,
                   r.factorizations == 1 ? "" : "s",
                   r.timings.analyse_s + r.timings.factorize_s + r.timings.solve_s + r.plate.timings.analyse_s +
                       r.plate.timings.factorize_s + r.plate.timings.solve_s);
  return s;
}

}  // namespace

std::string tensor_table(const ThermalProblem& p, const std::vector<TensorResult>& results) {
  const auto& c = p.config();
  const TensorResult& first = results.front();
  std::string s = fmt::format("{} grains in {}, {} in {} at {:g} K, model {} ({})\n", p.snapshot().size(),
                              p.snapshot().container.describe(), c.material.name, c.gas.name, c.temperature, model_choices().name(c.model),
                              first.model.note);
  const bool lateral = first.cell == TensorCell::LaterallyPeriodic;
  s += fmt::format("{} bonds ({} pair contacts, {} pair gaps{}); excluded {} grains in {} finite clusters\n",
                   first.bonds, first.units.pair_contact, first.units.pair_gap,
                   lateral ? fmt::format("; {} plate contacts, {} plate gaps, adiabatic in the x and y problems",
                                         first.units.wall_contact, first.units.wall_gap)
                           : "",
                   first.excluded_grains, first.excluded_clusters);
  for (const TensorResult& r : results) {
    if (results.size() > 1) s += fmt::format("--- P = {:g} Pa\n", r.pressure);
    s += tensor_block(r);
  }
  // One row per pressure.
  s += fmt::format("{:>10} {:>12} {:>12} {:>12} {:>11} {:>11} {:>11} {:>9} {:>9} {:>9}{}\n", "P/Pa", "K_xx", "K_yy",
                   "K_zz", "K_xy", "K_xz", "K_yz", "aniso.", "asym.", "balance",
                   lateral ? fmt::format(" {:>12} {:>9} {:>12} {:>12} {:>12}", "k_eff(2-14)", "Kzz/2-14", "bulk K_xx",
                                         "bulk K_yy", "bulk K_zz")
                           : "");
  for (const TensorResult& r : results) {
    double balance = 0;
    for (const TensorAxisSolve& a : r.axes) balance = std::max(balance, a.heat_balance);
    s += fmt::format("{:>10.4g} {:>12.7g} {:>12.7g} {:>12.7g} {:>11.3e} {:>11.3e} {:>11.3e} {:>9.5g} {:>9.2e} {:>9.2e}{}\n",
                     r.pressure, r.k(0, 0), r.k(1, 1), r.k(2, 2), r.k(0, 1), r.k(0, 2), r.k(1, 2), r.anisotropy,
                     r.asymmetry, balance,
                     lateral ? fmt::format(" {:>12} {:>9}", number_or_dash(r.plate.k_eff_gradient, "{:.7g}"),
                                           number_or_dash(r.plate.gradient_gap, "{:+.2e}")) +
                                   (r.bulk.valid ? fmt::format(" {:>12.7g} {:>12.7g} {:>12.7g}", r.bulk.k(0, 0),
                                                               r.bulk.k(1, 1), r.bulk.k(2, 2))
                                                 : fmt::format(" {:>12} {:>12} {:>12}", "n/a", "n/a", "n/a"))
                             : "");
  }
  return s;
}

}  // namespace gk
