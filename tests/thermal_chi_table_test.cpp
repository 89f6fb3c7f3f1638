// chi(alpha) fit and table file (sec. 2.2, eq. 2-5's form) and the unit/chi-table CLIs.
#include <gtest/gtest.h>

#include "cli_run.hpp"

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "gk/chi_table.hpp"
#include "gk/h5.hpp"

using namespace gk::fem;
namespace fs = std::filesystem;

namespace {

ConvergedUnit synthetic(double alpha, bool contact, double chi, double sensitivity) {
  ConvergedUnit u;
  u.geometry.alpha = alpha;
  (contact ? u.geometry.contact_radius : u.geometry.gap) = 0.01;
  u.chi = chi;
  u.chi_sensitivity = sensitivity;
  return u;
}

using gk::test::bin;
using gk::test::run;
using gk::test::RunResult;

}  // namespace

TEST(ChiFit, RecoversAPowerLaw) {
  std::vector<ConvergedUnit> units;
  for (double al : {4.0, 10.0, 100.0, 1000.0}) {
    units.push_back(synthetic(al, true, 1.3 * std::pow(al, -0.2), 1));
    units.push_back(synthetic(al, false, 1.3 * std::pow(al, -0.2), 1));
  }
  const PowerFit f = fit_chi(units, "paper");
  EXPECT_NEAR(f.a, 1.3, 1e-12);
  EXPECT_NEAR(f.b, -0.2, 1e-12);
  EXPECT_NEAR(f.b_err, 0, 1e-12);
  for (double r : f.residual) EXPECT_NEAR(r, 0, 1e-12);
}

TEST(ChiFit, RulesDropNegativeIllConditionedAndHighAlpha) {
  std::vector<ConvergedUnit> units;
  for (double al : {4.0, 10.0, 100.0, 1000.0}) {
    units.push_back(synthetic(al, true, 1.0 * std::pow(al, -0.2), 1));
    units.push_back(synthetic(al, false, 1.0 * std::pow(al, -0.2), 1));
  }
  units.push_back(synthetic(100, false, -0.3, 50));   // negative: dropped by both rules
  units.push_back(synthetic(100, false, 5.0, 50));    // ill-conditioned: dropped by "conditioned"
  units.push_back(synthetic(1e5, true, 9.0, 1));      // above alpha = 1000: never fitted
  const PowerFit paper = fit_chi(units, "paper"), cond = fit_chi(units, "conditioned");
  EXPECT_EQ(paper.alpha.size(), 4u);
  EXPECT_NEAR(cond.a, 1.0, 1e-12);
  EXPECT_NEAR(cond.b, -0.2, 1e-12);
  EXPECT_GT(paper.at(100), cond.at(100));  // the 5.0 case pulls the paper-rule mean up
  EXPECT_EQ(paper.kept_gap[2], 2);
  EXPECT_EQ(cond.kept_gap[2], 1);
}

TEST(ChiTableCli, SmallGridWritesTableAndFit) {
  const std::string out = (fs::path(::testing::TempDir()) / "gk_chi_small.h5").string();
  fs::remove(out);
  const RunResult r = run(bin("thermal/thermal") + " chi-table --out " + out +
                          " --alphas 10,100,1000 --contact-radii 0.01 --gaps 0.002");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("6/6"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("ETA"), std::string::npos);
  gk::h5::Handle f = gk::h5::open_read(out);
  EXPECT_EQ(*gk::h5::get_string(f.id(), "format"), "granular-keff/chi-table");
  EXPECT_EQ(gk::h5::read_doubles(f.id(), "contact/H_FEM").size(), 3u);
  const auto chi = gk::h5::read_doubles(f.id(), "contact/chi");
  ASSERT_EQ(chi.size(), 3u);  // rows in grid order: alpha = 10, 100, 1000
  EXPECT_GT(chi[2], 0);
  EXPECT_GT(chi[0], chi[1]);  // the cylinders narrow as the gas conducts less (Fig. 3c)
  EXPECT_GT(chi[1], chi[2]);
  gk::h5::Handle fit = gk::h5::open_group(f.id(), "fit/paper");
  EXPECT_LT(*gk::h5::get_double(fit.id(), "b"), 0);  // chi falls with alpha
  EXPECT_EQ(gk::h5::read_doubles(fit.id(), "residual").size(), 3u);
}

TEST(ChiTableCli, UnitBadInputIsANamedErrorWithExitTwo) {
  const std::string t = bin("thermal/thermal");
  RunResult r = run(t + " unit --alpha 10");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("--contact-radius/--gap: give exactly one positive value"), std::string::npos) << r.output;
  r = run(t + " unit --alpha 0.5 --gap 0.01");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("must be >= 1"), std::string::npos) << r.output;
  r = run(t + " unit --alpha 10 --contact-radius 0.5");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("(fix: the paper's range"), std::string::npos) << r.output;
  r = run(t + " chi-table --out /tmp/x.h5 --gaps 3");
  EXPECT_EQ(r.code, 2) << r.output;
}

TEST(ChiTableCli, UnitPrintsHFemHBobChiAndWritesJson) {
  const std::string json = (fs::path(::testing::TempDir()) / "gk_unit.json").string();
  fs::remove(json);
  const RunResult r = run(bin("thermal/thermal") + " unit --alpha 100 --gap 0.002 --json " + json);
  ASSERT_EQ(r.code, 0) << r.output;
  for (const char* s : {"H_FEM / (dT k_s r_c)", "H_BOB / (dT k_s r_c)", "chi (eq. 2-4)", "change over the last refinement"})
    EXPECT_NE(r.output.find(s), std::string::npos) << s;
  EXPECT_TRUE(fs::exists(json));
}
