// chi(alpha) fit and table file (sec. 2.2, eq. 2-5's form) and the unit/chi-table CLIs.
#include <gtest/gtest.h>

#include "cli_run.hpp"

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "gk/bob_formulas.hpp"
#include "gk/chi_provider.hpp"
#include "gk/chi_table.hpp"
#include "gk/error.hpp"
#include "gk/h5.hpp"
#include "gk/lattice.hpp"
#include "gk/thermal_solve.hpp"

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
  const PowerFit f = fit_chi(units, "paper", INFINITY);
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
  const PowerFit paper = fit_chi(units, "paper", INFINITY), cond = fit_chi(units, "conditioned", kMaxChiSensitivity);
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
  r = run(t + " chi-table --out /nonexistent-dir/x.h5");  // before any unit is solved
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("does not exist (fix: create it first)"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("[chi-table]"), std::string::npos);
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

namespace {
// A full synthetic table: units whose FEM conductance is BOB in series with two cylinders of
// chi = chi_of(alpha) (so the table must give that chi back), one gap unit with H_FEM > H_BOB.
std::string synthetic_table(const std::string& name, double (*chi_of)(double), bool fem_above_bob = false) {
  std::vector<ConvergedUnit> units;
  for (double al : {10.0, 100.0, 1000.0})
    for (int contact = 0; contact < 2; ++contact)
      for (double x : {0.001, 0.01}) {
        ConvergedUnit u;
        u.geometry.alpha = al;
        (contact ? u.geometry.contact_radius : u.geometry.gap) = x;
        u.levels.emplace_back();
        u.h_bob = unit_bob_conductance(u.geometry);
        const double chi = chi_of(al);
        u.h_fem = 1 / (1 / u.h_bob + 2 * gk::bob::cylinder_resistance(1, 1, chi));
        if ((!contact && al == 1000 && x == 0.01) || fem_above_bob) u.h_fem = 1.1 * u.h_bob;  // no cylinder fits
        u.chi = gk::bob::chi_from_conductances(u.h_fem, u.h_bob, 1, 1);
        units.push_back(u);
      }
  const std::string path = (fs::path(::testing::TempDir()) / name).string();
  write_chi_table(path, ChiGrid{}, units, {}, "test", 0);
  return path;
}
double chi_power(double alpha) { return 1.2 * std::pow(alpha, -0.2); }
double chi_constant(double) { return 0.6; }
}  // namespace

TEST(ChiProvider, BilinearIsExactOnPlanesAndClamps) {
  const std::vector<double> x = {0, 1, 3}, y = {0, 2};
  std::vector<double> v;
  for (double xi : x)
    for (double yj : y) v.push_back(2 * xi - yj + 1);
  EXPECT_NEAR(gk::bilinear_clamped(x, y, v, 2.0, 0.5), 2 * 2.0 - 0.5 + 1, 1e-12);
  EXPECT_NEAR(gk::bilinear_clamped(x, y, v, 10.0, 5.0), 2 * 3.0 - 2 + 1, 1e-12);  // clamped
  EXPECT_NEAR(gk::bilinear_clamped(x, y, v, -1.0, -1.0), 1, 1e-12);
}

TEST(ChiProvider, FemTableGivesItsChiBackAndPaperIsEq25) {
  gk::ThermalConfig cfg;
  EXPECT_NEAR(gk::make_chi_provider(cfg)->chi(120, true, 0.01), gk::bob::chi(120), 1e-15);
  cfg.chi.kind = gk::ChiRule::Kind::Fem;
  cfg.chi_table = synthetic_table("gk_chi_synthetic.h5", chi_power);
  const auto p = gk::make_chi_provider(cfg);
  EXPECT_EQ(p->name(), "fem");
  EXPECT_NEAR(p->chi(100, true, 0.01), chi_power(100), 1e-12);
  EXPECT_NEAR(p->chi(10, false, 0.001), chi_power(10), 1e-12);
  // between grid points: the excess resistance 2/(pi chi^2) is interpolated in ln alpha
  const double mid = std::sqrt(10.0 * 100.0);
  const double excess = 0.5 * (2 / (M_PI * std::pow(chi_power(10), 2)) + 2 / (M_PI * std::pow(chi_power(100), 2)));
  EXPECT_NEAR(p->chi(mid, true, 0.003), std::sqrt(2 / (M_PI * excess)), 1e-12);
  EXPECT_NEAR(p->chi(1e6, true, 1.0), chi_power(1000), 1e-12);  // clamped to the table
  EXPECT_TRUE(std::isinf(p->chi(1000, false, 0.01)));           // FEM > BOB: no cylinders
}

TEST(ChiProvider, BadSettingsAreNamedErrors) {
  gk::ThermalConfig cfg;
  cfg.chi.kind = gk::ChiRule::Kind::Fem;
  EXPECT_THROW(gk::make_chi_provider(cfg), gk::InputError);  // no table
  cfg.chi_table = "/nonexistent/chi.h5";
  EXPECT_THROW(gk::make_chi_provider(cfg), gk::InputError);
  EXPECT_THROW(gk::parse_chi_rule("f.toml", std::string("magic"), std::nullopt), gk::InputError);
  EXPECT_EQ(gk::parse_chi_rule("f.toml", std::string("fem"), std::nullopt).kind, gk::ChiRule::Kind::Fem);
}

TEST(ChiProvider, ThermalSolveUsesTheTablePerUnit) {
  // A column of touching spheres in helium (the units' alpha and r_cont/r_ij vary with the
  // Smoluchowski correction and the plates): a table of chi = 0.6 everywhere gives mean chi
  // 0.6; a table where FEM beats BOB everywhere gives exactly cylinders = off.
  gk::LatticeSpec spec;
  spec.kind = gk::LatticeKind::SC;
  spec.radius = 1e-3;
  spec.gap = -2e-6;  // overlapping: contacts
  spec.plate_gap = -1e-6;
  spec.nx = spec.ny = 2;
  spec.nz = 4;
  const gk::Snapshot snap = gk::make_lattice(spec);
  auto solve = [&](const std::vector<std::string>& sets) {
    std::vector<std::string> all = {"model.contact_radius=overlap", "model.cylinders=on"};
    all.insert(all.end(), sets.begin(), sets.end());
    gk::ThermalProblem p(snap, gk::load_thermal_config("", all, gk::default_database_dir()), "lattice");
    return p.solve({1e4}).front();
  };
  const auto paper = solve({});
  const auto constant = solve({"model.chi=fem", "model.chi_table=" + synthetic_table("gk_chi_const.h5", chi_constant)});
  EXPECT_NEAR(constant.model.mean_chi, 0.6, 1e-9);
  EXPECT_NE(constant.model.note.find("chi=fem"), std::string::npos);
  EXPECT_GT(std::abs(constant.k_eff_flux / paper.k_eff_flux - 1), 1e-3);
  const auto none = solve({"model.chi=fem", "model.chi_table=" + synthetic_table("gk_chi_none.h5", chi_constant, true)});
  const auto off = solve({"model.cylinders=off"});
  EXPECT_NEAR(none.k_eff_flux / off.k_eff_flux, 1.0, 1e-12);
  EXPECT_EQ(none.model.units_with_cylinders, 0u);
}
