#pragma once
// The effective conductivity tensor K by homogenisation (docs/thermal-model.md, "Conductivity
// tensor"), on two kinds of cell:
// - fully periodic: a mean temperature gradient G is imposed, T_i = G . x_i + theta_i with theta
//   periodic, along x, y and z (three jump problems, one factorisation);
// - laterally periodic between plates (x, y periodic): jump problems along x and y with adiabatic
//   plates (one factorisation, two right-hand sides), and along z the plate problem of
//   `thermal solve`, its flux per nominal gradient G_z = (T_top - T_bottom) / H.
// The network's mean flux gives K by <q> = -K G. Geometry (units, Domain) and physics (the
// conductance model) come from ThermalProblem, the solves from LinearSolver.
#include <Eigen/Core>

#include <array>
#include <functional>
#include <string>
#include <vector>

#include "gk/thermal_output.hpp"
#include "gk/thermal_solve.hpp"

namespace gk {

// One column of K: an imposed gradient G = e_axis (1 K/m), or the z plate problem per G_z.
struct TensorAxisSolve {
  Vec3 mean_flux{};            // <q> per unit gradient: sum_units q_u d_u / (V G), W/m^2 per K/m
  Vec3 grain_moment_flux{};    // the same with the contact-point arms (r_i + r_j) n_ij
  // Laterally periodic: mean flux over the interior slab, each unit's segment clipped to it
  // (per unit imposed gradient for x, y; W/m^2 of the plate problem for z).
  Vec3 slab_flux{};
  double heat_balance = 0;     // sum_i |net heat out of free grain i| / sum_units |q_u|
  double residual = 0;         // true relative residual of the linear solve
};

// The bulk tensor of a laterally periodic bed: flux and gradient averaged over the interior
// slab of eq. 2-14 (the bins touching a plate left out), K = -F G^-1.
struct BulkTensor {
  bool valid = false;
  std::string absent_reason;   // why not valid: a bed too thin for the slab and its fit, or K not positive definite
  InteriorSlab slab;
  Eigen::Matrix3d flux = Eigen::Matrix3d::Zero();      // columns: slab mean flux of each problem
  Eigen::Matrix3d gradient = Eigen::Matrix3d::Zero();  // columns: slab mean gradient of each problem
  Eigen::Matrix3d k = Eigen::Matrix3d::Zero();         // W/mK
  Eigen::Vector3d eigenvalues = Eigen::Vector3d::Zero();
  Eigen::Matrix3d principal = Eigen::Matrix3d::Zero();
  double asymmetry = 0, anisotropy = 0;
};

// What the cell is, and so how K's columns are found.
enum class TensorCell { FullyPeriodic, LaterallyPeriodic };

// The z plate problem of a laterally periodic bed, as `thermal solve` reports it.
struct PlateColumn {
  double k_eff_flux = 0;       // eq. 2-13 (equals K_zz to round-off)
  double k_eff_gradient = 0;   // eq. 2-14 (NaN when the bed is too thin for the fit)
  double gradient_gap = 0;     // K_zz / k_eff(2-14) - 1
  double flux_gap = 0;         // K_zz / k_eff(2-13) - 1
  double plate_heat_balance = 0;  // |H_in - H_out| / H_in, as thermal solve reports it
  double nominal_gradient = 0;    // G_z = (T_top - T_bottom) / H, K/m
  double interior_gradient = 0;   // the fitted dT/dz of eq. 2-14, K/m
  size_t excluded_grains = 0, excluded_clusters = 0;
  SolverTimings timings;
};

struct TensorResult {
  double pressure = 0;             // Pa
  TensorCell cell = TensorCell::FullyPeriodic;
  Eigen::Matrix3d k = Eigen::Matrix3d::Zero();  // W/mK; column a from G = e_a: K(:, a) = -<q>
  // The volume mean of the paper's grain tensor (eq. 4-2): the same sum with contact-point arms.
  Eigen::Matrix3d k_grain_moment = Eigen::Matrix3d::Zero();
  Eigen::Vector3d eigenvalues = Eigen::Vector3d::Zero();  // of (K + K^T) / 2, ascending
  Eigen::Matrix3d principal = Eigen::Matrix3d::Zero();    // columns: unit principal directions
  double asymmetry = 0;            // ||K - K^T||_F / ||K||_F
  double anisotropy = 0;           // largest / smallest eigenvalue
  std::array<TensorAxisSolve, 3> axes;
  // Jump network: grains in finite clusters (no loop around the cell) carry no mean heat and are left out.
  size_t bonds = 0, kept_grains = 0, kept_clusters = 0, excluded_grains = 0, excluded_clusters = 0;
  UnitCounts units;
  ModelStats model;
  std::string solver;
  SolverTimings timings;           // of the jump problems
  int factorizations = 0;          // fully periodic: 1; laterally periodic: 1 jump + 1 plate problem
  PlateColumn plate;               // laterally periodic only
  BulkTensor bulk;                 // laterally periodic only
  double jump_s = 0, plate_s = 0;  // wall time of the jump problems and of the z plate problem
  std::vector<Vec3> theta;         // per grain, K m (per 1 K/m along x, y, z); NaN where excluded
  std::vector<uint8_t> included;   // per grain: solved for in every column
};

// The cell kind of a domain; throws gk::InputError (exit 2) for anything else (a walled box, a
// cylinder, one periodic lateral axis). `file` names the packing in the message.
TensorCell check_tensor_domain(const Domain& domain, const std::string& file);
// Throws gk::InputError unless the config's boundary suits the cell: the z column of a
// laterally periodic bed is the plate problem (boundary.kind = plates).
void check_tensor_config(TensorCell cell, const ThermalConfig& config);

// K of the problem's snapshot at gas pressure `pressure`. Refuses (InputError) a network that
// does not percolate along every jump axis, a cell so small that a bond spans half of it, and a
// result that cannot be right (residual or heat balance above round-off, K not finite or not
// positive definite).
TensorResult solve_tensor(const ThermalProblem& problem, double pressure, const std::string& packing_file);
// K at every pressure (one factorisation per pressure and matrix); `progress` (optional) hears
// one line per pressure with the elapsed time and an ETA.
std::vector<TensorResult> solve_tensor_sweep(const ThermalProblem& problem, const std::vector<double>& pressures,
                                             const std::string& packing_file,
                                             const std::function<void(const std::string&)>& progress = {});

// Tensor helpers, each one formula.
// Mean heat flux density of a unit network: sum_u q_u d_u / V (W/m^2).
Vec3 network_mean_flux(const std::vector<double>& unit_heat, const std::vector<Vec3>& unit_vector, double volume);
// The part of the segment from height z along d that lies in the slab z_a <= z <= z_b, as a
// vector (a flux tube's share of the slab's volume integral of q).
Vec3 slab_part(double z, const Vec3& d, double z_a, double z_b);
// K = -F G^-1 from the mean fluxes F and mean gradients G (columns: one problem each).
Eigen::Matrix3d tensor_from_means(const Eigen::Matrix3d& flux, const Eigen::Matrix3d& gradient);
// ||K - K^T||_F / ||K||_F.
double tensor_asymmetry(const Eigen::Matrix3d& k);
// The nominal gradient of the plate problem: G_z = (T_top - T_bottom) / H.
double nominal_gradient(double t_bottom, double t_top, double plate_separation);

// Result file (format "granular-keff/thermal-tensor" v2, one group per pressure), written
// atomically; JSON and text summaries.
void write_tensor_result(const std::string& path, const ThermalProblem& problem, const std::vector<TensorResult>& r,
                         const ResultProvenance& prov);
std::string tensor_json(const ThermalProblem& problem, const std::vector<TensorResult>& r);
std::string tensor_table(const ThermalProblem& problem, const std::vector<TensorResult>& r);

}  // namespace gk
