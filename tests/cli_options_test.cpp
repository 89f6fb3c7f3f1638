// Option values that are not plain numbers in SI units are refused by every CLI with exit 2 and
// a message naming the option — never truncated ("1mm" read as 1) or accepted.
#include <gtest/gtest.h>

#include <fstream>

#include "cli_run.hpp"

using gk::test::bin;
using gk::test::run;

TEST(CliOptions, UnitSuffixesAndOutOfRangeNumbersAreRefused) {
  const std::string out = ::testing::TempDir() + "gk_cli_options.h5";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"packer/packer lattice --radius 1mm --out " + out, "--radius: '1mm' is not a number (values are in m, without a unit suffix)"},
      {"packer/packer lattice --radius -1 --out " + out, "--radius: '-1' must be > 0 m"},
      {"packer/packer lattice --radius 1e-3 --youngs-modulus 5MPa --out " + out, "--youngs-modulus: '5MPa' is not a number"},
      {"packer/packer lattice --radius 1e-3 --max-overlap 2 --out " + out, "--max-overlap"},
      // issue 21: ended in std::bad_alloc (exit 1) after filling memory
      {"packer/packer lattice --n 100000,100000,100000 --out " + out,
       "lattice.n: 100000 x 100000 x 100000 cells makes 1e+15 grains, more than the 1e+07 a lattice may have"},
      {"packer/packer lattice --kind fcc --n 136,136,136 --out " + out, "makes 1.01e+07 grains"},
      // issue 21 (non-finite input named as such): NaN was "overlap larger than a diameter",
      // inf "NaN or infinite coordinate (row 0)" without the option, --cylinder nan or 0 a box
      {"packer/packer lattice --gap nan --out " + out, "--gap: 'nan' is not a number (values are in m"},
      {"packer/packer lattice --plate-gap inf --out " + out, "--plate-gap: 'inf' is not a number"},
      {"packer/packer lattice --cylinder nan --out " + out, "--cylinder: 'nan' is not a number"},
      {"packer/packer lattice --cylinder 0 --out " + out, "--cylinder: '0' must be > 0 m"},
      {"packer/packer import data/external/box_1mm_pebbles_FFSN1_05.dat --scale 1e-3 --box 0,1,0,1 --z-bottom nan --out " + out,
       "--z-bottom: 'nan' is not a number"},
      {"packer/packer import data/external/box_1mm_pebbles_FFSN1_05.dat --scale 1e-3 --cylinder 0.01 --center 0,inf --out " + out,
       "--center: 'inf' is not a number"},
      {"packer/packer import data/external/box_1mm_pebbles_FFSN1_05.dat --scale 1e-3mm --box 0,1,0,1 --out " + out, "--scale: '1e-3mm' is not a number"},
      {"thermal/thermal solve x.h5 --pressures 10,1bar --out " + out, "Could not convert: --pressures = 10,1bar"},
      {"structure/structure analyse data/regression/fcc_lattice.h5 --threshold 0.7x --out " + out, "--threshold"},
      {"pipeline/gkpipe zs --ks 1.2W --kg 0.026 --phi 0.6", "--ks"},
      {"packer/packer run configs/packer/small.toml --seed -3 --out " + out, "--seed"},
      {"packer/packer run configs/packer/small.toml --seed 2.5 --out " + out, "--seed"},
      {"structure/structure analyse data/regression/fcc_lattice.h5 --ordered-s6 0 --out " + out, "--ordered-s6"},
      // issue 21: --bin 0 was taken as "the default"; refused before the input is read
      {"structure/structure map data/regression/fcc_lattice.h5 --bin 0 --out " + out, "--bin: must be a positive, finite cell size in m (got 0)"},
  };
  for (const auto& [args, expected] : cases) {
    const auto r = run(bin(args));
    EXPECT_EQ(r.code, 2) << args << "\n" << r.output;
    EXPECT_NE(r.output.find("error: "), std::string::npos) << args << "\n" << r.output;
    EXPECT_NE(r.output.find(expected), std::string::npos) << args << "\n" << r.output;
  }
}

// Issue 21: a NaN or infinite coordinate in an imported table or dump is named as a
// non-finite coordinate with its file and line (was "input: position: ..." from the neighbour
// search, without the file); a radius of inf ended in exit 1; a grain at z = 1e300 made the
// neighbour grid overflow (std::length_error, exit 1).
TEST(CliImport, NonFiniteRowsAreNamedWithFileAndLine) {
  const std::string csv = ::testing::TempDir() + "gk_nonfinite.csv", out = ::testing::TempDir() + "gk_nonfinite.h5";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"0.003 nan 0.001 0.001", csv + ": line 3: non-finite coordinate y = nan (grain 2)"},
      {"0.003 0.001 -inf 0.001", csv + ": line 3: non-finite coordinate z = -inf (grain 2)"},
      {"0.003 0.001 0.001 inf", csv + ": line 3: radius inf is not a positive finite number (grain 2)"},
  };
  for (const auto& [row, expected] : cases) {
    std::ofstream(csv) << "x y z r\n0.001 0.001 0.001 0.001\n" << row << "\n";
    const auto r = run(bin("packer/packer import " + csv + " --box 0,0.004,0,0.004 --out " + out));
    EXPECT_EQ(r.code, 2) << row << "\n" << r.output;
    EXPECT_NE(r.output.find("error: " + expected), std::string::npos) << row << "\n" << r.output;
  }
  // Finite but absurd: one grain 1e300 m up stretches the derived container; the overlap
  // search must finish (it now coarsens its grid) and name what it finds: the top plate,
  // 1e300 + r = 1e300, cuts through that grain.
  std::ofstream(csv) << "x y z r\n0.001 0.001 0.001 0.001\n0.003 0.001 1e300 0.001\n";
  const auto far = run(bin("packer/packer import " + csv + " --box 0,0.004,0,0.004 --out " + out));
  EXPECT_EQ(far.code, 2) << far.output;
  EXPECT_NE(far.output.find("grain id 2 overlaps the top plate by 50 %"), std::string::npos) << far.output;
}

// A LIGGGHTS dump of a `boundary p p f` run carries its container: import takes the periodic box
// from it and refuses a --box that would put walls where the simulation had none.
TEST(CliImport, PeriodicDumpBoxIsTheContainer) {
  const std::string dump = ::testing::TempDir() + "gk_periodic.dump", out = ::testing::TempDir() + "gk_periodic.h5";
  std::ofstream(dump) << "ITEM: TIMESTEP\n10\nITEM: NUMBER OF ATOMS\n2\nITEM: BOX BOUNDS pp pp ff\n0 10\n-5 5\n0 20\n"
                         "ITEM: ATOMS id type x y z radius\n1 1 0.5 0 1 1\n2 1 8.5 0 1 1\n";
  const auto refused = run(bin("packer/packer import " + dump + " --scale 1e-3 --box 0,0.01,-0.005,0.005 --out " + out));
  EXPECT_EQ(refused.code, 2) << refused.output;
  EXPECT_NE(refused.output.find("drop --cylinder/--box"), std::string::npos) << refused.output;
  const auto ok = run(bin("packer/packer import " + dump + " --scale 1e-3 --out " + out));
  ASSERT_EQ(ok.code, 0) << ok.output;
  // The two grains touch across the x faces; a walled box would have no such contact.
  EXPECT_NE(ok.output.find("periodic-box 10x10"), std::string::npos) << ok.output;
}
