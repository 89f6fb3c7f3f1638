// Bad inputs to `thermal solve`: each gives a named error, a non-zero exit and no output file.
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

#include "gk/lattice.hpp"
#include "gk/packing.hpp"
#include "gk/provenance.hpp"

namespace fs = std::filesystem;

namespace {

using gk::test::bin;
using gk::test::run;
using gk::test::RunResult;

// One directory per test: ctest runs tests in parallel and each checks its own leftovers.
std::string dir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  auto p = fs::path(::testing::TempDir()) / (std::string("gk_cli_") + info->name());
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
  const std::vector<BadCase> cases = {
      {"missing packing", [] { return dir() + "/nope.h5"; }, "packing file does not exist"},
      {"not HDF5", [] { return text_file("plain.h5", "x y z r\n"); }, "not an HDF5 file"},
      {"foreign HDF5", [] {
         const std::string p = dir() + "/foreign.h5";
         H5Fclose(H5Fcreate(p.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT));
         return p; }, "not a granular-keff packing file"},
      {"missing radius", [] { return without("noradius", "snapshots/000/radius"); }, "/snapshots/000/radius: missing dataset"},
      {"missing container", [] { return without("nocontainer", "snapshots/000/container"); }, "/snapshots/000/container: missing group"},
      {"NaN centre", [] { return corrupt("nan", "snapshots/000/position", 4, NAN); }, "NaN or infinite coordinate"},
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
           s.container.z_bottom -= 0.05; }); }, "no grain has a thermal path to a plate"},
      {"unknown config key", [] { return good_packing("k1") + " --config " + text_file("k1.toml", "[gas]\npresure = 10\n"); }, "gas.presure: unknown key"},
      {"unknown section", [] { return good_packing("k2") + " --config " + text_file("k2.toml", "[gass]\n"); }, "gass: unknown section"},
      {"TOML syntax", [] { return good_packing("k3") + " --config " + text_file("k3.toml", "[gas\n"); }, "fix the TOML syntax"},
      {"negative pressure", [] { return good_packing("k4") + " --set gas.pressure=-5"; }, "gas.pressure: must be a positive number"},
      {"temperature in Celsius", [] { return good_packing("k5") + " --set gas.temperature=-20"; }, "temperatures are absolute, in K"},
      {"k_s in mW/mK", [] { return good_packing("k6") + " --set material.k_s=1380"; }, ""},
      {"unknown material", [] { return good_packing("k7") + " --set material.name=unobtainium"; }, "unknown material 'unobtainium'"},
      {"unknown model", [] { return good_packing("k8") + " --set model.name=maxwell"; }, "model.name: unknown model 'maxwell'"},
      {"bad override", [] { return good_packing("k9") + " --set pressure"; }, "expected section.key=value"},
      {"hertz without DEM modulus", [] {
         return good_packing("nodem", [](gk::Snapshot& s) { s.dem = {}; }); }, "dem/youngs_modulus"},
      {"output over input", [] { const auto p = good_packing("same"); return p + " --out " + p; }, "is the input packing file"},
      {"missing config file", [] { return good_packing("k10") + " --config " + dir() + "/none.toml"; }, "config file does not exist"},
      {"negative sweep pressure", [] { return good_packing("k11") + " --pressures 10,-1"; }, "pressures must be positive"},
  };
  int counted = 0;
  for (const auto& c : cases) {
    const std::string out = dir() + "/out_" + std::to_string(counted) + ".h5";
    std::string args = c.args();
    if (args.find("--out") == std::string::npos) args += " --out " + out;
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
    EXPECT_NE(r.code, 0) << c.name;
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
  EXPECT_GE(counted, 15);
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
