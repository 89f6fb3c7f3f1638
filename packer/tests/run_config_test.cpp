// Config errors of `packer run` are named InputErrors raised before LIGGGHTS starts.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

#include "gk/error.hpp"
#include "gk/run_config.hpp"

namespace {

// Path inside configs/packer so that "../materials.toml" resolves (tests run in the source dir).
const std::string kPath = "configs/packer/test_case.toml";

std::string small_config() {
  std::ifstream in("configs/packer/small.toml");
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string replace(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

struct BadCase {
  const char* name;
  const char* from;
  const char* to;
  const char* field;  // the field the error must name
};

void PrintTo(const BadCase& c, std::ostream* os) { *os << c.name; }

class RunConfigErrors : public ::testing::TestWithParam<BadCase> {};

TEST_P(RunConfigErrors, NamesTheField) {
  const BadCase& c = GetParam();
  const std::string text = replace(small_config(), c.from, c.to);
  try {
    gk::parse_run_config(text, kPath);
    FAIL() << c.name << ": accepted";
  } catch (const gk::InputError& e) {
    EXPECT_EQ(e.field(), c.field) << e.what();
    EXPECT_NE(std::string(e.what()).find(kPath), std::string::npos) << e.what();
  }
}

INSTANTIATE_TEST_SUITE_P(
    Table, RunConfigErrors,
    ::testing::Values(
        BadCase{"unknown_key", "count = 3000", "count = 3000\ncuont = 3", "grains.cuont"},
        BadCase{"unknown_table", "[settle]", "[setle]", "setle"},
        BadCase{"negative_radius", "radius = 0.00115", "radius = -0.00115", "grains.radius"},
        BadCase{"radius_in_mm", "radius = 0.00115", "radius = 1.15", "grains.radius"},
        BadCase{"container_smaller_than_grain", "size_x = 0.0322", "size_x = 0.002", "container.size_x"},
        BadCase{"cylinder_smaller_than_grain", "kind = \"box\"", "kind = \"cylinder\"\ndiameter = 0.0015", "container.diameter"},
        BadCase{"load_grains_cannot_carry", "target_pressure = 1e6", "target_pressure = 5e8", "compress.target_pressure"},
        BadCase{"sweep_load_too_high", "target_pressure = 1e6", "target_pressure = 1e6\nsweep = [1e5, 1e9]", "compress.sweep"},
        BadCase{"negative_load", "target_pressure = 1e6", "target_pressure = -1e6", "compress.target_pressure"},
        BadCase{"more_grains_than_fit", "count = 3000", "count = 40000", "grains.count"},
        BadCase{"fractional_count", "count = 3000", "count = 3000.5", "grains.count"},
        BadCase{"unknown_material", "material = \"glass\"", "material = \"unobtainium\"", "run.material"},
        BadCase{"stiff_below_1GPa", "stiff_youngs_modulus = \"real\"", "stiff_youngs_modulus = 1e8", "dem.stiff_youngs_modulus"},
        BadCase{"durations_not_increasing", "durations = [0.4]", "durations = [0.4, 0.2]", "vibrate.durations"},
        BadCase{"amplitude_and_gamma", "gamma = 2.0", "gamma = 2.0\namplitude = 1e-4", "vibrate.gamma"},
        BadCase{"fractions_not_summing", "radius = 0.00115", "radii = [0.001, 0.0012]\nnumber_fractions = [0.5, 0.6]",
                "grains.number_fractions"},
        BadCase{"unknown_stage", "material = \"glass\"", "material = \"glass\"\nstop_after = \"shake\"", "run.stop_after"},
        BadCase{"unknown_kind", "kind = \"box\"", "kind = \"sphere\"", "container.kind"},
        // 4 diameters = 9.2 mm: a period must hold a grain's neighbour shell once.
        BadCase{"periodic_box_too_narrow", "kind = \"box\"\nsize_x = 0.0322", "kind = \"periodic-box\"\nsize_x = 0.0092",
                "container.size_x"},
        BadCase{"wrong_type", "count = 3000", "count = \"many\"", "grains.count"},
        BadCase{"steady_with_durations", "durations = [0.4]", "durations = [0.4]\nuntil_steady = true\nfirst_duration = 0.5\nmax_duration = 4",
                "vibrate.durations"},
        BadCase{"steady_without_first", "durations = [0.4]", "until_steady = true\nmax_duration = 4", "vibrate.first_duration"},
        BadCase{"steady_without_cap", "durations = [0.4]", "until_steady = true\nfirst_duration = 0.5", "vibrate.max_duration"},
        BadCase{"steady_cap_below_one_doubling", "durations = [0.4]", "until_steady = true\nfirst_duration = 0.5\nmax_duration = 0.9",
                "vibrate.max_duration"},
        BadCase{"steady_negative_first", "durations = [0.4]", "until_steady = true\nfirst_duration = -0.5\nmax_duration = 4",
                "vibrate.first_duration"},
        BadCase{"steady_tolerance_percent", "durations = [0.4]",
                "until_steady = true\nfirst_duration = 0.5\nmax_duration = 4\ns6_tolerance = 5", "vibrate.s6_tolerance"},
        BadCase{"steady_not_a_bool", "durations = [0.4]", "until_steady = \"yes\"\nfirst_duration = 0.5\nmax_duration = 4",
                "vibrate.until_steady"},
        BadCase{"steady_first_not_whole_periods", "durations = [0.4]", "until_steady = true\nfirst_duration = 0.05\nmax_duration = 4",
                "vibrate.first_duration"},
        BadCase{"tolerance_without_steady", "durations = [0.4]", "durations = [0.4]\ns6_tolerance = 0.05", "vibrate.s6_tolerance"}),
    [](const ::testing::TestParamInfo<BadCase>& i) { return std::string(i.param.name); });

TEST(RunConfig, GeometricDurationsDoubleUpToTheCap) {
  EXPECT_EQ(gk::geometric_durations(0.5, 16), (std::vector<double>{0.5, 1, 2, 4, 8, 16}));
  EXPECT_EQ(gk::geometric_durations(0.5, 12), (std::vector<double>{0.5, 1, 2, 4, 8}));  // 16 > cap
  EXPECT_EQ(gk::geometric_durations(1, 1), (std::vector<double>{1}));
  const gk::RunConfig c = gk::parse_run_config(
      replace(small_config(), "durations = [0.4]", "until_steady = true\nfirst_duration = 0.5\nmax_duration = 6"), kPath);
  EXPECT_TRUE(c.until_steady);
  EXPECT_EQ(c.durations, (std::vector<double>{0.5, 1, 2, 4}));  // 8 s is beyond the cap
  EXPECT_DOUBLE_EQ(c.s6_tolerance, 0.05);  // the default: 5 % over the last doubling
}

TEST(RunConfig, SmallConfigIsValidAndDerivesTheProtocol) {
  const gk::RunConfig c = gk::parse_run_config(small_config(), kPath);
  EXPECT_EQ(c.count, 3000);
  EXPECT_EQ(c.material.name, "glass");
  EXPECT_DOUBLE_EQ(c.stiff_modulus, c.material.youngs_modulus);  // "real"
  // Gamma = A w^2 / g = 2 at 50 Hz.
  EXPECT_NEAR(c.amplitude * std::pow(2 * M_PI * 50, 2) / 9.81, 2.0, 1e-12);
  // Rayleigh time of 2.3 mm glass at 5 MPa, as LIGGGHTS' fix check/timestep/gran computes it
  // (a step of 2e-5 s was reported as 14.396 % of it).
  EXPECT_NEAR(2e-5 / gk::rayleigh_time(c, 5e6), 0.14396122, 1e-6);
}

TEST(RunConfig, PeriodicBoxIsPeriodicAlongXAndYWithPlates) {
  const gk::RunConfig c =
      gk::parse_run_config(replace(small_config(), "kind = \"box\"", "kind = \"periodic-box\""), kPath);
  EXPECT_TRUE(c.container.periodic(0));
  EXPECT_TRUE(c.container.periodic(1));
  EXPECT_FALSE(c.container.periodic(2));
  EXPECT_TRUE(c.container.has_plates());
  EXPECT_EQ(c.container.kind_name(), "periodic-box");
  EXPECT_NEAR(c.cross_section(), 0.0322 * 0.0322, 1e-15);
  // Just above four diameters (9.2 mm) is accepted.
  const gk::RunConfig narrow = gk::parse_run_config(
      replace(replace(small_config(), "kind = \"box\"\nsize_x = 0.0322", "kind = \"periodic-box\"\nsize_x = 0.0093"),
              "count = 3000", "count = 500"),
      kPath);
  EXPECT_NEAR(narrow.container.lengths()[0], 0.0093, 1e-15);
}

TEST(RunConfig, PolyDisperseConfigsAreAccepted) {
  const std::string text =
      replace(small_config(), "radius = 0.00115", "radii = [0.001, 0.0012]\nnumber_fractions = [0.25, 0.75]");
  const gk::RunConfig c = gk::parse_run_config(text, kPath);
  EXPECT_DOUBLE_EQ(c.r_min(), 0.001);
  EXPECT_DOUBLE_EQ(c.r_max(), 0.0012);
}

}  // namespace
