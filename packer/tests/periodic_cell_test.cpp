// `packer cell` through LIGGGHTS (fully periodic, 30 grains, a few seconds per cell) and the
// meshable-radii step on pairs worked out by hand.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "dem_test_util.hpp"
#include "gk/meshable_cell.hpp"
#include "gk/overlap.hpp"
#include "gk/packing.hpp"
#include "gk/pair.hpp"

namespace {

namespace fs = std::filesystem;
using gk_test::bin;
using gk_test::slurp;

// Grains 2k and 2k+1 form pair k along x, the pairs far apart in a 40 x 40 x 40 periodic box.
gk::Snapshot pairs_at(const std::vector<double>& distances, double r = 1.0) {
  gk::Snapshot s;
  s.container = gk::Domain::periodic_box(0, 40, 0, 40, 0, 40);
  for (size_t k = 0; k < distances.size(); ++k) {
    const double y = 5 + 10.0 * k;
    s.position.push_back({10, y, 20});
    s.position.push_back({10 + distances[k], y, 20});
    s.radius.push_back(r);
    s.radius.push_back(r);
    s.id.push_back(int64_t(2 * k + 1));
    s.id.push_back(int64_t(2 * k + 2));
  }
  return s;
}

TEST(MeshableCell, MovesEachPairToTheNearerLimitAndLeavesTheRestAlone) {
  const gk::MeshableLimits lim{0.03, 0.01};
  // r = 1, r_ij = 1. Pair 0: lens a = 0.01 (overlap d from a^2 = d (4 - d) / 4: d = 1.000025e-4),
  // closes to a = 1.05 * 0.03. Pair 1: gap 0.009, opens to 1.05 * 0.01 r_ij (0.0015 away, where a
  // neck of 0.0315 needs 0.010 more). Pair 2: neck a = 0.2, pair 3: gap 0.5, both untouched.
  const double d0 = 2 - 2 * (1 - std::sqrt(1 - 0.01 * 0.01));
  const double d2 = 2 * std::sqrt(1 - 0.2 * 0.2);
  gk::Snapshot s = pairs_at({d0, 2.009, d2, 2.5});
  ASSERT_NEAR(gk::lens_contact_radius(1, 1, gk::pair_overlap(1, 1, d0)), 0.01, 1e-12);
  EXPECT_EQ(gk::unmeshable_pairs(s, lim), 2u);
  const gk::MeshableReport rep = gk::make_meshable(s, lim);
  EXPECT_EQ(rep.pairs_moved, 2u);
  EXPECT_EQ(rep.sweeps, 2);  // one that moves, one that finds nothing
  EXPECT_EQ(rep.grains_changed, 4u);
  EXPECT_EQ(gk::unmeshable_pairs(s, lim), 0u);
  // Pair 0: equal radii r' with lens 0.0315 r_ij' = 0.0315 r'.
  EXPECT_DOUBLE_EQ(s.radius[0], s.radius[1]);
  EXPECT_NEAR(gk::lens_contact_radius(s.radius[0], s.radius[1], gk::pair_overlap(s.radius[0], s.radius[1], d0)) /
                  gk::effective_radius(s.radius[0], s.radius[1]),
              0.0315, 1e-9);
  // Pair 1: gap 0.0105 r' (r_ij' = r'), so 2.009 - 2 r' = 0.0105 r': r' = 2.009 / 2.0105.
  EXPECT_NEAR(s.radius[2], 2.009 / 2.0105, 1e-12);
  EXPECT_NEAR(rep.max_radius_change, 1 - 2.009 / 2.0105, 1e-12);
  for (size_t i = 4; i < 8; ++i) EXPECT_EQ(s.radius[i], 1.0) << i;
}

TEST(MeshableCell, RefusesLimitsOutsideTheirRange) {
  gk::Snapshot s = pairs_at({2.5});
  EXPECT_THROW(gk::make_meshable(s, {0.0, 0.01}), std::invalid_argument);
  EXPECT_THROW(gk::make_meshable(s, {0.03, 0.5}), std::invalid_argument);
}

struct Cell {
  gk::PackingFile file;
  std::string log;
};

Cell run_cell(const std::string& name, const std::string& args) {
  const fs::path dir = fs::temp_directory_path() / "gk_packer_cell";
  fs::create_directories(dir);
  const std::string out = (dir / (name + ".h5")).string();
  fs::remove(out);
  const std::string cmd = "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 " + bin() +
                          "/packer/packer cell --count 30 --overlap 5e-4 --meshable 0.03,0.01 " + args + " --out " + out +
                          " > " + out + ".log 2>&1";
  const int rc = std::system(cmd.c_str());
  Cell c;
  c.log = slurp(out + ".log");
  if (rc != 0) throw std::runtime_error("packer cell failed:\n" + c.log);
  c.file = gk::read_packing(out);
  return c;
}

TEST(PackerCell, JamsAFullyPeriodicCellWhosePackingFractionFallsWithFriction) {
  const Cell smooth = run_cell("mu0", "--friction 0 --seed 3");
  const Cell rough = run_cell("mu1", "--friction 1 --seed 3");
  double phi[2];
  int k = 0;
  for (const Cell* c : {&smooth, &rough}) {
    ASSERT_EQ(c->file.snapshots.size(), 2u) << c->log;
    const gk::Snapshot& jammed = c->file.snapshots[0];
    const gk::Snapshot& meshable = c->file.snapshots[1];
    EXPECT_EQ(jammed.label, "jammed");
    EXPECT_EQ(meshable.label, "meshable");
    const gk::Domain& d = jammed.container;
    ASSERT_TRUE(d.periodic(0) && d.periodic(1) && d.periodic(2) && !d.has_plates()) << d.describe();
    ASSERT_EQ(jammed.size(), 30u);
    // Jammed: several contacts per grain, the mean overlap at the target (compression stops
    // once it is reached; a rest that relaxes it below half is compressed again).
    const gk::OverlapStats st = gk::overlap_stats(jammed);
    EXPECT_GT(2.0 * st.contacts / 30, 3.0) << c->log;
    EXPECT_GE(st.mean_pair, 0.5 * 5e-4) << c->log;
    EXPECT_LT(st.mean_pair, 4 * 5e-4) << c->log;
    EXPECT_EQ(gk::unmeshable_pairs(meshable, {0.03, 0.01}), 0u);
    EXPECT_GT(gk::unmeshable_pairs(jammed, {0.03, 0.01}), 0u);  // the DEM alone would not mesh
    for (size_t i = 0; i < 30; ++i) {
      EXPECT_EQ(meshable.position[i], jammed.position[i]);
      EXPECT_LT(std::abs(meshable.radius[i] / jammed.radius[i] - 1), 0.01);
    }
    phi[k++] = gk::container_packing_fraction(jammed);
  }
  // Frictionless grains jam near random close packing, rough ones well below it.
  EXPECT_GT(phi[0], 0.60) << smooth.log;
  EXPECT_LT(phi[0], 0.68) << smooth.log;
  EXPECT_LT(phi[1], phi[0] - 0.02) << rough.log;
  EXPECT_GT(phi[1], 0.50) << rough.log;
  EXPECT_NE(slurp((fs::temp_directory_path() / "gk_packer_cell" / "mu0.in").string()).find("boundary p p p"),
            std::string::npos);
}

TEST(PackerCell, RefusesABadOptionByName) {
  const std::string cmd = bin() + "/packer/packer cell --count 1 --out /tmp/gk_cell_bad.h5 > /tmp/gk_cell_bad.log 2>&1";
  const int rc = std::system(cmd.c_str());
  EXPECT_EQ(WEXITSTATUS(rc), 2);
  EXPECT_NE(slurp("/tmp/gk_cell_bad.log").find("--count"), std::string::npos) << slurp("/tmp/gk_cell_bad.log");
  const std::string cmd2 = bin() + "/packer/packer cell --meshable 0.5,0.01 --out /tmp/gk_cell_bad.h5 > /tmp/gk_cell_bad.log 2>&1";
  EXPECT_EQ(WEXITSTATUS(std::system(cmd2.c_str())), 2);
  EXPECT_NE(slurp("/tmp/gk_cell_bad.log").find("--meshable"), std::string::npos) << slurp("/tmp/gk_cell_bad.log");
  EXPECT_FALSE(fs::exists("/tmp/gk_cell_bad.h5"));
}

}  // namespace

namespace {

TEST(PackerTile, RepeatsAPeriodicCellAndRefusesAWalledOne) {
  const fs::path dir = fs::temp_directory_path() / "gk_packer_tile";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string cell = (dir / "sc.h5").string(), tiled = (dir / "tiled.h5").string();
  const std::string packer = bin() + "/packer/packer";
  ASSERT_EQ(std::system((packer + " lattice --periodic --kind sc --n 3,3,3 --radius 1e-3 --gap 1e-5 --out " + cell +
                         " > /dev/null").c_str()),
            0);
  ASSERT_EQ(std::system((packer + " tile " + cell + " --n 2,1,3 --out " + tiled + " > /dev/null").c_str()), 0);
  const gk::Snapshot a = gk::read_snapshot(cell), b = gk::read_snapshot(tiled);
  ASSERT_EQ(b.size(), 6 * a.size());
  const gk::Vec3 la = a.container.lengths(), lb = b.container.lengths();
  EXPECT_DOUBLE_EQ(lb[0], 2 * la[0]);
  EXPECT_DOUBLE_EQ(lb[1], la[1]);
  EXPECT_DOUBLE_EQ(lb[2], 3 * la[2]);
  EXPECT_TRUE(b.container.periodic(0) && b.container.periodic(1) && b.container.periodic(2));
  // The last copy is the cell shifted by (1, 0, 2) periods; ids run 1..N.
  const size_t last = 5 * a.size();
  EXPECT_DOUBLE_EQ(b.position[last][0], a.position[0][0] + la[0]);
  EXPECT_DOUBLE_EQ(b.position[last][2], a.position[0][2] + 2 * la[2]);
  EXPECT_EQ(b.id.back(), int64_t(b.size()));
  EXPECT_NEAR(gk::container_packing_fraction(b), gk::container_packing_fraction(a), 1e-12);
  const std::string walled = (dir / "walled.h5").string();
  ASSERT_EQ(std::system((packer + " lattice --kind sc --n 2,2,2 --out " + walled + " > /dev/null").c_str()), 0);
  const std::string bad = packer + " tile " + walled + " --out " + (dir / "bad.h5").string() + " > " +
                          (dir / "bad.log").string() + " 2>&1";
  EXPECT_EQ(WEXITSTATUS(std::system(bad.c_str())), 2);
  EXPECT_NE(slurp((dir / "bad.log").string()).find("fully periodic"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir / "bad.h5"));
}

}  // namespace
