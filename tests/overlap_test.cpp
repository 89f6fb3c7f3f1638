// The one overlap limit of io, on its own and through every stage's command line.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "cli_run.hpp"
#include "gk/error.hpp"
#include "gk/h5.hpp"
#include "gk/lattice.hpp"
#include "gk/overlap.hpp"

namespace fs = std::filesystem;
using gk::test::bin;
using gk::test::run;

TEST(Overlap, SharesOfTheSmallerDiameterByHand) {
  EXPECT_NEAR(gk::pair_overlap_share(1.0, 1.0, 1.9), 0.05, 1e-15);   // 0.1 of a diameter of 2
  EXPECT_NEAR(gk::pair_overlap_share(1.0, 3.0, 3.8), 0.1, 1e-15);   // 0.2 of the smaller diameter
  EXPECT_NEAR(gk::plate_overlap_share(2.0, 1.6), 0.1, 1e-15);      // 0.4 into the plate of a diameter 4
  EXPECT_LT(gk::pair_overlap_share(1.0, 1.0, 2.5), 0);             // a gap
}

TEST(Overlap, TheLimitNamesTheGrainsAndTheShare) {
  const gk::OverlapLimit limit;  // 5 %
  EXPECT_NO_THROW(gk::check_overlap_share(limit, "p.h5", 3, 4, 0.05));
  try {
    gk::check_overlap_share(limit, "p.h5", 3, 4, 0.0512);
    ADD_FAILURE();
  } catch (const gk::InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("p.h5: position/radius: grain id 3 overlaps grain id 4 by 5.12 % of the "
                                          "smaller diameter, more than the 5 %", 0), 0u) << e.what();
  }
  EXPECT_NO_THROW(gk::check_overlap_share({0.05, true}, "p.h5", 3, 4, 0.9));
  // A lattice with 10 % overlaps: the worst pair is named.
  gk::LatticeSpec spec;
  spec.radius = 1e-3;
  spec.gap = -2e-4;
  spec.nx = spec.ny = spec.nz = 3;
  const gk::Snapshot s = gk::make_lattice(spec);
  const gk::OverlapStats st = gk::overlap_stats(s);
  EXPECT_NEAR(st.max_pair, 0.1, 1e-12);
  EXPECT_THROW(gk::check_overlaps(s, {}, "lattice"), gk::InputError);
  EXPECT_NO_THROW(gk::check_overlaps(s, {0.11, false}, "lattice"));
}

TEST(Overlap, EveryStageRefusesLargeOverlapsUnlessTheRunOptsIn) {
  const fs::path d = fs::path(::testing::TempDir()) / "gk_overlap_cli";
  fs::remove_all(d);
  fs::create_directories(d);
  const std::string P = (d / "P.h5").string();
  const std::string lattice = bin("packer/packer") + " lattice --kind sc --n 4,4,6 --radius 1e-3 --gap -2e-4 "
                              "--plate-gap -1e-6 --material SiO2 --youngs-modulus 72e9 --poisson 0.17 --out " + P;
  auto refused = [](const gk::test::RunResult& r) {
    return r.code == 2 && r.output.find("overlaps grain id") != std::string::npos &&
           r.output.find("by 10 % of the smaller diameter, more than the 5 %") != std::string::npos;
  };
  EXPECT_TRUE(refused(run(lattice))) << run(lattice).output;
  EXPECT_FALSE(fs::exists(P));
  ASSERT_EQ(run(lattice + " --allow-overlap").code, 0);
  std::ofstream(d / "grains.csv") << "0 0 0.001 0.001\n0 0 0.0028 0.001\n";  // 10 % overlap
  const std::string imp = bin("packer/packer") + " import " + (d / "grains.csv").string() +
                          " --box -0.01,0.01,-0.01,0.01 --out " + (d / "I.h5").string();
  EXPECT_TRUE(refused(run(imp))) << run(imp).output;
  EXPECT_EQ(run(imp + " --max-overlap 0.2").code, 0);

  const std::string solve = bin("thermal/thermal") + " solve " + P + " --out " + (d / "R.h5").string();
  EXPECT_TRUE(refused(run(solve))) << run(solve).output;
  EXPECT_FALSE(fs::exists(d / "R.h5"));
  const auto allowed = run(solve + " --allow-overlap");
  ASSERT_EQ(allowed.code, 0) << allowed.output;
  {
    gk::h5::Handle f = gk::h5::open_read((d / "R.h5").string());
    gk::h5::Handle pg = gk::h5::open_group(f.id(), "provenance");
    EXPECT_NE(gk::h5::get_string(pg.id(), "config_text").value_or("").find("allow_overlap = true"), std::string::npos);
  }
  EXPECT_EQ(run(solve + " --set packing.max_overlap=0.11").code, 0);

  const std::string analyse = bin("structure/structure") + " analyse " + P + " --out " + (d / "S.h5").string();
  EXPECT_TRUE(refused(run(analyse))) << run(analyse).output;
  EXPECT_FALSE(fs::exists(d / "S.h5"));
  EXPECT_EQ(run(analyse + " --allow-overlap").code, 0);
  EXPECT_EQ(run(analyse + " --max-overlap 2").code, 2);
}
