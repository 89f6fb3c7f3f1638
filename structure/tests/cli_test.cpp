// The structure CLI end to end: analyse, map, correlate, and a bad input leaving no output.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <unistd.h>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "gk/h5.hpp"
#include "gk/xdmf.hpp"
#include "gk/lattice.hpp"
#include "gk/provenance.hpp"
#include "gk/structure_io.hpp"
#include "thermal_result_writer.hpp"

namespace {

std::string tmp(const std::string& name) { return ::testing::TempDir() + "gk_structure_cli_" + name; }
bool exists(const std::string& p) { return std::ifstream(p).good(); }

struct CliRun {
  int code;
  std::string out;
};
CliRun run(const std::string& args) {
  // One log per process: ctest -j runs the tests of this file side by side.
  const std::string log = tmp("stdout_" + std::to_string(getpid()) + ".txt");
  const int rc = std::system((std::string(GK_STRUCTURE_BIN) + " " + args + " > " + log + " 2>&1").c_str());
  std::stringstream ss;
  ss << std::ifstream(log).rdbuf();
  return {WEXITSTATUS(rc), ss.str()};
}
std::string last_line(const std::string& s) {
  const auto end = s.find_last_not_of('\n');
  const auto start = s.rfind('\n', end);
  return s.substr(start == std::string::npos ? 0 : start + 1, end - (start == std::string::npos ? 0 : start + 1) + 1);
}

gk::Snapshot sc() {
  gk::LatticeSpec spec;
  spec.nx = spec.ny = 4;
  spec.nz = 6;
  return gk::make_lattice(spec);
}

}  // namespace

TEST(StructureCli, AnalyseMapCorrelate) {
  const auto packing = tmp("sc.h5"), structure = tmp("sc_structure.h5");
  const auto s = sc();
  gk::write_packing(packing, {gk::make_provenance("test", ""), {s}});
  std::remove(structure.c_str());
  const CliRun a = run("analyse " + packing + " --out " + structure + " --json " + tmp("s.json"));
  ASSERT_EQ(a.code, 0) << a.out;
  EXPECT_NE(a.out.find("mean phi_V (interior)"), std::string::npos);
  const auto j = nlohmann::json::parse(last_line(a.out));
  EXPECT_NEAR(j["mean_phi_V"].get<double>(), M_PI / 6, 1e-9);
  EXPECT_EQ(j["grains"].get<int>(), 96);
  EXPECT_EQ(j["grains_interior"].get<int>() + j["grains_excluded"].get<int>(), 96);
  EXPECT_TRUE(exists(tmp("s.json")));
  EXPECT_TRUE(exists(gk::xdmf_path_for(structure)));

  const auto sf = gk::read_structure(structure);
  EXPECT_EQ(sf.id, s.id);
  EXPECT_EQ(sf.snapshot, "0");
  EXPECT_NEAR(sf.result.globals.mean_phi_v, M_PI / 6, 1e-9);
  EXPECT_EQ(gk::structure_snapshot(sf).container.kind_name(), s.container.kind_name());

  const auto result = tmp("sc_result.h5");
  gk::test::write_thermal_result(result, s, {gk::test::sc_column_solve(s, 6, 0.6, 1.4)});
  const CliRun m = run("map " + structure + " --result " + result + " --field S6 --field k_zz --field temperature --out " +
                    tmp("map.h5") + " --csv " + tmp("map.csv"));
  ASSERT_EQ(m.code, 0) << m.out;
  {
    gk::h5::Handle f = gk::h5::open_read(tmp("map.h5"));
    const auto t = gk::h5::read_doubles(f.id(), "maps/temperature/mean");
    ASSERT_EQ(t.size(), 4u * 6u);  // 4 x-bins, 6 z-bins of one diameter
    EXPECT_LT(t[0], t[4 * 5]);     // the top is hot
  }
  const CliRun bad_field = run("map " + structure + " --field nonsense --out " + tmp("map2.h5"));
  EXPECT_EQ(bad_field.code, 2);
  EXPECT_FALSE(exists(tmp("map2.h5")));

  const CliRun c = run("correlate " + structure + " " + result + " --out " + tmp("tensor.h5"));
  ASSERT_EQ(c.code, 0) << c.out;
  // issue 21: S6 is constant on a lattice, so Pearson r is undefined: "-" in the table (null in
  // the JSON), never nan.
  EXPECT_EQ(c.out.find("nan"), std::string::npos) << c.out;
  EXPECT_NE(c.out.find("         -         -           -  "), std::string::npos) << c.out;
  EXPECT_NE(c.out.find("\"pearson_S6_kzz\":null"), std::string::npos) << c.out;
  const auto cj = nlohmann::json::parse(last_line(c.out));
  const double kzz = cj["solves"][0]["kzz_volume_mean"].get<double>();
  EXPECT_NEAR(kzz / cj["solves"][0]["k_eff_gradient"].get<double>(), 1.0, 1e-9);
  EXPECT_TRUE(exists(gk::xdmf_path_for(tmp("tensor.h5"))));
}

TEST(StructureCli, TooFewGrainsFailsWithoutOutput) {
  gk::LatticeSpec spec;
  spec.nx = spec.ny = 2;
  spec.nz = 3;  // 12 grains
  const auto packing = tmp("tiny.h5"), out = tmp("tiny_structure.h5");
  gk::write_packing(packing, {gk::make_provenance("test", ""), {gk::make_lattice(spec)}});
  std::remove(out.c_str());
  const CliRun r = run("analyse " + packing + " --out " + out);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("at least 13"), std::string::npos) << r.out;
  EXPECT_FALSE(exists(out));
  EXPECT_FALSE(exists(gk::xdmf_path_for(out)));
}

TEST(StructureCli, OptionsOutOfRangeAreRefusedBeforeAnyWork) {
  const auto packing = tmp("range.h5"), structure = tmp("range_structure.h5");
  gk::write_packing(packing, {gk::make_provenance("test", ""), {sc()}});
  std::remove(structure.c_str());
  const std::vector<std::pair<std::string, std::string>> analyse = {
      {"--threshold 1.5", "--threshold: 1.5 is outside (-1, 1]"},
      {"--threshold -1", "--threshold: -1 is outside (-1, 1]"},
      {"--gap-epsilon -0.1", "--gap-epsilon: must be a number >= 0"},
      {"--wall-exclusion -1", "--wall-exclusion: must be a number >= 0"},
      // A 4 x 4 x 6 lattice has no grain two diameters from every wall.
      {"--wall-exclusion 2", "--wall-exclusion: no interior grain is left: of 96 grains, 96 are within 2 diameters"},
      {"--threshold 0.7x", "--threshold"},
  };
  for (const auto& [args, expected] : analyse) {
    const CliRun r = run("analyse " + packing + " --out " + structure + " " + args);
    EXPECT_EQ(r.code, 2) << args << ": " << r.out;
    EXPECT_NE(r.out.find(expected), std::string::npos) << args << ": " << r.out;
    EXPECT_FALSE(exists(structure)) << args;
  }
  EXPECT_EQ(run("analyse " + packing + " --out " + structure + " --threshold 1").code, 0);
  const std::vector<std::pair<std::string, std::string>> map = {
      {"--bin -1e-3", "--bin: must be a positive, finite cell size in m (got -0.001)"},
      // 0 is a size, not "the default" (issue 21: it used to give one mean diameter)
      {"--bin 0", "--bin: must be a positive, finite cell size in m (got 0)"},
      {"--bin nan", "--bin: must be a positive, finite cell size in m (got nan)"},
      {"--bin inf", "--bin: must be a positive, finite cell size in m (got inf)"},
      {"--bin -inf", "--bin: must be a positive, finite cell size in m (got -inf)"},
      {"--bin 1e-9", "--bin: a bin of 1e-09 m makes"},
  };
  for (const auto& [args, expected] : map) {
    const CliRun r = run("map " + structure + " --out " + tmp("range_map.h5") + " " + args);
    EXPECT_EQ(r.code, 2) << args << ": " << r.out;
    EXPECT_NE(r.out.find(expected), std::string::npos) << args << ": " << r.out;
    EXPECT_FALSE(exists(tmp("range_map.h5"))) << args;
  }
}
