// Assembly and solve of the FEM contact unit: GetFEM imports the gmsh mesh (curved P2
// triangles), assembles the axisymmetric conduction form k r grad T . grad v with quadratic
// Lagrange elements; T = 1 on the top face and 0 on the bottom face are eliminated and the SPD
// remainder is factorised by CHOLMOD. The heat through a face is 2 pi times the sum of the
// reactions (K T) over its degrees of freedom.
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
#include <stdexcept>

#include <fmt/core.h>

#include "gk/bob_formulas.hpp"
#include "gk/elapsed.hpp"
#include "fem_common.hpp"
#include "gk/fem_unit.hpp"
#include "gk/linear_solver.hpp"

namespace gk::fem {

namespace {

constexpr double kSolidConductivity = 1.0;  // k_s: conductances come out / (k_s r_c Delta T)

// Largest corner angle of the straight triangle through the vertices.
double largest_corner_angle_deg(const bgeot::base_node& a, const bgeot::base_node& b,
                                const bgeot::base_node& c) {
  auto angle = [](const bgeot::base_node& p, const bgeot::base_node& q, const bgeot::base_node& r) {
    const double ux = q[0] - p[0], uy = q[1] - p[1], vx = r[0] - p[0], vy = r[1] - p[1];
    return std::atan2(std::abs(ux * vy - uy * vx), ux * vx + uy * vy) * 180.0 / M_PI;
  };
  return std::max({angle(a, b, c), angle(b, c, a), angle(c, a, b)});
}

// Integration rule of the assembly (exact for degree 6 on straight triangles).
constexpr const char* kIntegration = "IM_TRIANGLE(6)";

// det J may vanish at a vertex where two curved edges meet tangentially (the gas cusp at the
// wall): no integration point lies there, so jacobian_ratio still passes such elements.
MeshQuality check_mesh(const getfem::mesh& m) {
  MeshQuality q;
  q.min_jacobian_ratio = INFINITY;
  const auto pts = getfem::int_method_descriptor(kIntegration)->approx_method()->pintegration_points();
  std::vector<bgeot::base_node> refs(pts->begin(), pts->end());
  refs.push_back(bgeot::base_node(1.0 / 3, 1.0 / 3));
  for (dal::bv_visitor cv(m.convex_index()); !cv.finished(); ++cv) {
    const double r = jacobian_ratio(m, cv, refs);
    q.min_jacobian_ratio = std::min(q.min_jacobian_ratio, r);
    if (!(r > 0)) ++q.inverted;
    const auto& ip = m.ind_points_of_convex(cv);
    // P2 triangle (GetFEM order): vertices are local nodes 0, 2, 5.
    const double a = largest_corner_angle_deg(m.points()[ip[0]], m.points()[ip[2]], m.points()[ip[5]]);
    q.max_angle_deg = std::max(q.max_angle_deg, a);
    if (a > kFlatAngleDeg) ++q.flat;
  }
  return q;
}

}  // namespace

UnitSolve solve_unit_mesh(const UnitGeometry& g, const UnitMeshFile& file) {
  const auto t0 = std::chrono::steady_clock::now();
  getfem::mesh m;
  import_gmsh(file.path, m, 6, "unit mesh (P2 triangles)");
  UnitSolve out;
  out.elements = m.convex_index().card();
  out.quality = check_mesh(m);
  if (out.quality.inverted || out.quality.flat)
    throw std::runtime_error(fmt::format(
        "unit mesh {}: {} inverted and {} flat elements (largest angle {:.2f} deg, min det J ratio "
        "{:.3g}); not solved",
        g.describe(), out.quality.inverted, out.quality.flat, out.quality.max_angle_deg,
        out.quality.min_jacobian_ratio));

  getfem::mesh_fem mf(m);
  mf.set_classical_finite_element(2);
  getfem::mesh_im mim(m);
  mim.set_integration_method(getfem::int_method_descriptor(kIntegration));
  const size_t n = mf.nb_dof();
  out.dofs = n;

  getfem::model_real_plain_vector u(n), k_s{kSolidConductivity}, k_g{kSolidConductivity / g.alpha};
  getfem::model_real_sparse_matrix K(n, n);
  {
    getfem::ga_workspace ws;
    ws.add_fem_variable("T", mf, gmm::sub_interval(0, n), u);
    ws.add_fixed_size_constant("ks", k_s);
    ws.add_fixed_size_constant("kg", k_g);
    ws.add_expression("ks*X(1)*Grad_T.Grad_Test_T", mim, m.region(UnitMeshFile::kSolid));
    ws.add_expression("kg*X(1)*Grad_T.Grad_Test_T", mim, m.region(UnitMeshFile::kGas));
    ws.set_assembled_matrix(K);
    ws.assembly(2);
  }

  const dal::bit_vector top = mf.basic_dof_on_region(m.region(UnitMeshFile::kTop));
  const dal::bit_vector bottom = mf.basic_dof_on_region(m.region(UnitMeshFile::kBottom));
  if (top.card() == 0 || bottom.card() == 0)
    throw std::runtime_error("unit mesh: top or bottom face has no degrees of freedom");
  for (dal::bv_visitor i(top); !i.finished(); ++i) u[i] = 1.0;

  // Free unknowns: lower triangle of K restricted to them, right-hand side -K_fd T_d.
  std::vector<int64_t> free_of(n, -1);
  std::vector<size_t> dof_of_free;
  for (size_t i = 0; i < n; ++i)
    if (!top.is_in(i) && !bottom.is_in(i)) {
      free_of[i] = static_cast<int64_t>(dof_of_free.size());
      dof_of_free.push_back(i);
    }
  const size_t nf = dof_of_free.size();
  std::vector<double> rhs(nf, 0.0);
  std::vector<Eigen::Triplet<double, int64_t>> lower;
  for (size_t jf = 0; jf < nf; ++jf) {
    const auto& col = gmm::mat_const_col(K, dof_of_free[jf]);
    for (auto it = gmm::vect_const_begin(col), e = gmm::vect_const_end(col); it != e; ++it) {
      const int64_t row = free_of[it.index()];
      if (row >= static_cast<int64_t>(jf)) lower.emplace_back(row, static_cast<int64_t>(jf), *it);
    }
  }
  SymmetricLower sys(static_cast<int64_t>(nf), static_cast<int64_t>(nf));
  sys.setFromTriplets(lower.begin(), lower.end());
  // rhs_i = - sum_j K_ij T_j over Dirichlet j (only the top has T != 0); K is symmetric.
  for (dal::bv_visitor j(top); !j.finished(); ++j) {
    const auto& col = gmm::mat_const_col(K, j);
    for (auto it = gmm::vect_const_begin(col), e = gmm::vect_const_end(col); it != e; ++it)
      if (free_of[it.index()] >= 0) rhs[free_of[it.index()]] -= *it;
  }
  const auto t1 = std::chrono::steady_clock::now();
  auto solver = make_cholmod_solver();
  solver->analyse(sys);
  solver->factorize(sys);
  const std::vector<double> x = solver->solve(rhs);
  for (size_t f = 0; f < nf; ++f) u[dof_of_free[f]] = x[f];
  for (double v : u)
    if (!std::isfinite(v)) throw std::runtime_error("unit solve " + g.describe() + ": non-finite temperature");

  // Reactions: (K u)_i summed over each face's dofs, times 2 pi for the full revolution.
  std::vector<double> ku(n, 0.0);
  gmm::mult(gmm::transposed(K), u, ku);  // K symmetric; column access is the fast one
  double sum_top = 0, sum_bottom = 0;
  for (dal::bv_visitor i(top); !i.finished(); ++i) sum_top += ku[i];
  for (dal::bv_visitor i(bottom); !i.finished(); ++i) sum_bottom -= ku[i];
  out.h_top = 2 * M_PI * sum_top;
  out.h_bottom = 2 * M_PI * sum_bottom;

  // Volume-weighted mean temperature: 1/2 when T(r, -z) = 1 - T(r, z).
  {
    getfem::ga_workspace ws;
    ws.add_fem_constant("T", mf, u);
    ws.add_expression("T*X(1)", mim);
    ws.assembly(0);
    const double tr = ws.assembled_potential();
    getfem::ga_workspace wv;
    wv.add_expression("X(1)", mim);
    wv.assembly(0);
    out.midplane_temperature = tr / wv.assembled_potential();
  }
  out.solve_s = seconds_since(t1);
  out.mesh_s = std::chrono::duration<double>(t1 - t0).count();
  return out;
}

UnitSolve solve_unit(const UnitGeometry& g, const MeshOptions& opt) {
  const TemporaryMeshFile tmp("gk_unit");
  const std::string& path = tmp.path;
  const auto t0 = std::chrono::steady_clock::now();
  UnitMeshFile file = mesh_unit(g, opt, path);
  const double gmsh_s = seconds_since(t0);
  UnitSolve s = solve_unit_mesh(g, file);
  s.mesh_s += gmsh_s;
  return s;
}

double unit_bob_conductance(const UnitGeometry& g) {
  const double f = g.contacting()
                       ? bob::contact_factor(g.alpha, bob::contact_beta(g.alpha, g.contact_radius, 1.0))
                       : bob::gap_factor(g.alpha, g.gap, 1.0);
  return M_PI * f / g.alpha;  // pi k_g r_ij f / (k_s r_c)
}

ConvergedUnit solve_unit_converged(const UnitGeometry& g, double tolerance, int max_refinements,
                                   MeshOptions opt) {
  validate(g, "unit");
  const auto t0 = std::chrono::steady_clock::now();
  ConvergedUnit c;
  c.geometry = g;
  for (int level = 0; level <= max_refinements; ++level) {
    opt.refinements = level;
    c.levels.push_back(solve_unit(g, opt));
    c.h_fem = c.levels.back().h_top;
    if (level > 0) {
      c.last_change = std::abs(c.h_fem - c.levels[level - 1].h_top) / c.h_fem;
      if (c.last_change < tolerance) {
        c.converged = true;
        break;
      }
    }
  }
  c.h_bob = unit_bob_conductance(g);
  c.chi = bob::chi_from_conductances(c.h_fem, c.h_bob, 1.0, 1.0);
  c.chi_sensitivity = bob::chi_sensitivity(c.h_fem, c.h_bob);
  c.seconds = seconds_since(t0);
  return c;
}

}  // namespace gk::fem
