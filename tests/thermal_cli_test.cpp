// Bad inputs to `thermal solve`: each gives a named error, exit code 2 and no output file.
#include <gtest/gtest.h>

#include "cli_run.hpp"
#include <hdf5.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <set>
#include <unistd.h>

#include "cli_run.hpp"
#include "gk/lattice.hpp"
#include "gk/packing.hpp"
#include "gk/provenance.hpp"

namespace fs = std::filesystem;

namespace {

using gk::test::bin;
using gk::test::run;
using gk::test::RunResult;

// One fresh directory per test and process: ctest runs tests in parallel, and each test checks
// that its outputs do not exist, which a file left by an earlier run (of another revision, whose
// case list numbered its outputs differently) would defeat.
std::string dir() {
  static std::set<std::string> emptied;
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const auto p = fs::path(::testing::TempDir()) /
                 ("gk_cli_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
  if (emptied.insert(p.string()).second) fs::remove_all(p);
  fs::create_directories(p);
  return p.string();
}

std::string good_packing(const std::string& name, const std::function<void(gk::Snapshot&)>& edit = {}) {
  gk::LatticeSpec spec;
  spec.radius = 1e-3;
  spec.nx = spec.ny = 2;
  spec.nz = 3;
  gk::PackingFile f;
  f.provenance = gk::make_provenance("test", "");
  f.snapshots.push_back(gk::make_lattice(spec));
  f.snapshots.back().dem = {"SiO2", 72e9, 0.17};
  if (edit) edit(f.snapshots.back());
  const std::string path = dir() + "/" + name + ".h5";
  gk::write_packing(path, f);
  return path;
}

// Overwrite one double of a dataset behind the validator's back.
std::string corrupt(const std::string& name, const char* dataset, size_t index, double value) {
  const std::string path = good_packing(name);
  hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  hid_t ds = H5Dopen2(file, dataset, H5P_DEFAULT);
  hid_t space = H5Dget_space(ds);
  std::vector<double> v(H5Sget_simple_extent_npoints(space));
  H5Dread(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
  v[index] = value;
  H5Dwrite(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
  H5Sclose(space);
  H5Dclose(ds);
  H5Fclose(file);
  return path;
}

std::string duplicate_first_id(const std::string& name) {
  const std::string path = good_packing(name);
  hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  hid_t ds = H5Dopen2(file, "snapshots/000/id", H5P_DEFAULT);
  std::vector<int64_t> v(12);
  H5Dread(ds, H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
  v[1] = v[0];
  H5Dwrite(ds, H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
  H5Dclose(ds);
  H5Fclose(file);
  return path;
}

std::string with_attr(const std::string& name, const char* group, const char* attr, double value) {
  const std::string path = good_packing(name);
  hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  hid_t g = H5Gopen2(file, group, H5P_DEFAULT);
  hid_t a = H5Aopen(g, attr, H5P_DEFAULT);
  H5Awrite(a, H5T_NATIVE_DOUBLE, &value);
  H5Aclose(a);
  H5Gclose(g);
  H5Fclose(file);
  return path;
}

std::string without(const std::string& name, const char* link) {
  const std::string path = good_packing(name);
  hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  H5Ldelete(file, link, H5P_DEFAULT);
  H5Fclose(file);
  return path;
}

std::string text_file(const std::string& name, const std::string& text) {
  const std::string path = dir() + "/" + name;
  std::ofstream(path) << text;
  return path;
}

struct BadCase {
  std::string name;
  std::function<std::string()> args;  // arguments after `thermal solve`, output added
  std::string expected;               // substring of the error message
};

}  // namespace

TEST(ThermalCli, BadInputsGiveNamedErrorsAndNoOutput) {
  const auto thin = [] {  // two layers of 2 x 2 grains: grain layers would hold every grain
    return good_packing("two_layers", [](gk::Snapshot& s) {
      s.position.resize(8);
      s.radius.resize(8);
      s.id.resize(8);
      s.container.z_top -= 2e-3; });
  };
  const std::vector<BadCase> cases = {
      {"missing packing", [] { return dir() + "/nope.h5"; }, "packing file does not exist"},
      {"not HDF5", [] { return text_file("plain.h5", "x y z r\n"); }, "not an HDF5 file"},
      {"foreign HDF5", [] {
         const std::string p = dir() + "/foreign.h5";
         H5Fclose(H5Fcreate(p.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT));
         return p; }, "not a granular-keff packing file"},
      {"missing radius", [] { return without("noradius", "snapshots/000/radius"); }, "/snapshots/000/radius: missing dataset"},
      {"missing container", [] { return without("nocontainer", "snapshots/000/container"); }, "/snapshots/000/container: missing group"},
      {"NaN centre", [] { return corrupt("nan", "snapshots/000/position", 4, NAN); }, "NaN or infinite coordinate y = nan"},
      // issue 21: a non-finite centre is named as such (never as a grain outside the container)
      {"infinite centre", [] { return corrupt("inf", "snapshots/000/position", 5, -INFINITY); }, "NaN or infinite coordinate z = -inf"},
      {"negative radius", [] { return corrupt("negr", "snapshots/000/radius", 2, -1e-3); }, "non-positive radius"},
      {"radius in mm", [] { return corrupt("mm", "snapshots/000/radius", 2, 1.5); }, "radii are in metres"},
      {"grain outside", [] { return corrupt("outside", "snapshots/000/position", 0, -0.05); }, "grain outside the container"},
      {"top below bottom", [] { return with_attr("inverted", "snapshots/000/container", "z_top", -0.01); }, "not above bottom plate"},
      {"duplicate ids", [] { return duplicate_first_id("dupid"); }, "duplicate grain id"},
      {"coincident centres", [] {
         return good_packing("coincident", [](gk::Snapshot& s) {
           s.position.push_back(s.position[0]);
           s.radius.push_back(s.radius[0]);
           s.id.push_back(1000); }); }, "coincident centres"},
      {"no path to a plate", [] {
         return good_packing("floating", [](gk::Snapshot& s) {
           s.container.z_top += 0.05;
           s.container.z_bottom -= 0.05; }); }, "no thermal path from the hot to the cold plate"},
      {"one plate only", [] {
         return good_packing("oneplate", [](gk::Snapshot& s) { s.container.z_top += 0.05; }); },
       "12 free grains reach only the bottom plate, 0 only the top plate"},
      {"temperature in Celsius, positive", [] { return good_packing("k5b") + " --set gas.temperature=20"; },
       "20 K is outside the range of the helium conductivity correlation (fix: did you mean 293.15 K?"},
      {"air above its correlation", [] { return good_packing("k5c") + " --set gas.name=air --set gas.temperature=1273"; },
       "gas.temperature: 1273 K is outside the range of the air conductivity correlation"},
      {"unit suffix in --set", [] { return good_packing("k5d") + " --set gas.pressure=1bar"; }, "gas.pressure"},
      {"unit suffix in --pressures", [] { return good_packing("k5e") + " --pressures 10,1bar"; }, "Could not convert: --pressures = 10,1bar"},
      {"unknown config key", [] { return good_packing("k1") + " --config " + text_file("k1.toml", "[gas]\npresure = 10\n"); }, "gas.presure: unknown key"},
      {"unknown section", [] { return good_packing("k2") + " --config " + text_file("k2.toml", "[gass]\n"); }, "gass: unknown section"},
      {"TOML syntax", [] { return good_packing("k3") + " --config " + text_file("k3.toml", "[gas\n"); }, "fix the TOML syntax"},
      {"negative pressure", [] { return good_packing("k4") + " --set gas.pressure=-5"; }, "gas.pressure: must be a positive number"},
      {"temperature in Celsius", [] { return good_packing("k5") + " --set gas.temperature=-20"; }, "temperatures are absolute, in K"},
      {"k_s in mW/mK", [] { return good_packing("k6") + " --set material.k_s=1380"; }, ""},
      {"unknown material", [] { return good_packing("k7") + " --set material.name=unobtainium"; }, "unknown material 'unobtainium'"},
      {"unknown model", [] { return good_packing("k8") + " --set model.name=maxwell"; }, "model.name: unknown value 'maxwell' (fix: use modified-bob, liggghts-contact or partitioned-bob)"},
      {"bad override", [] { return good_packing("k9") + " --set pressure"; }, "expected section.key=value"},
      {"hertz without DEM modulus", [] {
         return good_packing("nodem", [](gk::Snapshot& s) { s.dem = {}; }); }, "dem/youngs_modulus"},
      {"output over input", [] { const auto p = good_packing("same"); return p + " --out " + p; }, "is the same file as the packing"},
      {"missing config file", [] { return good_packing("k10") + " --config " + dir() + "/none.toml"; }, "file does not exist"},
      {"negative sweep pressure", [] { return good_packing("k11") + " --pressures 10,-1"; }, "pressures must be positive"},
      // the published resistor-network codes' conventions: each option, and each combination
      // that makes no sense
      {"unknown boundary", [] { return good_packing("b1") + " --set boundary.kind=walls"; }, "boundary.kind: unknown value 'walls' (fix: use plates or grain-layers)"},
      {"unknown boundary key", [] { return good_packing("b2") + " --set boundary.layer=1"; }, "boundary.layer: unknown key"},
      {"layers leave no unknown", [thin] { return thin() + " --set boundary.kind=grain-layers"; }, "boundary.kind: grain-layers hold all 8 grains (4 bottom, 4 top): no grain is left unknown"},
      {"unknown contact radius", [] { return good_packing("b3") + " --set model.contact_radius=circle"; }, "model.contact_radius: unknown value 'circle' (fix: use hertz-rescaled, overlap or lens)"},
      {"unknown chi rule", [] { return good_packing("b4") + " --set model.chi=magic"; }, "model.chi: unknown value 'magic' (fix: use paper, fem or a number in (0, 2])"},
      {"chi out of range", [] { return good_packing("b5") + " --set model.chi=-0.7"; }, "model.chi: a constant chi must lie in (0, 2]"},
      {"chi of the wrong type", [] { return good_packing("b6") + " --set model.chi=true"; }, "model.chi: has the wrong type"},
      {"constant chi without cylinders", [] { return good_packing("b7") + " --set model.chi=0.71 --set model.cylinders=off"; }, "model.chi: a constant chi sets the cylinders' radius, but model.cylinders = off"},
      {"constant chi in a model without cylinders", [] { return good_packing("b8") + " --set model.chi=0.71 --set model.name=liggghts-contact"; }, "model.chi: sets the cylinders of modified-bob"},
      {"vacuum with a gas conductivity", [] { return good_packing("b9") + " --set gas.name=vacuum --set gas.conductivity=0.1"; }, "gas.conductivity: a vacuum has no gas conductivity"},
      {"vacuum with eq. 2-5 cylinders", [] { return good_packing("b10") + " --set gas.name=vacuum --set model.cylinders=on"; }, "model.chi: chi = 1.3121 alpha^-0.19 (eq. 2-5) is 0 in a vacuum"},
      {"vacuum pressure sweep", [] { return good_packing("b11") + " --set gas.name=vacuum --pressures 10,100"; }, "--pressures: a vacuum has no gas pressure to sweep"},
  };
  int counted = 0;
  for (const auto& c : cases) {
    const std::string out = dir() + "/out_" + std::to_string(counted) + ".h5";
    std::string args = c.args();
    if (args.find("--out") == std::string::npos) args += " --out " + out;
    ASSERT_FALSE(fs::exists(out)) << c.name << ": " << out << " exists before the run";
    const RunResult r = run(bin("thermal/thermal") + " solve " + args);
    if (c.name == "k_s in mW/mK") {  // a plausible k_s of 1380 W/mK is accepted; 1.38e4 is not
      EXPECT_EQ(r.code, 0) << r.output;
      const RunResult r2 = run(bin("thermal/thermal") + " solve " + good_packing("k6b") +
                         " --set material.k_s=13800 --out " + out + "b");
      EXPECT_NE(r2.code, 0);
      EXPECT_NE(r2.output.find("material.k_s: above any solid's conductivity"), std::string::npos) << r2.output;
      EXPECT_FALSE(fs::exists(out + "b"));
      ++counted;
      continue;
    }
    EXPECT_EQ(r.code, 2) << c.name << ": " << r.output;  // input errors exit 2
    EXPECT_NE(r.output.find(c.expected), std::string::npos) << c.name << ": " << r.output;
    EXPECT_NE(r.output.find("error: "), std::string::npos) << c.name;
    if (args.find(" --out " + out) != std::string::npos) {
      EXPECT_FALSE(fs::exists(out)) << c.name;
      EXPECT_FALSE(fs::exists(out.substr(0, out.size() - 3) + ".xdmf")) << c.name;
    }
    for (const auto& e : fs::directory_iterator(dir()))
      EXPECT_EQ(e.path().string().find(".tmp."), std::string::npos) << c.name << " left " << e.path();
    ++counted;
  }
  EXPECT_GE(counted, 38);
}

TEST(ThermalCli, SolveWritesResultXdmfAndJson) {
  const std::string packing = good_packing("ok");
  const std::string out = dir() + "/ok_result.h5";
  const RunResult r = run(bin("thermal/thermal") + " solve " + packing + " --pressures 10,1e5 --units --out " + out);
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(fs::exists(out));
  EXPECT_TRUE(fs::exists(dir() + "/ok_result.xdmf"));
  EXPECT_TRUE(fs::exists(dir() + "/ok_result.json"));
  EXPECT_NE(r.output.find("\"k_eff_flux\""), std::string::npos);
  EXPECT_NE(r.output.find("k_eff(2-13)"), std::string::npos);
  hid_t f = H5Fopen(out.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  EXPECT_GT(H5Lexists(f, "solves/001/units", H5P_DEFAULT), 0);
  EXPECT_GT(H5Lexists(f, "solves/000/heat_moment", H5P_DEFAULT), 0);
  H5Fclose(f);
}

TEST(ThermalCli, AllFourComparisonConventionsTogether) {
  const std::string out = dir() + "/rn_result.h5";
  // touching grains conduct nothing in a vacuum: let them overlap by 2 um
  const std::string packing = good_packing("rn", [](gk::Snapshot& s) {
    for (double& radius : s.radius) radius += 1e-6; });
  const RunResult r = run(bin("thermal/thermal") + " solve " + packing +
                          " --set boundary.kind=grain-layers --set model.contact_radius=lens"
                          " --set gas.name=vacuum --set model.chi=0.71 --out " + out);
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("\"alpha_mean\":null"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("\"boundary\":\"grain-layers\""), std::string::npos);
  EXPECT_NE(r.output.find("\"held_grains\":{\"bottom\":4,\"top\":4}"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("chi=0.71, vacuum, contact_radius=lens"), std::string::npos);
  for (const char* bad : {"inf", "nan", "NaN"}) EXPECT_EQ(r.output.find(bad), std::string::npos) << bad << ": " << r.output;
  hid_t f = H5Fopen(out.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  EXPECT_GT(H5Lexists(f, "grains/boundary_layer", H5P_DEFAULT), 0);
  hid_t solve = H5Gopen2(f, "solves/000", H5P_DEFAULT);
  EXPECT_EQ(H5Aexists(solve, "alpha_mean"), 0);  // infinite in a vacuum: not written
  H5Gclose(solve);
  H5Fclose(f);
}

// Issue 21: `packer lattice` then `thermal solve` with every default. The default contact
// radius, hertz-rescaled, needs a DEM modulus a lattice does not have; the lattice now records
// geometric overlaps (dem/overlaps), which hertz-rescaled takes as they are (factor 1), so the
// solve runs and equals contact_radius = overlap. A lattice given --youngs-modulus is rescaled
// from it, as before.
TEST(ThermalCli, LatticeSolvesWithTheDefaults) {
  const std::string lattice = dir() + "/lattice.h5";
  const RunResult made = run(bin("packer/packer") + " lattice --n 3,3,4 --gap -2e-6 --plate-gap -1e-6 --out " + lattice);
  ASSERT_EQ(made.code, 0) << made.output;
  const RunResult r = run(bin("thermal/thermal") + " solve " + lattice + " --out " + dir() + "/default.h5 --json " +
                          dir() + "/default.json");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("contact_radius=hertz-rescaled (geometric overlaps: factor 1)"), std::string::npos) << r.output;
  const RunResult o = run(bin("thermal/thermal") + " solve " + lattice + " --set model.contact_radius=overlap --out " +
                          dir() + "/overlap.h5 --json " + dir() + "/overlap.json");
  ASSERT_EQ(o.code, 0) << o.output;
  std::ifstream a(dir() + "/default.json"), b(dir() + "/overlap.json");
  const std::string ja((std::istreambuf_iterator<char>(a)), {}), jb((std::istreambuf_iterator<char>(b)), {});
  const auto k_eff = [](const std::string& j) { return j.substr(j.find("\"k_eff_flux\""), 40); };
  EXPECT_EQ(k_eff(ja), k_eff(jb));
  // A soft modulus given to the lattice is still used: smaller contacts, lower k_eff.
  const std::string soft = dir() + "/soft.h5";
  ASSERT_EQ(run(bin("packer/packer") + " lattice --n 3,3,4 --gap -2e-6 --plate-gap -1e-6 --youngs-modulus 72e6 --out " +
                soft).code, 0);
  const RunResult s = run(bin("thermal/thermal") + " solve " + soft + " --out " + dir() + "/soft_r.h5 --json " +
                          dir() + "/soft.json");
  ASSERT_EQ(s.code, 0) << s.output;
  EXPECT_EQ(s.output.find("geometric overlaps"), std::string::npos) << s.output;
  std::ifstream c(dir() + "/soft.json");
  EXPECT_NE(k_eff(std::string((std::istreambuf_iterator<char>(c)), {})), k_eff(ja));
}
