// The packer's order measurement is the structure stage's (gk_structure) and the stopping rule
// of the vibration stage, against hand values.
#include <gtest/gtest.h>

#include <cmath>

#include "gk/lattice.hpp"
#include "gk/run_order.hpp"
#include "gk/structure.hpp"

namespace {

TEST(RunOrder, RelativeChangeAndSteadyRuleHandValues) {
  EXPECT_EQ(gk::relative_change(4.0, 4.5), 0.125);
  EXPECT_EQ(gk::relative_change(4.0, 3.0), 0.25);
  EXPECT_TRUE(std::isnan(gk::relative_change(0.0, 1.0)));  // nothing to be relative to
  EXPECT_TRUE(std::isnan(gk::relative_change(NAN, 1.0)));
  EXPECT_TRUE(gk::s6_steady(5.81, 5.90, 0.05));    // +1.5 %
  EXPECT_FALSE(gk::s6_steady(4.49, 5.81, 0.05));   // +29 % (the 8 s -> 16 s)
  EXPECT_FALSE(gk::s6_steady(4.0, 4.25, 0.0625));  // exactly at the tolerance: not below
  EXPECT_TRUE(gk::s6_steady(4.0, 3.9, 0.05));      // a fall counts by its size too
  EXPECT_FALSE(gk::s6_steady(NAN, 4.0, 0.05));     // NaN never stops the run
  EXPECT_FALSE(gk::s6_steady(0.0, 0.0, 0.05));
}

TEST(RunOrder, StandardErrorHandValue) {
  // {1, 2, 3, 4}: mean 2.5, sample variance 5/3, se = sqrt(5/3 / 4) = 0.6455
  EXPECT_NEAR(gk::standard_error({1, 2, 3, 4, 100}, {1, 1, 1, 1, 0}), std::sqrt(5.0 / 12.0), 1e-15);
  EXPECT_TRUE(std::isnan(gk::standard_error({1}, {})));
}

TEST(RunOrder, SnapshotOrderOfAnFccLatticeIsPerfectAndEqualsTheStructureStage) {
  gk::LatticeSpec spec;
  spec.kind = gk::LatticeKind::FCC;
  spec.radius = 1e-3;
  spec.nx = spec.ny = spec.nz = 4;
  const gk::Snapshot s = gk::make_lattice(spec);
  const gk::SnapshotOrder o = gk::snapshot_order(s);
  const gk::StructureResult r = gk::analyse_structure(s);
  ASSERT_GT(o.interior, 0u);
  EXPECT_EQ(o.interior, r.globals.counts.interior);
  // The same numbers as the structure stage, exactly (one implementation).
  EXPECT_EQ(o.mean_s6, r.globals.mean_s6);
  EXPECT_EQ(o.ordered_fraction, r.globals.ordered_fraction);
  size_t ge8 = 0;
  for (size_t i = 0; i < s.size(); ++i) ge8 += r.grains.interior[i] && r.grains.s6[i] >= 8;
  EXPECT_EQ(o.fraction_s6_ge_8, double(ge8) / double(o.interior));
  // A perfect crystal: bulk grains have S6 = 12; interior grains next to the surface layer lose
  // a few ordered bonds to neighbours whose own shells are cut (mean 11.69 on this lattice).
  EXPECT_GT(o.mean_s6, 11.5);
  EXPECT_LE(o.mean_s6, 12.0);
  EXPECT_EQ(o.fraction_s6_ge_8, 1.0);
  EXPECT_NEAR(o.mean_phi_v, M_PI / (3 * std::sqrt(2.0)), 1e-9);  // 0.7405
  EXPECT_EQ(o.mean_phi_v, r.globals.mean_phi_v);
}

}  // namespace
