// `packer run` with container.kind = "periodic-box" through LIGGGHTS on 2 ranks (LIGGGHTS
// `boundary p p f`, 300 grains, about 10 s): the grains stay inside the period, and contacts across
// the periodic faces are real DEM contacts, resolved like the others.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "dem_test_util.hpp"
#include "gk/neighbour_query.hpp"
#include "gk/packing.hpp"

namespace {

namespace fs = std::filesystem;

using gk_test::bin;
using gk_test::edit;
using gk_test::slurp;


TEST(PackerPeriodicBox, GrainsStayInThePeriodAndTouchAcrossItsFaces) {
  const fs::path dir = fs::temp_directory_path() / "gk_packer_periodic";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::string t = slurp("configs/packer/small.toml");
  t = edit(t, "kind = \"box\"", "kind = \"periodic-box\"");
  t = edit(t, "count = 3000", "count = 300");
  t = edit(t, "size_x = 0.0322", "size_x = 0.0138");  // 6 d
  t = edit(t, "size_y = 0.0322", "size_y = 0.0138");
  t = edit(t, "height = 0.050", "height = 0.030");
  t = edit(t, "durations = [0.4]", "durations = [0.1]");
  t = edit(t, "materials = \"../materials.toml\"", "materials = \"" + fs::absolute("configs/materials.toml").string() + "\"");
  const fs::path cfg = dir / "periodic.toml";
  std::ofstream(cfg) << t;
  const std::string out = (dir / "periodic.h5").string();
  const std::string cmd = "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 mpirun --oversubscribe -np 2 " +
                          bin() + "/packer/packer run " + cfg.string() + " --out " + out + " > " + out + ".log 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << slurp(out + ".log");
  EXPECT_NE(slurp(dir / "periodic.in").find("boundary p p f"), std::string::npos);
  const gk::PackingFile f = gk::read_packing(out);
  ASSERT_EQ(f.snapshots.size(), 3u);  // settled, compressed, vibrated_0.10s
  for (const gk::Snapshot& s : f.snapshots) {
    const gk::Domain& d = s.container;
    ASSERT_TRUE(d.periodic(0) && d.periodic(1) && d.has_plates()) << s.label;
    ASSERT_EQ(s.size(), 300u);
    size_t contacts = 0, across = 0;
    double worst_across = 0, worst_inside = 0;
    const gk::NeighbourQuery q(d, s.position, 2.0 * s.radius.front());
    gk::for_each_pair_within(q, 2.0 * s.radius.front(), [&](size_t i, size_t j, const gk::Vec3&, double d2) {
      const double overlap = (s.radius[i] + s.radius[j] - std::sqrt(d2)) / (2 * s.radius[i]);
      if (overlap <= 0) return;
      ++contacts;
      const bool crosses = std::abs(s.position[j][0] - s.position[i][0]) > 0.5 * d.lengths()[0] ||
                           std::abs(s.position[j][1] - s.position[i][1]) > 0.5 * d.lengths()[1];
      double& worst = crosses ? worst_across : worst_inside;
      worst = std::max(worst, overlap);
      across += crosses;
    });
    for (const gk::Vec3& p : s.position) {
      EXPECT_GE(p[0], d.x_min) << s.label;
      EXPECT_LT(p[0], d.x_max) << s.label;
      EXPECT_GE(p[1], d.y_min) << s.label;
      EXPECT_LT(p[1], d.y_max) << s.label;
    }
    // A 6 d period: about a third of the grains lie within one diameter of a face, so about a
    // fifth of the contacts cross one. A walled box would have none.
    EXPECT_GT(across, contacts / 10) << s.label << ": " << across << " of " << contacts;
    // The DEM resolved them: no cross-face pair overlaps by more than 1 % of d, or much more
    // than the worst pair inside the period.
    EXPECT_LT(worst_across, 0.01) << s.label;
    EXPECT_LT(worst_across, 2 * worst_inside + 1e-3) << s.label;
  }
}

}  // namespace
