// Option values that are not plain numbers in SI units are refused by every CLI with exit 2 and
// a message naming the option — never truncated ("1mm" read as 1) or accepted.
#include <gtest/gtest.h>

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
      {"packer/packer import data/external/box_1mm_pebbles_FFSN1_05.dat --scale 1e-3mm --box 0,1,0,1 --out " + out, "--scale: '1e-3mm' is not a number"},
      {"thermal/thermal solve x.h5 --pressures 10,1bar --out " + out, "Could not convert: --pressures = 10,1bar"},
      {"structure/structure analyse data/regression/fcc_lattice.h5 --threshold 0.7x --out " + out, "--threshold"},
      {"pipeline/gkpipe zs --ks 1.2W --kg 0.026 --phi 0.6", "--ks"},
      {"packer/packer run configs/packer/small.toml --seed -3 --out " + out, "--seed"},
      {"packer/packer run configs/packer/small.toml --seed 2.5 --out " + out, "--seed"},
      {"structure/structure analyse data/regression/fcc_lattice.h5 --ordered-s6 0 --out " + out, "--ordered-s6"},
  };
  for (const auto& [args, expected] : cases) {
    const auto r = run(bin(args));
    EXPECT_EQ(r.code, 2) << args << "\n" << r.output;
    EXPECT_NE(r.output.find("error: "), std::string::npos) << args << "\n" << r.output;
    EXPECT_NE(r.output.find(expected), std::string::npos) << args << "\n" << r.output;
  }
}
