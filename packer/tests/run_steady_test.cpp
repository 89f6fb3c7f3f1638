// The vibration stopping rule end to end through LIGGGHTS (1 rank, ~400 grains, well under a
// minute): snapshots at first_duration x 2^k, each with the structure stage's S6 in X.run.json,
// and the run ends exactly where the rule says (s6_quasi_equilibrium, or the cap).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "dem_test_util.hpp"
#include "gk/packing.hpp"
#include "gk/run_order.hpp"

namespace {

namespace fs = std::filesystem;

using gk_test::bin;
using gk_test::edit;
using gk_test::slurp;


std::string number(double v) {
  std::ostringstream o;
  o << v;  // 0.3, 1e-09: TOML floats
  return o.str();
}

// small.toml cut down to 400 grains in an 8 x 8 d box, vibrated 0.04, 0.08, 0.16, 0.32 s at most (2, 4, 8, 16 periods).
fs::path tiny_config(const fs::path& dir, double tolerance) {
  std::string t = slurp("configs/packer/small.toml");
  t = edit(t, "count = 3000", "count = 400");
  t = edit(t, "size_x = 0.0322", "size_x = 0.0184");
  t = edit(t, "size_y = 0.0322", "size_y = 0.0184");
  t = edit(t, "height = 0.050", "height = 0.030");
  t = edit(t, "durations = [0.4]",
           "until_steady = true\nfirst_duration = 0.04\nmax_duration = 0.32\ns6_tolerance = " + number(tolerance));
  t = edit(t, "materials = \"../materials.toml\"", "materials = \"" + fs::absolute("configs/materials.toml").string() + "\"");
  const fs::path cfg = dir / "tiny_steady.toml";
  std::ofstream(cfg) << t;
  return cfg;
}

// Runs the tiny config with s6_tolerance = tol and checks the rule on its sidecar; returns the stop reason.
std::string run_and_check_rule(const std::string& name, double tol) {
  const fs::path dir = fs::temp_directory_path() / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path cfg = tiny_config(dir, tol);
  const std::string out = (dir / "tiny.h5").string();
  const std::string cmd = "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 " + bin() + "/packer/packer run " +
                          cfg.string() + " --out " + out + " > " + out + ".log 2>&1";
  EXPECT_EQ(std::system(cmd.c_str()), 0) << slurp(out + ".log");
  const std::string log = slurp(out + ".log");
  EXPECT_NE(log.find("[order vibrated_0.04s"), std::string::npos) << log;  // S6 in the progress lines
  const nlohmann::json j = nlohmann::json::parse(slurp(dir / "tiny.run.json"));
  std::vector<nlohmann::json> vib;
  for (const auto& f : j["snapshots"]) {
    EXPECT_TRUE(f["mean_S6"].is_number()) << f["label"];
    EXPECT_TRUE(f["mean_phi_V"].is_number()) << f["label"];
    EXPECT_GT(f["interior_grains"].get<int>(), 20) << f["label"];
    if (f["label"].get<std::string>().rfind("vibrated_", 0) == 0) vib.push_back(f);
  }
  const std::vector<std::string> labels{"vibrated_0.04s", "vibrated_0.08s", "vibrated_0.16s", "vibrated_0.32s"};
  EXPECT_GE(vib.size(), 2u);
  EXPECT_LE(vib.size(), 4u);
  if (vib.size() < 2 || vib.size() > 4) return "";
  for (size_t k = 0; k < vib.size(); ++k) EXPECT_EQ(vib[k]["label"], labels[k]);  // geometric durations
  EXPECT_TRUE(vib[0]["S6_change"].is_null());  // nothing before the first vibrated snapshot
  std::vector<double> series;
  for (size_t k = 0; k < vib.size(); ++k) {
    series.push_back(vib[k]["mean_S6"]);
    if (k > 0) {
      const double a = vib[k - 1]["mean_S6"], b = vib[k]["mean_S6"];
      EXPECT_DOUBLE_EQ(vib[k]["S6_change"].get<double>(), std::abs(b - a) / a);
    }
    if (k + 1 < vib.size())  // the run went on: not steady yet by the rule
      EXPECT_EQ(gk::s6_quasi_equilibrium(series, tol), gk::SteadyBy::NotYet) << vib[k]["label"];
  }
  const std::string stop = j["vibration"]["stop"];
  if (stop == "steady") {
    EXPECT_NE(gk::s6_quasi_equilibrium(series, tol), gk::SteadyBy::NotYet);
  } else {
    EXPECT_EQ(stop, "cap");
    EXPECT_EQ(vib.size(), 4u);  // ran to max_duration
    EXPECT_EQ(gk::s6_quasi_equilibrium(series, tol), gk::SteadyBy::NotYet);
  }
  EXPECT_EQ(gk::read_packing(out).snapshots.size(), j["snapshots"].size());
  return stop;
}

TEST(PackerSteadyRule, StopsWhereTheQuasiEquilibriumRuleSaysOrAtTheCap) {
  run_and_check_rule("gk_packer_steady", 0.3);
}

// With a tolerance no real change gets below, the run goes to max_duration and says so.
TEST(PackerSteadyRule, RunsToTheCapWhenTheRuleIsNeverMet) {
  EXPECT_EQ(run_and_check_rule("gk_packer_steady_cap", 1e-9), "cap");
}

}  // namespace
