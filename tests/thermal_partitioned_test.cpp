// partitioned-bob (issue 19): the face geometry and tube formulas by hand, the model against
// the continuum FEM of SC and FCC lattices (the independent gmsh + dolfinx values quoted in the
// issue, < 0.2 % converged), alpha = 1 exact, plates and grain layers against the periodic
// cell, and the refusals.
#include <gtest/gtest.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "cli_run.hpp"
#include "gk/composite_bounds.hpp"
#include "gk/bob_formulas.hpp"
#include "gk/face_tubes.hpp"
#include "gk/lattice.hpp"
#include "gk/packing.hpp"
#include "gk/provenance.hpp"

namespace fs = std::filesystem;

namespace {

using gk::test::bin;
using gk::test::run;

std::string number(double x) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

std::string dir() {
  static const std::string d = [] {
    const auto p = fs::path(::testing::TempDir()) / ("gk_partitioned_" + std::to_string(::getpid()));
    fs::remove_all(p);
    fs::create_directories(p);
    return p.string();
  }();
  return d;
}

// The square face of an SC pair, side 2 (r = 1), foot at its centre, normal z.
gk::face::Polygon sc_face() {
  return gk::face::polygon_about_foot({{-1, -1, 1}, {1, -1, 1}, {1, 1, 1}, {-1, 1, 1}}, {0, 0, 1}, {0, 0, 1});
}

TEST(FaceTubes, ArcLengthInsideASquareByHand) {
  const auto f = sc_face();
  EXPECT_NEAR(f.inradius, 1.0, 1e-15);
  EXPECT_NEAR(f.outradius, std::sqrt(2.0), 1e-15);
  EXPECT_NEAR(gk::face::arc_length_inside(f, 0.5), M_PI, 1e-14);  // the whole circle
  // beyond the inradius each of the 4 edges cuts away 2 acos(1/rho) of the circle
  EXPECT_NEAR(gk::face::arc_length_inside(f, 1.2), 1.2 * (2 * M_PI - 8 * std::acos(1 / 1.2)), 1e-13);
  EXPECT_NEAR(gk::face::arc_length_inside(f, 1.5), 0.0, 1e-14);
  // the area: integral of L
  EXPECT_NEAR(gk::face::integrate([](double) { return 1.0; }, &f, 0, f.outradius, {}), 4.0, 1e-9);
  // a foot outside the face is refused
  EXPECT_THROW(gk::face::polygon_about_foot({{1, 1, 0}, {2, 1, 0}, {2, 2, 0}, {1, 2, 0}}, {0, 0, 0}, {0, 0, 1}),
               std::invalid_argument);
}

TEST(FaceTubes, SquareAreaInsideACircleByHand) {
  const auto f = sc_face();
  EXPECT_NEAR(gk::face::area_inside_disc(f, 0.5), M_PI * 0.25, 1e-15);  // the disc lies in the square
  // beyond the inradius: the disc less four circular segments of height R - 1
  const double R = 1.2, segment = R * R * std::acos(1 / R) - std::sqrt(R * R - 1);
  EXPECT_NEAR(gk::face::area_inside_disc(f, R), M_PI * R * R - 4 * segment, 1e-14);
  EXPECT_NEAR(gk::face::area_inside_disc(f, 1.5), 4.0, 1e-14);  // the whole square
  // and the quadrature of L agrees
  EXPECT_NEAR(gk::face::integrate([](double) { return 1.0; }, &f, 0, R, {}), gk::face::area_inside_disc(f, R), 1e-9);
}

TEST(FaceTubes, SolidUnderASquareFaceByHand) {
  const auto f = sc_face();
  // a sphere inside the square's inscribed circle: a hemisphere (d >= r), or a disc of solid
  // length d inside the neck rim rho_n and the sphere's cap beyond it
  EXPECT_NEAR(gk::face::solid_under_face(f, 0.8, 0.9), 2 * M_PI * std::pow(0.8, 3) / 3, 1e-14);
  const double rho_n = std::sqrt(0.64 - 0.25);
  EXPECT_NEAR(gk::face::solid_under_face(f, 0.8, 0.5), M_PI * rho_n * rho_n * 0.5 + 2 * M_PI * std::pow(0.5, 3) / 3,
              1e-14);
  EXPECT_NEAR(gk::face::solid_under_face(f, 2.0, 0.5), 4 * 0.5, 1e-14);  // the whole square inside the neck rim
  // between: the face integral of eq. P2's solid length
  for (const auto& [r, d] : {std::pair{1.2, 0.5}, std::pair{1.2, 0.9}, std::pair{1.05, 0.2}}) {
    const double rn = d < r ? std::sqrt(r * r - d * d) : 0.0;
    const double by_rho = gk::face::integrate([&](double rho) { return gk::face::tube_solid_length(r, d, rho); }, &f, 0,
                                              std::min(r, f.outradius), {rn, r}, -1);
    EXPECT_NEAR(gk::face::solid_under_face(f, r, d), by_rho, 1e-9 * by_rho) << "r " << r << " d " << d;
  }
  // a sphere past the face plane and the square's edges (d > r > 1): scipy's double integral of
  // sqrt(r^2 - x^2 - y^2) over the square within r (that quadrature in rho is 1.7e-7 off here)
  EXPECT_NEAR(gk::face::solid_under_face(f, 1.3, 1.4), 3.922802026782455, 1e-8);
}

TEST(FaceTubes, TubeSolidLengthAndConductanceByHand) {
  EXPECT_NEAR(gk::face::tube_solid_length(1, 1.2, 0.6), 0.8, 1e-15);
  EXPECT_NEAR(gk::face::tube_solid_length(1, 0.9, 0.1), 0.9, 1e-15);  // in the neck: up to the face
  EXPECT_EQ(gk::face::tube_solid_length(1, 1.2, 1.1), 0.0);
  const gk::face::TubeSides t{1, 1.1, 1, 1.1};
  // rho = 0.6: solid 0.8 + 0.8 at k_s = 1, gas 0.3 + 0.3 at k_g = 0.1
  EXPECT_NEAR(gk::face::tube_conductance_per_area(t, 1, 0.1, 0.6), 1 / (1.6 + 6.0), 1e-14);
  EXPECT_EQ(gk::face::tube_conductance_per_area(t, 1, 0.0, 0.6), 0.0);  // a vacuum gap
  const gk::face::TubeSides neck{1, 0.99, 1, 0.99};
  EXPECT_NEAR(gk::face::tube_conductance_per_area(neck, 2, 0.0, 0.05), 2 / 1.98, 1e-14);
}

// One SC pair with gap h (r = 1): on the disc rho < 1 the tubes integrate in closed form,
// 2 pi int_0^1 s ds / (A - B s) = 2 pi [-1/B - (A/B^2) ln((A - B)/A)], A = D/k_g,
// B = 2 (1/k_g - 1/k_s); the square's corners beyond rho = 1 are gas of length D.
TEST(FaceTubes, FaceIntegralOfOneSimpleCubicPairByHand) {
  const double h = 0.01, D = 2 + h, k_s = 1, k_g = 0.1;
  const gk::face::TubeSides t{1, D / 2, 1, D / 2};
  auto tube = [&](double rho) { return gk::face::tube_conductance_per_area(t, k_s, k_g, rho); };
  const double A = D / k_g, B = 2 * (1 / k_g - 1 / k_s);
  const double disc = 2 * M_PI * (-1 / B - A / (B * B) * std::log((A - B) / A));
  EXPECT_NEAR(gk::face::integrate(tube, nullptr, 0, 1, {}, 0), disc, 1e-5 * disc);
  const auto f = sc_face();
  const double face = gk::face::integrate(tube, nullptr, 0, 1, {}, 0) + gk::face::integrate(tube, &f, 1, f.outradius, {1});
  EXPECT_NEAR(face, disc + k_g * (4 - M_PI) / D, 1e-5 * face);
  // alpha = 1: k A / D
  auto homogeneous = [&](double rho) { return gk::face::tube_conductance_per_area(t, 1, 1, rho); };
  EXPECT_NEAR(gk::face::integrate(homogeneous, &f, 0, f.outradius, {1}), 4 / D, 1e-9);
}

struct Lattice {
  std::string kind;
  double neck;  // a / r of the lens
  int cells;
  double gap = 0;  // h / r of a surface gap instead of a neck (neck = 0)
};

// A periodic lattice of grains of radius 1 mm whose necks have radius a = neck r (or whose
// nearest neighbours are a gap h = gap r apart).
std::string periodic_lattice(const Lattice& l) {
  const std::string out = dir() + "/" + l.kind + "_" + std::to_string(l.neck) + "_" + std::to_string(l.gap) + ".h5";
  if (fs::exists(out)) return out;
  const double r = 1e-3, overlap = l.gap > 0 ? -l.gap * r : 2 * r * (1 - std::sqrt(1 - l.neck * l.neck));
  const std::string c = std::to_string(l.cells);
  const auto res = run(bin("packer/packer") + " lattice --periodic --kind " + l.kind + " --radius 0.001 --n " + c +
                       "," + c + "," + c + " --gap " + number(-overlap) + " --out " + out);
  EXPECT_EQ(res.code, 0) << res.output;
  return out;
}

std::string partitioned_sets(double alpha) {
  std::string s = " --set model.name=partitioned-bob --set model.contact_radius=lens --set material.k_s=1"
                  " --set model.smoluchowski=false";
  s += alpha > 0 ? " --set gas.conductivity=" + number(1 / alpha) : " --set gas.name=vacuum";
  return s;
}

nlohmann::json read_json(const std::string& h5) {
  std::ifstream f(h5.substr(0, h5.size() - 3) + ".json");
  return nlohmann::json::parse(f);
}

// K of the periodic cell (k_s = 1), mean of the diagonal; checks symmetry on the way.
double tensor_k(const std::string& cell, double alpha, const std::string& extra = "") {
  static int n = 0;
  const std::string out = dir() + "/tensor_" + std::to_string(n++) + ".h5";
  const auto r = run(bin("thermal/thermal") + " tensor " + cell + " --quiet --out " + out + partitioned_sets(alpha) + extra);
  EXPECT_EQ(r.code, 0) << r.output;
  if (r.code != 0) return NAN;
  const auto K = read_json(out)["tensors"][0]["K"];
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b)
      if (a != b) {
        EXPECT_LT(std::fabs(K[a][b].get<double>()), 1e-5 * K[0][0].get<double>());
      }
  return (K[0][0].get<double>() + K[1][1].get<double>() + K[2][2].get<double>()) / 3;
}

TEST(PartitionedBob, HomogeneousCellsConductExactly) {
  for (const Lattice& l : {Lattice{"sc", 0.05, 5}, Lattice{"fcc", 0.05, 4}})
    EXPECT_NEAR(tensor_k(periodic_lattice(l), 1.0), 1.0, 1e-4) << l.kind;
}

// The continuum FEM of the issue (gmsh + dolfinx, P2, < 0.2 %), K / k_g, necks a/r = 0.05:
// SC 3.508, 10.68, 54.75 at alpha = 10, 100, 1000 and 0.04786 k_s in a vacuum; FCC 5.539,
// 23.59, 142.5. The paper's model misses them by -29 ... +63 %.
TEST(PartitionedBob, SimpleCubicAndFccWithinTenPercentOfTheContinuum) {
  struct Row {
    Lattice lattice;
    double alpha, fem_over_ks, phi;
  };
  const double phi_sc = 0.525524, phi_fcc = 0.74;  // solid fractions (FEM cells), for the HS bound
  const Row rows[] = {{{"sc", 0.05, 5}, 10, 0.3508, phi_sc},   {{"sc", 0.05, 5}, 100, 0.1068, phi_sc},
                      {{"sc", 0.05, 5}, 1000, 0.05475, phi_sc}, {{"sc", 0.05, 5}, 0, 0.04786, phi_sc},
                      {{"fcc", 0.05, 4}, 10, 0.5539, phi_fcc},  {{"fcc", 0.05, 4}, 100, 0.2359, phi_fcc},
                      {{"fcc", 0.05, 4}, 1000, 0.1425, phi_fcc}};
  for (const Row& row : rows) {
    const double k = tensor_k(periodic_lattice(row.lattice), row.alpha);
    const std::string name = row.lattice.kind + " alpha " + std::to_string(row.alpha);
    EXPECT_NEAR(k / row.fem_over_ks, 1.0, 0.10) << name << ": K = " << k;
    if (row.lattice.kind == "sc") {
      EXPECT_NEAR(k / row.fem_over_ks, 1.0, 0.03) << name;  // measured <= 1.6 %
    }
    if (row.alpha > 0) {
      EXPECT_LT(k, gk::hashin_shtrikman_upper(1.0, 1 / row.alpha, row.phi)) << name;
    }
  }
}

// Gas-limited rows, where the solid the tubes count twice must weigh little (the weight of eq.
// P4): BCC and FCC with gaps at alpha 100 and 1000. Without the weight they were -6.0, -10.2,
// -9.5 and -5.6 %; FEM K_zz of `make fem-table` (docs/results/fem-table-2026-12-21).
TEST(PartitionedBob, GasLimitedLatticesWithinFivePercentOfTheContinuum) {
  struct Row {
    Lattice lattice;
    double alpha, fem_over_ks;
  };
  const Row rows[] = {{{"bcc", 0, 4, 0.001}, 100, 0.128115},
                      {{"bcc", 0, 4, 0.001}, 1000, 0.0174927},
                      {{"bcc", 0, 4, 0.01}, 1000, 0.0118317},
                      {{"fcc", 0, 4, 0.1}, 1000, 0.0071815}};
  for (const Row& row : rows) {
    const double k = tensor_k(periodic_lattice(row.lattice), row.alpha);
    EXPECT_NEAR(k / row.fem_over_ks, 1.0, 0.05) << row.lattice.kind << " gap " << row.lattice.gap << " alpha "
                                                << row.alpha << ": K = " << k;
  }
}

// An SC column between plates whose outer grains sit half a gap from them: every plate unit is
// half a pair, so k_eff of eq. 2-13 equals K_zz of the periodic cell; grain layers likewise
// cover whole periods. Lateral box walls are adiabatic faces.
TEST(PartitionedBob, PlatesAndGrainLayersMatchThePeriodicCell) {
  const double gap = 2e-5;  // h / r = 0.02
  const std::string cell = dir() + "/sc_gap_periodic.h5", bed = dir() + "/sc_gap_bed.h5";
  ASSERT_EQ(run(bin("packer/packer") + " lattice --periodic --kind sc --radius 0.001 --n 5,5,5 --gap " + std::to_string(gap) +
                " --out " + cell).code, 0);
  ASSERT_EQ(run(bin("packer/packer") + " lattice --kind sc --radius 0.001 --n 3,3,6 --gap " + std::to_string(gap) +
                " --plate-gap " + number(gap / 2) + " --out " + bed).code, 0);
  for (double alpha : {1.0, 10.0, 300.0}) {
    const double k_cell = tensor_k(cell, alpha);
    const std::string out = dir() + "/bed_" + std::to_string(int(alpha)) + ".h5";
    const auto r = run(bin("thermal/thermal") + " solve " + bed + " --quiet --out " + out + partitioned_sets(alpha));
    ASSERT_EQ(r.code, 0) << r.output;
    const double k_bed = read_json(out)["solves"][0]["k_eff_flux"].get<double>();
    EXPECT_NEAR(k_bed / k_cell, 1.0, 1e-3) << "plates, alpha " << alpha;
    if (alpha == 1.0) {
      EXPECT_NEAR(k_bed, 1.0, 1e-4);
    }
    const std::string out_layers = dir() + "/layers_" + std::to_string(int(alpha)) + ".h5";
    const auto rl = run(bin("thermal/thermal") + " solve " + bed + " --quiet --out " + out_layers +
                        partitioned_sets(alpha) + " --set boundary.kind=grain-layers");
    ASSERT_EQ(rl.code, 0) << rl.output;
    const double k_layers = read_json(out_layers)["solves"][0]["k_eff_flux"].get<double>();
    EXPECT_NEAR(k_layers / k_cell, 1.0, 1e-3) << "grain layers, alpha " << alpha;
  }
}

// Necks: a lattice's overlaps are geometric, so the default hertz-rescaled is the lens itself;
// a packing that records a soft DEM modulus gets the real modulus' smaller Hertz neck, and in
// a vacuum (conduction through the necks alone, nearly 2 k_s a each) K follows the neck radius.
TEST(PartitionedBob, NecksFromTheGeometryOrRescaledFromASoftDem) {
  const std::string lattice = periodic_lattice({"sc", 0.05, 5});
  const std::string lens = " --set model.contact_radius=lens";
  EXPECT_EQ(tensor_k(lattice, 10, " --set model.contact_radius=hertz-rescaled"), tensor_k(lattice, 10, lens));
  const std::string soft = dir() + "/sc_soft_dem.h5";
  const double r = 1e-3, overlap = 2 * r * (1 - std::sqrt(1 - 0.05 * 0.05));
  ASSERT_EQ(run(bin("packer/packer") + " lattice --periodic --kind sc --radius 0.001 --n 5,5,5 --gap " + number(-overlap) +
                " --youngs-modulus 5e6 --poisson 0.24 --out " + soft).code, 0);
  const double k_lens = tensor_k(soft, 0, lens);
  const double k_hertz = tensor_k(soft, 0, " --set model.contact_radius=hertz-rescaled");
  const double a_lens = gk::lens_contact_radius(r, r, overlap);
  const double a_hertz = gk::bob::hertz_rescale_factor(5e6, 0.24, 72e9, 0.17) * gk::hertz_contact_radius(r, overlap);
  EXPECT_NEAR(k_lens, tensor_k(lattice, 0, lens), 1e-12);  // a recorded modulus changes nothing for the lens
  EXPECT_NEAR((k_hertz / k_lens) / (a_hertz / a_lens), 1.0, 0.1) << k_hertz << " " << k_lens;
}

// Unequal radii: a CsCl cell (BCC sites, corners r = 1.1 mm, centres 0.9 mm: the radical plane
// off the middle, r_ij = 0.99 mm), necks a/r_ij = 0.05, gaps h/r_ij = 0.097 between corners.
// thermal-fem cell (mirror cell, two meshes, changes 0.5 %) gives K/k_s 0.675019, 0.494318,
// 0.173941, 0.0925854 at alpha 4, 10, 100, 1000 and 0.0815467 in a vacuum (run 2026-12-21);
// partitioned-bob measured +2.2, +2.0, -4.3, -4.3, -0.2 %; the paper's model +65, +42, +10,
// -30, +5 %.
TEST(PartitionedBob, UnequalRadiiWithinTenPercentOfTheContinuum) {
  gk::LatticeSpec spec;
  spec.kind = gk::LatticeKind::BCC;
  spec.periodic = true;
  spec.gap = -2.4765954252593987e-06;  // with r 1.1 / 0.9 mm: lens a = 0.05 r_ij
  gk::PackingFile f;
  f.provenance = gk::make_provenance("test", "");
  f.snapshots.push_back(gk::make_lattice(spec));
  gk::Snapshot& s = f.snapshots.back();
  const double a = s.container.lengths()[0] / spec.nx;
  for (size_t i = 0; i < s.size(); ++i) {
    const double fx = std::fmod(s.position[i][0] / a, 1.0);
    s.radius[i] = std::min(fx, 1 - fx) < 0.1 ? 1.1e-3 : 0.9e-3;  // corners and body centres
  }
  const std::string cell = dir() + "/cscl.h5";
  gk::write_packing(cell, f);
  const double alphas[] = {4, 10, 100, 1000, 0};
  const double fem[] = {0.675019, 0.494318, 0.173941, 0.0925854, 0.0815467};
  for (int k = 0; k < 5; ++k) {
    const double K = tensor_k(cell, alphas[k], " --set packing.max_overlap=0.1");
    EXPECT_NEAR(K / fem[k], 1.0, 0.10) << "alpha " << alphas[k] << ": K = " << K;
  }
}

// A pressure sweep gives each pressure what a single solve there gives, bit for bit (the face
// quadrature's stored arc lengths are used the same way at the first pressure and the others).
TEST(PartitionedBob, SweepEqualsSingleSolves) {
  const std::string cell = periodic_lattice({"sc", 0.05, 5});
  const std::string sets = " --quiet --set model.name=partitioned-bob --set gas.name=helium";
  ASSERT_EQ(run(bin("thermal/thermal") + " tensor " + cell + sets + " --pressures 100,1000 --out " + dir() + "/sweep.h5").code, 0);
  ASSERT_EQ(run(bin("thermal/thermal") + " tensor " + cell + sets + " --set gas.pressure=1000 --out " + dir() + "/single.h5").code, 0);
  const auto sweep = read_json(dir() + "/sweep.h5")["tensors"][1]["K"], single = read_json(dir() + "/single.h5")["tensors"][0]["K"];
  EXPECT_EQ(sweep, single);
}

TEST(PartitionedBob, BadCombinationsAreNamedErrors) {
  const std::string cell = periodic_lattice({"sc", 0.05, 5});
  const struct {
    std::string sets, expected;
  } cases[] = {
      {" --set model.cylinders=on", "model.cylinders: partitioned-bob has no cylinders"},
      {" --set model.chi=0.7", "model.chi: sets the cylinders of modified-bob"},
      {" --set model.unit_table=" + dir() + "/none.h5", "model.unit_table: unit table does not exist"},
  };
  for (const auto& c : cases) {
    std::string sets = partitioned_sets(10);
    // the later --set wins
    const auto r = run(bin("thermal/thermal") + " tensor " + cell + " --quiet --out " + dir() + "/bad.h5" + sets + c.sets);
    EXPECT_EQ(r.code, 2) << c.sets << ": " << r.output;
    EXPECT_NE(r.output.find(c.expected), std::string::npos) << c.sets << ": " << r.output;
    EXPECT_FALSE(fs::exists(dir() + "/bad.h5"));
  }
  // the unit table is an input: an output over it is refused and the table left as it was
  const std::string table = dir() + "/unit_table_copy.h5";
  fs::copy_file("configs/unit_table.h5", table, fs::copy_options::overwrite_existing);
  const auto size = fs::file_size(table);
  const auto r = run(bin("thermal/thermal") + " tensor " + cell + " --quiet --out " + table + partitioned_sets(10) +
                     " --set model.unit_table=" + table);
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("model.unit_table"), std::string::npos) << r.output;
  EXPECT_EQ(fs::file_size(table), size);
  EXPECT_EQ(run("cmp -s " + table + " configs/unit_table.h5").code, 0);
}

}  // namespace
