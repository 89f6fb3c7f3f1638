// Packing format: round trip, validation, lattices, the importers and the materials database.
#include <gtest/gtest.h>
#include <hdf5.h>

#include <cmath>
#include <cstdio>
#include <fstream>

#include "gk/error.hpp"
#include "gk/h5.hpp"
#include "gk/import.hpp"
#include "gk/lattice.hpp"
#include "gk/materials.hpp"
#include "gk/packing.hpp"
#include "gk/provenance.hpp"
#include "gk/xdmf.hpp"

namespace {

std::string tmp(const std::string& name) { return ::testing::TempDir() + "gk_io_" + name; }

bool file_exists(const std::string& p) { return std::ifstream(p).good(); }

gk::PackingFile two_snapshots() {
  gk::LatticeSpec s;
  s.kind = gk::LatticeKind::FCC;
  s.radius = 1e-3;
  s.nx = s.ny = s.nz = 2;
  gk::PackingFile f;
  f.provenance = gk::make_provenance("test", "config = 1", 42);
  f.snapshots.push_back(gk::make_lattice(s));
  f.snapshots.back().dem = {"glass", 5e6, 0.24};
  auto& dem = f.snapshots.back().dem;  // optional DEM facts (packer run)
  dem.soft_youngs_modulus = 5e6;
  dem.stiff_youngs_modulus = 63e9;
  dem.real_youngs_modulus = 63e9;
  dem.plate_force = 12.5;
  dem.plate_pressure = 1.01e6;
  dem.target_pressure = 1e6;
  dem.max_overlap = 4.6e-3;
  dem.mean_overlap = 1.2e-3;
  s.gap = 1e-5;
  f.snapshots.push_back(gk::make_lattice(s));
  f.snapshots.back().label = "second";
  f.snapshots.back().sim_time = 0.5;
  return f;
}

}  // namespace

TEST(PackingFormat, RoundTripKeepsEverything) {
  const auto path = tmp("roundtrip.h5");
  auto f = two_snapshots();
  gk::write_packing(path, f);
  auto g = gk::read_packing(path);
  ASSERT_EQ(g.snapshots.size(), 2u);
  EXPECT_EQ(g.provenance.seed, 42);
  EXPECT_EQ(g.provenance.config_text, "config = 1");
  EXPECT_EQ(g.provenance.git_revision, gk::git_revision());
  const auto& a = f.snapshots[1];
  const auto& b = g.snapshots[1];
  EXPECT_EQ(b.label, "second");
  EXPECT_DOUBLE_EQ(b.sim_time, 0.5);
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a.id[i], b.id[i]);
    EXPECT_EQ(a.radius[i], b.radius[i]);
    for (int k = 0; k < 3; ++k) EXPECT_EQ(a.position[i][k], b.position[i][k]);
  }
  EXPECT_EQ(g.snapshots[0].dem.material, "glass");
  EXPECT_DOUBLE_EQ(g.snapshots[0].dem.youngs_modulus, 5e6);
  const auto& d = g.snapshots[0].dem;
  EXPECT_EQ(d.soft_youngs_modulus, 5e6);
  EXPECT_EQ(d.stiff_youngs_modulus, 63e9);
  EXPECT_EQ(d.real_youngs_modulus, 63e9);
  EXPECT_EQ(d.plate_force, 12.5);
  EXPECT_EQ(d.plate_pressure, 1.01e6);
  EXPECT_EQ(d.target_pressure, 1e6);
  EXPECT_EQ(d.max_overlap, 4.6e-3);
  EXPECT_EQ(d.mean_overlap, 1.2e-3);
  // Snapshots without them (imports, lattices, files written before) read them as 0.
  EXPECT_EQ(g.snapshots[1].dem.plate_pressure, 0);
  EXPECT_EQ(g.snapshots[1].dem.max_overlap, 0);
  // dem/overlaps: written only for a lattice (geometric); absent reads as "dem"
  EXPECT_EQ(g.snapshots[0].dem.overlaps, "dem");
  EXPECT_EQ(g.snapshots[1].dem.overlaps, "geometric");
  EXPECT_EQ(gk::read_snapshot(path, "second").label, "second");
  EXPECT_EQ(gk::read_snapshot(path, "0").label, f.snapshots[0].label);
  EXPECT_EQ(gk::read_snapshot(path).label, "second");
  EXPECT_THROW(gk::read_snapshot(path, "7"), gk::InputError);
  EXPECT_TRUE(file_exists(gk::xdmf_path_for(path)));
  EXPECT_FALSE(file_exists(path + ".tmp." + std::to_string(::getpid())));
}

TEST(PackingFormat, ValidationNamesTheProblem) {
  auto s = gk::make_lattice({});
  auto expect_error = [&](gk::Snapshot bad, const std::string& needle) {
    try {
      gk::validate(bad, "f.h5", "/snapshots/000");
      FAIL() << "no error for " << needle;
    } catch (const gk::InputError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  { auto b = s; b.radius[3] = -1e-3; expect_error(b, "non-positive radius"); }
  { auto b = s; b.radius[3] = NAN; expect_error(b, "radius: NaN"); }
  { auto b = s; b.position[2][1] = INFINITY; expect_error(b, "NaN or infinite coordinate y = inf (grain id 3, row 2)"); }
  // NaN is named as such, not as a grain outside the container
  { auto b = s; b.position[2][2] = NAN; expect_error(b, "/snapshots/000/position: NaN or infinite coordinate z = nan"); }
  { auto b = s; b.id[4] = b.id[5]; expect_error(b, "duplicate grain id"); }
  { auto b = s; b.position[0][0] = -1.0; expect_error(b, "outside the container"); }
  { auto b = s; b.container.z_top = -1; expect_error(b, "not above bottom plate"); }
  { auto b = s; b.radius.pop_back(); expect_error(b, "rows but radius has"); }
  { auto b = s; for (auto& r : b.radius) r *= 2000; expect_error(b, "implausible"); }
  { auto b = s; b.dem.overlaps = "soft"; expect_error(b, "dem/overlaps: must be 'dem' or 'geometric' (got 'soft')"); }
}

TEST(PackingFormat, RejectsForeignAndIncompleteFiles) {
  const auto path = tmp("foreign.h5");
  {
    auto file = gk::h5::create_file(path);
    gk::h5::set_attr(file.id(), "format", "something-else");
  }
  EXPECT_THROW(gk::read_packing(path), gk::InputError);
  EXPECT_THROW(gk::read_packing(tmp("does_not_exist.h5")), gk::InputError);
  // A packing whose radius dataset was removed.
  const auto p2 = tmp("noradius.h5");
  gk::write_packing(p2, two_snapshots());
  {
    hid_t f = H5Fopen(p2.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    H5Ldelete(f, "snapshots/000/radius", H5P_DEFAULT);
    H5Fclose(f);
  }
  try {
    gk::read_packing(p2);
    FAIL();
  } catch (const gk::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/snapshots/000/radius: missing dataset"), std::string::npos)
        << e.what();
  }
}

TEST(Lattice, CountsAndSpacings) {
  for (auto [kind, per_cell] : {std::pair{gk::LatticeKind::SC, 1}, {gk::LatticeKind::BCC, 2},
                                {gk::LatticeKind::FCC, 4}, {gk::LatticeKind::HCP, 1}}) {
    gk::LatticeSpec s;
    s.kind = kind;
    s.radius = 0.5e-3;
    s.nx = 3; s.ny = 4; s.nz = 5;
    auto snap = gk::make_lattice(s);
    EXPECT_EQ(snap.size(), size_t(3 * 4 * 5 * per_cell));
    // nearest-neighbour distance is exactly one diameter
    double dmin = 1e9;
    for (size_t i = 0; i < snap.size(); ++i)
      for (size_t j = i + 1; j < snap.size(); ++j) {
        double d = std::hypot(snap.position[i][0] - snap.position[j][0],
                              std::hypot(snap.position[i][1] - snap.position[j][1],
                                         snap.position[i][2] - snap.position[j][2]));
        dmin = std::min(dmin, d);
      }
    EXPECT_NEAR(dmin, 1e-3, 1e-15);
    gk::validate(snap, "lattice", "");
  }
}

// Issue 21: a lattice beyond gk::kMaxLatticeGrains is refused by name before any allocation
// (it ended in std::bad_alloc after filling memory); the count is taken in doubles.
TEST(Lattice, TooManyGrainsAreRefusedBeforeAllocating) {
  gk::LatticeSpec s;
  s.nx = s.ny = s.nz = 100000;  // 1e15 sites; the int product would overflow
  try {
    gk::make_lattice(s);
    FAIL() << "no error";
  } catch (const gk::InputError& e) {
    EXPECT_EQ(e.field(), "lattice.n");
    EXPECT_NE(std::string(e.what()).find("1e+15 grains, more than the 1e+07"), std::string::npos) << e.what();
  }
  s.kind = gk::LatticeKind::FCC;
  s.nx = s.ny = s.nz = 135;  // 9 841 500 grains: allowed (not built here)
  EXPECT_LE(4.0 * 135 * 135 * 135, gk::kMaxLatticeGrains);
  s.nx = s.ny = s.nz = 136;  // 10 061 824
  EXPECT_THROW(gk::make_lattice(s), gk::InputError);
}

// Non-finite gaps and a cylinder radius that is not positive are named (NaN passed every
// comparison: "overlap larger than a diameter", or silently no cylinder).
TEST(Lattice, NonFiniteGapsAndBadCylinderRadiiAreNamed) {
  const auto field_of = [](gk::LatticeSpec s) {
    try {
      gk::make_lattice(s);
    } catch (const gk::InputError& e) {
      return e.field();
    }
    return std::string("no error");
  };
  gk::LatticeSpec s;
  s.gap = NAN;
  EXPECT_EQ(field_of(s), "lattice.gap");
  s.gap = 0;
  s.plate_gap = -INFINITY;
  EXPECT_EQ(field_of(s), "lattice.plate_gap");
  s.plate_gap = 0;
  s.cylinder = true;
  for (double r : {0.0, -1e-3, double(NAN), double(INFINITY)}) {
    s.cylinder_radius = r;
    EXPECT_EQ(field_of(s), "lattice.cylinder_radius") << r;
  }
}

TEST(Lattice, ScColumnTouchesBothPlates) {
  gk::LatticeSpec s;
  s.nx = s.ny = 1;
  s.nz = 7;
  s.radius = 1e-3;
  auto snap = gk::make_lattice(s);
  EXPECT_NEAR(snap.container.z_top, 14e-3, 1e-15);
  EXPECT_NEAR(snap.position.front()[2], 1e-3, 1e-15);
  EXPECT_NEAR(snap.container.cross_section(), 4e-6, 1e-18);
}

TEST(Import, LiggghtsDumpOfFiveThousandGrains) {
  auto frames = gk::read_liggghts_dump("data/external/D40_glass_E5MPa_10kPa.dump");
  ASSERT_EQ(frames.size(), 1u);
  auto& s = frames[0];
  EXPECT_EQ(s.size(), 5000u);
  EXPECT_TRUE(s.material.empty());  // one type only
  EXPECT_DOUBLE_EQ(s.radius[0], 0.00115);
  EXPECT_EQ(s.id[0], 1494);
  s.container = gk::Domain::cylinder(0, 0, 0.020, 0, 0.0410900972);
  gk::validate(s, "dump", "");
  // 5000 (4/3)pi(1.15 mm)^3 / (pi (20 mm)^2 41.09 mm) = 0.61689
  EXPECT_NEAR(gk::container_packing_fraction(s), 0.61689, 1e-4);
}

TEST(Import, PlainTableOfTwentyThousandGrains) {
  auto s = gk::read_xyzr("data/external/box_1mm_pebbles_FFSN1_05.dat");
  EXPECT_EQ(s.size(), 20000u);
  s.container = gk::Domain::box(-0.0125, 0.0125, -0.0125, 0.0125, 0, 0.0272882);
  gk::validate(s, "box", "");
  EXPECT_NEAR(gk::container_packing_fraction(s), 0.616, 0.002);
}

TEST(Import, BadTablesAreNamed) {
  const auto p = tmp("bad.csv");
  std::ofstream(p) << "x,y,z,r\n0,0,0.001,0.001\n0,0,zz,0.001\n";
  try {
    gk::read_xyzr(p);
    FAIL();
  } catch (const gk::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("line 3"), std::string::npos) << e.what();
  }
  const auto d = tmp("bad.dump");
  std::ofstream(d) << "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n1\nITEM: ATOMS id x y z\n1 0 0 0\n";
  EXPECT_THROW(gk::read_liggghts_dump(d), gk::InputError);
}

// Issue 21: strtod reads "nan", "inf" and 1e400 as numbers; such a coordinate (or radius) is
// named as what it is, with its line, when the table or dump is read. Before, the packer
// derived the plates from the finite grains and the neighbour search refused the row without
// naming the file ("input: position: ...", or exit 1 for an infinite radius).
TEST(Import, NonFiniteCoordinatesAndRadiiAreNamedWithTheirLine) {
  const std::vector<std::pair<std::string, std::string>> rows = {
      {"0.003 nan 0.001 0.001", "line 3: non-finite coordinate y = nan (grain 2)"},
      {"0.003 0.001 inf 0.001", "line 3: non-finite coordinate z = inf (grain 2)"},
      {"-inf 0.001 0.001 0.001", "line 3: non-finite coordinate x = -inf (grain 2)"},
      {"0.003 0.001 1e400 0.001", "line 3: non-finite coordinate z = inf (grain 2)"},
      {"0.003 0.001 0.001 nan", "line 3: radius nan is not a positive finite number (grain 2)"},
      {"0.003 0.001 0.001 inf", "line 3: radius inf is not a positive finite number (grain 2)"},
      {"0.003 0.001 0.001 -1e-3", "line 3: radius -0.001 is not a positive finite number (grain 2)"},
  };
  for (const auto& [row, expected] : rows) {
    const auto p = tmp("nonfinite.csv");
    std::ofstream(p) << "x y z r\n0.001 0.001 0.001 0.001\n" << row << "\n";
    try {
      gk::read_xyzr(p);
      ADD_FAILURE() << row << " accepted";
    } catch (const gk::InputError& e) {
      EXPECT_NE(std::string(e.what()).find(p + ": " + expected), std::string::npos) << e.what();
    }
  }
  const auto d = tmp("nonfinite.dump");
  std::ofstream(d) << "ITEM: TIMESTEP\n10\nITEM: NUMBER OF ATOMS\n2\nITEM: BOX BOUNDS pp pp ff\n0 10\n-5 5\n0 20\n"
                      "ITEM: ATOMS id type x y z radius\n1 1 0.5 0 1 1\n7 1 nan 0 3 1\n";
  try {
    gk::read_liggghts_dump(d, 1e-3);
    ADD_FAILURE() << "NaN atom accepted";
  } catch (const gk::InputError& e) {
    EXPECT_NE(std::string(e.what()).find(d + ": line 11: non-finite coordinate x = nan (atom id 7)"), std::string::npos)
        << e.what();
  }
}

TEST(Import, PeriodicDumpBoxBecomesTheDomainAndAtomsAreWrapped) {
  const auto d = tmp("periodic.dump");
  // Two grains touching across the x faces (one just outside the box, as dumps between
  // re-neighbourings hold them), in mm.
  std::ofstream(d) << "ITEM: TIMESTEP\n10\nITEM: NUMBER OF ATOMS\n2\nITEM: BOX BOUNDS pp pp ff\n0 10\n-5 5\n0 20\n"
                      "ITEM: ATOMS id type x y z radius\n1 1 0.5 0 1 1\n2 1 10.5 0 3 1\n";
  std::vector<gk::DumpBox> boxes;
  auto frames = gk::read_liggghts_dump(d, 1e-3, &boxes);
  ASSERT_EQ(boxes.size(), 1u);
  EXPECT_TRUE(boxes[0].present);
  EXPECT_TRUE(boxes[0].periodic[0] && boxes[0].periodic[1] && !boxes[0].periodic[2]);
  EXPECT_DOUBLE_EQ(boxes[0].upper[0], 0.010);
  const gk::Domain dom = gk::periodic_domain_of_dump(boxes[0], 0, 0.020, d);
  EXPECT_TRUE(dom.periodic(0) && dom.periodic(1) && dom.has_plates());
  EXPECT_NEAR(dom.cross_section(), 1e-4, 1e-18);
  // 0.5 mm and 10.5 mm are 10 mm apart raw but the same x by the minimum image.
  EXPECT_NEAR(dom.distance(frames[0].position[0], frames[0].position[1]), 0.002, 1e-15);
  EXPECT_NEAR(dom.wrap(frames[0].position[1])[0], 0.0005, 1e-15);
}

TEST(Import, DumpBoxesPeriodicAlongSomeAxesOnlyAreRefused) {
  for (const std::string flags : {"pp ff ff", "ff ff pp", "ff pp pp"}) {
    gk::DumpBox b;
    b.present = true;
    b.lower = {0, 0, 0};
    b.upper = {1, 1, 1};
    b.periodic = {flags[0] == 'p', flags[3] == 'p', flags[6] == 'p'};
    try {
      gk::periodic_domain_of_dump(b, 0, 1, "x.dump");
      ADD_FAILURE() << flags << " accepted";
    } catch (const gk::InputError& e) {
      EXPECT_EQ(e.field(), "ITEM: BOX BOUNDS") << e.what();
    }
  }
  const auto d = tmp("triclinic.dump");
  std::ofstream(d) << "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n1\nITEM: BOX BOUNDS xy xz yz pp pp ff\n0 1 0\n0 1 0\n"
                      "0 1 0\nITEM: ATOMS id x y z radius\n1 0 0 0 0.1\n";
  try {
    gk::read_liggghts_dump(d);
    ADD_FAILURE() << "triclinic accepted";
  } catch (const gk::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("triclinic"), std::string::npos) << e.what();
  }
}

namespace {

std::string write_text(const std::string& name, const std::string& text) {
  const std::string p = tmp(name);
  std::ofstream(p) << text;
  return p;
}

std::string error_of(const std::string& path) {
  try {
    gk::read_material_database(path);
  } catch (const gk::InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(Materials, DatabaseHoldsThePapersSolids) {
  const gk::MaterialDatabase db = gk::read_material_database("configs/materials.toml");
  EXPECT_EQ(db.names(), "SiO2, glass, steel304, Li4SiO4");
  const gk::MaterialRecord* sio2 = db.find("SiO2");
  ASSERT_NE(sio2, nullptr);
  EXPECT_DOUBLE_EQ(*sio2->k_s, 1.38);  // paper sec. 4, alpha ~ 9 against helium at 1e5 Pa
  EXPECT_DOUBLE_EQ(*sio2->molar_mass, 60.08);
  EXPECT_DOUBLE_EQ(*sio2->youngs_modulus, 72e9);
  EXPECT_DOUBLE_EQ(*db.find("steel304")->k_s, 16.2);
  EXPECT_EQ(db.find("unobtainium"), nullptr);
}

TEST(Materials, BadEntriesAreNamed) {
  struct Case {
    std::string text, expected;
  };
  for (const Case& c : std::vector<Case>{
           {"[a]\nk_s = 1.0\ncolour = 2\n", "a.colour: unknown key"},
           {"[a]\nk_s = \"high\"\n", "a.k_s: must be a number"},
           {"[a]\ndensity = -2500.0\n", "a.density: must be a positive number (kg/m^3)"},
           {"[a]\nk_s = 1380.0e3\n", "a.k_s: above any solid's conductivity"},
           {"[a]\nyoungs_modulus = 72.0\n", "a.youngs_modulus: below any solid's modulus"},
           {"[a]\npoisson_ratio = 0.5\n", "a.poisson_ratio: must lie in [0, 0.5)"},
           {"[a]\nfriction = nan\n", "a.friction: must be a finite number, got nan"},
           {"a = 3\n", "a: is not a material table"},
           {"[a\n", "line 1: "},
       }) {
    const std::string path = write_text("materials.toml", c.text);
    const std::string what = error_of(path);
    EXPECT_NE(what.find(c.expected), std::string::npos) << c.text << " -> " << what;
    EXPECT_NE(what.find(path), std::string::npos) << what;  // the message names the file
  }
}
