#include "gk/thermal_tensor.hpp"
#include "gk/radiation_network.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <fmt/core.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <numeric>

#include "gk/elapsed.hpp"
#include "gk/error.hpp"

namespace gk {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

Eigen::Vector3d as_eigen(const Vec3& v) { return {v[0], v[1], v[2]}; }

// An orthonormal basis of the loop windings seen so far (Gram-Schmidt). Windings are small
// integer vectors, so an independent one leaves a residual of order one, never round-off.
struct WindingSpan {
  Eigen::Matrix3d basis = Eigen::Matrix3d::Zero();
  int rank = 0;
  void add(const Eigen::Vector3d& w) {
    if (rank == 3) return;
    Eigen::Vector3d r = w;
    for (int k = 0; k < rank; ++k) r -= basis.col(k).dot(r) * basis.col(k);
    if (r.norm() > 1e-6) basis.col(rank++) = r.normalized();
  }
};

// Clusters of the bond graph and how each wraps around the periodic cell: walking a spanning
// tree with unwrapped positions, a bond that closes a loop ends d_ij away from where the tree put
// its far grain by a whole number of periods, the loop's winding. A cluster whose loops never
// wind (finite) carries no mean heat; the cell conducts along every axis only if the windings
// of all clusters span three dimensions.
struct WrappingClusters {
  std::vector<int32_t> reference;  // per cluster: the grain whose theta is fixed (theta = 0)
  std::vector<int> rank;           // per cluster: dimension its windings span
  WindingSpan all;                 // windings of every cluster together
};

WrappingClusters wrapping_clusters(size_t n, const std::vector<ContactUnit>& units, const std::vector<double>& g,
                                   const std::vector<Vec3>& d, const Vec3& period) {
  // Bonds by grain (compressed rows): unit index and direction (+1: the grain is unit.i).
  std::vector<int64_t> start(n + 1, 0);
  for (size_t u = 0; u < units.size(); ++u)
    if (g[u] > 0) ++start[units[u].i + 1], ++start[units[u].j + 1];
  std::partial_sum(start.begin(), start.end(), start.begin());
  std::vector<std::pair<int64_t, int>> bond(start[n]);
  std::vector<int64_t> fill(start.begin(), start.end() - 1);
  for (size_t u = 0; u < units.size(); ++u)
    if (g[u] > 0) {
      bond[fill[units[u].i]++] = {static_cast<int64_t>(u), 1};
      bond[fill[units[u].j]++] = {static_cast<int64_t>(u), -1};
    }
  WrappingClusters out;
  std::vector<uint8_t> seen(n, 0);
  std::vector<Eigen::Vector3d> unwrapped(n);
  std::vector<int32_t> queue;
  for (size_t root = 0; root < n; ++root) {
    if (seen[root]) continue;
    WindingSpan span;
    seen[root] = 1;
    unwrapped[root].setZero();
    queue.assign(1, static_cast<int32_t>(root));
    for (size_t q = 0; q < queue.size(); ++q) {
      const int32_t i = queue[q];
      for (int64_t b = start[i]; b < start[i + 1]; ++b) {
        const ContactUnit& c = units[bond[b].first];
        const int32_t j = bond[b].second > 0 ? c.j : c.i;
        const Eigen::Vector3d step = bond[b].second * as_eigen(d[bond[b].first]);
        if (!seen[j]) {
          seen[j] = 1;
          unwrapped[j] = unwrapped[i] + step;
          queue.push_back(j);
          continue;
        }
        const Eigen::Vector3d gap = unwrapped[i] + step - unwrapped[j];
        span.add({std::round(gap[0] / period[0]), std::round(gap[1] / period[1]), std::round(gap[2] / period[2])});
      }
    }
    out.reference.push_back(static_cast<int32_t>(root));
    out.rank.push_back(span.rank);
    for (int k = 0; k < span.rank; ++k) out.all.add(span.basis.col(k));
  }
  return out;
}

// Directions the windings span, e.g. "(1, 0, 0), (0, 1, 0)", for the refusal message.
std::string describe_span(const WindingSpan& s) {
  if (s.rank == 0) return "none (every cluster is finite)";
  std::string out;
  for (int k = 0; k < s.rank; ++k)
    out += fmt::format("{}({:.3g}, {:.3g}, {:.3g})", k ? ", " : "", s.basis(0, k), s.basis(1, k), s.basis(2, k));
  return out;
}

// Jump right-hand sides b(G) for G = e_a of each axis a in `axes`: grain i's row collects
// sum_j g_ij G . d_ij (from T_i - T_j = -G . d_ij + theta_i - theta_j and zero net heat).
Eigen::MatrixXd jump_rhs(const ReducedNetwork& net, const std::vector<ContactUnit>& units,
                         const std::vector<double>& g, const std::vector<Vec3>& d, const std::vector<int>& axes) {
  Eigen::MatrixXd b = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(net.unknowns()),
                                            static_cast<Eigen::Index>(axes.size()));
  for (size_t u = 0; u < units.size(); ++u) {
    if (!net.active[u]) continue;
    const int64_t a = net.unknown_of_grain[units[u].i], c = net.unknown_of_grain[units[u].j];
    for (size_t k = 0; k < axes.size(); ++k) {
      if (a >= 0) b(a, k) += g[u] * d[u][axes[k]];
      if (c >= 0) b(c, k) -= g[u] * d[u][axes[k]];
    }
  }
  return b;
}

// q_ij = g_ij (T_i - T_j) = g_ij (-G . d_ij + theta_i - theta_j): heat through the bond from i
// to j under the imposed gradient G and the periodic part theta.
double bond_heat(double g, double g_dot_d, double theta_i, double theta_j) { return g * (-g_dot_d + theta_i - theta_j); }

// d of a grain-plate unit: from the grain centre to the plate plane, along z.
Vec3 plate_vector(double z_grain, double z_plate) { return {0, 0, z_plate - z_grain}; }

// The z plate problem's fluctuation per unit nominal gradient: T_i = T_bottom + G_z (z_i - z_b + theta_i),
// zero on both plates.
double plate_fluctuation(double t, double t_bottom, double g_z, double z, double z_bottom) {
  return (t - t_bottom) / g_z - (z - z_bottom);
}

// K_zz against a k_eff of thermal solve: K_zz / k_eff - 1.
double relative_gap(double k_zz, double k_eff) { return k_zz / k_eff - 1; }

[[noreturn]] void refuse_result(const std::string& file, const std::string& what, const std::string& fix) {
  throw InputError(file, "thermal tensor", what, fix);
}

// The gradients each cell takes by a jump problem: x, y, z (fully periodic) or x, y (plates at z).
std::vector<int> jump_axes(TensorCell cell) {
  return cell == TensorCell::FullyPeriodic ? std::vector<int>{0, 1, 2} : std::vector<int>{0, 1};
}

// True when e_axis lies in the span of the windings.
bool spans_axis(const WindingSpan& s, int axis) {
  Eigen::Vector3d r = Eigen::Vector3d::Unit(axis);
  for (int k = 0; k < s.rank; ++k) r -= s.basis.col(k).dot(r) * s.basis.col(k);
  return r.norm() < 1e-6;
}

// Bond vectors: pairs d_ij = x_j - x_i by the minimum image, plate units to their plate. A bond
// of half a period or more has a second image just as near: the cell is too small to hold it once.
std::vector<Vec3> unit_vectors(const Snapshot& s, const std::vector<ContactUnit>& units, const std::vector<double>& g,
                               const std::string& file) {
  const Domain& domain = s.container;
  const Vec3 period = domain.lengths();
  std::vector<Vec3> d(units.size());
  for (size_t u = 0; u < units.size(); ++u) {
    const ContactUnit& c = units[u];
    if (c.is_wall()) {
      d[u] = plate_vector(s.position[c.i][2], c.j == kBottomPlate ? domain.z_bottom : domain.z_top);
      continue;
    }
    d[u] = domain.displacement(s.position[c.i], s.position[c.j]);
    for (int k = 0; k < 3; ++k)
      if (domain.periodic(k) && g[u] > 0 && std::abs(d[u][k]) >= 0.5 * period[k] * (1 - 1e-12))
        throw InputError(file, describe_unit(units, s, u),
                         fmt::format("the bond spans half the periodic length along {} ({:g} m): two images of one "
                                     "neighbour would both be bonds",
                                     "xyz"[k], period[k]),
                         "use a larger cell (more lattice cells along that axis)");
  }
  return d;
}

// Mean flux (per unit gradient), grain-moment flux and nodal balance of one solve from its unit
// heats q_u (i -> j); plates are no nodes.
TensorAxisSolve axis_from_heat(const std::vector<ContactUnit>& units, const std::vector<double>& q,
                               const std::vector<Vec3>& d, const std::vector<Vec3>& arm, size_t grains,
                               double volume_times_gradient) {
  std::vector<double> net_out(grains, 0.0);
  double sum_abs = 0;
  for (size_t u = 0; u < units.size(); ++u) {
    if (q[u] == 0) continue;
    net_out[units[u].i] += q[u];
    if (!units[u].is_wall()) net_out[units[u].j] -= q[u];
    sum_abs += std::abs(q[u]);
  }
  TensorAxisSolve ax;
  ax.mean_flux = network_mean_flux(q, d, volume_times_gradient);
  ax.grain_moment_flux = network_mean_flux(q, arm, volume_times_gradient);
  double sum_residual = 0;
  for (double h : net_out) sum_residual += std::abs(h);
  ax.heat_balance = sum_abs > 0 ? sum_residual / sum_abs : kNaN;
  return ax;
}

// Mean flux over the interior slab: sum_u q_u (part of d_u in the slab) / (A (z_b - z_a)); a
// unit's segment starts at grain i (its far end by the minimum image, or on its plate).
Vec3 slab_mean_flux(const Snapshot& s, const std::vector<ContactUnit>& units, const std::vector<double>& q,
                    const std::vector<Vec3>& d, const InteriorSlab& slab) {
  std::vector<Vec3> part(units.size());
  for (size_t u = 0; u < units.size(); ++u)
    part[u] = q[u] == 0 ? Vec3{0, 0, 0} : slab_part(s.position[units[u].i][2], d[u], slab.z_a, slab.z_b);
  return network_mean_flux(q, part, s.container.cross_section() * (slab.z_b - slab.z_a));
}

// Refuses a column whose solve cannot be right; otherwise writes it into K.
void take_column(TensorResult& r, int a, const TensorAxisSolve& ax, double limit, const std::string& solver,
                 const std::string& where, const std::string& file) {
  if (!(ax.heat_balance >= 0))
    refuse_result(file, where + ": no bond carries heat", "check the packing and the conductances");
  if (!(ax.residual <= limit))
    refuse_result(file, fmt::format("{}: relative residual {:.3g} of the {} solve exceeds {:.1g}", where,
                                    ax.residual, solver, limit),
                  "try --solver cholmod, or a smaller solver.tolerance");
  if (!(ax.heat_balance <= limit))
    refuse_result(file, fmt::format("{}: heat balance {:.3g} (sum of nodal residuals / sum |q|) exceeds {:.1g}",
                                    where, ax.heat_balance, limit),
                  "with an iterative solver try --solver cholmod; a direct solve balances to round-off, so "
                  "otherwise report the packing");
  r.axes[a] = ax;
  for (int k = 0; k < 3; ++k) {
    r.k(k, a) = -ax.mean_flux[k];  // <q> = -K G with G = e_a
    r.k_grain_moment(k, a) = -ax.grain_moment_flux[k];
  }
}

// The refusal of a network whose clusters do not wrap around the cell along every jump axis.
[[noreturn]] void refuse_percolation(TensorCell cell, const WindingSpan& span, double pressure,
                                     const std::string& file) {
  if (cell == TensorCell::FullyPeriodic)
    throw InputError(file, "position",
                     fmt::format("the bond network at {:g} Pa does not percolate in all three directions: its "
                                 "clusters wrap around the cell only along {}; no heat would cross the cell along "
                                 "the rest and K would be singular",
                                 pressure, describe_span(span)),
                     "check the packing and model.gap_cutoff (in a vacuum only contacts conduct)");
  throw InputError(file, "position",
                   fmt::format("the bond network at {:g} Pa does not wrap around the bed along both x and y: its "
                               "clusters wrap around the periodic faces only along {}; with adiabatic plates no "
                               "heat would cross the bed along the rest and K_xx or K_yy would be zero",
                               pressure, describe_span(span)),
                   "the grains must touch (or lie within model.gap_cutoff) across the periodic x and y faces: "
                   "check the packing's box bounds and model.gap_cutoff (in a vacuum only contacts conduct)");
}

// The jump problems (homogenisation): T_i = G . x_i + theta_i, theta periodic, plates adiabatic
// (their units carry no heat). One factorisation for every axis of `axes`.
// `units` over `nodes` network nodes (the grains first; radiosity nodes after them sit at their
// grain's centre); `self_bonds`: bonds of a node to its own image (g, d), which only jump.
struct SelfBond {
  double g = 0;
  Vec3 d{};
};
void solve_jump_columns(const ThermalProblem& problem, const std::vector<ContactUnit>& units, size_t nodes,
                        const std::vector<double>& g_all, const std::vector<Vec3>& d, const std::vector<Vec3>& arm,
                        const std::vector<SelfBond>& self_bonds, TensorResult& r, const std::string& file) {
  const Snapshot& s = problem.snapshot();
  const ThermalConfig& cfg = problem.config();
  const std::vector<int> axes = jump_axes(r.cell);
  std::vector<double> g = g_all;  // adiabatic plates: a plate unit conducts nothing here
  for (size_t u = 0; u < units.size(); ++u)
    if (units[u].is_wall()) g[u] = 0;

  const WrappingClusters clusters = wrapping_clusters(nodes, units, g, d, s.container.lengths());
  for (int a : axes)
    if (!spans_axis(clusters.all, a)) refuse_percolation(r.cell, clusters.all, r.pressure, file);
  // One theta per wrapping cluster is free: fix it by holding its reference grain at theta = 0.
  std::vector<HeldAt> held(nodes, HeldAt::Free);
  for (size_t c = 0; c < clusters.reference.size(); ++c)
    if (clusters.rank[c] > 0) {
      held[clusters.reference[c]] = HeldAt::Bottom;
      ++r.kept_clusters;
    }
  ReducedNetwork net = build_reduced_network(nodes, units, g, held);
  std::vector<double> unused_rhs;  // theta = 0 at the held grains: the jump is the only source
  assemble(net, units, g, PlateTemperatures{0.0, 0.0}, unused_rhs);
  r.excluded_grains = net.excluded_among_first(s.size());  // grains only: a radiosity network has more nodes
  r.excluded_clusters = net.excluded_clusters;
  r.kept_grains = s.size() - r.excluded_grains;

  const Eigen::MatrixXd b = jump_rhs(net, units, g, d, axes);
  std::unique_ptr<LinearSolver> solver = make_linear_solver(cfg.solver, net.unknowns(),
                                                            static_cast<size_t>(cfg.auto_amg_above), cfg.amg_tolerance);
  solver->analyse(net.matrix);
  solver->factorize(net.matrix);
  const Eigen::MatrixXd x = solver->solve(b);  // every jump gradient, one factorisation
  const Eigen::VectorXd residual = relative_residuals(net.matrix, x, b);
  r.solver = solver->name();
  r.timings = solver->timings();
  r.factorizations += solver->factorizations();

  std::vector<Vec3> theta(nodes, Vec3{kNaN, kNaN, kNaN});
  for (size_t i = 0; i < nodes; ++i)
    if (net.kept(static_cast<int32_t>(i))) {
      const int64_t k = net.unknown_of_grain[i];
      for (size_t c = 0; c < axes.size(); ++c) theta[i][axes[c]] = k >= 0 ? x(k, c) : 0.0;
    }
  r.theta.assign(theta.begin(), theta.begin() + static_cast<std::ptrdiff_t>(s.size()));
  r.included.assign(s.size(), 0);
  for (size_t i = 0; i < s.size(); ++i) r.included[i] = net.kept(static_cast<int32_t>(i)) ? 1 : 0;

  const double limit = residual_limit(cfg.amg_tolerance);
  std::vector<double> q(units.size());
  for (size_t c = 0; c < axes.size(); ++c) {
    const int a = axes[c];
    for (size_t u = 0; u < units.size(); ++u)
      q[u] = net.active[u] ? bond_heat(g[u], d[u][a], theta[units[u].i][a], theta[units[u].j][a]) : 0.0;
    TensorAxisSolve ax = axis_from_heat(units, q, d, arm, nodes, s.container.volume());
    // a bond to a node's own image: theta cancels, only the jump drives it
    for (const SelfBond& b : self_bonds)
      for (int k = 0; k < 3; ++k) ax.mean_flux[k] += bond_heat(b.g, b.d[a], 0.0, 0.0) * b.d[k] / s.container.volume();
    if (r.cell == TensorCell::LaterallyPeriodic && !r.bulk.slab.empty())
      ax.slab_flux = slab_mean_flux(s, units, q, d, r.bulk.slab);
    ax.residual = residual[static_cast<Eigen::Index>(c)];
    take_column(r, a, ax, limit, r.solver, fmt::format("the solve with G along {}", "xyz"[a]), file);
  }
  r.bonds = static_cast<size_t>(std::count(net.active.begin(), net.active.end(), uint8_t{1}));
}

// The z column of a laterally periodic bed: the plate problem exactly as thermal solve runs it,
// its mean flux over every active unit (grain-plate units included) per nominal gradient.
void solve_plate_column(const ThermalProblem& problem, const std::vector<Vec3>& d, const std::vector<Vec3>& arm,
                        TensorResult& r, const std::string& file) {
  const Snapshot& s = problem.snapshot();
  const Domain& domain = s.container;
  const SolveResult z = problem.solve({r.pressure}).front();
  const bool top_hot = domain.hot_plate == Plate::Top;
  const double t_top = top_hot ? z.delta_t : 0.0, t_bottom = top_hot ? 0.0 : z.delta_t;
  PlateColumn& pc = r.plate;
  pc.nominal_gradient = nominal_gradient(t_bottom, t_top, domain.height());
  // K(:, z) = -<q> / G_z: the flux per unit nominal gradient, so V G_z divides the sum.
  TensorAxisSolve ax = axis_from_heat(problem.units(), z.unit_heat_flow, d, arm, s.size(),
                                      domain.volume() * pc.nominal_gradient);
  if (!r.bulk.slab.empty()) ax.slab_flux = slab_mean_flux(s, problem.units(), z.unit_heat_flow, d, r.bulk.slab);
  ax.residual = z.residual;
  take_column(r, 2, ax, residual_limit(problem.config().amg_tolerance), z.solver, "the plate problem along z", file);
  pc.k_eff_flux = z.k_eff_flux;
  pc.k_eff_gradient = z.k_eff_gradient;
  pc.interior_gradient = z.gradient;
  pc.flux_gap = relative_gap(r.k(2, 2), z.k_eff_flux);
  pc.gradient_gap = relative_gap(r.k(2, 2), z.k_eff_gradient);
  pc.plate_heat_balance = z.heat_balance;
  pc.excluded_grains = z.excluded_grains;
  pc.excluded_clusters = z.excluded_clusters;
  pc.timings = z.timings;
  ++r.factorizations;
  for (size_t i = 0; i < s.size(); ++i) {
    if (std::isfinite(z.temperature[i]))
      r.theta[i][2] = plate_fluctuation(z.temperature[i], t_bottom, pc.nominal_gradient, s.position[i][2],
                                        domain.z_bottom);
    else
      r.included[i] = 0;
  }
}

// Eigenvalues, principal directions, asymmetry and anisotropy of a tensor.
struct TensorShape {
  Eigen::Vector3d eigenvalues;
  Eigen::Matrix3d principal;
  double asymmetry, anisotropy;
};
TensorShape shape_of(const Eigen::Matrix3d& k) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(0.5 * (k + k.transpose()));
  return {eig.eigenvalues(), eig.eigenvectors(), tensor_asymmetry(k), eig.eigenvalues()[2] / eig.eigenvalues()[0]};
}

// The bulk tensor over the interior slab. Gradients: along x and y the jump problems impose
// e_x, e_y exactly (theta is periodic, so its mean lateral gradient vanishes; a linear fit of a
// periodic field would not give zero) and theta may add a mean dT/dz, fitted like eq. 2-14; the
// plate problem's field is laterally periodic, so its mean gradient is (0, 0, dT/dz of eq. 2-14).
// So K_zz = k_eff (2-14) once the slab carries the plates' heat Q / A (every plane does).
void bulk_tensor(const Snapshot& s, TensorResult& r) {
  BulkTensor& b = r.bulk;
  b.absent_reason = "the bed is too thin for an interior slab and its fit (fewer than 4 bins of one mean diameter)";
  if (b.slab.empty() || !std::isfinite(r.plate.interior_gradient)) return;
  std::vector<double> theta(s.size());
  for (int a = 0; a < 2; ++a) {
    for (size_t i = 0; i < s.size(); ++i) theta[i] = r.theta[i][a];
    const double dz = fitted_gradient(s, theta, r.included);
    if (!std::isfinite(dz)) return;
    b.gradient(a, a) = 1;
    b.gradient(2, a) = dz;
  }
  b.gradient(2, 2) = r.plate.interior_gradient;
  for (int a = 0; a < 3; ++a) b.flux.col(a) = as_eigen(r.axes[a].slab_flux);
  b.k = tensor_from_means(b.flux, b.gradient);
  b.absent_reason = "K_bulk is not finite";
  if (!b.k.allFinite()) return;
  const TensorShape sh = shape_of(b.k);
  b.eigenvalues = sh.eigenvalues;
  b.principal = sh.principal;
  b.asymmetry = sh.asymmetry;
  b.anisotropy = sh.anisotropy;
  b.valid = sh.eigenvalues[0] > 0;
  b.absent_reason = b.valid ? "" : fmt::format("K_bulk is not positive definite (smallest eigenvalue {:.6g} W/mK)",
                                               sh.eigenvalues[0]);
}

}  // namespace

Vec3 slab_part(double z, const Vec3& d, double z_a, double z_b) {
  double t0 = 0, t1 = 1;  // the segment is z + t d_z, 0 <= t <= 1
  if (d[2] == 0) {
    if (z < z_a || z > z_b) return {0, 0, 0};
  } else {
    double ta = (z_a - z) / d[2], tb = (z_b - z) / d[2];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (!(t1 > t0)) return {0, 0, 0};
  }
  const double f = t1 - t0;
  return {f * d[0], f * d[1], f * d[2]};
}

Eigen::Matrix3d tensor_from_means(const Eigen::Matrix3d& flux, const Eigen::Matrix3d& gradient) {
  return -flux * gradient.inverse();
}

TensorCell check_tensor_domain(const Domain& domain, const std::string& file) {
  if (domain.periodic(0) && domain.periodic(1)) return domain.periodic(2) ? TensorCell::FullyPeriodic
                                                                          : TensorCell::LaterallyPeriodic;
  throw InputError(file, "container (periodic_x, periodic_y, periodic_z)",
                   "thermal tensor needs a fully periodic cell (x, y and z periodic) or a laterally periodic bed "
                   "(x and y periodic, plates at z); this snapshot's domain is " + domain.describe(),
                   "write a fully periodic cell, e.g. packer lattice --periodic, or a box periodic along x and y; "
                   "or use thermal solve for the conductivity between the plates");
}

void check_tensor_config(TensorCell cell, const ThermalConfig& config) {
  if (cell == TensorCell::LaterallyPeriodic && config.radiation.on())
    throw InputError(config.source, "radiation.model",
                     "the tensor of a laterally periodic bed takes its z column from the plate problem, which with "
                     "radiation is the operating-point solve; only a fully periodic cell has a radiative tensor here",
                     "use thermal solve for the bed's k_eff with radiation, or a fully periodic cell");
  // The tensor is the linear response about one mean temperature (gas.temperature).
  if (config.has_source())
    throw InputError(config.source, "source.power_density", "a heat source has no conductivity tensor",
                     "use thermal solve for a heated bed");
  if (config.hot_temperature)
    throw InputError(config.source, "boundary.hot_temperature",
                     "the tensor is the response to a small gradient about gas.temperature; absolute plate temperatures "
                     "belong to thermal solve",
                     "drop boundary.hot_temperature / cold_temperature, or set gas.temperature");
  if (config.adiabatic != AdiabaticPlate::None)
    throw InputError(config.source, "boundary.adiabatic", "the tensor's plates are not adiabatic", "drop boundary.adiabatic");
  if (!config.sweep_temperatures.empty())
    throw InputError(config.source, "sweep.temperatures", "thermal tensor solves at gas.temperature only",
                     "run one tensor per temperature with --set gas.temperature=T");
  if (config.properties == Properties::Temperature)
    throw InputError(config.source, "model.properties", "thermal tensor evaluates k_s and k_g at gas.temperature",
                     "drop model.properties (the tensor's mean temperature is gas.temperature)");
  if (cell == TensorCell::LaterallyPeriodic && config.boundary != BoundaryKind::Plates)
    throw InputError(config.source, "boundary.kind",
                     "the z column of a laterally periodic bed is the plate problem (plates at fixed temperatures); "
                     "grain-layers holds grains instead",
                     "use boundary.kind = plates (the default)");
}

Vec3 network_mean_flux(const std::vector<double>& q, const std::vector<Vec3>& d, double volume) {
  Vec3 sum{0, 0, 0};
  for (size_t u = 0; u < q.size(); ++u)
    for (int k = 0; k < 3; ++k) sum[k] += q[u] * d[u][k];
  return {sum[0] / volume, sum[1] / volume, sum[2] / volume};
}

double tensor_asymmetry(const Eigen::Matrix3d& k) { return (k - k.transpose()).norm() / k.norm(); }

double nominal_gradient(double t_bottom, double t_top, double plate_separation) {
  return (t_top - t_bottom) / plate_separation;
}

TensorResult solve_tensor(const ThermalProblem& problem, double pressure, const std::string& file) {
  const Snapshot& s = problem.snapshot();
  TensorResult r;
  r.cell = check_tensor_domain(s.container, file);
  check_tensor_config(r.cell, problem.config());
  r.pressure = pressure;
  const std::vector<ContactUnit>& units = problem.units();
  r.units = count_units(units);
  auto t0 = std::chrono::steady_clock::now();
  const std::vector<double> g = problem.conductances(pressure, r.model);
  const std::vector<Vec3> d = unit_vectors(s, units, g, file);
  std::vector<Vec3> arm(units.size());  // contact points: r_i n_ij from i, r_j n_ij to j (r_j = 0 at a plate)
  for (size_t u = 0; u < units.size(); ++u) {
    const Vec3 normal = unit_normal(s.container, s.position, units[u]);
    for (int k = 0; k < 3; ++k) arm[u][k] = (units[u].r_i + units[u].r_j) * normal[k];
  }
  if (r.cell == TensorCell::LaterallyPeriodic) r.bulk.slab = interior_slab(s);
  if (const RadiationNetwork* rad = problem.radiation()) {
    // Radiation at the mean temperature: every unit conducts 4 sigma T^3 A (R-2 at T_a = T_b).
    std::vector<ContactUnit> all = units;
    all.insert(all.end(), rad->units.begin(), rad->units.end());
    std::vector<double> g_all = g, g_rad;
    radiation_conductances(*rad, std::vector<double>(rad->nodes, problem.config().temperature), PlateTemperatures{}, g_rad);
    g_all.insert(g_all.end(), g_rad.begin(), g_rad.end());
    std::vector<Vec3> d_all = d, arm_all = arm;
    d_all.insert(d_all.end(), rad->offset.begin(), rad->offset.end());
    arm_all.resize(all.size(), Vec3{0, 0, 0});  // the grain tensor (eq. 4-2) is conduction's
    std::vector<SelfBond> self;
    for (const auto& b : rad->self_images) self.push_back({b.area * radiative_secant(problem.config().temperature, problem.config().temperature), b.offset});
    solve_jump_columns(problem, all, rad->nodes, g_all, d_all, arm_all, self, r, file);
  } else {
    solve_jump_columns(problem, units, s.size(), g, d, arm, {}, r, file);
  }
  r.jump_s = seconds_since(t0);
  if (r.cell == TensorCell::LaterallyPeriodic) {
    t0 = std::chrono::steady_clock::now();
    solve_plate_column(problem, d, arm, r, file);
    r.plate_s = seconds_since(t0);
    bulk_tensor(s, r);
  }

  if (!r.k.allFinite()) refuse_result(file, "K is not finite", "check the conductances (--units of thermal solve)");
  const TensorShape sh = shape_of(r.k);
  r.eigenvalues = sh.eigenvalues;
  r.principal = sh.principal;
  r.asymmetry = sh.asymmetry;
  if (!(r.eigenvalues[0] > 0))
    refuse_result(file,
                  fmt::format("K is not positive definite (eigenvalues {:.6g}, {:.6g}, {:.6g} W/mK)", r.eigenvalues[0],
                              r.eigenvalues[1], r.eigenvalues[2]),
                  "check the packing: heat must run down every gradient");
  r.anisotropy = sh.anisotropy;
  return r;
}

std::vector<TensorResult> solve_tensor_sweep(const ThermalProblem& problem, const std::vector<double>& pressures,
                                             const std::string& file,
                                             const std::function<void(const std::string&)>& progress) {
  const auto start = std::chrono::steady_clock::now();
  std::vector<TensorResult> out;
  for (double p : pressures) {
    out.push_back(solve_tensor(problem, p, file));
    const TensorResult& r = out.back();
    const double elapsed = seconds_since(start);
    if (progress)
      progress(fmt::format("tensor {}/{} (P = {:g} Pa): K_xx {:.6g}, K_yy {:.6g}, K_zz {:.6g} W/mK, {:.2f} s; "
                           "elapsed {:.1f} s, ETA {:.1f} s",
                           out.size(), pressures.size(), p, r.k(0, 0), r.k(1, 1), r.k(2, 2), r.jump_s + r.plate_s,
                           elapsed, elapsed / out.size() * (pressures.size() - out.size())));
  }
  return out;
}

}  // namespace gk
