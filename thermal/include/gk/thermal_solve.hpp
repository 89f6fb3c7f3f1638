#pragma once
// The thermal stage as a library: geometry -> physics -> solve -> post-processing.
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "gk/conductance_model.hpp"
#include "gk/contact_units.hpp"
#include "gk/linear_solver.hpp"
#include "gk/network.hpp"
#include "gk/packing.hpp"
#include "gk/thermal_config.hpp"

namespace gk {

// K: the paper's Delta T_gap between the plates, and the difference about each mean temperature of
// an operating-point solve without absolute plate temperatures.
inline constexpr double kPlateDifference = 1.0;

struct RadiationNetwork;
struct ViewFactors;

struct SolveResult {
  double pressure = 0;          // Pa
  double k_eff_flux = 0;        // eq. 2-13 (grain layers: with the mean of H_in and H_out)
  double k_eff_gradient = 0;    // eq. 2-14
  double gradient = 0;          // fitted dT/dz, K/m
  double heat_in = 0, heat_out = 0, heat_balance = 0;  // W, W, |in-out|/in
  double length = 0;            // L of eq. 2-13: plate separation, or layer mean-height distance
  double residual = 0;          // true relative residual of the linear solve
  double delta_t = 1;           // K, plate difference (hot - cold)
  // Operating point (issue 20). `absolute`: temperatures are in K (absolute plate temperatures, a
  // temperature sweep, k(T), radiation or a source); else K above the cold side, as the paper's
  // 1 K difference.
  bool absolute = false;
  double mean_temperature = 0;  // K: gas.temperature or the sweep's value (the plates' mean)
  double t_bottom = 0, t_top = 0;  // K, plate (or held layer) temperatures; the adiabatic one NaN
  int iterations = 0;           // nonlinear (Picard) iterations, 0 for the linear solve
  double temperature_change = 0;  // last iteration's largest change / temperature span
  // Heat source (source.power_density > 0): k_eff is not defined (NaN); instead
  bool heated = false;
  double power_generated = 0, heat_out_bottom = 0, heat_out_top = 0;  // W
  double t_max = 0;             // K, hottest grain
  int64_t t_max_grain = -1;     // its row
  double k_slab = 0;            // W/mK: a uniform slab with the same source and plates has this T_max
  // Radiation: share of the heat carried by radiative exchange (across the bed's mid-plane for a
  // plate-driven bed; of the heat reaching the plates for a heated one), and per grain (of its
  // outflow); NaN without radiation.
  double radiative_share = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> grain_radiative_share;
  // The Monte Carlo view factors behind it: rays per grain, the summed exchange's relative
  // statistical error, and the time they took (the first solve of a problem).
  long radiation_rays = 0;
  double radiation_error = std::numeric_limits<double>::quiet_NaN(), radiation_s = 0;
  UnitCounts units;
  size_t excluded_grains = 0, excluded_clusters = 0;
  ModelStats model;
  std::string solver;
  SolverTimings timings;
  double build_s = 0;           // geometry (first solve) + conductances + pattern + assembly
  double geometry_s = 0, conductance_s = 0, pattern_s = 0, assemble_s = 0, post_s = 0;  // s
  // per grain (rows of the snapshot)
  std::vector<double> temperature;   // K above the cold side; NaN when excluded
  std::vector<double> heat_flow;     // H_flow = sum of outflows, W
  std::vector<Vec3> heat_moment;     // sum_c x_c H_c, W m
  std::vector<uint8_t> included;     // 1: solved for (neither excluded nor held in a layer)
  // per unit
  std::vector<double> unit_conductance, unit_heat_flow;  // W/K, W (i -> j)
};

class ThermalProblem {
 public:
  ThermalProblem(Snapshot snapshot, ThermalConfig config, std::string packing_file);
  // One solve per pressure (and per sweep.temperatures); the pattern is analysed once and
  // refactorised per pressure.
  // `progress` (optional) hears one line per finished stage, for long runs.
  std::vector<SolveResult> solve(const std::vector<double>& pressures,
                                 const std::function<void(const std::string&)>& progress = {}) const;
  // One solve per mean temperature and pressure (temperature-major). A configuration with
  // config().nonlinear() false and one temperature, gas.temperature, is the call above.
  std::vector<SolveResult> solve(const std::vector<double>& pressures, const std::vector<double>& temperatures,
                                 const std::function<void(const std::string&)>& progress = {}) const;
  const std::vector<ContactUnit>& units() const { return units_; }
  // Conductance of every unit at `pressure` by the configured model, checked: a NaN, infinite or
  // negative one is an InputError naming the unit (what every solve of this problem uses).
  std::vector<double> conductances(double pressure, ModelStats& stats, const UnitProperties* properties = nullptr) const;
  const Snapshot& snapshot() const { return snapshot_; }
  const ThermalConfig& config() const { return config_; }
  // Held grains (boundary.kind = grain-layers; all Free with plates or without them, a fully
  // periodic cell).
  const GrainLayers& layers() const { return layers_; }
  double geometry_s() const { return geometry_s_; }
  // Radiation (radiation.model = view-factor): the view factors and their network; null without.
  const ViewFactors* view_factors() const { return view_factors_.get(); }
  const RadiationNetwork* radiation() const { return radiation_.get(); }

 private:
  // Heat flows, k_eff and the fields; `units` (conduction first, then any radiative units over
  // the extra network nodes) and `temperature` (all nodes) describe the network that was solved.
  void post_process(const std::vector<ContactUnit>& units, const std::vector<double>& g,
                    const std::vector<double>& temperature, const PlateTemperatures& plates, double pressure,
                    SolveResult& r) const;
  // solver.initial_guess at height z, and for every unknown of `net` (an iterative solver's start).
  double start_temperature(double z, const PlateTemperatures& plates) const;
  std::vector<double> linear_start(const ReducedNetwork& net, const PlateTemperatures& plates) const;
  // Today's linear solve: 1 K about gas.temperature, constant properties.
  std::vector<SolveResult> solve_linear(const std::vector<double>& pressures,
                                        const std::function<void(const std::string&)>& progress) const;
  // The solved network's residual, excluded grains, model statistics and solver name.
  void record_network(const ReducedNetwork& net, const std::vector<double>& x, const std::vector<double>& rhs,
                      const ModelStats& stats, const LinearSolver& solver, SolveResult& r) const;
  // Radiation's share of the heat, of the bed and of each grain (thermal_nonlinear.cpp).
  void radiation_shares(const std::vector<ContactUnit>& units, const std::vector<double>& g,
                        const std::vector<double>& temperature, const PlateTemperatures& plates, SolveResult& r) const;
  // The nonlinear operating-point solve (thermal_nonlinear.cpp).
  SolveResult solve_operating_point(double pressure, double mean_temperature) const;

  Snapshot snapshot_;
  ThermalConfig config_;
  std::string packing_file_;
  std::vector<ContactUnit> units_;
  GrainLayers layers_;
  std::unique_ptr<ConductanceModel> model_;
  double geometry_s_ = 0;
  std::shared_ptr<const ViewFactors> view_factors_;
  std::shared_ptr<const RadiationNetwork> radiation_;
  double radiation_s_ = 0;
};

// A solve between plates needs them: throws gk::InputError (naming `file`) for a fully periodic
// cell, which has a tensor (gk/thermal_tensor.hpp) instead.
void check_solve_domain(const Domain& domain, const std::string& file);

// "unit 7 (grain id 3 - top plate, plate contact)": names a unit in error messages.
std::string describe_unit(const std::vector<ContactUnit>& units, const Snapshot& snapshot, size_t u);
// Throws gk::InputError naming the unit for a NaN, infinite or negative conductance.
void check_conductances(const std::vector<ContactUnit>& units, const Snapshot& snapshot, const std::vector<double>& g,
                        double pressure, const std::string& file);
// Largest relative residual a solve may leave: round-off for direct solves, a small multiple of
// the tolerance for iterative ones.
double residual_limit(double iterative_tolerance);
// Throws gk::InputError for a result that cannot be right: residual above the solver's tolerance
// (1e-9 for direct solves), heat not running from the hot plate to the cold one, a non-finite
// k_eff, or an eq. 2-14 slope whose sign says heat runs up the gradient.
void check_solution(const SolveResult& r, const Domain& container, double iterative_tolerance,
                    const std::string& file);

// A uniform slab 0 <= z <= L with volumetric source q (W/m^3) and conductivity k: its peak
// temperature with plates at t_0 (z = 0) and t_L (z = L), or with z = L adiabatic; and the k
// at which it peaks at t_peak (NaN when t_peak does not exceed the plates).
double slab_peak_temperature(double q, double length, double k, double t_0, double t_L, bool adiabatic_far);
double slab_conductivity_for_peak(double q, double length, double t_peak, double t_0, double t_L, bool adiabatic_far);

// The bed's interior for eq. 2-14 and the bulk tensor: bins of about one mean diameter
// (H / round(H / d_mean)) tile the plate gap; the bins touching a plate are left out, so the
// interior is z_a = z_bottom + width .. z_b = z_top - width (empty, z_b <= z_a, below 3 bins).
struct InteriorSlab {
  int bins = 0;        // bins over the whole gap
  double width = 0;    // m
  double z_a = 0, z_b = 0;
  bool empty() const { return !(z_b > z_a); }
};
InteriorSlab interior_slab(const Snapshot& s);

// Eq. 2-14 helper: slope of bin-mean temperature against bin centre height over the `included`
// grains, in the bins of interior_slab (the bin touching each plate dropped). Returns NaN with
// fewer than two usable bins.
double fitted_gradient(const Snapshot& s, const std::vector<double>& temperature,
                       const std::vector<uint8_t>& included);

}  // namespace gk
