// Assembly and solve of the periodic cell: GetFEM imports the curved 10-node tetrahedra,
// assembles the stiffness of the solid (k = 1) and of the gas (k = 1) once, and each alpha
// combines them as A = A_s + A_g / alpha (k_s = 1: K comes out / k_s).
//
// Periodic fluctuation: T = g + P theta, g_i the coordinate x_a of dof i (exact in P2), theta
// periodic: a dof on an upper face is the copy of its partner on the lower face (P maps it
// there). P^T A P theta = -P^T A g for a = x, y, z, one factorisation; one dof per connected
// part of the conductor is held at theta = 0 (a vacuum cell's grains without necks float).
// K_ab = g_b^T A T_a / V, which equals the mean flux -<k dT/dx_b> (the fluctuation does no
// work against a periodic field) and, for b = a, the energy: a conforming FEM on the exact
// geometry can only overestimate it, so refinement moves K down.
#include <getfem/bgeot_geometric_trans.h>
#include <getfem/getfem_generic_assembly.h>
#include <getfem/getfem_import.h>
#include <getfem/getfem_integration.h>
#include <getfem/getfem_mesh_fem.h>
#include <getfem/getfem_mesh_im.h>

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <map>
#include <numeric>
#include <stdexcept>

#include <fmt/core.h>

#include "gk/elapsed.hpp"
#include "fem_common.hpp"
#include "gk/fem_cell.hpp"
#include "gk/linear_solver.hpp"

namespace gk::fem {

double CellConductivity::anisotropy() const {
  double hi = -INFINITY, lo = INFINITY;
  for (int a : axes) {
    hi = std::max(hi, K[a][a]);
    lo = std::min(lo, K[a][a]);
  }
  return hi / lo - 1;
}

namespace {

constexpr const char* kIntegration = "IM_TETRAHEDRON(5)";

using GmmMatrix = getfem::model_real_sparse_matrix;

// min over elements of (min det J / max det J) at the integration points and the centroid:
// <= 0 where a curved tetrahedron folds.
double min_jacobian_ratio(const getfem::mesh& m) {
  const auto pts = getfem::int_method_descriptor(kIntegration)->approx_method()->pintegration_points();
  std::vector<bgeot::base_node> refs(pts->begin(), pts->end());
  refs.push_back(bgeot::base_node(0.25, 0.25, 0.25));
  double worst = INFINITY;
  for (dal::bv_visitor cv(m.convex_index()); !cv.finished(); ++cv) {
    const double r = jacobian_ratio(m, cv, refs);
    worst = std::min(worst, r);
  }
  return worst;
}

GmmMatrix assemble_laplacian(const getfem::mesh_fem& mf, const getfem::mesh_im& mim, const getfem::mesh_region& rg) {
  const size_t n = mf.nb_dof();
  GmmMatrix A(n, n);
  getfem::model_real_plain_vector u(n);
  getfem::ga_workspace ws;
  ws.add_fem_variable("T", mf, gmm::sub_interval(0, n), u);
  ws.add_expression("Grad_T.Grad_Test_T", mim, rg);
  ws.set_assembled_matrix(A);
  ws.assembly(2);
  return A;
}

double region_volume(const getfem::mesh_im& mim, const getfem::mesh_region& rg) {
  getfem::ga_workspace ws;
  ws.add_expression("1", mim, rg);
  ws.assembly(0);
  return ws.assembled_potential();
}

// Canonical (lower-face) dof of every dof: coordinates wrapped into the box and matched.
std::vector<size_t> periodic_partners(const getfem::mesh_fem& mf, const CellGeometry& g) {
  const size_t n = mf.nb_dof();
  const Vec3 len = g.lengths();
  const double tol = 1e-8 * std::max({len[0], len[1], len[2]});
  using Key = std::array<int64_t, 3>;
  auto key_of = [&](const bgeot::base_node& p, bool wrap) {
    Key k;
    for (int a = 0; a < 3; ++a) {
      double x = p[a];
      if (wrap && std::abs(x - g.upper[a]) < tol) x = g.lower[a];
      k[a] = static_cast<int64_t>(std::llround((x - g.lower[a]) / tol));
    }
    return k;
  };
  std::map<Key, size_t> owner;
  std::vector<bool> on_upper(n, false);
  for (size_t i = 0; i < n; ++i) {
    const bgeot::base_node p = mf.point_of_basic_dof(i);
    for (int a = 0; a < 3; ++a) on_upper[i] = on_upper[i] || std::abs(p[a] - g.upper[a]) < tol;
    if (!on_upper[i] && !owner.emplace(key_of(p, false), i).second)
      throw std::runtime_error("cell mesh: two dofs at one point");
  }
  std::vector<size_t> partner(n);
  std::iota(partner.begin(), partner.end(), 0);
  for (size_t i = 0; i < n; ++i)
    if (on_upper[i]) {
      auto it = owner.find(key_of(mf.point_of_basic_dof(i), true));
      if (it == owner.end())
        throw std::runtime_error(fmt::format("cell mesh is not periodic: the dof at ({:.6g}, {:.6g}, {:.6g}) has no copy",
                                             mf.point_of_basic_dof(i)[0], mf.point_of_basic_dof(i)[1],
                                             mf.point_of_basic_dof(i)[2]));
      partner[i] = it->second;
    }
  return partner;
}

struct UnionFind {
  std::vector<size_t> parent;
  explicit UnionFind(size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  size_t find(size_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  }
  void unite(size_t a, size_t b) { parent[find(a)] = find(b); }
};

using Csc = Eigen::SparseMatrix<double, Eigen::ColMajor, int64_t>;

Csc to_csc(const GmmMatrix& A) {
  std::vector<Eigen::Triplet<double, int64_t>> t;
  for (size_t j = 0; j < gmm::mat_ncols(A); ++j) {
    const auto& col = gmm::mat_const_col(A, j);
    for (auto it = gmm::vect_const_begin(col), e = gmm::vect_const_end(col); it != e; ++it)
      t.emplace_back(static_cast<int64_t>(it.index()), static_cast<int64_t>(j), *it);
  }
  Csc c(static_cast<int64_t>(gmm::mat_nrows(A)), static_cast<int64_t>(gmm::mat_ncols(A)));
  c.setFromTriplets(t.begin(), t.end());
  return c;
}

// The conductor A = A_s + w A_g (w = 0: solid only) under one constraint set: T = t0 +
// theta[index], index[i] < 0 holding dof i at t0_i. The pattern is analysed once; each w only
// refactorises.
class ConstrainedProblem {
 public:
  ConstrainedProblem(const Csc& A_s, const Csc& A_g, bool with_gas, std::vector<int64_t> index, int64_t unknowns)
      : A_s_(A_s), A_g_(A_g), index_(std::move(index)), m_(unknowns) {
    // Reduced lower triangles of both parts on one pattern (explicit zeros kept).
    std::vector<Eigen::Triplet<double, int64_t>> ts, tg;
    auto gather = [&](const Csc& A, std::vector<Eigen::Triplet<double, int64_t>>& mine,
                      std::vector<Eigen::Triplet<double, int64_t>>& other) {
      for (int64_t j = 0; j < A.outerSize(); ++j) {
        const int64_t cj = index_[j];
        if (cj < 0) continue;
        for (Csc::InnerIterator it(A, j); it; ++it) {
          const int64_t ri = index_[it.row()];
          if (ri >= cj) {
            mine.emplace_back(ri, cj, it.value());
            other.emplace_back(ri, cj, 0.0);
          }
        }
      }
    };
    gather(A_s_, ts, tg);
    if (with_gas) gather(A_g_, tg, ts);
    R_s_.resize(m_, m_);
    R_g_.resize(m_, m_);
    R_s_.setFromTriplets(ts.begin(), ts.end());
    R_g_.setFromTriplets(tg.begin(), tg.end());
    solver_ = make_cholmod_solver();
    solver_->analyse(R_s_);
  }

  // T for every column of t0 at gas weight w.
  std::vector<Eigen::VectorXd> solve(double w, const std::vector<Eigen::VectorXd>& t0) {
    SymmetricLower sys = R_s_ + w * R_g_;
    solver_->factorize(sys);
    Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(m_, static_cast<Eigen::Index>(t0.size()));
    for (size_t c = 0; c < t0.size(); ++c) {
      const Eigen::VectorXd At = apply(w, t0[c]);
      for (int64_t i = 0; i < At.size(); ++i)
        if (index_[i] >= 0) rhs(index_[i], static_cast<Eigen::Index>(c)) -= At[i];
    }
    const Eigen::MatrixXd theta = solver_->solve(rhs);
    std::vector<Eigen::VectorXd> T = t0;
    for (size_t c = 0; c < t0.size(); ++c)
      for (int64_t i = 0; i < T[c].size(); ++i) {
        if (index_[i] >= 0) T[c][i] += theta(index_[i], static_cast<Eigen::Index>(c));
        if (!std::isfinite(T[c][i])) throw std::runtime_error("cell solve: non-finite temperature");
      }
    return T;
  }

  Eigen::VectorXd apply(double w, const Eigen::VectorXd& x) const {
    Eigen::VectorXd y = A_s_ * x;
    if (w > 0) y += w * (A_g_ * x);
    return y;
  }

 private:
  const Csc& A_s_;
  const Csc& A_g_;
  std::vector<int64_t> index_;
  int64_t m_;
  SymmetricLower R_s_, R_g_;
  std::unique_ptr<LinearSolver> solver_;
};

// Unknown numbering: dofs in `active` that are not `fixed`, through `canonical` (periodic
// copies share their partner's unknown); the first dof of each connected part of the conductor
// with no fixed dof is held too (its level is free: a grain without a neck in a vacuum).
int64_t number_unknowns(const Csc& A_s, const Csc& A_g, bool with_gas, const std::vector<size_t>& canonical,
                        const std::vector<bool>& active, const std::vector<bool>& fixed, std::vector<int64_t>& index) {
  const size_t n = canonical.size();
  UnionFind parts(n);
  auto visit = [&](const Csc& A) {
    for (int64_t j = 0; j < A.outerSize(); ++j)
      for (Csc::InnerIterator it(A, j); it; ++it) parts.unite(canonical[it.row()], canonical[j]);
  };
  visit(A_s);
  if (with_gas) visit(A_g);
  std::vector<bool> anchored(n, false);
  for (size_t i = 0; i < n; ++i)
    if (fixed[i]) anchored[parts.find(canonical[i])] = true;
  std::vector<int64_t> own(n, -1);
  int64_t m = 0;
  for (size_t i = 0; i < n; ++i) {
    if (canonical[i] != i || !active[i] || fixed[i]) continue;
    const size_t root = parts.find(i);
    if (!anchored[root]) {
      anchored[root] = true;  // held at t0
      continue;
    }
    own[i] = m++;
  }
  index.assign(n, -1);
  for (size_t i = 0; i < n; ++i) index[i] = fixed[i] ? -1 : own[canonical[i]];
  return m;
}

}  // namespace

double CellConductivity::mean_diagonal() const {
  double s = 0;
  for (int a : axes) s += K[a][a];
  return s / axes.size();
}

CellSolve solve_cell_mesh(const CellMesh& file, const CellGeometry& g, const std::vector<double>& alphas,
                          const std::vector<int>& axes) {
  for (double a : alphas)
    if (!(a == kVacuum || (a >= 1 && std::isfinite(a))))
      throw std::invalid_argument(fmt::format("alpha {:g}: must be >= 1 or vacuum", a));
  const auto t0 = std::chrono::steady_clock::now();
  getfem::mesh mesh;
  import_gmsh(file.path, mesh, 10, "cell mesh (10-node tetrahedra)");
  CellSolve out;
  out.tetrahedra = mesh.convex_index().card();
  out.import_s = seconds_since(t0);
  const auto t_check = std::chrono::steady_clock::now();
  out.min_jacobian_ratio = min_jacobian_ratio(mesh);
  out.check_s = seconds_since(t_check);
  if (!(out.min_jacobian_ratio > 0))
    throw std::runtime_error(fmt::format("cell mesh: a tetrahedron is inverted or folds (min det J ratio {:.3g}: "
                                         "-1 is an inverted element from the mesher, as HXT gives on rare runs); "
                                         "not solved",
                                         out.min_jacobian_ratio));
  getfem::mesh_fem mf(mesh);
  mf.set_classical_finite_element(2);
  getfem::mesh_im mim(mesh);
  mim.set_integration_method(getfem::int_method_descriptor(kIntegration));
  const size_t n = mf.nb_dof();
  out.dofs = n;
  const getfem::mesh_region& solid = mesh.region(CellMesh::kSolid);
  const getfem::mesh_region& gas = mesh.region(CellMesh::kGas);
  const auto t_assemble = std::chrono::steady_clock::now();
  const Csc A_s = to_csc(assemble_laplacian(mf, mim, solid));
  const Csc A_g = to_csc(assemble_laplacian(mf, mim, gas));
  const double v_solid = region_volume(mim, solid), v_gas = region_volume(mim, gas);
  const double volume = file.box_lengths[0] * file.box_lengths[1] * file.box_lengths[2];
  if (std::abs(v_solid + v_gas - volume) > 1e-6 * volume)
    throw std::runtime_error(fmt::format("cell mesh: solid + gas volume {:.9g} differs from the box {:.9g}",
                                         v_solid + v_gas, volume));
  out.solid_fraction = v_solid / volume;
  out.assemble_s = seconds_since(t_assemble);

  std::vector<std::array<double, 3>> coords(n);
  for (size_t i = 0; i < n; ++i) {
    const bgeot::base_node p = mf.point_of_basic_dof(i);
    coords[i] = {p[0], p[1], p[2]};
  }
  std::vector<size_t> canonical(n);
  std::iota(canonical.begin(), canonical.end(), 0);
  if (!file.mirror) canonical = periodic_partners(mf, g);
  for (size_t i = 0; i < n; ++i) out.constrained += canonical[i] != i;
  std::vector<bool> in_solid(n, false);
  for (getfem::mr_visitor v(solid); !v.finished(); ++v)
    for (size_t d : mf.ind_basic_dof_of_element(v.cv())) in_solid[d] = true;
  out.mirror = file.mirror;
  out.axes = file.mirror ? axes : std::vector<int>{0, 1, 2};
  const auto t1 = std::chrono::steady_clock::now();
  for (double alpha : alphas) {
    CellConductivity c;
    c.alpha = alpha;
    c.axes = out.axes;
    out.results.push_back(c);
  }
  // One constraint set per kind of conductor (with gas / solid only) and, for a mirror cell,
  // per axis; its pattern is analysed once for all alphas of that kind.
  for (const bool vacuum : {false, true}) {
    std::vector<size_t> which;
    for (size_t k = 0; k < alphas.size(); ++k)
      if ((alphas[k] == kVacuum) == vacuum) which.push_back(k);
    if (which.empty()) continue;
    const std::vector<bool> active = vacuum ? in_solid : std::vector<bool>(n, true);
    std::vector<int64_t> index;
    if (!file.mirror) {
      // T = x_a + theta, theta periodic; K_ba = g_b^T A T_a / V.
      const int64_t m = number_unknowns(A_s, A_g, !vacuum, canonical, active, std::vector<bool>(n, false), index);
      ConstrainedProblem problem(A_s, A_g, !vacuum, index, m);
      std::vector<Eigen::VectorXd> g(3, Eigen::VectorXd(n));
      for (int a = 0; a < 3; ++a)
        for (size_t i = 0; i < n; ++i) g[a][i] = coords[i][a];
      for (size_t k : which) {
        const double w = vacuum ? 0.0 : 1.0 / alphas[k];
        const auto T = problem.solve(w, g);
        for (int a = 0; a < 3; ++a) {
          const Eigen::VectorXd AT = problem.apply(w, T[a]);
          for (int b = 0; b < 3; ++b) out.results[k].K[b][a] = g[b].dot(AT) / volume;
        }
      }
    } else {
      // T = 0 on the low face, 1 on the high face: K_aa = T^T A T l_a^2 / V_box.
      for (int a : out.axes) {
        const dal::bit_vector low = mf.basic_dof_on_region(mesh.region(CellMesh::face_group(a, false)));
        const dal::bit_vector high = mf.basic_dof_on_region(mesh.region(CellMesh::face_group(a, true)));
        if (low.card() == 0 || high.card() == 0)
          throw std::runtime_error(fmt::format("mirror cell: a {} face has no dofs", "xyz"[a]));
        std::vector<bool> fixed(n, false);
        Eigen::VectorXd t0 = Eigen::VectorXd::Zero(n);
        for (dal::bv_visitor i(low); !i.finished(); ++i) fixed[i] = true;
        for (dal::bv_visitor i(high); !i.finished(); ++i) {
          fixed[i] = true;
          t0[i] = 1.0;
        }
        const int64_t m = number_unknowns(A_s, A_g, !vacuum, canonical, active, fixed, index);
        ConstrainedProblem problem(A_s, A_g, !vacuum, index, m);
        const double l = file.box_lengths[a];
        for (size_t k : which) {
          const double w = vacuum ? 0.0 : 1.0 / alphas[k];
          const auto T = problem.solve(w, {t0});
          out.results[k].K[a][a] = T[0].dot(problem.apply(w, T[0])) * l * l / volume;
        }
      }
    }
  }
  out.solve_s = seconds_since(t1);
  out.mesh_s = std::chrono::duration<double>(t1 - t0).count();
  return out;
}

ConvergedCell solve_cell_converged(const CellGeometry& g, const std::vector<double>& alphas, double tolerance,
                                   int max_levels, CellMeshOptions opt, const std::vector<int>& axes,
                                   const CellProgress& progress) {
  validate(g, "cell");
  const auto t0 = std::chrono::steady_clock::now();
  const double base_scale = opt.scale;
  ConvergedCell c;
  for (int level = 0; level < max_levels; ++level) {
    opt.scale = base_scale * std::pow(0.75, level);
    const TemporaryMeshFile tmp("gk_cell");
    const std::string& path = tmp.path;
    CellMesh mesh = mesh_cell(g, opt, path);
    CellSolve s = solve_cell_mesh(mesh, g, alphas, axes);
    s.scale = opt.scale;
    s.mesh_s += mesh.seconds;
    c.levels.push_back(std::move(s));
    if (progress) progress(c.levels.back(), level, seconds_since(t0));
    if (level > 0) {
      const auto& now = c.levels[level].results;
      const auto& before = c.levels[level - 1].results;
      c.last_change = 0;
      for (size_t k = 0; k < now.size(); ++k)
        for (int a : now[k].axes)
          c.last_change = std::max(c.last_change, std::abs(now[k].K[a][a] - before[k].K[a][a]) / now[k].K[a][a]);
      if (c.last_change < tolerance) {
        c.converged = true;
        break;
      }
    }
  }
  c.seconds = seconds_since(t0);
  return c;
}

}  // namespace gk::fem
