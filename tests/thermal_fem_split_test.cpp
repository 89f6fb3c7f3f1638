// Issue 21: the light `thermal` loads no FEM library (nor hypre / Open MPI); `thermal unit` and
// `thermal chi-table` run in thermal-fem (by execv) and print exactly what thermal-fem prints.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <regex>
#include <string>

#include "cli_run.hpp"

namespace fs = std::filesystem;

namespace {

using gk::test::bin;
using gk::test::run;
using gk::test::RunResult;

// Shared libraries of the FEM stack: gmsh, GetFEM, OpenCASCADE (TKernel is its base), FLTK.
const char* const kFemLibraries[] = {"libgmsh", "libgetfem", "libTKernel", "libfltk"};

// Wall times differ from run to run, and the last digits of a solve (threaded BLAS sums in any
// order); the rest must not: times masked, numbers rounded to 8 significant digits.
std::string comparable(const std::string& s) {
  static const std::regex times(R"re(("(seconds|mesh_s|solve_s)":)[-+0-9.eE]+|(time )[0-9.]+( s))re");
  const std::string masked = std::regex_replace(s, times, "$1$3T$4");
  static const std::regex number(R"re([-+]?[0-9]+\.[0-9]+([eE][-+]?[0-9]+)?)re");
  std::string out;
  auto last = masked.cbegin();
  for (std::sregex_iterator it(masked.begin(), masked.end(), number), end; it != end; ++it) {
    out.append(last, (*it)[0].first);
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.8g", std::stod(it->str()));
    out += buf;
    last = (*it)[0].second;
  }
  return out.append(last, masked.cend());
}

}  // namespace

TEST(FemSplit, LightThermalLoadsNoFemLibrary) {
  const RunResult thermal = run("ldd " + bin("thermal/thermal"));
  ASSERT_EQ(thermal.code, 0) << thermal.output;
  const RunResult fem = run("ldd " + bin("thermal/thermal-fem"));
  ASSERT_EQ(fem.code, 0) << fem.output;
  for (const char* lib : kFemLibraries) {
    EXPECT_EQ(thermal.output.find(lib), std::string::npos) << "thermal loads " << lib << ":\n" << thermal.output;
    EXPECT_NE(fem.output.find(lib), std::string::npos) << "thermal-fem does not load " << lib << " (the check is stale)";
  }
}

// hypre and Open MPI come with the amg module, loaded on the first amg solve (the solve itself is
// tested in thermal_network_test: Network.CholmodAmgAndPcgAgree).
TEST(FemSplit, LightThermalLoadsNoAmgLibraryUntilAsked) {
  const RunResult thermal = run("ldd " + bin("thermal/thermal"));
  const RunResult amg = run("ldd " + bin("thermal/libgk_amg.so"));
  ASSERT_EQ(amg.code, 0) << amg.output;
  for (const char* lib : {"libHYPRE", "libmpi"}) {
    EXPECT_EQ(thermal.output.find(lib), std::string::npos) << "thermal loads " << lib << ":\n" << thermal.output;
    EXPECT_NE(amg.output.find(lib), std::string::npos) << "the amg module does not load " << lib;
  }
}

TEST(FemSplit, HelpListsTheFemCommands) {
  const RunResult r = run(bin("thermal/thermal") + " --help");
  ASSERT_EQ(r.code, 0) << r.output;
  for (const char* line : {"\n  unit ", "\n  chi-table "}) EXPECT_NE(r.output.find(line), std::string::npos) << r.output;
}

TEST(FemSplit, ForwardedUnitPrintsWhatThermalFemPrints) {
  const std::string args = " unit --alpha 10 --contact-radius 0.02 --max-refinements 1 --tolerance 0.5 --neck-size 0.02";
  // thermal-fem run under the name thermal, as the forwarder runs it (argv unchanged).
  const std::string thermal = bin("thermal/thermal");
  const RunResult direct = run("bash -c 'exec -a " + thermal + " " + bin("thermal/thermal-fem") + args + "'");
  const RunResult forwarded = run(thermal + args);
  ASSERT_EQ(direct.code, 0) << direct.output;
  ASSERT_EQ(forwarded.code, 0) << forwarded.output;
  EXPECT_NE(forwarded.output.find("H_FEM / (dT k_s r_c)"), std::string::npos) << forwarded.output;
  EXPECT_EQ(comparable(forwarded.output), comparable(direct.output));

  // Errors and help too, to the letter.
  for (const std::string bad : {" unit --alpha 10", " chi-table --out /nonexistent-dir/x.h5", " unit --help",
                                " chi-table --gaps x --out y.h5"}) {
    const RunResult d = run("bash -c 'exec -a " + thermal + " " + bin("thermal/thermal-fem") + bad + "'");
    const RunResult f = run(thermal + bad);
    EXPECT_EQ(f.code, d.code) << bad;
    EXPECT_EQ(f.output, d.output) << bad;
  }
}

TEST(FemSplit, MissingThermalFemIsANamedErrorWithExitTwo) {
  const fs::path dir = fs::path(::testing::TempDir()) / "gk_fem_split_alone";
  fs::remove_all(dir);
  fs::create_directories(dir);
  fs::copy_file(bin("thermal/thermal"), dir / "thermal");
  fs::permissions(dir / "thermal", fs::perms::owner_all);
  const RunResult r = run((dir / "thermal").string() + " unit --alpha 10 --gap 0.01");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("error: thermal unit runs in thermal-fem, expected beside thermal at " +
                          (fs::canonical(dir) / "thermal-fem").string()),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("(fix: "), std::string::npos) << r.output;
  const RunResult help = run((dir / "thermal").string() + " --help");  // the rest works without it
  EXPECT_EQ(help.code, 0) << help.output;
  fs::remove_all(dir);
}

// thermal-fem cell's named values come from one table each: a wrong one is refused with exit 2,
// naming the option and every value, before any packing is read.
TEST(FemSplit, CellRefusesUnknownNamedValues) {
  const struct {
    const char *option, *names;
  } cases[] = {{"--method", "auto, mirror or periodic"}, {"--mesher", "delaunay or hxt"}, {"--geometry", "curved or straight"}};
  for (const auto& c : cases) {
    const RunResult r = run(bin("thermal/thermal-fem") + " cell missing.h5 " + c.option + " bent");
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_NE(r.output.find(std::string(c.option) + ": unknown value 'bent' (fix: use " + c.names + ")"),
              std::string::npos)
        << r.output;
  }
}
