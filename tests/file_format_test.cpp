// Issue 10: how project files are written (checksummed format, fixed-length strings) and how
// the readers treat damaged ones (named gk::InputError, never a crash, a bad_alloc or raw bytes).
#include <gtest/gtest.h>
#include <hdf5.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>

#include "gk/error.hpp"
#include "gk/h5.hpp"
#include "gk/heat_reference.hpp"
#include "gk/lattice.hpp"
#include "gk/packing.hpp"
#include "gk/provenance.hpp"
#include "gk/thermal_result.hpp"

namespace fs = std::filesystem;

namespace {

std::string tmp(const std::string& name) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const fs::path d = fs::path(::testing::TempDir()) / (std::string("gk_format_") + info->name());
  fs::create_directories(d);
  return (d / name).string();
}

gk::Snapshot lattice() {
  gk::LatticeSpec spec;
  spec.radius = 1e-3;
  spec.nx = spec.ny = 2;
  spec.nz = 3;
  gk::Snapshot s = gk::make_lattice(spec);
  s.dem = {"SiO2", 72e9, 0.17};
  return s;
}

std::string packing(const std::string& name) {
  gk::PackingFile f;
  f.provenance = gk::make_provenance("test", "");
  f.snapshots.push_back(lattice());
  const std::string p = tmp(name);
  gk::write_packing(p, f);
  return p;
}

// Edits a written file through raw HDF5 calls, behind the writer's validation.
void edit(const std::string& path, const std::function<void(hid_t)>& f) {
  hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(file, 0);
  f(file);
  H5Fclose(file);
}

// The InputError `f` throws (fails the test when it throws something else or nothing).
gk::InputError input_error(const std::function<void()>& f) {
  try {
    f();
  } catch (const gk::InputError& e) {
    return e;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "not an InputError: " << e.what();
    return gk::InputError("", "", "");
  }
  ADD_FAILURE() << "no error";
  return gk::InputError("", "", "");
}

std::vector<std::string> string_attributes(hid_t obj, bool variable) {
  std::pair<std::vector<std::string>, bool> acc{{}, variable};
  H5Aiterate2(obj, H5_INDEX_NAME, H5_ITER_INC, nullptr,
              [](hid_t loc, const char* name, const H5A_info_t*, void* data) -> herr_t {
                auto* a = static_cast<std::pair<std::vector<std::string>, bool>*>(data);
                hid_t at = H5Aopen(loc, name, H5P_DEFAULT);
                hid_t t = H5Aget_type(at);
                if (H5Tget_class(t) == H5T_STRING && (H5Tis_variable_str(t) > 0) == a->second) a->first.push_back(name);
                H5Tclose(t);
                H5Aclose(at);
                return 0;
              },
              &acc);
  return acc.first;
}

}  // namespace

TEST(FileFormat, WrittenWithChecksummedMetadataAndFixedLengthStrings) {
  const std::string p = packing("p.h5");
  hid_t f = H5Fopen(p.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  H5F_info2_t info;
  ASSERT_GE(H5Fget_info2(f, &info), 0);
  EXPECT_GE(info.super.version, 2u) << "superblock 2+ carries a checksum (newest format bounds)";
  for (const char* obj : {"/", "/provenance", "/snapshots/000", "/snapshots/000/container"}) {
    hid_t o = H5Oopen(f, obj, H5P_DEFAULT);
    EXPECT_TRUE(string_attributes(o, true).empty()) << obj << ": variable-length strings live in the global heap";
    EXPECT_FALSE(string_attributes(o, false).empty()) << obj;
    H5Oclose(o);
  }
  H5Fclose(f);
  EXPECT_EQ(gk::read_snapshot(p).container.hot_plate, gk::Plate::Top);
}

TEST(FileFormat, LongStringAttributesStillFit) {
  // Fixed-length attributes over 64 KiB need dense attribute storage (newest format only).
  gk::PackingFile f;
  f.provenance = gk::make_provenance("test", std::string(200000, 'c'));
  f.snapshots.push_back(lattice());
  const std::string p = tmp("long.h5");
  gk::write_packing(p, f);
  EXPECT_EQ(gk::read_provenance(p).config_text.size(), 200000u);
}

TEST(FileFormat, OldVariableLengthFilesStillRead) {
  // Stored before fixed-length strings: superblock 0, strings in the global heap.
  const gk::PackingFile f = gk::read_packing("data/regression/fcc_lattice.h5");
  ASSERT_FALSE(f.snapshots.empty());
  EXPECT_FALSE(f.provenance.generator.empty());
}

TEST(FileFormat, FlippedMetadataByteIsANamedError) {
  const std::string p = packing("flip.h5");
  std::string bytes;
  {
    std::ifstream in(p, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  const size_t at = bytes.find("granular-keff/packing");
  ASSERT_NE(at, std::string::npos) << "the format string sits in the root object header";
  bytes[at + 3] ^= 0x20;
  std::ofstream(p, std::ios::binary | std::ios::trunc) << bytes;
  const gk::InputError e = input_error([&] { gk::read_packing(p); });
  EXPECT_EQ(e.file(), p);
  EXPECT_NE(std::string(e.what()).find("checksum"), std::string::npos) << e.what() << "\n";
}

TEST(FileFormat, ArrayAttributeIsRefusedNotReadPastItsEnd) {
  const std::string p = packing("array.h5");
  edit(p, [](hid_t f) {
    hid_t c = H5Gopen2(f, "/snapshots/000/container", H5P_DEFAULT);
    H5Adelete(c, "z_top");
    hsize_t n = 3;
    hid_t sp = H5Screate_simple(1, &n, nullptr);
    hid_t a = H5Acreate2(c, "z_top", H5T_NATIVE_DOUBLE, sp, H5P_DEFAULT, H5P_DEFAULT);
    const double v[3] = {1, 2, 3};
    H5Awrite(a, H5T_NATIVE_DOUBLE, v);
    H5Aclose(a);
    H5Sclose(sp);
    H5Gclose(c);
  });
  const gk::InputError e = input_error([&] { gk::read_packing(p); });
  EXPECT_EQ(e.field(), "/snapshots/000/container/z_top");
  EXPECT_NE(std::string(e.what()).find("single value"), std::string::npos) << e.what();
}

TEST(FileFormat, HugeUnwrittenDatasetIsRefusedBeforeAllocating) {
  const std::string p = packing("huge.h5");
  edit(p, [](hid_t f) {
    H5Ldelete(f, "/snapshots/000/radius", H5P_DEFAULT);
    hsize_t n = hsize_t{1} << 40;  // 8 TiB of doubles, none stored
    hid_t sp = H5Screate_simple(1, &n, nullptr);
    H5Dclose(H5Dcreate2(f, "/snapshots/000/radius", H5T_NATIVE_DOUBLE, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
    H5Sclose(sp);
  });
  const gk::InputError e = input_error([&] { gk::read_snapshot(p); });
  EXPECT_EQ(e.field(), "/snapshots/000/radius");
}

TEST(FileFormat, WrongDtypeNamesFileAndDataset) {
  const std::string p = packing("dtype.h5");
  edit(p, [](hid_t f) {
    H5Ldelete(f, "/snapshots/000/id", H5P_DEFAULT);
    hid_t st = H5Tcopy(H5T_C_S1);
    H5Tset_size(st, 4);
    hsize_t n = 12;
    hid_t sp = H5Screate_simple(1, &n, nullptr);
    hid_t d = H5Dcreate2(f, "/snapshots/000/id", st, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    const std::string data(48, 'x');
    H5Dwrite(d, st, H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data());
    H5Dclose(d);
    H5Sclose(sp);
    H5Tclose(st);
  });
  const gk::InputError e = input_error([&] { gk::read_snapshot(p); });
  EXPECT_EQ(e.file(), p);
  EXPECT_EQ(e.field(), "/snapshots/000/id");
}

TEST(FileFormat, NonUtf8BytesAreEscapedInMessages) {
  const std::string p = packing("utf8.h5");
  edit(p, [](hid_t f) {
    hid_t c = H5Gopen2(f, "/snapshots/000/container", H5P_DEFAULT);
    gk::h5::set_attr(c, "kind", std::string("cyl\xff\xfe\x1b[31m"));
    H5Gclose(c);
  });
  const std::string m = input_error([&] { gk::read_snapshot(p); }).what();
  EXPECT_NE(m.find("cyl\\xff\\xfe\\x1b[31m"), std::string::npos) << m;
  EXPECT_EQ(m.find('\xff'), std::string::npos);
  EXPECT_EQ(gk::InputError::printable("caf\xc3\xa9"), "caf\xc3\xa9") << "valid UTF-8 passes unchanged";
}

// The hot and cold plates are read into gk::Plate: names other than top and bottom, or one plate
// for both, are refused by name; the bottom as the hot plate round-trips.
TEST(FileFormat, HotAndColdPlatesAreTopAndBottomOneEach) {
  const std::string p = packing("plates.h5");
  auto set_plates = [&](const char* hot, const char* cold) {
    edit(p, [&](hid_t f) {
      hid_t c = H5Gopen2(f, "/snapshots/000/container", H5P_DEFAULT);
      gk::h5::set_attr(c, "hot_plate", std::string(hot));
      gk::h5::set_attr(c, "cold_plate", std::string(cold));
      H5Gclose(c);
    });
  };
  set_plates("bottom", "top");
  EXPECT_EQ(gk::read_snapshot(p).container.hot_plate, gk::Plate::Bottom);
  for (const auto& [hot, cold] : {std::pair{"top", "top"}, std::pair{"left", "bottom"}, std::pair{"top", ""}}) {
    set_plates(hot, cold);
    const gk::InputError e = input_error([&] { gk::read_snapshot(p); });
    EXPECT_EQ(e.field(), "/snapshots/000/container/hot_plate") << hot << " " << cold;
  }
}

TEST(FileFormat, SnapshotIndexBeyondSizeTIsANamedError) {
  const std::string p = packing("index.h5");
  const gk::InputError e = input_error([&] { gk::read_snapshot(p, "99999999999999999999999"); });
  EXPECT_EQ(e.field(), "/snapshots");
}

TEST(ThermalResultFormat, WrittenAndReadByIo) {
  const gk::Snapshot s = lattice();
  gk::ThermalSolve t;
  t.gas_pressure = 1e5;
  t.k_eff_flux = 0.5;
  t.k_eff_gradient = 0.6;
  t.gradient = -100;
  t.k_s = 1.4;
  t.alpha_mean = 9;
  t.temperature.assign(s.size(), 0.5);
  t.H_flow.assign(s.size(), 1e-3);
  t.heat_moment.assign(s.size(), gk::Vec3{0, 0, -1e-6});
  t.included.assign(s.size(), 1);
  const std::string p = tmp("r.h5");
  {
    gk::h5::Handle f = gk::create_thermal_result(p, s, 1);
    gk::write_thermal_solve(f.id(), 0, t);
  }
  const gk::ThermalResult r = gk::read_thermal_result(p);
  ASSERT_EQ(r.solves.size(), 1u);
  EXPECT_EQ(r.solves[0].group, gk::thermal_solve_group(0));
  EXPECT_EQ(r.id, s.id);
  EXPECT_DOUBLE_EQ(r.solves[0].k_eff_flux, 0.5);
  EXPECT_EQ(r.solves[0].heat_moment[3][2], -1e-6);

  // heat_moment flattened to 3N values in one column: refused, not silently regrouped.
  edit(p, [&](hid_t f) {
    H5Ldelete(f, "/solves/000/heat_moment", H5P_DEFAULT);
    gk::h5::write(f, "/solves/000/heat_moment", std::vector<double>(3 * s.size(), 0.0));
  });
  const gk::InputError e = input_error([&] { gk::read_thermal_result(p); });
  EXPECT_EQ(e.field(), "/solves/000/heat_moment");
}

TEST(HeatReferenceFormat, HasAFormatAndIsOpenedLikeEveryProjectFile) {
  const gk::Snapshot s = lattice();
  gk::HeatReference h;
  h.id = s.id;
  h.temperature.assign(s.size(), 0.5);
  h.heat_in = h.heat_out = 1e-3;
  const std::string p = tmp("ref.h5");
  gk::write_heat_reference(p, h, "packing.h5", s.label, gk::HeatReferenceOptions{});
  {
    gk::h5::Handle f = gk::h5::open_read(p);
    EXPECT_EQ(gk::h5::get_string(f.id(), "format").value_or(""), gk::kHeatReferenceFormat);
  }
  EXPECT_EQ(gk::read_heat_reference(p).temperature.size(), s.size());
  // Any other project file is refused by its format attribute, naming it.
  const std::string other = packing("p.h5");
  const gk::InputError e = input_error([&] { gk::read_heat_reference(other); });
  EXPECT_EQ(e.field(), "/format");
}
