// Continuum FEM of periodic cells (thermal-fem cell): exact limits, symmetry, refinement, the
// Hashin-Shtrikman bounds, an independent FEM's numbers, and the refusals.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "gk/composite_bounds.hpp"
#include "gk/error.hpp"
#include "gk/fem_cell.hpp"
#include "gk/fem_unit.hpp"

using namespace gk::fem;

namespace {

// Cubic lattice of unit spheres: neck a/r > 0 (centre distance 2 sqrt(1 - a^2)) or gap h/r < 0
// (distance 2 + h); `cells` lattice cells per axis.
CellGeometry lattice(const std::string& kind, double ratio, int cells = 1) {
  const double d = ratio > 0 ? 2 * std::sqrt(1 - ratio * ratio) : 2 - ratio;
  std::vector<gk::Vec3> basis = {{0, 0, 0}};
  double a = d;
  if (kind == "bcc") {
    a = 2 * d / std::sqrt(3.0);
    basis.push_back({0.5, 0.5, 0.5});
  } else if (kind == "fcc") {
    a = d * std::sqrt(2.0);
    basis = {{0, 0, 0}, {0.5, 0.5, 0}, {0.5, 0, 0.5}, {0, 0.5, 0.5}};
  }
  CellGeometry g;
  g.lower = {0.3, -0.2, 0.1};  // an origin off the sites: the mirror planes must be found
  g.upper = {0.3 + cells * a, -0.2 + cells * a, 0.1 + cells * a};
  for (int i = 0; i < cells; ++i)
    for (int j = 0; j < cells; ++j)
      for (int k = 0; k < cells; ++k)
        for (const auto& b : basis)
          g.grains.push_back({{gk::wrap_coordinate((i + b[0]) * a, g.lower[0], cells * a),
                               gk::wrap_coordinate((j + b[1]) * a, g.lower[1], cells * a),
                               gk::wrap_coordinate((k + b[2]) * a, g.lower[2], cells * a)},
                              1.0});
  return g;
}

CellMeshOptions coarse(CellMethod method) {
  CellMeshOptions o;
  o.method = method;
  o.scale = 1.5;
  o.neck_elements = 4;
  return o;
}

// Finer than coarse(): the meshes that compare two routes or two meshers to 1 %.
CellMeshOptions medium(CellMethod method) {
  CellMeshOptions o = coarse(method);
  o.scale = 1.2;
  o.neck_elements = 8;
  return o;
}

double k_of(const ConvergedCell& c, size_t alpha_index, int axis) { return c.finest().results[alpha_index].K[axis][axis]; }

}  // namespace

TEST(FemCell, HomogeneousCellConductsExactly) {
  // alpha = 1: T = G . x is the exact solution and lies in P2, on either route.
  for (CellMethod m : {CellMethod::Periodic, CellMethod::Mirror}) {
    const ConvergedCell c = solve_cell_converged(lattice("sc", 0.1), {1.0}, 0.5, 1, coarse(m));
    const auto& K = c.finest().results[0].K;
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) EXPECT_NEAR(K[a][b], a == b ? 1.0 : 0.0, 1e-9) << a << b;
    EXPECT_EQ(c.finest().mirror, m == CellMethod::Mirror);
  }
}

TEST(FemCell, CubicLatticeIsIsotropicAndMirrorEqualsPeriodic) {
  CellMeshOptions o = medium(CellMethod::Periodic);
  const CellGeometry sc = lattice("sc", 0.08);
  const ConvergedCell p = solve_cell_converged(sc, {10.0, kVacuum}, 0.5, 1, o);
  o.method = CellMethod::Mirror;
  const ConvergedCell m = solve_cell_converged(sc, {10.0, kVacuum}, 0.5, 1, o);
  const ConvergedCell bcc = solve_cell_converged(lattice("bcc", 0.08), {10.0, kVacuum}, 0.5, 1, o);
  for (size_t k = 0; k < 2; ++k) {
    const auto& Kp = p.finest().results[k];
    EXPECT_LT(Kp.anisotropy(), 0.01) << k;
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b)
        if (a != b) EXPECT_LT(std::abs(Kp.K[a][b]), 1e-3 * Kp.K[a][a]) << k << a << b;
    EXPECT_LT(m.finest().results[k].anisotropy(), 0.01) << k;
    EXPECT_LT(bcc.finest().results[k].anisotropy(), 0.01) << k;
    EXPECT_NEAR(m.finest().results[k].mean_diagonal() / Kp.mean_diagonal(), 1, 0.01) << k;
  }
  // the mirror cell is an eighth of the period
  EXPECT_TRUE(m.finest().mirror);
  EXPECT_FALSE(p.finest().mirror);
  EXPECT_LT(m.finest().tetrahedra, p.finest().tetrahedra / 3);
}

TEST(FemCell, HxtMesherAgreesWithDelaunay) {
  // gmsh's HXT mesher (the fallback of the FEM table where Delaunay's high-order optimiser
  // fails): a different mesh of the same cell, the same K to the discretisation error.
  CellMeshOptions o = medium(CellMethod::Mirror);
  const CellGeometry bcc = lattice("bcc", 0.05);
  const ConvergedCell d = solve_cell_converged(bcc, {10.0, kVacuum}, 0.5, 1, o);
  o.algorithm3d = 10;
  const ConvergedCell h = solve_cell_converged(bcc, {10.0, kVacuum}, 0.5, 1, o);
  EXPECT_NE(d.finest().tetrahedra, h.finest().tetrahedra);  // another mesher, another mesh
  for (size_t k = 0; k < 2; ++k) {
    std::printf("HXT / Delaunay, K_zz at %s: %.5f (%zu and %zu tetrahedra)\n", k ? "vacuum" : "alpha 10",
                k_of(h, k, 2) / k_of(d, k, 2), h.finest().tetrahedra, d.finest().tetrahedra);
    EXPECT_NEAR(k_of(h, k, 2) / k_of(d, k, 2), 1, 0.01) << k;
  }
}

TEST(FemCell, StraightSidedElementsOnThePeriodicRoute) {
  // Straight-sided P2 (random cells): no optimiser, no folded element; the facets lose a little
  // solid, and K follows the curved mesh's to that loss.
  CellMeshOptions o = medium(CellMethod::Periodic);
  const CellGeometry sc = lattice("sc", 0.08);
  const ConvergedCell curved = solve_cell_converged(sc, {10.0, kVacuum}, 0.5, 1, o);
  o.straight_edges = true;
  const ConvergedCell straight = solve_cell_converged(sc, {10.0, kVacuum}, 0.5, 1, o);
  const double phi = geometric_solid_fraction(sc);
  std::printf("solid fraction: geometry %.5f, curved %.5f, straight %.5f\n", phi, curved.finest().solid_fraction,
              straight.finest().solid_fraction);
  EXPECT_NEAR(curved.finest().solid_fraction / phi, 1, 2e-4);
  EXPECT_LT(straight.finest().solid_fraction, phi);  // inscribed facets
  EXPECT_GT(straight.finest().solid_fraction, 0.98 * phi);
  for (size_t k = 0; k < 2; ++k) {
    std::printf("straight / curved, mean K at %s: %.5f\n", k ? "vacuum" : "alpha 10",
                straight.finest().results[k].mean_diagonal() / curved.finest().results[k].mean_diagonal());
    EXPECT_NEAR(straight.finest().results[k].mean_diagonal() / curved.finest().results[k].mean_diagonal(), 1, 0.03) << k;
  }
}

TEST(FemCell, RefinementMovesKDown) {
  // A conforming FEM overestimates the energy: K falls with every finer mesh.
  CellMeshOptions o = coarse(CellMethod::Mirror);
  const ConvergedCell c = solve_cell_converged(lattice("sc", 0.05), {100.0, kVacuum}, 1e-9, 3, o, {2});
  ASSERT_EQ(c.levels.size(), 3u);
  for (size_t k = 0; k < 2; ++k)
    for (size_t l = 1; l < 3; ++l)
      EXPECT_LT(c.levels[l].results[k].K[2][2], c.levels[l - 1].results[k].K[2][2]) << "alpha " << k << " level " << l;
  EXPECT_FALSE(c.converged);
}

TEST(FemCell, InsideTheHashinShtrikmanBounds) {
  for (const char* kind : {"sc", "fcc"})
    for (double ratio : {0.05, -0.01}) {
      const ConvergedCell c = solve_cell_converged(lattice(kind, ratio), {4.0, 100.0}, 0.5, 1, coarse(CellMethod::Auto), {2});
      const double phi = c.finest().solid_fraction;
      for (const auto& r : c.finest().results) {
        const double kg = 1 / r.alpha;
        EXPECT_GT(r.K[2][2], gk::hashin_shtrikman_lower(1, kg, phi)) << kind << " " << ratio << " " << r.alpha;
        EXPECT_LT(r.K[2][2], gk::hashin_shtrikman_upper(1, kg, phi)) << kind << " " << ratio << " " << r.alpha;
      }
    }
}

TEST(FemCell, SimpleCubicAgreesWithAnIndependentFem) {
  // gmsh + dolfinx, P2 on curved tetrahedra refined to < 0.2 % (the project's issue 19):
  // SC, neck a/r = 0.05: K/k_g 3.508 (alpha 10), 54.75 (alpha 1000), K/k_s 0.04786 (vacuum).
  const CellGeometry g = lattice("sc", 0.05);
  const ConvergedCell c = solve_cell_converged(g, {10.0, 1000.0, kVacuum}, 0.5, 1, CellMeshOptions{}, {2});
  EXPECT_NEAR(k_of(c, 0, 2) * 10 / 3.508, 1, 0.005);
  EXPECT_NEAR(k_of(c, 1, 2) * 1000 / 54.75, 1, 0.01);
  EXPECT_NEAR(k_of(c, 2, 2) / 0.04786, 1, 0.01);
  // solid fraction of the overlapping spheres: (4/3 pi - 6 lenses) / d^3, lens height
  // 1 - sqrt(1 - a^2) per cap, cap volume pi t^2 (3 - t) / 3
  const double a = 0.05, t = 1 - std::sqrt(1 - a * a), d = 2 * std::sqrt(1 - a * a);
  const double solid = 4.0 / 3 * M_PI - 6 * M_PI * t * t * (3 - t) / 3;
  EXPECT_NEAR(c.finest().solid_fraction, solid / (d * d * d), 2e-4);
  EXPECT_NEAR(geometric_solid_fraction(g), solid / (d * d * d), 1e-12);
  // In a vacuum the SC octant's solid is the axisymmetric unit's (the sphere fits in both the
  // square prism and the cylinder of radius r, the gas carries nothing): the 3-D cell equals
  // `thermal unit` (2-D, alpha = 1e6: gas ~1e-5 of the neck's heat), H = 2 r K. Measured +1.0 %:
  // the cell's neck-ring error, as against dolfinx above.
  gk::fem::UnitGeometry unit;
  unit.alpha = 1e6;
  unit.contact_radius = a;
  const double h_unit = gk::fem::solve_unit_converged(unit).h_fem;
  EXPECT_NEAR(2 * k_of(c, 2, 2) / h_unit, 1, 0.015) << "unit " << h_unit;
}

TEST(FemCell, PrimitiveCellOfALatticeBlock) {
  const CellGeometry block = lattice("fcc", 0.05, 3);
  const CellGeometry cell = primitive_cell(block);
  EXPECT_EQ(block.grains.size(), 108u);
  EXPECT_EQ(cell.grains.size(), 4u);
  EXPECT_NEAR(cell.volume() * 27, block.volume(), 1e-9);
}

TEST(FemCell, RefusesTangentSpheresAndOversizedCells) {
  auto message = [](const CellGeometry& g) {
    try {
      validate(g, "cell.h5");
    } catch (const gk::InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message(lattice("sc", 1e-3)).find("tangent spheres without a neck"), std::string::npos);
  EXPECT_NE(message(lattice("sc", -1e-4)).find("tangent spheres: gap"), std::string::npos);
  EXPECT_NE(message(lattice("sc", 0.6)).find("the spheres merge"), std::string::npos);
  EXPECT_NE(message(lattice("fcc", 0.05, 4)).find("the cell FEM takes 1 to"), std::string::npos);
  EXPECT_EQ(message(lattice("sc", 0.05)), "");
  EXPECT_EQ(message(lattice("sc", -1e-3)), "");
}
