// `packer run` on the small config, end to end through LIGGGHTS on 2 MPI ranks: geometry,
// overlaps, plate pressure, packing fraction, the effect of vibration, and determinism.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "gk/h5.hpp"
#include "gk/heat_reference.hpp"
#include "dem_test_util.hpp"
#include "gk/packing.hpp"
#include "gk/run_checks.hpp"

namespace {

namespace fs = std::filesystem;

using gk_test::bin;
using gk_test::slurp;

// Runs `packer run` and returns its exit code; output goes to LOG.
int packer_run(const std::string& config, const std::string& out, int ranks) {
  // OpenMPI refuses root without these (everything runs as root on the project's machines).
  const std::string cmd = std::string("OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 ") +
                          (ranks > 1 ? "mpirun --oversubscribe -np " + std::to_string(ranks) + " " : std::string()) +
                          bin() + "/packer/packer run " + config + " --out " + out + " > " + out + ".log 2>&1";
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

class SmallRun : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // ctest runs the DEM once (fixture packer_run_small) and passes its output; alone, run it here.
    const std::string shared = bin() + "/packer_test_runs/small.h5";
    if (fs::exists(shared)) {
      out_ = shared;
      dir_ = fs::path(out_).parent_path();
      rc_ = 0;
    } else {
      dir_ = fs::temp_directory_path() / "gk_packer_run_test";
      fs::remove_all(dir_);
      fs::create_directories(dir_);
      out_ = (dir_ / "small.h5").string();
      rc_ = packer_run("configs/packer/small.toml", out_, 2);
    }
    if (rc_ == 0) {
      file_ = gk::read_packing(out_);
      facts_ = nlohmann::json::parse(slurp(sibling(".run.json")));
    }
  }
  void SetUp() override { ASSERT_EQ(rc_, 0) << slurp(out_ + ".log"); }
  static std::string sibling(const std::string& suffix) {
    return out_.substr(0, out_.size() - 3) + suffix;  // X.h5 -> X<suffix>
  }

  const gk::Snapshot& snap(const std::string& label) {
    for (const auto& s : file_.snapshots)
      if (s.label == label) return s;
    ADD_FAILURE() << "no snapshot " << label;
    return file_.snapshots.front();
  }
  // Every snapshot that was compressed to the target load (all but "settled").
  std::vector<const gk::Snapshot*> loaded() {
    std::vector<const gk::Snapshot*> v;
    for (const auto& s : file_.snapshots)
      if (s.label != "settled") v.push_back(&s);
    return v;
  }

  static fs::path dir_;
  static std::string out_;
  static int rc_;
  static gk::PackingFile file_;
  static nlohmann::json facts_;
};
fs::path SmallRun::dir_;
std::string SmallRun::out_;
int SmallRun::rc_ = -1;
gk::PackingFile SmallRun::file_;
nlohmann::json SmallRun::facts_;

TEST_F(SmallRun, WritesSettledCompressedAndVibratedSnapshotsWithProvenance) {
  ASSERT_EQ(file_.snapshots.size(), 3u);
  EXPECT_EQ(file_.snapshots[0].label, "settled");
  EXPECT_EQ(file_.snapshots[1].label, "compressed");
  EXPECT_EQ(file_.snapshots[2].label, "vibrated_0.40s");
  EXPECT_EQ(file_.provenance.mpi_ranks, 2);
  EXPECT_EQ(file_.provenance.generator, "packer run");
  // The LIGGGHTS script is in provenance and beside the HDF5 file.
  EXPECT_NE(file_.provenance.config_text.find("mesh/surface/stress/servo"), std::string::npos);
  const std::string script = slurp(sibling(".in"));
  ASSERT_FALSE(script.empty());
  EXPECT_NE(script.find("fix gk_ins all insert/pack"), std::string::npos);
  EXPECT_NE(script.find("wiggle amplitude"), std::string::npos);
  for (const auto& s : file_.snapshots) EXPECT_EQ(s.size(), 3000u) << s.label;
  // The soft modulus for the free state, the stiff (real) one for the loaded snapshots.
  EXPECT_DOUBLE_EQ(snap("settled").dem.youngs_modulus, 5e6);
  for (const auto* s : loaded()) EXPECT_DOUBLE_EQ(s->dem.youngs_modulus, 63e9) << s->label;
}

TEST_F(SmallRun, EveryGrainIsInsideTheContainer) {
  for (const auto& s : file_.snapshots)
    for (size_t i = 0; i < s.size(); ++i) {
      const double r = s.radius[i], tol = 0.01 * 2 * r;  // contact overlap allowed
      EXPECT_GE(s.container.lateral_clearance(s.position[i]), r - tol) << s.label << " grain " << s.id[i];
      EXPECT_GE(s.position[i][2] - s.container.z_bottom, r - tol) << s.label << " grain " << s.id[i];
      EXPECT_GE(s.container.z_top - s.position[i][2], r - tol) << s.label << " grain " << s.id[i];
    }
}

TEST_F(SmallRun, LargestOverlapOfLoadedSnapshotsIsBelowOnePercentOfDiameter) {
  for (const auto* s : loaded()) {
    const gk::OverlapStats o = gk::overlap_stats(*s);
    EXPECT_LT(o.max_pair, 0.01) << s->label;
    EXPECT_LT(o.max_plate, 0.01) << s->label;
    EXPECT_GT(o.contacts, s->size()) << s->label;  // a loaded packing is connected: > 2 contacts per grain
  }
}

// The plate pressure from the grain positions alone: Hertz force of every grain pressing into the
// top plate (grain-wall: R* = r, 1/E* = 2 (1 - nu^2) / E) over the cross-section.
double hertz_plate_pressure(const gk::Snapshot& s) {
  const double nu = s.dem.poisson_ratio, e_star = s.dem.youngs_modulus / (2 * (1 - nu * nu));
  double force = 0;
  for (size_t i = 0; i < s.size(); ++i) {
    const double delta = s.radius[i] - (s.container.z_top - s.position[i][2]);
    if (delta > 0) force += 4.0 / 3.0 * e_star * std::sqrt(s.radius[i]) * std::pow(delta, 1.5);
  }
  return force / s.container.cross_section();
}

TEST_F(SmallRun, PlatePressureIsAtTheTargetWithinFivePercent) {
  ASSERT_TRUE(facts_.contains("snapshots"));
  for (const auto& f : facts_["snapshots"]) {
    if (f["label"] == "settled") continue;
    const double target = f["target_pressure"];
    EXPECT_NEAR(f["pressure"].get<double>(), target, 0.05 * target) << f["label"];
    // Independently of LIGGGHTS' servo reading, from the written positions.
    EXPECT_NEAR(hertz_plate_pressure(snap(f["label"])), target, 0.05 * target) << f["label"];
  }
}

// Random packing (0.57-0.66 for mono-disperse spheres in a box): the container fraction (grain
// volume over box cross-section x plate gap) and, denser, the fraction away from walls and plates.
TEST_F(SmallRun, PackingFractionIsInTheRandomPackingRange) {
  for (const auto* s : loaded()) {
    const double d = 2 * s->radius[0];
    const double phi = gk::container_packing_fraction(*s);
    EXPECT_GE(phi, 0.57) << s->label;
    EXPECT_LE(phi, 0.66) << s->label;
    const double phi_in = gk::interior_packing_fraction(*s, d);
    EXPECT_GE(phi_in, 0.57) << s->label;
    EXPECT_LE(phi_in, 0.66) << s->label;
    EXPECT_LT(phi, phi_in) << s->label;  // the wall layers are looser, never denser
  }
}

// Mean Voronoi fraction and bond order of the interior grains, from the structure stage's CLI.
nlohmann::json structure_summary(const std::string& packing, const std::string& snapshot, const fs::path& dir) {
  const std::string out = (dir / ("structure_" + snapshot)).string();
  const std::string cmd = bin() + "/structure/structure analyse " + packing + " --snapshot " + snapshot + " --out " +
                          out + ".h5 --json " + out + ".json > " + out + ".log 2>&1";
  if (std::system(cmd.c_str()) != 0) throw std::runtime_error("structure analyse failed: " + slurp(out + ".log"));
  return nlohmann::json::parse(slurp(out + ".json"));
}

TEST_F(SmallRun, VibrationChangesThePacking) {
  const gk::Snapshot& before = snap("compressed");
  const gk::Snapshot& after = snap("vibrated_0.40s");
  ASSERT_EQ(before.size(), after.size());
  double mean_disp = 0;
  for (size_t i = 0; i < before.size(); ++i) {
    ASSERT_EQ(before.id[i], after.id[i]);
    double d2 = 0;
    for (int k = 0; k < 3; ++k) d2 += std::pow(after.position[i][k] - before.position[i][k], 2);
    mean_disp += std::sqrt(d2) / (2 * before.radius[i]);
  }
  mean_disp /= before.size();
  EXPECT_GT(mean_disp, 0.05);  // grains moved by more than 5 % of a diameter on average
  // and the bed got denser and more ordered (paper Fig. 5): container fraction, mean phi_V, S6
  EXPECT_GT(gk::container_packing_fraction(after), gk::container_packing_fraction(before));
  const nlohmann::json b = structure_summary(out_, "compressed", dir_);
  const nlohmann::json a = structure_summary(out_, "vibrated_0.40s", dir_);
  EXPECT_GT(a["grains_interior"].get<int>(), 1000);
  EXPECT_GT(a["mean_phi_V"].get<double>(), b["mean_phi_V"].get<double>() + 0.005);
  EXPECT_GT(a["mean_S6"].get<double>(), b["mean_S6"].get<double>());
  // The packer's own per-snapshot S6 and phi_V (X.run.json) are the structure stage's, exactly.
  for (const auto& f : facts_["snapshots"]) {
    const nlohmann::json& st = f["label"] == "compressed" ? b : f["label"] == "vibrated_0.40s" ? a : nlohmann::json();
    if (st.is_null()) continue;
    EXPECT_EQ(f["mean_S6"].get<double>(), st["mean_S6"].get<double>()) << f["label"];
    EXPECT_EQ(f["mean_phi_V"].get<double>(), st["mean_phi_V"].get<double>()) << f["label"];
    EXPECT_EQ(f["interior_grains"].get<int>(), st["grains_interior"].get<int>()) << f["label"];
  }
  EXPECT_EQ(facts_["vibration"]["stop"], "durations");
}

TEST_F(SmallRun, RerunOnTheSameRanksGivesIdenticalPositions) {
  const std::string again = sibling("_again.h5");
  ASSERT_EQ(packer_run("configs/packer/small.toml", again, 2), 0) << slurp(again + ".log");
  const gk::PackingFile f = gk::read_packing(again);
  ASSERT_EQ(f.snapshots.size(), file_.snapshots.size());
  for (size_t k = 0; k < f.snapshots.size(); ++k) {
    EXPECT_EQ(f.snapshots[k].position, file_.snapshots[k].position) << f.snapshots[k].label;
    EXPECT_EQ(f.snapshots[k].radius, file_.snapshots[k].radius) << f.snapshots[k].label;
  }
}

// The small config with one edit, written to DIR/NAME.toml with an absolute materials path.
fs::path edited_config(const fs::path& dir, const std::string& name, const std::string& from, const std::string& to) {
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::string text = slurp("configs/packer/small.toml");
  text.replace(text.find(from), from.size(), to);
  const std::string mat = "materials = \"../materials.toml\"";
  text.replace(text.find(mat), mat.size(), "materials = \"" + fs::absolute("configs/materials.toml").string() + "\"");
  const fs::path cfg = dir / (name + ".toml");
  std::ofstream(cfg) << text;
  return cfg;
}

TEST(PackerRunCli, LiggghtsErrorIsReportedWithItsMessageAndNoPackingIsWritten) {
  const fs::path dir = fs::temp_directory_path() / "gk_packer_run_liggghts_error";
  // Valid for the config reader, refused by LIGGGHTS on one rank.
  const fs::path cfg = edited_config(dir, "grid", "seed = 7", "seed = 7\nprocessors_x = 3");
  const std::string out = (dir / "grid.h5").string();
  EXPECT_EQ(packer_run(cfg.string(), out, 1), 1);
  const std::string log = slurp(out + ".log");
  EXPECT_NE(log.find("error: LIGGGHTS: ERROR: Could not create 3d grid of processors"), std::string::npos) << log;
  EXPECT_FALSE(fs::exists(out));
  EXPECT_FALSE(fs::exists(dir / "grid.xdmf"));
}

TEST(PackerRunCli, BadConfigFailsWithExitTwoBeforeLiggghtsStarts) {
  const fs::path dir = fs::temp_directory_path() / "gk_packer_run_bad";
  const fs::path cfg = edited_config(dir, "bad", "radius = 0.00115", "radius = -0.001");
  const std::string out = (dir / "bad.h5").string();
  EXPECT_EQ(packer_run(cfg.string(), out, 1), 2);
  EXPECT_NE(slurp(out + ".log").find("grains.radius"), std::string::npos) << slurp(out + ".log");
  EXPECT_FALSE(fs::exists(out));
  EXPECT_FALSE(fs::exists(dir / "bad.liggghts"));  // LIGGGHTS never started
}

}  // namespace

// The paper's route against ours on the compressed snapshot: LIGGGHTS fix heat/gran/conduction
// stepped to a 1e-6 heat balance (packer heat-reference) and thermal's direct solve of the same
// network (liggghts-contact model) must give the same plate heat flows and grain temperatures.
TEST_F(SmallRun, LiggghtsHeatReferenceMatchesThermalLiggghtsContact) {
  const std::string ref = (dir_ / "heat_reference_compressed.h5").string();
  const std::string ours = (dir_ / "thermal_liggghts_contact_compressed.h5").string();
  const std::string heat = bin() + "/packer/packer heat-reference " + out_ + " --snapshot compressed --start linear --out " + ref +
                           " > " + ref + ".log 2>&1";
  ASSERT_EQ(std::system(heat.c_str()), 0) << slurp(ref + ".log");
  const std::string solve = bin() + "/thermal/thermal solve " + out_ +
                            " --set packing.snapshot=compressed --set model.name=liggghts-contact --set material.name=glass"
                            " --out " + ours + " > " + ours + ".log 2>&1";
  ASSERT_EQ(std::system(solve.c_str()), 0) << slurp(ours + ".log");

  gk::h5::Handle f = gk::h5::open_read(ours);
  gk::h5::Handle grains = gk::h5::open_group(f.id(), "grains");
  gk::h5::Handle s0 = gk::h5::open_group(f.id(), "solves/000");
  const auto id = gk::h5::read_int64(grains.id(), "id");
  const auto temperature = gk::h5::read_doubles(s0.id(), "temperature");
  const double heat_in = gk::h5::get_double(s0.id(), "heat_in").value();
  const double heat_out = gk::h5::get_double(s0.id(), "heat_out").value();

  const gk::HeatReference r = gk::read_heat_reference(ref);
  EXPECT_TRUE(r.converged);
  EXPECT_LT(r.balance, 1e-6);
  const gk::HeatComparison c = gk::compare_heat(r, id, temperature, heat_in, heat_out);
  EXPECT_LE(c.heat_in_error, 1e-5) << "H_in " << r.heat_in << " vs " << heat_in;
  EXPECT_LE(c.heat_out_error, 1e-5) << "H_out " << r.heat_out << " vs " << heat_out;
  EXPECT_LE(c.max_temperature_error, 1e-3) << "worst grain id " << c.worst_id;
  EXPECT_GE(c.compared, 2700u);  // nearly all 3000 grains conduct (rattlers are excluded by thermal)
}
