// The packer's order measurement is the structure stage's (gk_structure) and the stopping rule
// of the vibration stage, against hand values.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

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

// Mean interior S6 at 1, 2, 4, 8, 16 s of vibration, recorded by the committed runs:
// docs/results/paper-2026-12-15 (cylinders D30, D40, D50) and paper-periodic-2026-12-21 (P40).
struct RecordedSeries {
  const char* name;
  std::vector<double> s6;
  int stops_at;  // index of the first entry where the rule stops, -1: never within 16 s
};

const std::vector<RecordedSeries> kRecorded = {
    {"D30_H75 seed 1", {0.77, 0.85, 1.14, 1.42, 1.93}, -1},
    {"D40_H60 seed 1", {1.35, 1.73, 2.26, 4.85, 7.49}, -1},
    {"D40_H60 seed 2", {1.21, 1.47, 2.08, 4.04, 6.42}, -1},
    {"D40_H60 seed 3", {1.26, 1.45, 2.50, 4.22, 6.90}, -1},
    {"D50_H25 seed 1", {2.27, 3.54, 6.04, 8.77, 9.00}, 4},  // +2.6 % at S6 9.0: ordered and flat
    {"D50_H25 seed 2", {1.77, 2.76, 4.37, 7.46, 8.63}, -1},
    {"D50_H25 seed 3", {1.69, 3.17, 4.78, 8.05, 8.64}, -1},
    {"P40_H60 seed 1", {1.00, 1.56, 1.92, 3.50, 5.68}, -1},
    {"P40_H60 seed 2", {0.96, 1.00, 1.33, 2.43, 6.95}, -1},  // induction: +4.5 % from 1 to 2 s
    {"P40_H60 seed 3", {0.93, 1.14, 2.19, 5.56, 11.38}, -1},
    {"P40_H60 seed 4", {1.09, 1.66, 2.39, 4.99, 8.01}, -1},
    {"P40_H60 seed 5", {0.95, 0.98, 1.27, 2.42, 5.54}, -1},  // induction: +3.2 % from 1 to 2 s
};

int first_stop(const std::vector<double>& s6, double tolerance) {
  for (size_t n = 2; n <= s6.size(); ++n)
    if (gk::s6_quasi_equilibrium({s6.begin(), s6.begin() + static_cast<long>(n)}, tolerance) != gk::SteadyBy::NotYet)
      return static_cast<int>(n) - 1;
  return -1;
}

// The rule on every recorded run: the induction periods of P40 seeds 2 and 5 (which stopped the
// old one-doubling rule at 2 s, before ordering began) do not stop it; D50 seed 1 stops at 16 s,
// ordered (S6 9.0) and flat (+2.6 %); every other run is still changing at 16 s.
TEST(RunOrder, QuasiEquilibriumRuleOnTheRecordedRuns) {
  for (const RecordedSeries& r : kRecorded) EXPECT_EQ(first_stop(r.s6, 0.05), r.stops_at) << r.name;
  // the old rule was fooled: one doubling below 5 % at S6 ~ 1
  EXPECT_TRUE(gk::s6_steady(0.96, 1.00, 0.05));
  EXPECT_TRUE(gk::s6_steady(0.95, 0.98, 0.05));
  EXPECT_EQ(gk::s6_quasi_equilibrium({0.96, 1.00}, 0.05), gk::SteadyBy::NotYet);
  EXPECT_EQ(gk::s6_quasi_equilibrium({3.54, 6.04, 8.77, 9.00}, 0.05), gk::SteadyBy::Ordered);
}

// The runs of docs/results/vibration-rule-2026-12-24 under this rule with a 64 s cap: mean
// interior S6 at 1, 2, ... s as the packer logged it (three decimals), and where each stopped.
// D50 seed 2 needed 64 s because 16 -> 32 s changed S6 by 5.06 %; D30 seed 3 (a run stopped by
// hand at 32 s) still gains 28 % per doubling at S6 2.5.
const std::vector<RecordedSeries> kRecordedToTheRule = {
    {"D40_H60 seed 1", {1.347, 1.731, 2.261, 4.847, 7.494, 7.597}, 5},
    {"D40_H60 seed 2", {1.210, 1.468, 2.077, 4.039, 6.415, 8.398, 8.469}, 6},
    {"D40_H60 seed 3", {1.259, 1.446, 2.500, 4.219, 6.902, 8.421, 8.574}, 6},
    {"D50_H25 seed 1", {2.272, 3.541, 6.038, 8.768, 9.005}, 4},
    {"D50_H25 seed 2", {1.767, 2.755, 4.367, 7.462, 8.633, 9.070, 9.473}, 6},
    {"D50_H25 seed 3", {1.693, 3.167, 4.782, 8.048, 8.636, 8.611}, 5},
    {"D30_H75 seed 3", {0.801, 0.990, 1.143, 1.721, 1.967, 2.527}, -1},
};

TEST(RunOrder, QuasiEquilibriumRuleWhereTheRunsStopped) {
  for (const RecordedSeries& r : kRecordedToTheRule) EXPECT_EQ(first_stop(r.s6, 0.05), r.stops_at) << r.name;
  EXPECT_FALSE(gk::s6_steady(8.633, 9.070, 0.05));  // +5.06 %
  EXPECT_TRUE(gk::s6_steady(9.070, 9.473, 0.05));   // +4.44 %
}

// A bed that settles below the ordered level stops after two flat doublings, not one; an
// ordered bed still rising does not stop; a series shorter than one doubling never does; a
// series that never flattens runs to the cap (the caller's max_duration).
TEST(RunOrder, QuasiEquilibriumRulePlateauBelowOrderAndCap) {
  const std::vector<double> plateau = {2.0, 2.9, 3.00, 3.05, 3.07};
  EXPECT_EQ(first_stop(plateau, 0.05), 3);  // 2.9 -> 3.0 (+3.4 %) and 3.0 -> 3.05 (+1.7 %)
  EXPECT_EQ(gk::s6_quasi_equilibrium({2.9, 3.00, 3.05}, 0.05), gk::SteadyBy::TwoDoublings);
  EXPECT_EQ(gk::s6_quasi_equilibrium({2.0, 2.9, 3.0}, 0.05), gk::SteadyBy::NotYet);  // one flat doubling
  EXPECT_EQ(gk::s6_quasi_equilibrium({6.5, 7.5}, 0.05), gk::SteadyBy::NotYet);       // ordered, +15 %
  EXPECT_EQ(gk::s6_quasi_equilibrium({7.5}, 0.05), gk::SteadyBy::NotYet);
  EXPECT_EQ(gk::s6_quasi_equilibrium({}, 0.05), gk::SteadyBy::NotYet);
  EXPECT_EQ(first_stop({1.0, 1.3, 1.8, 2.6, 3.9, 5.9}, 0.05), -1);  // to the cap
  EXPECT_EQ(gk::s6_quasi_equilibrium({NAN, 6.5, 6.6}, 0.05), gk::SteadyBy::Ordered);  // only the last doubling counts there
  EXPECT_EQ(gk::s6_quasi_equilibrium({NAN, 3.0, 3.05}, 0.05), gk::SteadyBy::NotYet);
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
