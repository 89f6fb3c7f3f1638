// No command may write over one of its inputs or write two outputs to one file: the shared
// check (gk::check_output_paths) on its own, then every writing command with every clash.
#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>

#include "cli_run.hpp"
#include "gk/error.hpp"
#include "gk/path_guard.hpp"

namespace fs = std::filesystem;

namespace {

std::string dir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  auto p = fs::path(::testing::TempDir()) / (std::string("gk_clash_") + info->name());
  fs::remove_all(p);
  fs::create_directories(p);
  return p.string();
}

void touch(const std::string& p, const std::string& text = "x\n") { std::ofstream(p) << text; }

// The message of the InputError the check throws ("" when it accepts).
std::string refusal(const std::vector<gk::NamedPath>& in, const std::vector<gk::NamedPath>& out) {
  try {
    gk::check_output_paths(in, out);
  } catch (const gk::InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(OutputPaths, SameSpellingDifferentSpellingSymlinkAndHardLinkAreOneFile) {
  const std::string d = dir();
  touch(d + "/in.h5");
  fs::create_symlink(d + "/in.h5", d + "/link.h5");
  fs::create_hard_link(d + "/in.h5", d + "/hard.h5");
  fs::create_directories(d + "/sub");
  for (const std::string& out : {d + "/in.h5", d + "/sub/../in.h5", d + "/./in.h5", d + "/link.h5", d + "/hard.h5"}) {
    const std::string m = refusal({{"packing", d + "/in.h5"}}, {{"--out", out}});
    EXPECT_NE(m.find("--out"), std::string::npos) << out << ": " << m;
    EXPECT_NE(m.find("packing"), std::string::npos) << out << ": " << m;
  }
  EXPECT_EQ(refusal({{"packing", d + "/in.h5"}}, {{"--out", d + "/new.h5"}}), "");
}

TEST(OutputPaths, OutputsThatDoNotExistYetCompareByResolvedParentAndName) {
  const std::string d = dir();
  fs::create_directories(d + "/real");
  fs::create_directory_symlink(d + "/real", d + "/alias");
  EXPECT_NE(refusal({}, {{"--out", d + "/real/r.json"}, {"--json", d + "/alias/r.json"}}).find("same file as the --out"),
            std::string::npos);
  EXPECT_NE(refusal({}, {{"--out", d + "/real/r.json"}, {"--json", d + "/real/../real/r.json"}}), "");
  // Parents that do not exist either: lexical comparison of the absolute path.
  EXPECT_NE(refusal({}, {{"--out", d + "/none/a"}, {"--json", d + "/none/./a"}}), "");
  EXPECT_EQ(refusal({}, {{"--out", d + "/real/r.h5"}, {"--json", d + "/real/r.json"}}), "");
  // A dangling symlink resolves to where the write would land.
  fs::create_symlink(d + "/real/target.json", d + "/dangling.json");
  EXPECT_NE(refusal({}, {{"--out", d + "/real/target.json"}, {"--json", d + "/dangling.json"}}), "");
}

TEST(OutputPaths, DirectoriesAndEmptyPaths) {
  const std::string d = dir();
  EXPECT_NE(refusal({}, {{"--out", d}}).find("is a directory"), std::string::npos);
  EXPECT_EQ(refusal({{"--config", ""}}, {{"--json", ""}, {"--out", d + "/x.h5"}}), "");
}

TEST(OutputPaths, SiblingNames) {
  EXPECT_EQ(gk::sibling_path("runs/a.h5", ".json"), "runs/a.json");
  EXPECT_EQ(gk::sibling_path("a.h5", ".xdmf"), "a.xdmf");
  EXPECT_EQ(gk::sibling_path("runs.v2/a", ".json"), "runs.v2/a.json");
  EXPECT_EQ(gk::sibling_path("runs/a.b.h5", ".run.json"), "runs/a.b.run.json");
}

// ---- every writing command, every clash ------------------------------------------------------

namespace {

using gk::test::bin;
using Ran = gk::test::RunResult;
using gk::test::run;

std::string slurp(const std::string& p) {
  std::ifstream f(p, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

// A hash of the contents of every regular file under `d` (symlinks by their target name).
std::map<std::string, size_t> snapshot_of(const std::string& d) {
  std::map<std::string, size_t> m;
  for (const auto& e : fs::recursive_directory_iterator(d)) {
    if (e.is_symlink()) m[e.path().string()] = std::hash<std::string>{}("-> " + fs::read_symlink(e.path()).string());
    else if (e.is_regular_file()) m[e.path().string()] = std::hash<std::string>{}(slurp(e.path().string()));
  }
  return m;
}

struct Clash {
  std::string args;      // the command after the binary, with {d} for the case directory
  std::string expected;  // substring of the refusal (names the option)
};

}  // namespace

TEST(OutputPaths, EveryWritingCommandRefusesEveryClashAndLeavesItsInputs) {
  const std::string d = dir();
  const std::string packer = bin("packer/packer"), thermal = bin("thermal/thermal"),
                    structure = bin("structure/structure"), gkpipe = bin("pipeline/gkpipe");
  // Valid inputs, made by the commands themselves.
  ASSERT_EQ(run(packer + " lattice --kind sc --n 3,3,6 --radius 1e-3 --gap -2e-6 --plate-gap -2e-6 --material SiO2 "
                         "--youngs-modulus 72e9 --poisson 0.17 --out " + d + "/P.h5").code, 0);
  ASSERT_EQ(run(structure + " analyse " + d + "/P.h5 --out " + d + "/S.h5").code, 0);
  ASSERT_EQ(run(thermal + " solve " + d + "/P.h5 --out " + d + "/R.h5").code, 0);
  ASSERT_EQ(run(structure + " correlate " + d + "/S.h5 " + d + "/R.h5 --out " + d + "/T.h5").code, 0);
  touch(d + "/C.toml", "[gas]\npressure = 1e3\n");
  touch(d + "/grains.csv", "0 0 0.001 0.001\n0 0 0.003 0.001\n");
  touch(d + "/run.in", "[run]\n");  // a TOML named like the script `packer run --out run.h5` writes
  fs::create_directories(d + "/db");
  fs::copy_file("configs/materials.toml", d + "/db/materials.toml");
  fs::copy_file("configs/gases.toml", d + "/db/gases.toml");
  fs::create_directories(d + "/case");
  fs::copy_file(d + "/R.json", d + "/case/thermal.json");
  touch(d + "/case/structure.json", "{}\n");
  fs::create_symlink(d + "/P.h5", d + "/P_link.h5");
  fs::copy_file(d + "/P.h5", d + "/Pj.json");  // a packing with an odd name: Pj.h5's sidecar
  fs::copy_file(d + "/R.json", d + "/R.run.json");

  const std::vector<std::pair<std::string, std::vector<Clash>>> commands = {
      {packer, {{"lattice --kind sc --n 2,2,2 --out {d}/L.xdmf", "--out"},
                {"import {d}/grains.csv --box -0.01,0.01,-0.01,0.01 --out {d}/grains.csv", "--out"},
                {"import {d}/grains.csv --box -0.01,0.01,-0.01,0.01 --out {d}/grains.xdmf", "XDMF beside --out"},
                {"run {d}/run.in --out {d}/run.h5", "LIGGGHTS script beside --out"},
                {"run {d}/R.run.json --out {d}/R.h5", "run sidecar beside --out"},
                {"heat-reference {d}/P.h5 --conductivity 1 --out {d}/P.h5", "--out"},
                {"heat-reference {d}/P.h5 --materials {d}/run.in --out {d}/run.h5", "LIGGGHTS script beside --out"}}},
      {thermal, {{"solve {d}/P.h5 --out {d}/P.h5", "--out"},
                 {"solve {d}/P.h5 --out {d}/P_link.h5", "--out"},
                 {"solve {d}/P.h5 --out {d}/R2.h5 --json {d}/P.h5", "--json"},
                 {"solve {d}/P.h5 --config {d}/C.toml --out {d}/C.toml", "--out"},
                 {"solve {d}/P.h5 --out {d}/R2.xdmf", "XDMF beside --out"},
                 {"solve {d}/P.h5 --out {d}/R2.h5 --json {d}/R2.xdmf", "--json"},
                 {"solve {d}/P.h5 --database {d}/db --out {d}/R2.h5 --json {d}/db/gases.toml", "--json"},
                 {"solve {d}/P.h5 --database {d}/db --out {d}/db/materials.h5 --json {d}/db/materials.toml", "--json"}}},
      {structure, {{"analyse {d}/P.h5 --out {d}/P.h5", "--out"},
                   {"analyse {d}/P.h5 --out {d}/S2.h5 --json {d}/P.h5", "--json"},
                   {"analyse {d}/P_link.h5 --out {d}/P.xdmf", "XDMF beside --out"},
                   {"map {d}/S.h5 --out {d}/S.h5", "--out"},
                   {"map {d}/S.h5 --out {d}/M.h5 --csv {d}/M.h5", "--csv"},
                   {"map {d}/S.h5 --out {d}/P.h5", "--out"},
                   {"map {d}/S.h5 --result {d}/R.h5 --field k_zz --out {d}/M.h5 --csv {d}/R.h5", "--csv"},
                   {"correlate {d}/S.h5 {d}/R.h5 --out {d}/S.h5", "--out"},
                   {"correlate {d}/S.h5 {d}/R.h5 --out {d}/R.h5", "--out"},
                   {"correlate {d}/S.h5 {d}/R.h5 --out {d}/T2.h5 --json {d}/S.h5", "--json"},
                   {"correlate {d}/S.h5 {d}/R.h5 --out {d}/S.xdmf", "XDMF beside --out"}}},
      {gkpipe, {{"scale-radii {d}/P.h5 --factor 0.99 --out {d}/P.h5", "--out"},
                {"scale-radii {d}/P.h5 --factor 0.99 --out {d}/P_link.h5", "--out"},
                {"scale-radii {d}/Pj.json --factor 0.99 --out {d}/Pj.h5", "JSON beside --out"},
                {"snapinfo {d}/P.h5 --out {d}/P.h5", "--out"},
                {"table --row c={d}/case --out {d}/case/thermal.json", "--out"},
                {"regress-merge --case c={d}/case --out {d}/case/structure.json", "--out"}}},
  };
  size_t n = 0;
  for (const auto& [exe, clashes] : commands)
    for (const auto& c : clashes) {
      std::string args = c.args;
      for (size_t at; (at = args.find("{d}")) != std::string::npos;) args.replace(at, 3, d);
      const auto before = snapshot_of(d);
      const Ran r = run(exe + " " + args);
      EXPECT_EQ(r.code, 2) << args << "\n" << r.output;
      EXPECT_NE(r.output.find("same file"), std::string::npos) << args << "\n" << r.output;
      EXPECT_NE(r.output.find(c.expected), std::string::npos) << args << "\n" << r.output;
      EXPECT_EQ(snapshot_of(d), before) << args << ": files changed";
      ++n;
    }
  EXPECT_EQ(n, 32u);
}
