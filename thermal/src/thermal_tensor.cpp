#include "gk/thermal_tensor.hpp"

#include <Eigen/Eigenvalues>
#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <numeric>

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

// Jump right-hand sides b(G) for G = e_x, e_y, e_z: grain i's row collects
// sum_j g_ij G . d_ij (from T_i - T_j = -G . d_ij + theta_i - theta_j and zero net heat).
Eigen::MatrixXd jump_rhs(const ReducedNetwork& net, const std::vector<ContactUnit>& units,
                         const std::vector<double>& g, const std::vector<Vec3>& d) {
  Eigen::MatrixXd b = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(net.unknowns()), 3);
  for (size_t u = 0; u < units.size(); ++u) {
    if (!net.active[u]) continue;
    const int64_t a = net.unknown_of_grain[units[u].i], c = net.unknown_of_grain[units[u].j];
    for (int k = 0; k < 3; ++k) {
      if (a >= 0) b(a, k) += g[u] * d[u][k];
      if (c >= 0) b(c, k) -= g[u] * d[u][k];
    }
  }
  return b;
}

// q_ij = g_ij (T_i - T_j) = g_ij (-G . d_ij + theta_i - theta_j): heat through the bond from i
// to j under the imposed gradient G and the periodic part theta.
double bond_heat(double g, double g_dot_d, double theta_i, double theta_j) { return g * (-g_dot_d + theta_i - theta_j); }

[[noreturn]] void refuse_result(const std::string& file, const std::string& what, const std::string& fix) {
  throw InputError(file, "thermal tensor", what, fix);
}

}  // namespace

void check_fully_periodic(const Domain& domain, const std::string& file) {
  if (domain.periodic(0) && domain.periodic(1) && domain.periodic(2)) return;
  const std::string later = domain.periodic(0) && domain.periodic(1)
                                ? " Laterally periodic beds with plates (x, y periodic, z between plates) are a later "
                                  "step: use thermal solve for their z conductivity."
                                : "";
  throw InputError(file, "container (periodic_x, periodic_y, periodic_z)",
                   "thermal tensor needs a fully periodic cell (x, y and z periodic); this snapshot's domain is " +
                       domain.describe() + "." + later,
                   "write a fully periodic cell, e.g. packer lattice --periodic, or use thermal solve");
}

Vec3 network_mean_flux(const std::vector<double>& q, const std::vector<Vec3>& d, double volume) {
  Vec3 sum{0, 0, 0};
  for (size_t u = 0; u < q.size(); ++u)
    for (int k = 0; k < 3; ++k) sum[k] += q[u] * d[u][k];
  return {sum[0] / volume, sum[1] / volume, sum[2] / volume};
}

double tensor_asymmetry(const Eigen::Matrix3d& k) { return (k - k.transpose()).norm() / k.norm(); }

TensorResult solve_tensor(const ThermalProblem& problem, double pressure, const std::string& file) {
  const Snapshot& s = problem.snapshot();
  const Domain& domain = s.container;
  check_fully_periodic(domain, file);
  const std::vector<ContactUnit>& units = problem.units();
  const ThermalConfig& cfg = problem.config();
  TensorResult r;
  r.pressure = pressure;
  r.units = count_units(units);
  const std::vector<double> g = problem.conductances(pressure, r.model);

  // Bond vectors d_ij = x_j - x_i by the minimum image. A bond of half a period or more has a
  // second image just as near: the cell is too small to hold it once.
  const Vec3 period = domain.lengths();
  std::vector<Vec3> d(units.size());
  for (size_t u = 0; u < units.size(); ++u) {
    d[u] = domain.displacement(s.position[units[u].i], s.position[units[u].j]);
    for (int k = 0; k < 3; ++k)
      if (g[u] > 0 && std::abs(d[u][k]) >= 0.5 * period[k] * (1 - 1e-12))
        throw InputError(file, describe_unit(units, s, u),
                         fmt::format("the bond spans half the periodic length along {} ({:g} m): two images of one "
                                     "neighbour would both be bonds",
                                     "xyz"[k], period[k]),
                         "use a larger cell (more lattice cells along that axis)");
  }

  const WrappingClusters clusters = wrapping_clusters(s.size(), units, g, d, period);
  if (clusters.all.rank < 3)
    throw InputError(file, "position",
                     fmt::format("the bond network at {:g} Pa does not percolate in all three directions: its "
                                 "clusters wrap around the cell only along {}; no heat would cross the cell along "
                                 "the rest and K would be singular",
                                 pressure, describe_span(clusters.all)),
                     "check the packing and model.gap_cutoff (in a vacuum only contacts conduct)");
  // One theta per wrapping cluster is free: fix it by holding its reference grain at theta = 0.
  std::vector<HeldAt> held(s.size(), HeldAt::Free);
  for (size_t c = 0; c < clusters.reference.size(); ++c)
    if (clusters.rank[c] > 0) {
      held[clusters.reference[c]] = HeldAt::Bottom;
      ++r.kept_clusters;
    }
  ReducedNetwork net = build_reduced_network(s.size(), units, g, held);
  std::vector<double> unused_rhs;  // theta = 0 at the held grains: the jump is the only source
  assemble(net, units, g, PlateTemperatures{0.0, 0.0}, unused_rhs);
  r.excluded_grains = net.excluded_grains;
  r.excluded_clusters = net.excluded_clusters;
  r.kept_grains = s.size() - net.excluded_grains;

  const Eigen::MatrixXd b = jump_rhs(net, units, g, d);
  std::unique_ptr<LinearSolver> solver = make_linear_solver(cfg.solver, net.unknowns(),
                                                            static_cast<size_t>(cfg.auto_amg_above), cfg.amg_tolerance);
  solver->analyse(net.matrix);
  solver->factorize(net.matrix);
  const Eigen::MatrixXd x = solver->solve(b);  // three gradients, one factorisation
  const Eigen::VectorXd residual = relative_residuals(net.matrix, x, b);
  r.solver = solver->name();
  r.timings = solver->timings();
  r.factorizations = solver->factorizations();

  r.theta.assign(s.size(), Vec3{kNaN, kNaN, kNaN});
  r.included.assign(s.size(), 0);
  for (size_t i = 0; i < s.size(); ++i)
    if (net.kept(static_cast<int32_t>(i))) {
      r.included[i] = 1;
      const int64_t k = net.unknown_of_grain[i];
      r.theta[i] = k >= 0 ? Vec3{x(k, 0), x(k, 1), x(k, 2)} : Vec3{0, 0, 0};
    }

  const double volume = domain.volume();
  const double limit = residual_limit(cfg.amg_tolerance);
  std::vector<double> q(units.size());
  std::vector<Vec3> arm(units.size());  // contact points: r_i n_ij from i, r_j n_ij to j
  for (size_t u = 0; u < units.size(); ++u)
    for (int k = 0; k < 3; ++k) arm[u][k] = (units[u].r_i + units[u].r_j) * units[u].normal[k];
  for (int a = 0; a < 3; ++a) {
    std::vector<double> net_out(s.size(), 0.0);
    double sum_abs = 0;
    for (size_t u = 0; u < units.size(); ++u) {
      q[u] = 0;
      if (!net.active[u]) continue;
      const ContactUnit& c = units[u];
      q[u] = bond_heat(g[u], d[u][a], r.theta[c.i][a], r.theta[c.j][a]);
      net_out[c.i] += q[u];
      net_out[c.j] -= q[u];
      sum_abs += std::abs(q[u]);
    }
    TensorAxisSolve& ax = r.axes[a];
    ax.residual = residual[a];
    ax.mean_flux = network_mean_flux(q, d, volume);
    ax.grain_moment_flux = network_mean_flux(q, arm, volume);
    double sum_residual = 0;
    for (double h : net_out) sum_residual += std::abs(h);
    ax.heat_balance = sum_abs > 0 ? sum_residual / sum_abs : kNaN;
    const std::string where = fmt::format("the solve with G along {}", "xyz"[a]);
    if (!(sum_abs > 0))
      refuse_result(file, where + ": no bond carries heat", "check the packing and the conductances");
    if (!(ax.residual <= limit))
      refuse_result(file, fmt::format("{}: relative residual {:.3g} of the {} solve exceeds {:.1g}", where,
                                      ax.residual, r.solver, limit),
                    "try --solver cholmod, or a smaller solver.tolerance");
    if (!(ax.heat_balance <= limit))
      refuse_result(file, fmt::format("{}: heat balance {:.3g} (sum of nodal residuals / sum |q|) exceeds {:.1g}",
                                      where, ax.heat_balance, limit),
                    "with an iterative solver try --solver cholmod; a direct solve balances to round-off, so "
                    "otherwise report the packing");
    for (int k = 0; k < 3; ++k) {
      r.k(k, a) = -ax.mean_flux[k];  // <q> = -K G with G = e_a
      r.k_grain_moment(k, a) = -ax.grain_moment_flux[k];
    }
  }
  r.bonds = static_cast<size_t>(std::count(net.active.begin(), net.active.end(), uint8_t{1}));

  if (!r.k.allFinite()) refuse_result(file, "K is not finite", "check the conductances (--units of thermal solve)");
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(0.5 * (r.k + r.k.transpose()));
  r.eigenvalues = eig.eigenvalues();
  r.principal = eig.eigenvectors();
  r.asymmetry = tensor_asymmetry(r.k);
  if (!(r.eigenvalues[0] > 0))
    refuse_result(file,
                  fmt::format("K is not positive definite (eigenvalues {:.6g}, {:.6g}, {:.6g} W/mK)", r.eigenvalues[0],
                              r.eigenvalues[1], r.eigenvalues[2]),
                  "check the packing: heat must run down every gradient");
  r.anisotropy = r.eigenvalues[2] / r.eigenvalues[0];
  return r;
}

}  // namespace gk
