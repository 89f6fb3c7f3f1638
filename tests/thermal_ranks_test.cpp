// `mpirun -np 2 thermal ...`: rank 0 runs the command, rank 1 takes half the rows of every AMG
// solve. The answers are those of one rank and of CHOLMOD to the solver tolerance, the same bits
// on a second run, and the job ends (no rank left waiting) whatever rank 0 does.
#include <gtest/gtest.h>
#include <hdf5.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "cli_run.hpp"
#include "gk/import.hpp"
#include "gk/packing.hpp"
#include "gk/provenance.hpp"
#include "sc_lattice.hpp"

namespace fs = std::filesystem;

namespace {

using gk::test::bin;
using gk::test::run;

std::string dir() {
  static const std::string d = [] {
    const fs::path p = fs::path(::testing::TempDir()) / ("gk_ranks_" + std::to_string(::getpid()));
    fs::remove_all(p);
    fs::create_directories(p);
    return p.string();
  }();
  return d;
}

// The 5000-grain D40 dump (cylinder, 8 % overlaps at most: packing.max_overlap 0.1).
const std::string& d40() {
  static const std::string path = [] {
    gk::PackingFile f;
    f.provenance = gk::make_provenance("test", "");
    f.snapshots.push_back(gk::read_liggghts_dump("data/external/D40_glass_E5MPa_10kPa.dump").front());
    f.snapshots.back().container = gk::Domain::cylinder(0, 0, 0.020, 0, 0.0410900972);
    f.snapshots.back().dem = {"glass", 5e6, 0.24};
    const std::string p = dir() + "/d40.h5";
    gk::write_packing(p, f);
    return p;
  }();
  return path;
}

// A simple-cubic lattice of 8 x 8 x 20 grains, x fastest: its order is compact (neighbours
// at most 64 apart), so the AMG module keeps it; the D40 dump's file order it renumbers.
const std::string& lattice() {
  static const std::string path = [] {
    gk::PackingFile f;
    f.provenance = gk::make_provenance("test", "");
    f.snapshots.push_back(gk::test::sc_lattice(8, 8, 20, 0, 0));  // touching, as the lattice default
    const std::string p = dir() + "/lattice.h5";
    gk::write_packing(p, f);
    return p;
  }();
  return path;
}

// `mpirun -np ranks` of thermal (ranks 0: no mpirun), with a time limit: a rank left waiting
// would hang the job. Test machines may run as root, which mpirun refuses unless told.
gk::test::RunResult thermal(int ranks, const std::string& args) {
  const std::string launch =
      ranks ? "mpirun -np " + std::to_string(ranks) + " --allow-run-as-root --oversubscribe --bind-to none " : "";
  return run("timeout 120 " + launch + bin("thermal/thermal") + " " + args);
}

nlohmann::json solve(int ranks, const std::string& name, const std::string& extra, const std::string& packing = "") {
  const std::string out = dir() + "/" + name + ".h5";
  const std::string input = packing.empty() ? d40() + " --set packing.max_overlap=0.1" : packing;
  const auto r = thermal(ranks, "solve " + input + " --quiet --out " + out + " " + extra);
  EXPECT_EQ(r.code, 0) << r.output;
  std::ifstream in(dir() + "/" + name + ".json");
  nlohmann::json j;
  if (in) in >> j;
  return j;
}

std::vector<double> temperatures(const std::string& name, int solve_index) {
  const std::string path = dir() + "/" + name + ".h5", ds = "/solves/00" + std::to_string(solve_index) + "/temperature";
  std::vector<double> t;
  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) return t;
  const hid_t d = H5Dopen2(f, ds.c_str(), H5P_DEFAULT);
  if (d >= 0) {
    const hid_t space = H5Dget_space(d);
    t.resize(static_cast<size_t>(H5Sget_simple_extent_npoints(space)));
    H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, t.data());
    H5Sclose(space);
    H5Dclose(d);
  }
  H5Fclose(f);
  return t;
}

// Both packings: the D40 dump (renumbered for hypre) and the lattice (kept in its order).
class RanksOn : public ::testing::TestWithParam<const char*> {};

TEST_P(RanksOn, TwoRanksSolveWhatOneRankAndCholmodSolve) {
  const std::string which = GetParam(), packing = which == "d40" ? "" : lattice();
  const size_t grains = which == "d40" ? 5000 : 1280;
  const std::string sweep = "--pressures 10,1000,100000";
  const nlohmann::json direct = solve(0, which + "_cholmod", "--solver cholmod " + sweep, packing);
  const nlohmann::json one = solve(0, which + "_amg1", "--solver amg " + sweep, packing);
  const nlohmann::json two = solve(2, which + "_amg2", "--solver amg " + sweep, packing);
  ASSERT_EQ(two["solves"].size(), 3u);
  EXPECT_EQ(one["mpi_ranks"], 1);
  EXPECT_EQ(two["mpi_ranks"], 2);
  for (size_t k = 0; k < 3; ++k) {
    const double k_direct = direct["solves"][k]["k_eff_flux"], k_two = two["solves"][k]["k_eff_flux"];
    EXPECT_NEAR(k_two, k_direct, 1e-10 * k_direct) << "pressure " << k;
    EXPECT_LT(two["solves"][k]["heat_balance"].get<double>(), 1e-10);
    EXPECT_GT(two["solves"][k]["iterations"].get<int>(), 0);  // it did run AMG-PCG
    // every grain's temperature, not only the flux through the plates
    const std::vector<double> t0 = temperatures(which + "_cholmod", static_cast<int>(k)),
                              t1 = temperatures(which + "_amg1", static_cast<int>(k)),
                              t2 = temperatures(which + "_amg2", static_cast<int>(k));
    ASSERT_EQ(t1.size(), grains);
    ASSERT_EQ(t0.size(), grains);
    ASSERT_EQ(t2.size(), t1.size());
    double worst = 0;
    for (size_t i = 0; i < t1.size(); ++i) worst = std::max({worst, std::abs(t2[i] - t1[i]), std::abs(t2[i] - t0[i])});
    EXPECT_LT(worst, 1e-9) << "pressure " << k;  // plates at 0 and 1
  }
}

INSTANTIATE_TEST_SUITE_P(Packings, RanksOn, ::testing::Values("d40", "lattice"));

TEST(Ranks, TwoRanksGiveTheSameBitsTwice) {
  const nlohmann::json a = solve(2, "again_a", "--solver amg"), b = solve(2, "again_b", "--solver amg");
  ASSERT_FALSE(a["solves"].empty());
  EXPECT_EQ(a["solves"][0]["k_eff_flux"].dump(), b["solves"][0]["k_eff_flux"].dump());
  EXPECT_EQ(temperatures("again_a", 0), temperatures("again_b", 0));
}

// The operating-point loop: a new right-hand side and values each Picard step, started from the
// last iterate, on the hierarchy of an earlier step while it serves (update_values).
TEST(Ranks, TwoRanksFollowTheNonlinearLoop) {
  const std::string hot = "--solver amg --set model.properties=temperature --set boundary.hot_temperature=1000 "
                          "--set boundary.cold_temperature=300";
  const nlohmann::json one = solve(0, "hot1", hot), two = solve(2, "hot2", hot);
  ASSERT_FALSE(two["solves"].empty());
  const double k1 = one["solves"][0]["k_eff_flux"], k2 = two["solves"][0]["k_eff_flux"];
  EXPECT_NEAR(k2, k1, 1e-7 * k1);
  EXPECT_LT(two["solves"][0]["heat_balance"].get<double>(), 1e-6);
}

// A job whose rank 0 never solves with AMG, or stops on bad input, still ends: rank 0 releases
// the solver ranks at exit, and its exit status is the job's.
TEST(Ranks, EveryJobEnds) {
  const auto cholmod = thermal(2, "solve " + d40() + " --set packing.max_overlap=0.1 --quiet --solver cholmod --out " +
                                      dir() + "/direct2.h5");
  EXPECT_EQ(cholmod.code, 0) << cholmod.output;
  const auto help = thermal(2, "--help");
  EXPECT_EQ(help.code, 0) << help.output;
  const auto missing = thermal(2, "solve " + dir() + "/missing.h5 --solver amg --out " + dir() + "/missing_out.h5");
  EXPECT_EQ(missing.code, 2) << missing.output;
  EXPECT_NE(missing.output.find("missing.h5"), std::string::npos) << missing.output;
  EXPECT_FALSE(fs::exists(dir() + "/missing_out.h5"));
}

}  // namespace
