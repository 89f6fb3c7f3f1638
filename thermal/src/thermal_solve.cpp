#include "gk/elapsed.hpp"
#include "gk/thermal_solve.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "gk/error.hpp"
#include "gk/overlap.hpp"
#include "gk/radiation_network.hpp"
#include "gk/view_factors.hpp"

namespace gk {

namespace {
constexpr double kDirectResidualLimit = 1e-9;  // relative; a direct solve of the network gives ~1e-15

// The hot plate is Delta T above the cold one, which is the zero of reported temperatures.
// Held grain layers take the temperature of the plate on their side.
PlateTemperatures plate_temperatures(const Domain& c) {
  return c.hot_plate == Plate::Top ? PlateTemperatures{0.0, kPlateDifference}
                                  : PlateTemperatures{kPlateDifference, 0.0};
}

// Grain layers that leave nothing to solve, or that overlap, are refused.
void check_grain_layers(const GrainLayers& layers, size_t grains, const std::string& config_file) {
  if (layers.shared > 0)
    throw InputError(config_file, "boundary.kind",
                     fmt::format("grain-layers: {} grains lie within one mean radius of both the lowest and the "
                                 "highest centre (the packing is too thin for two layers)", layers.shared),
                     "use boundary.kind = plates or a taller packing");
  if (layers.bottom + layers.top >= grains)
    throw InputError(config_file, "boundary.kind",
                     fmt::format("grain-layers hold all {} grains ({} bottom, {} top): no grain is left unknown",
                                 grains, layers.bottom, layers.top),
                     "use boundary.kind = plates or a packing more than two layers tall");
}
}  // namespace

// solver.initial_guess: linear in height between the plates (the heat-conduction profile of a
// uniform bed), or the plates' mean everywhere.
double ThermalProblem::start_temperature(double z, const PlateTemperatures& plates) const {
  if (config_.initial_guess == InitialGuess::Uniform) return 0.5 * (plates.bottom + plates.top);
  const double f = std::clamp((z - snapshot_.container.z_bottom) / snapshot_.container.height(), 0.0, 1.0);
  return plates.bottom + f * (plates.top - plates.bottom);
}

std::vector<double> ThermalProblem::linear_start(const ReducedNetwork& net, const PlateTemperatures& plates) const {
  std::vector<double> x0(net.unknowns());
  for (size_t k = 0; k < x0.size(); ++k) x0[k] = start_temperature(snapshot_.position[net.grain_of_unknown[k]][2], plates);
  return x0;
}

ThermalProblem::ThermalProblem(Snapshot snapshot, ThermalConfig config, std::string packing_file)
    : snapshot_(std::move(snapshot)), config_(std::move(config)), packing_file_(std::move(packing_file)) {
  auto t0 = std::chrono::steady_clock::now();
  model_ = make_conductance_model(config_, snapshot_, packing_file_);
  const bool plates = config_.boundary == BoundaryKind::Plates;
  try {
    units_ = find_contact_units(snapshot_, model_->gap_reach(config_.gap_cutoff), plates);
  } catch (const InputError& e) {
    throw e.in_file(packing_file_);
  }
  // Every overlapping pair and plate contact is a unit: the first one (in unit order) past the
  // limit is named, found on all threads.
  const auto share = [](const ContactUnit& c) {
    return c.is_wall() ? plate_overlap_share(c.r_i, c.r_i - c.overlap)
                       : pair_overlap_share(c.r_i, c.r_j, c.r_i + c.r_j - c.overlap);
  };
  int64_t refused = static_cast<int64_t>(units_.size());
  if (!config_.overlap.allowed) {
#pragma omp parallel for reduction(min : refused) schedule(static) if (units_in_parallel(units_.size()))
    for (int64_t u = 0; u < static_cast<int64_t>(units_.size()); ++u)
      if (units_[u].is_contact() && overlap_share_refused(config_.overlap, share(units_[u]))) refused = std::min(refused, u);
  }
  if (refused < static_cast<int64_t>(units_.size())) {
    const ContactUnit& c = units_[refused];
    check_overlap_share(config_.overlap, packing_file_, snapshot_.id[c.i], c.is_wall() ? int64_t{c.j} : snapshot_.id[c.j],
                        share(c));
  }
  if (plates || !snapshot_.container.has_plates()) {  // no layers to hold without a z boundary
    layers_.held.assign(snapshot_.size(), HeldAt::Free);
  } else {
    layers_ = find_grain_layers(snapshot_);
    check_grain_layers(layers_, snapshot_.size(), config_.source);
  }
  geometry_s_ = seconds_since(t0);
  if (config_.power_from_packing && snapshot_.power.empty())
    throw InputError(packing_file_, "power", "source.per_grain = packing, but the snapshot has no power dataset",
                     "write one (W per grain, docs/packing-format.md) or use source.power_density");
  if (config_.power_from_packing && config_.power_density == 0 &&
      std::none_of(snapshot_.power.begin(), snapshot_.power.end(), [](double w) { return w > 0; }))
    throw InputError(packing_file_, "power", "every grain's power is 0: nothing heats the bed",
                     "give some grains a power, or drop source.per_grain");
  if (config_.radiation.on()) {
    t0 = std::chrono::steady_clock::now();
    ViewFactorOptions o;
    if (config_.radiation.rays > 0) o.rays_per_grain = config_.radiation.rays;
    o.seed = static_cast<uint64_t>(config_.radiation.seed);
    o.patches = config_.radiation.patches;
    try {
      auto vf = std::make_shared<ViewFactors>(compute_view_factors(snapshot_, o));
      radiation_ = std::make_shared<RadiationNetwork>(build_radiation_network(snapshot_, *vf, config_));
      view_factors_ = std::move(vf);
    } catch (const InputError& e) {
      throw e.in_file(config_.source);
    }
    radiation_s_ = seconds_since(t0);
  }
}

std::vector<SolveResult> ThermalProblem::solve(const std::vector<double>& pressures,
                                               const std::function<void(const std::string&)>& progress) const {
  return solve(pressures, config_.sweep_temperatures.empty() ? std::vector<double>{config_.temperature} : config_.sweep_temperatures,
               progress);
}

std::vector<SolveResult> ThermalProblem::solve_linear(const std::vector<double>& pressures,
                                                      const std::function<void(const std::string&)>& progress) const {
  auto report = [&](const std::string& line) {
    if (progress) progress(line);
  };
  report(fmt::format("geometry: {} units among {} grains in {:.2f} s", units_.size(), snapshot_.size(), geometry_s_));
  const auto start = std::chrono::steady_clock::now();
  std::vector<SolveResult> out;
  ReducedNetwork net;
  std::unique_ptr<LinearSolver> solver;
  std::vector<double> last_x;
  const PlateTemperatures plates = plate_temperatures(snapshot_.container);
  for (double p : pressures) {
    SolveResult r;
    auto t0 = std::chrono::steady_clock::now();
    ModelStats stats;
    std::vector<double> g = conductances(p, stats);
    r.conductance_s = seconds_since(t0);
    bool analysed = false;
    if (!solver || !same_active_set(net, units_, g)) {
      t0 = std::chrono::steady_clock::now();
      net.replace_with(build_reduced_network(snapshot_.size(), units_, g, layers_.held));
      if (!net.boundaries_joined) {  // every temperature would be a boundary value and no heat flow
        const bool plates = config_.boundary == BoundaryKind::Plates;
        throw InputError(packing_file_, "position",
                         fmt::format("no thermal path from the hot to the cold {} at {:g} Pa: {} free grains reach "
                                     "only the bottom {}, {} only the top {}, {} neither",
                                     plates ? "plate" : "grain layer", p, net.grains_bottom_only,
                                     plates ? "plate" : "layer", net.grains_top_only, plates ? "plate" : "layer",
                                     net.excluded_grains),
                         plates ? "check the plate heights (container z_bottom, z_top) and model.gap_cutoff"
                                : "check the packing: nothing connects the two grain layers");
      }
      if (net.unknowns() == 0)
        throw InputError(packing_file_, "position",
                         "no free grain has a thermal path to a held grain layer (" +
                             std::to_string(net.excluded_grains) + " grains excluded)",
                         "check the packing and model.gap_cutoff");
      solver = make_linear_solver(config_.solver, net.unknowns(),
                                  static_cast<size_t>(config_.auto_amg_above), config_.amg_tolerance);
      r.pattern_s = seconds_since(t0);
      report(fmt::format("pattern: {} unknowns, {} excluded grains, {} nonzeros", net.unknowns(),
                         net.excluded_grains, net.nonzeros()));
      solver->analyse(net.matrix);
      analysed = true;
      report(fmt::format("{}: analysed in {:.2f} s", solver->name(), solver->timings().analyse_s));
    }
    t0 = std::chrono::steady_clock::now();
    std::vector<double> rhs;
    assemble(net, units_, g, plates, rhs);
    r.assemble_s = seconds_since(t0);
    solver->factorize(net.matrix);
    // An iterative solver starts from the last pressure's temperatures when the network is the
    // same, else from solver.initial_guess: fewer iterations to the same tolerance (relative to
    // the right-hand side; 22 -> 19 at 10^6 grains with the linear start).
    if (!solver->direct()) solver->set_initial_guess(analysed ? linear_start(net, plates) : last_x);
    std::vector<double> x = solver->solve(rhs);
    if (!solver->direct()) last_x = x;

    t0 = std::chrono::steady_clock::now();
    std::vector<double> temperature(snapshot_.size(), std::numeric_limits<double>::quiet_NaN());
    for (size_t k = 0; k < x.size(); ++k) temperature[net.grain_of_unknown[k]] = x[k];
    for (size_t i = 0; i < temperature.size(); ++i)
      if (layers_.held[i] != HeldAt::Free) temperature[i] = plates.of(layers_.held[i]);
    post_process(units_, g, temperature, plates, p, r);
    record_network(net, x, rhs, stats, *solver, r);
    r.timings = solver->timings();
    if (!analysed) r.timings.analyse_s = 0;  // the pattern of an earlier solve served
    r.geometry_s = out.empty() ? geometry_s_ : 0.0;
    check_solution(r, snapshot_.container, config_.amg_tolerance, packing_file_);
    r.post_s = seconds_since(t0);
    r.build_s = r.geometry_s + r.conductance_s + r.pattern_s + r.assemble_s;
    const double elapsed = seconds_since(start);
    report(fmt::format("solve {}/{} (P = {:g} Pa): k_eff = {:.6g} W/mK, {:.2f} s; elapsed {:.1f} s, ETA {:.1f} s",
                       out.size() + 1, pressures.size(), p, r.k_eff_flux, r.build_s + r.timings.factorize_s + r.timings.solve_s,
                       elapsed, elapsed / (out.size() + 1) * (pressures.size() - out.size() - 1)));
    out.push_back(std::move(r));
  }
  return out;
}

std::vector<SolveResult> ThermalProblem::solve(const std::vector<double>& pressures,
                                               const std::vector<double>& temperatures,
                                               const std::function<void(const std::string&)>& progress) const {
  if (!config_.nonlinear() && temperatures.size() == 1 && temperatures[0] == config_.temperature)
    return solve_linear(pressures, progress);
  std::vector<SolveResult> out;
  const auto start = std::chrono::steady_clock::now();
  const size_t total = pressures.size() * temperatures.size();
  for (double t : temperatures)
    for (double p : pressures) {
      out.push_back(solve_operating_point(p, t));
      const SolveResult& r = out.back();
      const double elapsed = seconds_since(start);
      if (progress)
        progress(fmt::format("solve {}/{} (T = {:g} K, P = {:g} Pa): {} in {} iterations; elapsed {:.1f} s, ETA {:.1f} s",
                             out.size(), total, t, p,
                             r.heated ? fmt::format("T_max = {:.6g} K", r.t_max)
                                      : fmt::format("k_eff = {:.6g} W/mK", r.k_eff_flux),
                             r.iterations, elapsed, elapsed / out.size() * (total - out.size())));
    }
  return out;
}

void ThermalProblem::record_network(const ReducedNetwork& net, const std::vector<double>& x, const std::vector<double>& rhs,
                                    const ModelStats& stats, const LinearSolver& solver, SolveResult& r) const {
  r.residual = relative_residual(net.matrix, x, rhs);
  r.excluded_grains = net.excluded_among_first(snapshot_.size());  // grains only: a radiosity network has more nodes
  r.excluded_clusters = net.excluded_clusters;
  r.model = stats;
  r.solver = solver.name();
}

std::vector<double> ThermalProblem::conductances(double pressure, ModelStats& stats,
                                                 const UnitProperties* properties) const {
  std::vector<double> g = model_->conductances(units_, pressure, stats, properties);
  check_conductances(units_, snapshot_, g, pressure, packing_file_);
  return g;
}

// Direct solves reach round-off; iterative ones stop at their tolerance on a residual that may
// differ from the true one by a small factor.
double residual_limit(double iterative_tolerance) {
  return std::max(kDirectResidualLimit, 100 * iterative_tolerance);
}

std::string describe_unit(const std::vector<ContactUnit>& units, const Snapshot& snapshot, size_t u) {
  const ContactUnit& c = units[u];
  static const char* kinds[] = {"pair contact", "pair gap", "plate contact", "plate gap"};
  const std::string other = c.j == kBottomPlate ? "bottom plate"
                            : c.j == kTopPlate  ? "top plate"
                                                : fmt::format("grain id {}", snapshot.id[c.j]);
  return fmt::format("unit {} (grain id {} - {}, {})", u, snapshot.id[c.i], other, kinds[static_cast<int>(c.kind)]);
}

// A NaN, infinite or negative conductance is an error, never a silently dropped link.
void check_conductances(const std::vector<ContactUnit>& units, const Snapshot& snapshot, const std::vector<double>& g,
                        double pressure, const std::string& file) {
  for (size_t u = 0; u < g.size(); ++u)
    if (!std::isfinite(g[u]) || g[u] < 0)
      throw InputError(file, describe_unit(units, snapshot, u),
                       fmt::format("conductance {} W/K at {:g} Pa", g[u], pressure),
                       "check the material's k_s, the gas conductivity and the grain radii");
}

void check_solve_domain(const Domain& domain, const std::string& file) {
  if (!domain.has_plates())
    throw InputError(file, "container (periodic_z)",
                     "thermal solve needs plates; this snapshot is a fully periodic cell (" + domain.describe() + ")",
                     "use thermal tensor for a periodic cell");
}

// Results that cannot be right: a residual above the solver's tolerance, heat that does not
// run from the hot plate to the cold one, a non-finite k_eff, an eq. 2-14 slope of the wrong sign.
void check_solution(const SolveResult& r, const Domain& container, double iterative_tolerance,
                    const std::string& file) {
  const std::string where = fmt::format("solve at {:g} Pa", r.pressure);
  const double limit = residual_limit(iterative_tolerance);
  if (!std::isfinite(r.residual) || r.residual > limit)
    throw InputError(file, where,
                     fmt::format("relative residual {:.3g} of the {} solve exceeds {:.1g}", r.residual, r.solver, limit),
                     "try --solver cholmod, or a smaller solver.tolerance");
  if (!(r.heat_in > 0) || !std::isfinite(r.heat_in) || !std::isfinite(r.heat_balance))
    throw InputError(file, where,
                     fmt::format("heat from the hot plate {:.6g} W, to the cold plate {:.6g} W: heat does not "
                                 "run from the hot to the cold plate",
                                 r.heat_in, r.heat_out),
                     "check the packing's plates and the conductances (--units)");
  const bool top_hot = container.hot_plate == Plate::Top;
  // A bed too thin for the fit has no eq. 2-14 value (NaN, never written as a number).
  if (std::isfinite(r.gradient) && ((top_hot && !(r.gradient > 0)) || (!top_hot && !(r.gradient < 0))))
    throw InputError(file, where + ": k_eff (eq. 2-14)",
                     fmt::format("the fitted temperature gradient {:.6g} K/m points from the {} plate to the other: "
                                 "heat would run up the gradient",
                                 r.gradient, top_hot ? "top (hot)" : "bottom (hot)"),
                     "inspect the temperature field (XDMF); the bed may be too thin or split into clusters");
  if (!std::isfinite(r.k_eff_flux))
    throw InputError(file, where, "k_eff is not finite", "check the container's cross-section and height");
}

void ThermalProblem::post_process(const std::vector<ContactUnit>& units, const std::vector<double>& g,
                                  const std::vector<double>& temp, const PlateTemperatures& plates, double pressure,
                                  SolveResult& r) const {
  const Snapshot& s = snapshot_;
  const int32_t n = static_cast<int32_t>(s.size());
  const bool top_hot = s.container.hot_plate == Plate::Top;
  const bool plates_mode = config_.boundary == BoundaryKind::Plates;
  const HeldAt hot_side = top_hot ? HeldAt::Top : HeldAt::Bottom;
  const HeldAt cold_side = top_hot ? HeldAt::Bottom : HeldAt::Top;
  const std::vector<HeldAt>& held = layers_.held;
  r.pressure = pressure;
  r.delta_t = std::abs(plates.top - plates.bottom);
  r.units = count_units(units_);
  r.temperature.assign(temp.begin(), temp.begin() + n);
  r.included.resize(s.size());
  for (size_t i = 0; i < s.size(); ++i) r.included[i] = std::isfinite(temp[i]) && held[i] == HeldAt::Free ? 1 : 0;
  r.heat_flow.assign(s.size(), 0.0);
  r.heat_moment.assign(s.size(), Vec3{0, 0, 0});
  r.unit_conductance.assign(g.begin(), g.begin() + units_.size());
  r.unit_heat_flow.assign(units_.size(), 0.0);
  double into_hot_side = 0, out_cold_side = 0;
  r.heat_out_bottom = r.heat_out_top = 0;
  for (size_t u = 0; u < units.size(); ++u) {
    const ContactUnit& c = units[u];
    if (!std::isfinite(temp[c.i]) || !(g[u] > 0)) continue;
    const double t_j = plates.far_end(c, temp);
    const double h = g[u] * (temp[c.i] - t_j);  // heat leaving i through this unit
    // the conduction units come first; radiation units (to radiosity nodes too) have no normal
    const bool conduction = u < units_.size();
    const Vec3 normal = conduction ? unit_normal(s.container, s.position, c) : Vec3{0, 0, 0};
    if (conduction) r.unit_heat_flow[u] = h;
    // grain i: contact point at r_i along the normal
    if (c.i < n) {
      for (int k = 0; k < 3; ++k) r.heat_moment[c.i][k] += c.r_i * normal[k] * h;
      r.heat_flow[c.i] += std::max(h, 0.0);
    }
    if (c.is_wall()) {
      const bool hot_plate = (c.j == kTopPlate) == top_hot;
      if (hot_plate) into_hot_side -= h;
      else out_cold_side += h;
      (c.j == kTopPlate ? r.heat_out_top : r.heat_out_bottom) += h;
    } else if (c.j < n) {
      // grain j: contact point at -r_j n, heat leaving j is -h
      for (int k = 0; k < 3; ++k) r.heat_moment[c.j][k] += c.r_j * normal[k] * h;
      r.heat_flow[c.j] += std::max(-h, 0.0);
      if (c.i >= n) continue;
      // Grain layers: heat crossing a layer's edge (units inside a layer carry none).
      if (held[c.i] == hot_side && held[c.j] != hot_side) into_hot_side += h;
      if (held[c.j] == hot_side && held[c.i] != hot_side) into_hot_side -= h;
      if (held[c.j] == cold_side && held[c.i] != cold_side) out_cold_side += h;
      if (held[c.i] == cold_side && held[c.j] != cold_side) out_cold_side -= h;
    }
  }
  r.heat_in = into_hot_side;
  r.heat_out = out_cold_side;
  r.heat_balance = std::abs(into_hot_side - out_cold_side) / std::abs(into_hot_side);
  const double area = s.container.cross_section();
  // Plates: the paper's H_in over the plate separation. Grain layers: the mean of the heat
  // leaving the hot layer and entering the cold one, over the distance of their mean heights.
  const double heat = plates_mode ? r.heat_in : 0.5 * (r.heat_in + r.heat_out);
  r.length = plates_mode ? s.container.height() : layers_.separation();
  r.k_eff_flux = heat * r.length / (area * r.delta_t);  // eq. 2-13
  r.gradient = fitted_gradient(s, temp, r.included);
  // eq. 2-14: heat flows against the gradient; the magnitude is the conductivity.
  r.k_eff_gradient = (heat / area) / std::abs(r.gradient);
}

InteriorSlab interior_slab(const Snapshot& s) {
  double d_mean = 0;
  for (double r : s.radius) d_mean += 2 * r;
  d_mean /= s.size();
  // Bins of one mean diameter, stretched to tile the plate gap exactly so that the fit is the
  // same for a packing and its mirror image.
  const double height = s.container.height();
  InteriorSlab slab;
  slab.bins = std::max(1, static_cast<int>(std::lround(height / d_mean)));
  slab.width = height / slab.bins;
  slab.z_a = s.container.z_bottom + slab.width;
  slab.z_b = s.container.z_bottom + (slab.bins - 1) * slab.width;
  return slab;
}

double fitted_gradient(const Snapshot& s, const std::vector<double>& temp,
                       const std::vector<uint8_t>& included) {
  const InteriorSlab slab = interior_slab(s);
  const double z0 = s.container.z_bottom;
  const int nbins = slab.bins;
  const double width = slab.width;
  std::vector<double> sum(nbins, 0.0);
  std::vector<size_t> count(nbins, 0);
  for (size_t i = 0; i < s.size(); ++i) {
    if (!included[i]) continue;
    int b = static_cast<int>(std::floor((s.position[i][2] - z0) / width));
    b = std::min(std::max(b, 0), nbins - 1);
    sum[b] += temp[i];
    ++count[b];
  }
  // Least squares over the bins not touching a plate.
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  int m = 0;
  for (int b = 1; b < nbins - 1; ++b) {
    if (!count[b]) continue;
    const double zc = z0 + (b + 0.5) * width, t = sum[b] / count[b];
    sx += zc;
    sy += t;
    sxx += zc * zc;
    sxy += zc * t;
    ++m;
  }
  if (m < 2) return std::numeric_limits<double>::quiet_NaN();
  return (m * sxy - sx * sy) / (m * sxx - sx * sx);
}

}  // namespace gk
