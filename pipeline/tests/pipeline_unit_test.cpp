// Pipeline helpers: Zehner-Schluender against a hand computation, the regression comparison,
// and gkpipe scale-radii on a real lattice file.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <string>

#include "gk/packing.hpp"
#include "gk/pipeline_tables.hpp"
#include "gk/zehner_schlunder.hpp"

namespace fs = std::filesystem;

TEST(ZehnerSchlunder, GlassBeadsInAirHandComputed) {
  // k_s = 1.2, k_g = 0.026, phi = 0.6, C = 1.25 (by hand):
  //   B = 1.25 * (0.6/0.4)^(10/9) = 1.25 * 1.5^1.1111 = 1.96140360
  //   kappa = 46.1538462, n = 1 - B/kappa = 0.95750292
  //   bracket = (1 - 1/kappa) B / n^2 ln(kappa/B) - (B+1)/2 - (B-1)/n
  //           = 0.978333 * 2.139370 * ln(23.53078) - 1.480702 - 1.004072 = 4.1256547
  //   k_eff / k_g = 1 - sqrt(0.6) + 2 sqrt(0.6) / n * bracket = 6.900513
  EXPECT_NEAR(gk::zehner_schlunder(1.2, 0.026, 0.6), 0.179413329683, 1e-11);
}

TEST(ZehnerSchlunder, EqualConductivitiesGiveTheGas) {
  // kappa = 1: the bed is homogeneous, k_eff = k_g for any phi.
  for (double phi : {0.3, 0.55, 0.64}) EXPECT_NEAR(gk::zehner_schlunder(0.5, 0.5, phi), 0.5, 1e-12);
}

TEST(ZehnerSchlunder, RisesWithSolidConductivityAndFraction) {
  const double glass = gk::zehner_schlunder(1.2, 0.026, 0.6);
  const double steel = gk::zehner_schlunder(16.2, 0.026, 0.6);
  EXPECT_GT(steel, glass);
  EXPECT_GT(gk::zehner_schlunder(1.2, 0.026, 0.64), glass);
  EXPECT_LT(glass, 1.2);
  EXPECT_GT(glass, 0.026);
}

TEST(ZehnerSchlunder, RejectsBadInput) {
  EXPECT_THROW(gk::zehner_schlunder(1.2, 0.026, 1.0), std::invalid_argument);
  EXPECT_THROW(gk::zehner_schlunder(1.2, 0.0, 0.6), std::invalid_argument);
  EXPECT_THROW(gk::zehner_schlunder(-1, 0.026, 0.6), std::invalid_argument);
}

namespace {
nlohmann::json one_case(double keff, double balance) {
  nlohmann::json c;
  c["grains"] = 100;
  c["mean_phi_V"] = 0.64;
  c["mean_S6"] = 3.5;
  c["solves"] = {{{"pressure", 1e5}, {"k_eff_flux", keff}, {"k_eff_gradient", nullptr}, {"heat_balance", balance}}};
  nlohmann::json j;
  j["cases"]["a"] = c;
  return j;
}
}  // namespace

TEST(Regression, ToleranceIsRelative) {
  const auto e = one_case(0.5, 1e-14);
  EXPECT_TRUE(gk::compare_regression(e, one_case(0.5 * (1 + 5e-10), 1e-14), 1e-9, {}, 1e-9).failures.empty());
  const auto r = gk::compare_regression(e, one_case(0.5 * (1 + 2e-9), 1e-14), 1e-9, {}, 1e-9);
  ASSERT_EQ(r.failures.size(), 1u);
  EXPECT_NE(r.failures[0].find("k_eff_flux"), std::string::npos);
  // A per-case tolerance loosens only that case.
  EXPECT_TRUE(gk::compare_regression(e, one_case(0.52, 1e-14), 1e-9, {{"a", 0.05}}, 1e-9).failures.empty());
}

// Mean S6 is compared by the same relative tolerance as every other value (the DEM regression
// is exact now; the absolute S6 band it used is gone).
TEST(Regression, MeanS6IsComparedRelatively) {
  const auto e = one_case(0.5, 1e-14);
  auto a = one_case(0.5, 1e-14);
  a["cases"]["a"]["mean_S6"] = 4.9;  // 3.5 expected: 40 % off (relative to the larger, 29 %)
  EXPECT_EQ(gk::compare_regression(e, a, 0.1, {}, 1e-9).failures.size(), 1u);
  EXPECT_TRUE(gk::compare_regression(e, a, 0.3, {}, 1e-9).failures.empty());
}

TEST(Regression, HeatBalanceNullsAndCases) {
  const auto e = one_case(0.5, 1e-14);
  EXPECT_EQ(gk::compare_regression(e, one_case(0.5, 1e-6), 1e-9, {}, 1e-9).failures.size(), 1u);
  auto a = one_case(0.5, 1e-14);
  a["cases"]["a"]["solves"][0]["k_eff_gradient"] = 0.4;  // null expected
  EXPECT_EQ(gk::compare_regression(e, a, 1e-9, {}, 1e-9).failures.size(), 1u);
  auto extra = one_case(0.5, 1e-14);
  extra["cases"]["b"] = extra["cases"]["a"];
  EXPECT_EQ(gk::compare_regression(e, extra, 1e-9, {}, 1e-9).failures.size(), 1u);
  nlohmann::json none;
  none["cases"] = nlohmann::json::object();
  EXPECT_EQ(gk::compare_regression(e, none, 1e-9, {}, 1e-9).failures.size(), 1u);
}

TEST(ScaleRadii, CliScalesRadiiAndPackingFraction) {
  const char* bin = std::getenv("GK_BIN");
  ASSERT_NE(bin, nullptr) << "GK_BIN (build dir) not set";
  const fs::path dir = fs::temp_directory_path() / ("gkpipe_scale_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string lat = (dir / "sc.h5").string(), out = (dir / "sc_x.h5").string();
  const std::string b(bin);
  ASSERT_EQ(std::system((b + "/packer/packer lattice --kind sc --radius 0.001 --n 3,3,3 --out " + lat + " > /dev/null").c_str()), 0);
  ASSERT_EQ(std::system((b + "/pipeline/gkpipe scale-radii " + lat + " --factor 0.9 --out " + out + " > /dev/null").c_str()), 0);
  const gk::Snapshot s0 = gk::read_snapshot(lat), s1 = gk::read_snapshot(out);
  ASSERT_EQ(s0.size(), s1.size());
  for (size_t i = 0; i < s0.size(); ++i) {
    EXPECT_DOUBLE_EQ(s1.radius[i], 0.9 * s0.radius[i]);
    EXPECT_EQ(s1.position[i], s0.position[i]);
  }
  EXPECT_NEAR(gk::container_packing_fraction(s1), 0.729 * gk::container_packing_fraction(s0), 1e-12);
  // SC in a tight box: phi = pi/6; --phi 0.4 gives factor (0.4/(pi/6))^(1/3).
  ASSERT_EQ(std::system((b + "/pipeline/gkpipe scale-radii " + lat + " --phi 0.4 --out " + out + " > /dev/null").c_str()), 0);
  EXPECT_NEAR(gk::container_packing_fraction(gk::read_snapshot(out)), 0.4, 1e-12);
  const nlohmann::json j = gk::read_json_file((dir / "sc_x.json").string());
  EXPECT_NEAR(j["factor"].get<double>(), std::cbrt(0.4 / (M_PI / 6)), 1e-9);
  // A factor that pushes grains through the plates is refused with exit 2 and no file.
  fs::remove(out);
  EXPECT_EQ(WEXITSTATUS(std::system((b + "/pipeline/gkpipe scale-radii " + lat + " --factor 2.5 --out " + out +
                                     " > /dev/null 2>&1").c_str())), 2);
  EXPECT_FALSE(fs::exists(out));
  fs::remove_all(dir);
}
