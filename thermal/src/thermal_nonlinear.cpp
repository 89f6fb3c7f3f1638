// The operating-point solve (issue 20): absolute plate temperatures, k_s(T) and k_g(T) in every
// unit at its own temperatures, heat sources in the grains, an adiabatic plate; one Picard
// iteration over linear solves that reuse the pattern and its symbolic analysis.
#include <fmt/core.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "gk/elapsed.hpp"
#include "gk/error.hpp"
#include "gk/radiation_network.hpp"
#include "gk/pair.hpp"
#include "gk/view_factors.hpp"
#include "gk/thermal_solve.hpp"

namespace gk {

namespace {

double nan() { return std::numeric_limits<double>::quiet_NaN(); }

// An inexact Picard solve reduces the nonlinear residual by this factor (a forcing term in the
// sense of Eisenstat & Walker 1996): small against Picard's own contraction (~0.1 per
// iteration here), so the outer convergence keeps its rate.
constexpr double kForcing = 1e-2;


}  // namespace

// Peak of a uniform slab 0 <= z <= L with volumetric source q and conductivity k (textbook 1-D
// conduction): plates at t_0 (z = 0) and t_L (z = L) give T(z) = t_0 + (t_L - t_0) z/L + q z (L - z) / (2k);
// an adiabatic z = L gives T(z) = t_0 + q z (2L - z) / (2k). Returns its largest temperature.
double slab_peak_temperature(double q, double length, double k, double t_0, double t_L, bool adiabatic_far) {
  if (adiabatic_far) return t_0 + q * length * length / (2 * k);
  const double z = std::clamp(0.5 * length + k * (t_L - t_0) / (q * length), 0.0, length);
  return t_0 + (t_L - t_0) * z / length + q * z * (length - z) / (2 * k);
}

// The k at which that slab peaks at t_peak (the peak falls as k grows): closed form for equal or
// adiabatic plates (q L^2 / (8 (T_max - T_w)), q L^2 / (2 (T_max - T_w))), else by bisection in ln k.
// NaN when t_peak does not exceed the plates (no slab with this source peaks there).
double slab_conductivity_for_peak(double q, double length, double t_peak, double t_0, double t_L, bool adiabatic_far) {
  const double wall = adiabatic_far ? t_0 : std::max(t_0, t_L);
  if (!(q > 0) || !(t_peak > wall)) return nan();
  if (adiabatic_far) return q * length * length / (2 * (t_peak - t_0));
  if (t_0 == t_L) return q * length * length / (8 * (t_peak - t_0));
  double lo = 1e-12, hi = 1e12;  // W/mK
  for (int k = 0; k < 200; ++k) {
    const double mid = std::sqrt(lo * hi);
    (slab_peak_temperature(q, length, mid, t_0, t_L, false) > t_peak ? lo : hi) = mid;
  }
  return std::sqrt(lo * hi);
}

// Plate-driven: the radiative share of the heat crossing the mid-plane z_m (every unit whose two
// ends lie on either side of it, the radiation units between radiosity nodes at their grains'
// centres). Heated: the share of the heat reaching the plates. Per grain: the share of its
// outflow through radiation units.
void ThermalProblem::radiation_shares(const std::vector<ContactUnit>& units, const std::vector<double>& g,
                                      const std::vector<double>& t, const PlateTemperatures& plates,
                                      SolveResult& r) const {
  const RadiationNetwork& rad = *radiation_;
  const Snapshot& s = snapshot_;
  const size_t n = s.size(), first = units_.size();
  const double mid = 0.5 * (s.container.z_bottom + s.container.z_top);
  auto height = [&](int32_t node) {
    return node == kBottomPlate ? s.container.z_bottom
           : node == kTopPlate  ? s.container.z_top
           : static_cast<size_t>(node) < n ? s.position[static_cast<size_t>(node)][2]
                                           : rad.node_height[static_cast<size_t>(node) - n];
  };
  std::vector<double> rad_out(n, 0.0);
  double mid_all = 0, mid_rad = 0, plates_all = 0, plates_rad = 0;
  for (size_t u = 0; u < units.size(); ++u) {
    const ContactUnit& c = units[u];
    if (!(g[u] > 0) || !std::isfinite(t[c.i])) continue;
    const double h = g[u] * (t[c.i] - plates.far_end(c, t));  // i -> j
    const bool radiative = u >= first;
    if (radiative) {
      if (static_cast<size_t>(c.i) < n) rad_out[c.i] += std::max(h, 0.0);
      if (c.j >= 0 && static_cast<size_t>(c.j) < n) rad_out[c.j] += std::max(-h, 0.0);
    }
    const double za = height(c.i), zb = height(c.j);
    if ((za < mid) != (zb < mid)) {
      const double up = za < mid ? h : -h;
      mid_all += up;
      if (radiative) mid_rad += up;
    }
    if (c.is_wall()) {
      plates_all += h;
      if (radiative) plates_rad += h;
    }
  }
  r.radiative_share = r.heated ? plates_rad / plates_all : mid_rad / mid_all;
  r.grain_radiative_share.assign(n, 0.0);
  for (size_t i = 0; i < n; ++i)
    if (r.heat_flow[i] > 0) r.grain_radiative_share[i] = rad_out[i] / r.heat_flow[i];
  r.radiation_rays = view_factors_->rays_per_grain;
  r.radiation_error = view_factors_->exchange > 0 ? view_factors_->exchange_error / view_factors_->exchange : 0.0;
  r.radiation_s = radiation_s_;
}

SolveResult ThermalProblem::solve_operating_point(double pressure, double mean_temperature) const {
  const ThermalConfig& c = config_;
  const Snapshot& s = snapshot_;
  const size_t n = s.size();
  const bool top_hot = s.container.hot_plate == Plate::Top;
  const double t_hot = c.hot_temperature ? *c.hot_temperature : mean_temperature + 0.5 * kPlateDifference;
  const double t_cold = c.cold_temperature ? *c.cold_temperature : mean_temperature - 0.5 * kPlateDifference;
  PlateTemperatures plates{top_hot ? t_cold : t_hot, top_hot ? t_hot : t_cold};
  const bool adiabatic_bottom = c.adiabatic == AdiabaticPlate::Bottom, adiabatic_top = c.adiabatic == AdiabaticPlate::Top;
  // An adiabatic plate takes no heat: its units carry nothing, its temperature is the other's
  // (read by nothing; it keeps every number finite).
  if (adiabatic_bottom) plates.bottom = plates.top;
  if (adiabatic_top) plates.top = plates.bottom;
  const bool follows_temperature = c.properties == Properties::Temperature || c.radiation.on();
  const std::string where = fmt::format("solve at {:g} K, {:g} Pa", 0.5 * (t_hot + t_cold), pressure);

  // Heat generated in each grain, W: the power density over its volume and the packing's own.
  std::vector<double> generated(n, 0.0);
  for (size_t i = 0; i < n; ++i)
    generated[i] = c.power_density * sphere_volume(s.radius[i]) + (c.power_from_packing ? s.power[i] : 0.0);

  SolveResult r;
  r.absolute = true;
  r.mean_temperature = c.hot_temperature ? 0.5 * (t_hot + t_cold) : mean_temperature;
  r.heated = c.has_source();
  // The network: conduction units over the grains, then radiation units over grains and radiosity nodes.
  const RadiationNetwork* rad = radiation_.get();
  const size_t nodes = rad ? rad->nodes : n;
  std::vector<ContactUnit> units = units_;
  if (rad) units.insert(units.end(), rad->units.begin(), rad->units.end());
  std::vector<HeldAt> held = layers_.held;
  held.resize(nodes, HeldAt::Free);

  // Initial guess: linear in height between the plates (the adiabatic one: the other's
  // temperature); a radiosity node starts at its grain's, a plate's at the plates' mean.
  std::vector<double> temperature(nodes);
  for (size_t i = 0; i < n; ++i) temperature[i] = start_temperature(s.position[i][2], plates);
  for (size_t i = 0; i < n; ++i)
    if (layers_.held[i] != HeldAt::Free) temperature[i] = plates.of(layers_.held[i]);
  for (size_t k = n; k < nodes; ++k) {
    const int32_t grain = rad->grain_of_node[k - n];
    temperature[k] = grain >= 0 ? temperature[static_cast<size_t>(grain)] : 0.5 * (plates.bottom + plates.top);
  }

  const double k_g_constant = c.gas.is_vacuum()            ? 0.0
                              : c.fixed_gas_conductivity ? *c.fixed_gas_conductivity
                                                         : c.gas.conductivity(mean_temperature);
  // Constant properties: every unit at the mean temperature. Temperature-dependent ones are
  // re-evaluated from the current field each iteration (an excluded grain keeps these: no heat).
  UnitProperties props;
  props.k_s.assign(units_.size(), c.material.k_s);
  props.k_g.assign(units_.size(), k_g_constant);
  props.temperature.assign(units_.size(), mean_temperature);
  auto evaluate_properties = [&]() {
    if (c.properties == Properties::Constant) return;
    for (size_t u = 0; u < units_.size(); ++u) {
      const double a = temperature[units[u].i], b = plates.far_end(units[u], temperature);
      if (!std::isfinite(a) || !std::isfinite(b)) continue;
      props.k_s[u] = c.material.k_s_mean(a, b);
      props.k_g[u] = c.gas.is_vacuum() ? 0.0 : c.gas.mean_conductivity(a, b);
      props.temperature[u] = 0.5 * (a + b);
    }
  };

  ReducedNetwork net;
  std::unique_ptr<LinearSolver> solver;
  std::vector<double> g, g_rad, rhs, x;
  ModelStats stats;
  double change = std::numeric_limits<double>::infinity();
  for (int it = 1;; ++it) {
    evaluate_properties();
    auto t0 = std::chrono::steady_clock::now();
    g = conductances(pressure, stats, &props);
    for (size_t u = 0; u < units_.size(); ++u)
      if ((units[u].j == kBottomPlate && adiabatic_bottom) || (units[u].j == kTopPlate && adiabatic_top)) g[u] = 0;
    if (rad) {
      radiation_conductances(*rad, temperature, plates, g_rad);
      g.insert(g.end(), g_rad.begin(), g_rad.end());
    }
    r.conductance_s += seconds_since(t0);
    bool fresh = false;  // the solver sets up this iteration's matrix afresh
    if (!solver || !same_active_set(net, units, g)) {
      t0 = std::chrono::steady_clock::now();
      net.replace_with(build_reduced_network(nodes, units, g, held));
      if (!r.heated && !net.boundaries_joined)
        throw InputError(packing_file_, "position",
                         fmt::format("no thermal path from the hot to the cold boundary at {:g} Pa", pressure),
                         "check the plate heights (container z_bottom, z_top) and model.gap_cutoff");
      if (net.unknowns() == 0)
        throw InputError(packing_file_, "position", "no free grain has a thermal path to a boundary",
                         "check the packing and model.gap_cutoff");
      if (r.heated)  // a heated grain that no path cools would heat without bound
        for (size_t i = 0; i < n; ++i)
          if (generated[i] > 0 && !net.kept(static_cast<int32_t>(i)))
            throw InputError(packing_file_, fmt::format("grain id {}", s.id[i]),
                             "generates heat but has no thermal path to a plate (a rattler, or a cluster that "
                             "touches neither plate)",
                             "use a gas (its gaps conduct), radiation, or a packing without loose grains");
      // auto: a radiosity network's long links fill a Cholesky factor (D40, 35 000 nodes and 760 000
      // radiation units: 12 s per factorisation against 0.7 s per AMG solve), so it takes amg
      const bool dense = rad && net.nonzeros() > 10 * net.unknowns();
      r.pattern_s += seconds_since(t0);
      solver = make_linear_solver(c.solver, net.unknowns(), dense ? 0 : static_cast<size_t>(c.auto_amg_above),
                                  c.amg_tolerance);
      solver->analyse(net.matrix);
      r.timings.analyse_s = solver->timings().analyse_s;
      fresh = true;
    }
    t0 = std::chrono::steady_clock::now();
    assemble(net, units, g, plates, rhs);
    if (r.heated)
      for (size_t k = 0; k < net.unknowns(); ++k)
        if (static_cast<size_t>(net.grain_of_unknown[k]) < n)  // radiosity nodes generate nothing
          rhs[k] += generated[static_cast<size_t>(net.grain_of_unknown[k])];
    r.assemble_s += seconds_since(t0);
    // Inexact Picard (NT-2): each solve starts from the last iterate and reduces its residual,
    // the nonlinear residual b(T) - A(T) T, by kForcing only; the tolerance itself once the
    // temperatures have nearly stopped moving. After the first, the solves keep the first
    // factorisation or AMG hierarchy as their preconditioner while it converges quickly.
    std::vector<double> x0(net.unknowns());
    for (size_t k = 0; k < x0.size(); ++k) x0[k] = temperature[static_cast<size_t>(net.grain_of_unknown[k])];
    // this solve reaches the solver's own tolerance (a linear problem: its only solve)
    const bool exact = !follows_temperature || change <= 100 * c.nonlinear_tolerance;
    const double tolerance = solver->direct() ? kRoundOffResidual : c.amg_tolerance;
    solver->set_tolerance(exact ? tolerance : std::max(tolerance, kForcing * relative_residual(net.matrix, x0, rhs)));
    solver->set_initial_guess(x0);
    if (fresh || !solver->update_values(net.matrix)) solver->factorize(net.matrix);
    x = solver->solve(rhs);
    r.timings.factorize_s += solver->timings().factorize_s;
    r.timings.solve_s += solver->timings().solve_s;
    r.timings.iterations = std::max(r.timings.iterations, solver->timings().iterations);

    double lo = std::min(plates.bottom, plates.top), hi = std::max(plates.bottom, plates.top), largest = 0;
    for (size_t k = 0; k < x.size(); ++k) {
      const int32_t i = net.grain_of_unknown[k];
      largest = std::max(largest, std::abs(x[k] - temperature[i]));
      temperature[i] = x[k];
      lo = std::min(lo, x[k]);
      hi = std::max(hi, x[k]);
    }
    if (!(hi - lo < std::numeric_limits<double>::infinity()))
      throw InputError(packing_file_, where, "the temperature field is not finite", "check the conductances (--units)");
    change = largest / std::max(hi - lo, 1e-300);
    r.iterations = it;
    if (!c.gas.is_vacuum() && !c.fixed_gas_conductivity && c.properties == Properties::Temperature) {
      if (lo < c.gas.t_min || hi > c.gas.t_max)
        throw InputError(c.source, where,
                         fmt::format("grain temperatures reach {:.6g} .. {:.6g} K, outside the {} correlation's "
                                     "{:g} .. {:g} K",
                                     lo, hi, c.gas.name, c.gas.t_min, c.gas.t_max),
                         "lower source.power_density or the plate temperatures");
    }
    // Constant properties without radiation: the problem is linear and the first solve is exact.
    // (a converged change from a loose solve is confirmed by one more at the full tolerance)
    if (!follows_temperature || (change <= c.nonlinear_tolerance && exact)) break;
    if (it >= c.max_iterations)
      throw InputError(c.source, "solver.max_iterations",
                       fmt::format("{}: the Picard iteration did not converge in {} iterations (last change {:.3g} of "
                                   "the temperature span, tolerance {:.3g})",
                                   where, it, change, c.nonlinear_tolerance),
                       "raise solver.max_iterations or loosen solver.nonlinear_tolerance");
  }
  r.temperature_change = change;
  for (size_t i = 0; i < nodes; ++i)
    if (!net.kept(static_cast<int32_t>(i))) temperature[i] = nan();

  const auto t0 = std::chrono::steady_clock::now();
  post_process(units, g, temperature, plates, pressure, r);
  record_network(net, x, rhs, stats, *solver, r);
  r.geometry_s = geometry_s_;
  r.t_bottom = adiabatic_bottom ? nan() : plates.bottom;
  r.t_top = adiabatic_top ? nan() : plates.top;
  if (r.heated) {
    r.delta_t = std::abs(t_hot - t_cold);
    for (size_t i = 0; i < n; ++i)
      if (r.included[i]) r.power_generated += generated[i];
    // heat leaving through the plates: the units' flows towards them (sign: out of the bed)
    r.heat_balance = std::abs(r.heat_out_bottom + r.heat_out_top - r.power_generated) / r.power_generated;
    r.t_max = -std::numeric_limits<double>::infinity();
    for (size_t i = 0; i < n; ++i)
      if (r.included[i] && temperature[i] > r.t_max) {
        r.t_max = temperature[i];
        r.t_max_grain = static_cast<int64_t>(i);
      }
    const double q_bed = r.power_generated / s.container.volume(), height = s.container.height();
    r.k_slab = adiabatic_top      ? slab_conductivity_for_peak(q_bed, height, r.t_max, plates.bottom, plates.bottom, true)
               : adiabatic_bottom ? slab_conductivity_for_peak(q_bed, height, r.t_max, plates.top, plates.top, true)
                                  : slab_conductivity_for_peak(q_bed, height, r.t_max, plates.bottom, plates.top, false);
    r.k_eff_flux = r.k_eff_gradient = r.gradient = nan();
    const double limit = residual_limit(c.amg_tolerance);
    if (!(r.residual <= limit))
      throw InputError(packing_file_, where, fmt::format("relative residual {:.3g} exceeds {:.1g}", r.residual, limit),
                       "try --solver cholmod, or a smaller solver.tolerance");
    if (!(r.heat_balance <= 1e-8))
      throw InputError(packing_file_, where,
                       fmt::format("heat out through the plates {:.10g} W differs from the power generated {:.10g} W",
                                   r.heat_out_bottom + r.heat_out_top, r.power_generated),
                       "report this: the network does not conserve heat");
  } else {
    check_solution(r, s.container, c.amg_tolerance, packing_file_);
  }
  if (rad) radiation_shares(units, g, temperature, plates, r);
  if (rad && !r.heated && !(r.radiative_share >= 0 && r.radiative_share <= 1 + 1e-9))
    throw InputError(packing_file_, where, fmt::format("radiative share {:.6g} of the mid-plane heat", r.radiative_share),
                     "report this: radiation runs against conduction");
  r.post_s = seconds_since(t0);
  r.build_s = r.geometry_s + r.conductance_s + r.pattern_s + r.assemble_s;
  return r;
}

}  // namespace gk
