// Pipeline helpers: Zehner-Schluender against a hand computation, the regression comparison,
// and gkpipe scale-radii on a real lattice file.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <set>
#include <sstream>
#include <algorithm>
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
gk::ZbsInput zbs_input(double k_s, double k_g, double phi, double T, double eps) {
  gk::ZbsInput in;
  in.k_s = k_s;
  in.k_g = k_g;
  in.phi = phi;
  in.diameter = 1e-3;
  in.temperature = T;
  in.emissivity = eps;
  return in;
}
}  // namespace

TEST(ZehnerBauerSchlunder, WithoutRadiationIsZehnerSchlunder) {
  // k_rad = 0, k_G = 1, phi_f = 0: the VDI bed equation reduces term by term to the 1970 form
  // (voids: (1 - s) psi / psi = 1 - s; core: N = 1 - B/kappa, the rad term -(B+1)/2).
  for (double k_s : {0.5, 1.2, 16.2, 400.0})
    for (double phi : {0.3, 0.6, 0.64}) {
      const double zs = gk::zehner_schlunder(k_s, 0.026, phi);
      EXPECT_NEAR(gk::zehner_bauer_schlunder(zbs_input(k_s, 0.026, phi, 1000, 0.0)), zs, 1e-13 * zs)
          << k_s << " " << phi;
      // T -> 0 with eps > 0: k_rad ~ T^3 vanishes (1.9e-10 W/mK at 1 K, d = 1 mm).
      EXPECT_NEAR(gk::zehner_bauer_schlunder(zbs_input(k_s, 0.026, phi, 1.0, 0.9)), zs, 1e-7 * zs);
    }
}

TEST(ZehnerBauerSchlunder, RadiativeConductivityByHand) {
  // 4 sigma T^3 d / (2/eps - 1) at d = 1 mm, T = 1000 K, eps = 0.9:
  //   4 * 5.670374419e-8 * 1e9 * 1e-3 = 0.22681497676; / (2/0.9 - 1 = 11/9) = 0.18557589008
  EXPECT_NEAR(gk::zbs_radiative_conductivity(1000, 1e-3, 0.9), 0.18557589008, 1e-11);
  EXPECT_NEAR(gk::zbs_radiative_conductivity(1000, 1e-3, 1.0), 0.22681497676, 1e-11);  // black: 2/eps - 1 = 1
  EXPECT_EQ(gk::zbs_radiative_conductivity(1000, 1e-3, 0.0), 0.0);
  EXPECT_NEAR(gk::zbs_radiative_conductivity(500, 1e-3, 0.9), 0.18557589008 / 8, 1e-12);  // T^3
}

TEST(ZehnerBauerSchlunder, GlassBeadsInAirAt1000K) {
  // k_s = 1.2, k_g = 0.026, phi = 0.6, d = 1 mm, eps = 0.9, 1000 K: kappa_rad = 7.13753, B = 1.96140,
  // N = 1 + (kappa_rad - B)/kappa_p = 1.11215; evaluated by a separate Python transcription of the
  // same equations (not a published value: the chapter's examples could not be read).
  EXPECT_NEAR(gk::zehner_bauer_schlunder(zbs_input(1.2, 0.026, 0.6, 1000, 0.9)), 0.3476727897800483, 1e-12);
  // Li4SiO4 at 293.15 K (k_s(T) = 2.5658618 from materials.toml), helium 0.15 W/mK, phi 0.64, eps 0.8
  EXPECT_NEAR(gk::zehner_bauer_schlunder(zbs_input(2.5658618107199995, 0.15, 0.64, 293.15, 0.8)),
              0.7760939068953546, 1e-12);
}

TEST(ZehnerBauerSchlunder, GrowsWithTemperatureEmissivityAndFlattening) {
  double last = 0;
  for (double T = 300; T <= 1500; T += 100) {
    const double k = gk::zehner_bauer_schlunder(zbs_input(1.2, 0.026, 0.6, T, 0.9));
    EXPECT_GT(k, last) << T;
    last = k;
  }
  EXPECT_GT(gk::zehner_bauer_schlunder(zbs_input(1.2, 0.026, 0.6, 1000, 0.9)),
            gk::zehner_bauer_schlunder(zbs_input(1.2, 0.026, 0.6, 1000, 0.3)));
  // phi_f enters linearly: equal steps give equal differences.
  gk::ZbsInput in = zbs_input(1.2, 0.026, 0.6, 800, 0.9);
  const double k0 = gk::zehner_bauer_schlunder(in);
  in.flattening = 0.01;
  const double k1 = gk::zehner_bauer_schlunder(in);
  in.flattening = 0.02;
  const double k2 = gk::zehner_bauer_schlunder(in);
  EXPECT_GT(k1, k0);
  EXPECT_NEAR(k2 - k1, k1 - k0, 1e-14);
  // A Smoluchowski-reduced gas (k_G < 1) conducts less.
  in.flattening = 0;
  in.gas_factor = 0.5;
  EXPECT_LT(gk::zehner_bauer_schlunder(in), k0);
}

TEST(ZehnerBauerSchlunder, RejectsBadInput) {
  EXPECT_THROW(gk::zehner_bauer_schlunder(zbs_input(1.2, 0.026, 1.0, 300, 0.9)), std::invalid_argument);
  EXPECT_THROW(gk::zehner_bauer_schlunder(zbs_input(1.2, 0.026, 0.6, 300, 1.5)), std::invalid_argument);
  EXPECT_THROW(gk::zehner_bauer_schlunder(zbs_input(1.2, 0.0, 0.6, 300, 0.9)), std::invalid_argument);
  EXPECT_THROW(gk::zehner_bauer_schlunder(zbs_input(1.2, 0.026, 0.6, -1, 0.9)), std::invalid_argument);
  gk::ZbsInput in = zbs_input(1.2, 0.026, 0.6, 300, 0.9);
  in.gas_factor = 0;
  EXPECT_THROW(gk::zehner_bauer_schlunder(in), std::invalid_argument);
}

TEST(ZehnerBauerSchlunder, CliPrintsTheTableAndRefusesNamed) {
  const char* bin = std::getenv("GK_BIN");
  ASSERT_NE(bin, nullptr) << "GK_BIN (build dir) not set";
  const fs::path dir = fs::temp_directory_path() / ("gkpipe_zbs_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string gk = std::string(bin) + "/pipeline/gkpipe zbs ", out = (dir / "out.txt").string();
  auto run = [&](const std::string& args) {
    return WEXITSTATUS(std::system((gk + args + " > " + out + " 2>&1").c_str()));
  };
  auto text = [&] {
    std::ifstream f(out);
    return std::string(std::istreambuf_iterator<char>(f), {});
  };
  ASSERT_EQ(run("--material Li4SiO4 --k-g 0.15 --phi 0.64 --diameter 1e-3 --temperatures 293.15,773.15"), 0) << text();
  // k_s from the law (2.5658618 at 293.15 K), eps 0.8 from the database
  EXPECT_NE(text().find("293.15\t2.5658618\t0.0038093437\t0.77609391"), std::string::npos) << text();
  EXPECT_NE(text().find("Li4SiO4.k_s_polynomial"), std::string::npos) << text();
  EXPECT_EQ(run("--material Li4SiO4 --k-g 0.15 --phi 0.64 --diameter 1e-3 --temperatures 300,1200"), 2);
  EXPECT_NE(text().find("Li4SiO4.k_s_polynomial: holds over [273.15, 1073.15] K, asked at 1200 K"), std::string::npos)
      << text();
  EXPECT_EQ(text().find("# T_K"), std::string::npos) << "refused before any output: " << text();
  EXPECT_EQ(run("--k-s 1.2 --k-g 0.026 --phi 0.6 --diameter 1e-3 --emissivity 1.5 --temperatures 300"), 2);
  EXPECT_NE(text().find("--emissivity: must lie in [0, 1]"), std::string::npos) << text();
  EXPECT_EQ(run("--k-s 1.2 --k-g 0.026 --phi 0.6 --diameter 1e-3 --temperatures 300"), 2);
  EXPECT_NE(text().find("--emissivity: missing"), std::string::npos) << text();
  EXPECT_EQ(run("--k-g 0.026 --phi 0.6 --diameter 1e-3 --emissivity 0.9 --temperatures 300"), 2);
  EXPECT_NE(text().find("needs exactly one of --k-s and --material"), std::string::npos) << text();
  EXPECT_EQ(run("--material unobtainium --k-g 0.026 --phi 0.6 --diameter 1e-3 --temperatures 300"), 2);
  EXPECT_NE(text().find("unknown material"), std::string::npos) << text();
  EXPECT_EQ(run("--k-s 1.2 --k-g 0.026 --phi 0.6 --diameter 0 --emissivity 0.9 --temperatures 300"), 2);
  EXPECT_NE(text().find("--diameter: must be a positive number"), std::string::npos) << text();
  fs::remove_all(dir);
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

namespace {

// A case directory whose every summary key a column reads holds "FILE:KEY" (pressures 100 Pa,
// which the tensor's must match), two solves.
fs::path table_case(const std::string& name) {
  const fs::path d = fs::path(::testing::TempDir()) / ("gk_table_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  std::map<std::string, nlohmann::json> j;
  for (const char* f : gk::kCaseSummaries) j[f] = {{"solves", {nlohmann::json::object(), nlohmann::json::object()}}};
  for (const auto& c : gk::table_columns())
    for (const auto& s : c.sources) {
      const std::string v = std::string(s.file) + ":" + s.key;
      for (auto& e : j[s.file]["solves"]) if (s.per_solve) e[s.key] = v;
      if (!s.per_solve) j[s.file][s.key] = v;
    }
  for (auto& e : j[gk::kThermalSummary]["solves"]) e["pressure"] = 100.0;
  for (auto& e : j[gk::kTensorSummary]["solves"]) e["gas_pressure"] = 100.0;
  for (const auto& [f, v] : j) std::ofstream(d / f) << v.dump();
  return d;
}

std::vector<std::string> tsv_line(const std::string& text, size_t index) {
  std::vector<std::string> lines, cells;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);)
    if (l.rfind("#", 0) != 0) lines.push_back(l);
  std::istringstream row(lines.at(index));
  for (std::string c; std::getline(row, c, '\t');) cells.push_back(c);
  return cells;
}

}  // namespace

// Every column of the study table from the one list: the header is its names and each value is
// its first source's (file, key), never a neighbour's (issue 21: 34 values were matched by position).
TEST(PipelineTable, EveryColumnFromItsNamedSource) {
  const fs::path d = table_case("all");
  const std::string out = (fs::path(::testing::TempDir()) / "gk_table_all.tsv").string();
  ASSERT_EQ(gk::write_table({"c1=" + d.string()}, out, "test"), 0);
  std::ifstream in(out);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto& cols = gk::table_columns();
  const auto header = tsv_line(text, 0);
  ASSERT_EQ(header.size(), cols.size());
  std::set<std::string> names;
  for (size_t i = 0; i < cols.size(); ++i) {
    EXPECT_EQ(header[i], cols[i].name);
    EXPECT_TRUE(names.insert(cols[i].name).second) << cols[i].name << " twice";
    for (const auto& s : cols[i].sources)
      EXPECT_NE(std::find(std::begin(gk::kCaseSummaries), std::end(gk::kCaseSummaries), std::string(s.file)),
                std::end(gk::kCaseSummaries))
          << s.file;
  }
  for (size_t row : {1, 2}) {
    const auto cells = tsv_line(text, row);
    ASSERT_EQ(cells.size(), cols.size());
    for (size_t i = 0; i < cols.size(); ++i) {
      const auto& c = cols[i];
      const std::string want = c.sources.empty() ? "c1"
                               : std::string(c.name) == "pressure_Pa"
                                   ? "100"
                                   : std::string(c.sources[0].file) + ":" + c.sources[0].key;
      EXPECT_EQ(cells[i], want) << c.name;
    }
  }
}

// Without its first source a column takes the next, and without any its fallback.
TEST(PipelineTable, LaterSourcesAndFallbacks) {
  const fs::path d = table_case("fallback");
  fs::remove(d / gk::kSnapshotSummary);
  const auto& cols = gk::table_columns();
  auto column = [&](const std::vector<std::string>& row, const std::string& name) {
    for (size_t i = 0; i < cols.size(); ++i)
      if (name == cols[i].name) return row.at(i);
    ADD_FAILURE() << "no column " << name;
    return std::string();
  };
  auto rows = gk::table_rows("c", d.string());
  EXPECT_EQ(column(rows[0], "label"), "scaled.json:source_label");
  EXPECT_EQ(column(rows[0], "phi_container"), "scaled.json:phi_container");
  EXPECT_EQ(column(rows[0], "vibration_s"), "nan");
  fs::remove(d / gk::kScaledSummary);
  rows = gk::table_rows("c", d.string());
  EXPECT_EQ(column(rows[0], "label"), "nan");
  EXPECT_EQ(column(rows[0], "radius_factor"), "1");
}
