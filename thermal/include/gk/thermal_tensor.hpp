#pragma once
// The effective conductivity tensor of a fully periodic cell by homogenisation
// (docs/thermal-model.md, "Conductivity tensor"): a mean temperature gradient G is imposed,
// T_i = G . x_i + theta_i with theta periodic; the network's mean flux gives K by <q> = -K G.
// Geometry (units, Domain) and physics (the conductance model) come from ThermalProblem, the
// solve from LinearSolver: one factorisation for the three axes.
#include <Eigen/Core>

#include <array>
#include <string>
#include <vector>

#include "gk/thermal_output.hpp"
#include "gk/thermal_solve.hpp"

namespace gk {

// One imposed gradient G = e_axis (1 K/m).
struct TensorAxisSolve {
  Vec3 mean_flux{};            // <q> = sum_bonds q_ij d_ij / V, W/m^2
  Vec3 grain_moment_flux{};    // the same with the contact-point arms (r_i + r_j) n_ij
  double heat_balance = 0;     // sum_i |net heat out of grain i| / sum_bonds |q_ij|
  double residual = 0;         // true relative residual of the linear solve
};

struct TensorResult {
  double pressure = 0;             // Pa
  Eigen::Matrix3d k = Eigen::Matrix3d::Zero();  // W/mK; column a from G = e_a: K(:, a) = -<q>
  // The volume mean of the paper's grain tensor (eq. 4-2): the same sum with contact-point arms.
  Eigen::Matrix3d k_grain_moment = Eigen::Matrix3d::Zero();
  Eigen::Vector3d eigenvalues = Eigen::Vector3d::Zero();  // of (K + K^T) / 2, ascending
  Eigen::Matrix3d principal = Eigen::Matrix3d::Zero();    // columns: unit principal directions
  double asymmetry = 0;            // ||K - K^T||_F / ||K||_F
  double anisotropy = 0;           // largest / smallest eigenvalue
  std::array<TensorAxisSolve, 3> axes;
  // Network: grains in finite clusters (no loop around the cell) carry no mean heat and are left out.
  size_t bonds = 0, kept_grains = 0, kept_clusters = 0, excluded_grains = 0, excluded_clusters = 0;
  UnitCounts units;
  ModelStats model;
  std::string solver;
  SolverTimings timings;
  int factorizations = 0;          // of this tensor: 1
  std::vector<Vec3> theta;         // per grain, K m (for G = e_x, e_y, e_z); NaN where excluded
  std::vector<uint8_t> included;   // per grain
};

// Throws gk::InputError (exit 2) unless x, y and z are all periodic: the tensor's cell must tile
// space. `file` names the packing in the message.
void check_fully_periodic(const Domain& domain, const std::string& file);

// K of the problem's fully periodic snapshot at gas pressure `pressure`. Refuses (InputError) a
// network that does not percolate along all three directions, a cell so small that a bond spans
// half of it, and a result that cannot be right (residual or heat balance above round-off, K not
// finite or not positive definite).
TensorResult solve_tensor(const ThermalProblem& problem, double pressure, const std::string& packing_file);

// Tensor helpers, each one formula.
// Mean heat flux density of a bond network: sum_u q_u d_u / V (W/m^2).
Vec3 network_mean_flux(const std::vector<double>& bond_heat, const std::vector<Vec3>& bond_vector, double volume);
// ||K - K^T||_F / ||K||_F.
double tensor_asymmetry(const Eigen::Matrix3d& k);

// Result file (format "granular-keff/thermal-tensor"), written atomically; JSON and text summaries.
void write_tensor_result(const std::string& path, const ThermalProblem& problem, const TensorResult& r,
                         const ResultProvenance& prov);
std::string tensor_json(const ThermalProblem& problem, const TensorResult& r);
std::string tensor_table(const ThermalProblem& problem, const TensorResult& r);

}  // namespace gk
