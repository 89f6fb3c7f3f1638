// FEM contact unit (sec. 2.2) against answers known without the FEM.
#include <gtest/gtest.h>

#include <cmath>

#include "gk/error.hpp"
#include "gk/fem_unit.hpp"

using namespace gk::fem;

namespace {
// A homogeneous cylinder of radius r_c and height 2 r_c + h: H / (k r_c) = pi / (2 + h / r_c).
double homogeneous_cylinder(double gap) { return M_PI / (2 + gap); }
}  // namespace

TEST(FemUnit, HomogeneousCylinderAtAlphaOne) {
  for (double gap : {1e-3, 0.5}) {
    UnitGeometry g;
    g.alpha = 1;
    g.gap = gap;
    const ConvergedUnit c = solve_unit_converged(g, 1e-3, 2);
    EXPECT_NEAR(c.h_fem / homogeneous_cylinder(gap), 1.0, 1e-3) << "gap " << gap;
  }
  UnitGeometry g;
  g.alpha = 1;
  g.contact_radius = 0.01;
  const double zc = std::sqrt(1 - 0.01 * 0.01);  // truncated quadrants: height 2 zc
  const ConvergedUnit c = solve_unit_converged(g, 1e-3, 2);
  EXPECT_NEAR(c.h_fem / (M_PI / (2 * zc)), 1.0, 1e-3);
}

TEST(FemUnit, ValidatesGeometry) {
  UnitGeometry g;
  g.alpha = 10;
  EXPECT_THROW(validate(g, "t"), gk::InputError);  // neither gap nor contact
  g.gap = 0.1;
  g.contact_radius = 0.01;
  EXPECT_THROW(validate(g, "t"), gk::InputError);  // both
  g.contact_radius = 0;
  g.alpha = 0.5;
  EXPECT_THROW(validate(g, "t"), gk::InputError);
  g.alpha = 10;
  EXPECT_NO_THROW(validate(g, "t"));
  // below 1e-6 r_c the gap nears OpenCASCADE's 1e-7 point tolerance; above 0.5 r_ij the
  // network has no gap units
  for (double gap : {1e-7, 0.7}) {
    g.gap = gap;
    EXPECT_THROW(validate(g, "t"), gk::InputError) << gap;
  }
  g.gap = 0;
  for (double rc : {1e-4, 0.3}) {
    g.contact_radius = rc;
    EXPECT_THROW(validate(g, "t"), gk::InputError) << rc;
  }
}

namespace {
// Constriction of a circular contact of radius a at the end of a flux tube of radius b
// (Yovanovich's series): R = psi(a/b) / (4 k a) per side, psi = 1 - 1.40925 e + 0.29591 e^3.
double tube_constriction_factor(double e) { return 1 - 1.40925 * e + 0.29591 * e * e * e; }
}  // namespace

TEST(FemUnit, ContactAtHighAlphaIsTwoHalfSpaces) {
  // alpha = 1e6, r_cont = 0.01: H -> 2 k_s r_cont (two half-spaces). Bounds:
  // above: the gas is nearly an insulator, and taking solid away only adds resistance
  // (Rayleigh), so the resistance is at least that of the full cylinder of radius r_c:
  // 2 [psi / (4 a) + zc / pi]; the gas adds at most its BOB share 2 pi ln(1/a) / alpha.
  // below: the hemispheres' own resistance is of order 1 / (k_s r_c), i.e. ~ 2 a = 2 % of
  // 1 / H here: H must not fall more than 3 % below 2 a.
  const double a = 0.01, alpha = 1e6, zc = std::sqrt(1 - a * a);
  UnitGeometry g;
  g.alpha = alpha;
  g.contact_radius = a;
  const ConvergedUnit c = solve_unit_converged(g, 1e-3, 3);
  ASSERT_TRUE(c.converged);
  const double upper = 1 / (2 * (tube_constriction_factor(a) / (4 * a) + zc / M_PI)) +
                       2 * M_PI * std::log(1 / a) / alpha;
  EXPECT_LT(c.h_fem, upper);
  EXPECT_GT(c.h_fem, 0.97 * 2 * a);
  EXPECT_NEAR(c.h_fem / (2 * a), 1.0, 0.03);
}

TEST(FemUnit, SeparatedAtHighAlphaApproachesOriginalBob) {
  // The paper: BOB is accurate for alpha >= 1e4. Narrow gaps at alpha = 1e6 agree to 1 %.
  for (double gap : {2e-6, 2e-3}) {
    UnitGeometry g;
    g.alpha = 1e6;
    g.gap = gap;
    const ConvergedUnit c = solve_unit_converged(g, 1e-3, 3);
    ASSERT_TRUE(c.converged);
    EXPECT_NEAR(c.h_fem / c.h_bob, 1.0, 0.01) << "gap " << gap;
  }
}

TEST(FemUnit, HalvesCarryTheSameHeatAndRefinementIsMonotone) {
  UnitGeometry g;
  g.alpha = 100;
  g.contact_radius = 0.0477;
  const ConvergedUnit c = solve_unit_converged(g, 1e-6, 2);  // force every level
  ASSERT_EQ(c.levels.size(), 3u);
  for (size_t k = 0; k < c.levels.size(); ++k) {
    const UnitSolve& s = c.levels[k];
    EXPECT_NEAR(s.h_bottom / s.h_top, 1.0, 1e-9);  // heat in = heat out
    // T(r, -z) = 1 - T(r, z): the volume-weighted mean temperature is 1/2
    EXPECT_NEAR(s.midplane_temperature, 0.5, 1e-5);
    EXPECT_EQ(s.quality.inverted + s.quality.flat, 0u);
    EXPECT_GT(s.quality.min_jacobian_ratio, 0.1);
    // nested refinement: the Dirichlet principle makes the conductance fall monotonically
    if (k > 0) {
      EXPECT_LT(s.h_top, c.levels[k - 1].h_top);
      EXPECT_GT(s.elements, 3 * c.levels[k - 1].elements);
    }
  }
}
