// Structure stage: radical cells, bond order, maps and statistics against exact answers.
#include <gtest/gtest.h>

#include <boost/math/special_functions/spherical_harmonic.hpp>
#include <cmath>
#include <filesystem>
#include <random>

#include "gk/bond_order.hpp"
#include "gk/error.hpp"
#include "gk/grid_map.hpp"
#include "gk/lattice.hpp"
#include "gk/neighbours.hpp"
#include "gk/packing.hpp"
#include "gk/path_guard.hpp"
#include "gk/statistics.hpp"
#include "gk/structure.hpp"
#include "gk/voronoi.hpp"

namespace {

gk::Snapshot lattice(gk::LatticeKind kind, int cells) {
  gk::LatticeSpec s;
  s.kind = kind;
  s.radius = 1e-3;
  s.nx = s.ny = s.nz = cells;
  return gk::make_lattice(s);
}

// Grains whose centres are at least `diameters` grain diameters from every wall.
std::vector<uint8_t> deep(const gk::Snapshot& s, double diameters) {
  std::vector<uint8_t> m(s.size());
  for (size_t i = 0; i < s.size(); ++i)
    m[i] = gk::wall_distance(s.container, s.position[i]) >= diameters * 2 * s.radius[i];
  return m;
}

size_t count(const std::vector<uint8_t>& m) { return std::count(m.begin(), m.end(), 1); }

// Grains with whole neighbour shells (two diameters from every wall) have the bulk cell.
void expect_bulk_phi(const gk::Snapshot& s, double exact) {
  const auto r = gk::analyse_structure(s);
  const auto& g = r.grains;
  const auto inner = deep(s, 2.0);
  ASSERT_GT(count(inner), 8u);
  for (size_t i = 0; i < s.size(); ++i)
    if (inner[i]) {
      EXPECT_TRUE(g.interior[i]) << i;
      EXPECT_NEAR(g.phi_v[i], exact, 1e-9) << "grain " << i;
    }
  // Wall images close every cell against the tight box: the cells tile it exactly.
  double total = 0;
  for (double v : g.volume) total += v;
  EXPECT_NEAR(total / s.container.volume(), 1.0, 1e-9);
}

std::vector<gk::Vec3> random_points(size_t n, double side, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, side);
  std::vector<gk::Vec3> p(n);
  for (auto& x : p) x = {u(rng), u(rng), u(rng)};
  return p;
}

}  // namespace

TEST(RadicalCells, SimpleCubicIsPiOverSix) { expect_bulk_phi(lattice(gk::LatticeKind::SC, 7), M_PI / 6); }
TEST(RadicalCells, BodyCentredCubic) {
  expect_bulk_phi(lattice(gk::LatticeKind::BCC, 5), M_PI * std::sqrt(3.0) / 8);
}
TEST(RadicalCells, FaceCentredCubicIsClosePacked) {
  expect_bulk_phi(lattice(gk::LatticeKind::FCC, 5), M_PI / (3 * std::sqrt(2.0)));
}

TEST(RadicalCells, HexagonalClosePacked) {
  expect_bulk_phi(lattice(gk::LatticeKind::HCP, 8), M_PI / (3 * std::sqrt(2.0)));
}

// `packer lattice --periodic`: the cell written and read back is periodic along x, y and z, and
// every grain has the bulk cell (no surface, no grain near a wall).
void expect_periodic_cell_phi(gk::LatticeKind kind, int cells, double exact) {
  gk::LatticeSpec spec;
  spec.kind = kind;
  spec.radius = 1e-3;
  spec.gap = 1e-5;
  spec.nx = spec.ny = spec.nz = cells;
  spec.periodic = true;
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("gk_periodic_lattice_" + std::to_string(static_cast<int>(kind)) + ".h5")).string();
  gk::PackingFile f;
  f.snapshots.push_back(gk::make_lattice(spec));
  gk::write_packing(path, f);
  const gk::Snapshot s = gk::read_snapshot(path);
  std::filesystem::remove(path);
  std::filesystem::remove(gk::sibling_path(path, ".xdmf"));
  for (int k = 0; k < 3; ++k) EXPECT_TRUE(s.container.periodic(k)) << "axis " << k;
  EXPECT_FALSE(s.container.has_plates());
  // the gap holds across the faces: the closest pair is a_nn apart, some of them through a face
  const gk::Snapshot& w = f.snapshots.back();
  double closest = INFINITY;
  for (size_t i = 0; i < w.size(); ++i)
    for (size_t j = i + 1; j < w.size(); ++j) closest = std::min(closest, w.container.distance(w.position[i], w.position[j]));
  EXPECT_NEAR(closest, 2 * spec.radius + spec.gap, 1e-15);
  const auto r = gk::analyse_structure(s);
  ASSERT_EQ(r.globals.counts.interior, s.size());
  EXPECT_EQ(r.globals.counts.near_wall, 0u);
  double total = 0;
  for (size_t i = 0; i < s.size(); ++i) {
    EXPECT_TRUE(r.grains.interior[i]) << i;
    EXPECT_NEAR(r.grains.phi_v[i] * std::pow(1 + spec.gap / (2 * spec.radius), 3), exact, 1e-9) << "grain " << i;
    total += r.grains.volume[i];
  }
  EXPECT_NEAR(total / s.container.volume(), 1.0, 1e-9);  // the cells tile the box
}

TEST(PeriodicLattice, FccEveryGrainClosePacked) { expect_periodic_cell_phi(gk::LatticeKind::FCC, 3, M_PI / (3 * std::sqrt(2.0))); }
TEST(PeriodicLattice, ScEveryGrainPiOverSix) { expect_periodic_cell_phi(gk::LatticeKind::SC, 4, M_PI / 6); }
TEST(PeriodicLattice, BccAndHcp) {
  expect_periodic_cell_phi(gk::LatticeKind::BCC, 3, M_PI * std::sqrt(3.0) / 8);
  expect_periodic_cell_phi(gk::LatticeKind::HCP, 4, M_PI / (3 * std::sqrt(2.0)));
}

TEST(PeriodicLattice, RefusesCellsTooSmallForOneImage) {
  gk::LatticeSpec spec;
  spec.periodic = true;
  spec.nx = spec.ny = spec.nz = 2;  // SC: a neighbour half a period away would be two bonds
  EXPECT_THROW(gk::make_lattice(spec), gk::InputError);
  spec.kind = gk::LatticeKind::HCP;
  spec.nx = spec.ny = spec.nz = 5;  // odd rows: the AB stacking does not repeat
  EXPECT_THROW(gk::make_lattice(spec), gk::InputError);
}

TEST(RadicalCells, FccInteriorMeanIsExact) {
  // In FCC the second layer already has a whole shell: every interior grain is a bulk grain.
  const auto r = gk::analyse_structure(lattice(gk::LatticeKind::FCC, 4));
  EXPECT_NEAR(r.globals.mean_phi_v, 0.7404804896930610, 1e-9);
  EXPECT_GT(r.globals.counts.interior, 50u);
  EXPECT_LT(r.globals.counts.interior, 256u);
}

TEST(RadicalCells, FacesCountVoronoiNeighbours) {
  const auto fcc_s = lattice(gk::LatticeKind::FCC, 4), bcc_s = lattice(gk::LatticeKind::BCC, 5);
  const auto fcc = gk::analyse_structure(fcc_s), bcc = gk::analyse_structure(bcc_s);
  const auto fcc_in = deep(fcc_s, 2.0), bcc_in = deep(bcc_s, 2.0);
  for (size_t i = 0; i < fcc_s.size(); ++i)
    if (fcc_in[i]) { EXPECT_EQ(fcc.grains.faces[i], 12); }  // rhombic dodecahedron
  for (size_t i = 0; i < bcc_s.size(); ++i)
    if (bcc_in[i]) { EXPECT_EQ(bcc.grains.faces[i], 14); }  // truncated octahedron
  EXPECT_GT(count(bcc_in), 8u);
}

TEST(RadicalCells, SurfaceGrainsAreFlaggedWithReasons) {
  const auto s = lattice(gk::LatticeKind::FCC, 4);
  const auto r = gk::analyse_structure(s);
  const auto& c = r.globals.counts;
  EXPECT_EQ(c.interior + c.excluded, s.size());
  for (size_t i = 0; i < s.size(); ++i) {
    // Outermost grains touch the walls: their cells are cut by the wall images.
    if (gk::wall_distance(s.container, s.position[i]) < 1.01 * s.radius[i]) {
      EXPECT_TRUE(r.grains.cell_flags[i] & gk::kCellCutByWall) << i;
      EXPECT_TRUE(r.grains.near_wall[i]);
      EXPECT_FALSE(r.grains.interior[i]);
    }
  }
  EXPECT_GT(c.cut_by_wall, 0u);
  EXPECT_EQ(c.unbounded, 0u);
  EXPECT_EQ(c.hidden, 0u);
}

TEST(RadicalCells, WithoutImagesHullCellsAreUnbounded) {
  const auto s = lattice(gk::LatticeKind::SC, 4);
  const auto cells = gk::radical_cells(s, 0.0);  // no wall images at all
  size_t unbounded = 0;
  for (size_t i = 0; i < s.size(); ++i) {
    const bool on_hull = gk::wall_distance(s.container, s.position[i]) < 1.5 * s.radius[i];
    EXPECT_EQ(bool(cells.flags[i] & gk::kCellUnbounded), on_hull) << i;
    EXPECT_EQ(std::isnan(cells.volume[i]), on_hull);
    unbounded += on_hull;
  }
  EXPECT_EQ(unbounded, 64u - 8u);  // 4^3 grains minus the 2^3 inner ones
}

// Two identical calls in one process give bit-identical volumes. The first call's blocks of
// cells come from mmap and are freed, which raises glibc's mmap threshold: the second call's
// blocks lie on the heap in another address order. Cells used to be ordered by address (as
// CGAL's finite_edges() does), so a face could be taken at another cell and summed in another
// order (last-bit differences in 1 volume in ~10); they are ordered by storage position now.
TEST(RadicalCells, TwoIdenticalCallsGiveBitIdenticalVolumes) {
  gk::Snapshot s = lattice(gk::LatticeKind::FCC, 14);  // 10 976 grains
  std::mt19937_64 rng(21);
  std::uniform_real_distribution<double> u(-0.1e-3, 0.1e-3);
  for (auto& p : s.position)
    for (auto& x : p) x += u(rng);
  const auto a = gk::radical_cells(s), b = gk::radical_cells(s);
  ASSERT_EQ(a.volume.size(), b.volume.size());
  size_t differ = 0;
  for (size_t i = 0; i < a.volume.size(); ++i)
    differ += !(a.volume[i] == b.volume[i] || (std::isnan(a.volume[i]) && std::isnan(b.volume[i])));
  EXPECT_EQ(differ, 0u) << "of " << a.volume.size() << " volumes";
  EXPECT_EQ(a.faces, b.faces);
  EXPECT_EQ(a.flags, b.flags);
}

TEST(RadicalCells, BinaryMixtureTilesTheBoxAndFavoursLargeGrains) {
  // Random sequential addition of 150 large and 300 small non-overlapping grains.
  const double side = 0.03, r_big = 1.5e-3, r_small = 1e-3;
  gk::Snapshot s;
  s.container = gk::Domain::box(0, side, 0, side, 0, side);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0, 1);
  for (int want_big = 150, want_small = 300; want_big + want_small > 0;) {
    const double r = want_big > 0 ? r_big : r_small;
    const gk::Vec3 p = {r + u(rng) * (side - 2 * r), r + u(rng) * (side - 2 * r), r + u(rng) * (side - 2 * r)};
    bool free = true;
    for (size_t j = 0; j < s.size() && free; ++j) {
      const auto& q = s.position[j];
      free = std::hypot(p[0] - q[0], p[1] - q[1], p[2] - q[2]) > r + s.radius[j];
    }
    if (!free) continue;
    s.position.push_back(p);
    s.radius.push_back(r);
    s.id.push_back(int64_t(s.size()));
    (want_big > 0 ? want_big : want_small)--;
  }
  const auto radical = gk::radical_cells(s, 6.0);
  double total = 0, big_rad = 0, small_rad = 0, big_plain = 0, small_plain = 0;
  for (size_t i = 0; i < s.size(); ++i) {
    ASSERT_TRUE(std::isfinite(radical.volume[i])) << i;
    total += radical.volume[i];
  }
  EXPECT_NEAR(total / s.container.volume(), 1.0, 1e-9);

  gk::Snapshot plain = s;
  std::fill(plain.radius.begin(), plain.radius.end(), r_small);  // equal weights: plain Voronoi
  const auto voronoi = gk::radical_cells(plain, 6.0);
  for (size_t i = 0; i < s.size(); ++i)
    (s.radius[i] == r_big ? big_rad : small_rad) += radical.volume[i],
        (s.radius[i] == r_big ? big_plain : small_plain) += voronoi.volume[i];
  EXPECT_NEAR((big_plain + small_plain) / s.container.volume(), 1.0, 1e-9);
  EXPECT_GT(big_rad, 1.05 * big_plain);
  EXPECT_LT(small_rad, 0.97 * small_plain);
}

TEST(BondOrder, HarmonicsAgreeWithBoost) {
  // closed forms of P_6^m against boost::math::spherical_harmonic (acos, atan2, its own Legendre)
  std::mt19937_64 rng(3);
  std::normal_distribution<double> n(0, 1);
  for (int k = 0; k < 53; ++k) {
    gk::Vec3 v = {n(rng), n(rng), n(rng)};
    if (k >= 50) v = std::array<gk::Vec3, 3>{{{0, 0, 1}, {0, 0, -1}, {0, 1, 0}}}[k - 50];  // poles, equator
    const double len = std::hypot(v[0], v[1], v[2]);
    for (auto& x : v) x /= len;
    const auto y = gk::spherical_harmonics_6(v);
    const double theta = std::acos(v[2]), phi = std::atan2(v[1], v[0]);
    for (int m = 0; m <= 6; ++m) {
      const auto b = boost::math::spherical_harmonic(6, m, theta, phi);
      EXPECT_NEAR(y[m].real(), b.real(), 1e-12);
      EXPECT_NEAR(y[m].imag(), b.imag(), 1e-12);
    }
  }
}

TEST(BondOrder, CloseLatticesHaveFullS6AndSteinhardtValues) {
  struct Case { gk::LatticeKind kind; int cells; double q6; };
  for (const Case c : {Case{gk::LatticeKind::FCC, 5, 0.57452}, Case{gk::LatticeKind::HCP, 10, 0.48476}}) {
    const auto s = lattice(c.kind, c.cells);
    const auto r = gk::analyse_structure(s);
    const auto inner = deep(s, 2.0);  // whole neighbour shells of whole shells
    ASSERT_GT(count(inner), 10u);
    for (size_t i = 0; i < s.size(); ++i) {
      if (!inner[i]) continue;
      EXPECT_EQ(r.grains.s6[i], 12) << i;
      EXPECT_NEAR(r.grains.q6[i], c.q6, 5e-6) << i;
      // Touching lattice: overlap 0 up to round-off, so contact or zero gap.
      EXPECT_EQ(r.grains.contacts[i] + r.grains.gap_neighbours[i], 12);
    }
    EXPECT_GT(r.globals.mean_s6, 11.0);
  }
}

TEST(BondOrder, JitteredFccKeepsS6RandomPointsDoNot) {
  auto s = lattice(gk::LatticeKind::FCC, 5);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-0.05e-3, 0.05e-3);  // 5 % of the radius
  for (auto& p : s.position)
    for (auto& x : p) x += u(rng);
  const auto inner = deep(s, 2.0);
  const auto jitter = gk::bond_order(s.position, gk::build_neighbours(s.container, s.position, s.radius, 0.5), 0.7);
  for (size_t i = 0; i < s.size(); ++i)
    if (inner[i]) { EXPECT_EQ(jitter.s6[i], 12) << i; }

  const auto p = random_points(4000, 1.0, 5);
  const std::vector<double> r(p.size(), 1e-3);
  const auto rnd = gk::bond_order(p, gk::build_neighbours(gk::Domain::box(0, 1, 0, 1, 0, 1), p, r, 0.5), 0.7);
  double mean = 0;
  for (int v : rnd.s6) mean += v;
  mean /= rnd.s6.size();
  EXPECT_LT(mean, 3.0);
  EXPECT_GT(mean, 0.0);
}

TEST(BondOrder, ThresholdIsConfigurable) {
  const auto p = random_points(2000, 1.0, 9);
  const std::vector<double> r(p.size(), 1e-3);
  const auto t = gk::build_neighbours(gk::Domain::box(0, 1, 0, 1, 0, 1), p, r, 0.5);
  const auto strict = gk::bond_order(p, t, 0.9), loose = gk::bond_order(p, t, 0.3);
  long a = 0, b = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    EXPECT_LE(strict.s6[i], loose.s6[i]);
    a += strict.s6[i], b += loose.s6[i];
  }
  EXPECT_LT(a, b);
}

TEST(Neighbours, ContactsAndGapNeighboursUseTheThermalCutoff) {
  // SC lattice with a gap of 0.4 r between neighbours: no contacts, 6 gap neighbours at eps 0.5
  // (r_ij = r), none at eps 0.3; the next shell at 2.83 r is far beyond the cutoff.
  gk::LatticeSpec spec;
  spec.radius = 1e-3;
  spec.gap = 0.4e-3;
  spec.nx = spec.ny = spec.nz = 6;
  const auto s = gk::make_lattice(spec);
  const auto inner = deep(s, 1.5);
  for (double eps : {0.5, 0.3}) {
    gk::StructureOptions o;
    o.gap_epsilon = eps;
    const auto r = gk::analyse_structure(s, o);
    for (size_t i = 0; i < s.size(); ++i)
      if (inner[i]) {
        EXPECT_EQ(r.grains.contacts[i], 0);
        EXPECT_EQ(r.grains.gap_neighbours[i], eps > 0.4 ? 6 : 0);
      }
  }
  spec.gap = -1e-6;  // slight overlap: 6 contacts
  const auto r = gk::analyse_structure(gk::make_lattice(spec));
  EXPECT_NEAR(r.globals.mean_coordination, 6.0, 1e-12);
}

TEST(StructureInput, BadInputsNameTheField) {
  auto expect_error = [](const gk::Snapshot& s, const std::string& field, const std::string& needle) {
    try {
      gk::analyse_structure(s, {}, "p.h5");
      FAIL() << "no error for " << needle;
    } catch (const gk::InputError& e) {
      EXPECT_EQ(e.field(), field);
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
      EXPECT_EQ(e.file(), "p.h5");
    }
  };
  auto s = lattice(gk::LatticeKind::SC, 3);  // 27 grains
  { auto b = s; b.position.resize(12); b.radius.resize(12); b.id.resize(12);
    expect_error(b, "radius", "at least 13"); }
  { auto b = s; b.position[5] = b.position[9]; expect_error(b, "position", "coincident"); }
  { auto b = s; b.position[4][1] = NAN; expect_error(b, "position", "non-finite"); }
  { auto b = s; b.radius[2] = NAN; expect_error(b, "radius", "radius"); }
}

TEST(Statistics, PearsonAndWeightedMeans) {
  const std::vector<double> x{1, 2, 3, 4, 5}, up{3, 5, 7, 9, 11}, down{5, 4, 3, 2, 1},
      mixed{2, 1, 4, 3, 5}, flat{2, 2, 2, 2, 2};
  EXPECT_NEAR(gk::pearson(x, up, {}), 1.0, 1e-15);
  EXPECT_NEAR(gk::pearson(x, down, {}), -1.0, 1e-15);
  EXPECT_NEAR(gk::pearson(x, mixed, {}), 0.8, 1e-15);  // cov 2 / (var 2.5 ... ) = 8/10
  EXPECT_TRUE(std::isnan(gk::pearson(x, flat, {})));
  EXPECT_NEAR(gk::pearson(x, mixed, {1, 1, 1, 1, 0}), 0.6, 1e-15);
  EXPECT_NEAR(gk::weighted_mean(x, {1, 0, 0, 0, 3}, {}), 4.0, 1e-15);
  const auto m = gk::masked_mean({1, NAN, 3}, {});
  EXPECT_EQ(m.count, 2u);
  EXPECT_DOUBLE_EQ(m.mean, 2.0);
}

TEST(Statistics, Splitmix64AndQuantileHandValues) {
  uint64_t state = 0;
  EXPECT_EQ(gk::splitmix64(state), 0xE220A8397B1DCDAFULL);  // published first output from seed 0
  EXPECT_EQ(gk::splitmix64(state), 0x6E789E6AA1B965F4ULL);
  const std::vector<double> v{1, 2, 3, 4};
  EXPECT_DOUBLE_EQ(gk::sorted_quantile(v, 0.5), 2.5);
  EXPECT_DOUBLE_EQ(gk::sorted_quantile(v, 0.25), 1.75);  // h = 0.75: 1 + 0.75 * (2 - 1)
  EXPECT_DOUBLE_EQ(gk::sorted_quantile(v, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(gk::sorted_quantile(v, 1.0), 4.0);
  EXPECT_TRUE(std::isnan(gk::sorted_quantile({}, 0.5)));
}

TEST(Statistics, BootstrapIntervalOfPerfectlyCorrelatedSampleIsAPoint) {
  std::vector<double> x(300), up(300), down(300);
  for (size_t i = 0; i < x.size(); ++i) x[i] = double(i), up[i] = 2 * x[i] + 1, down[i] = 5 - 3 * x[i];
  const auto a = gk::bootstrap_pearson(x, up, {});
  EXPECT_NEAR(a.r, 1.0, 1e-12);
  EXPECT_NEAR(a.lo, 1.0, 1e-12);
  EXPECT_NEAR(a.hi, 1.0, 1e-12);
  EXPECT_EQ(a.used, 2000);
  EXPECT_EQ(a.pairs, 300u);
  const auto b = gk::bootstrap_pearson(x, down, {});
  EXPECT_NEAR(b.lo, -1.0, 1e-12);
  EXPECT_NEAR(b.hi, -1.0, 1e-12);
}

TEST(Statistics, BootstrapIntervalOfUncorrelatedSampleContainsZeroWithTheNormalWidth) {
  // y = x^2 over x symmetric about 0: Pearson r = 0 exactly (dependent, but not linearly).
  std::vector<double> x, y;
  for (int i = -200; i <= 200; ++i) x.push_back(i), y.push_back(double(i) * i);
  const auto c = gk::bootstrap_pearson(x, y, {});
  EXPECT_NEAR(c.r, 0.0, 1e-12);
  EXPECT_LT(c.lo, 0.0);
  EXPECT_GT(c.hi, 0.0);
  // Independent pseudo-random pairs, n = 2000: sd of r ~ 1/sqrt(n), so the 95 % interval is
  // about 2 * 1.96 / sqrt(2000) = 0.088 wide and holds 0.
  uint64_t st = 99;
  std::vector<double> u(2000), w(2000);
  for (size_t i = 0; i < u.size(); ++i) u[i] = double(gk::splitmix64(st) >> 11), w[i] = double(gk::splitmix64(st) >> 11);
  const auto d = gk::bootstrap_pearson(u, w, {});
  EXPECT_LT(d.lo, 0.0);
  EXPECT_GT(d.hi, 0.0);
  EXPECT_NEAR(d.hi - d.lo, 2 * 1.96 / std::sqrt(2000.0), 0.015);
}

TEST(Statistics, BootstrapIsSeededAndRefusesUndefinedCoefficients) {
  std::vector<double> x(100), y(100);
  uint64_t st = 5;
  for (size_t i = 0; i < x.size(); ++i) x[i] = double(i), y[i] = double(i) + double(gk::splitmix64(st) % 50);
  const auto a = gk::bootstrap_pearson(x, y, {}), b = gk::bootstrap_pearson(x, y, {});
  EXPECT_EQ(a.lo, b.lo);  // bit-identical on a rerun
  EXPECT_EQ(a.hi, b.hi);
  EXPECT_LT(a.lo, a.r);
  EXPECT_GT(a.hi, a.r);
  const auto c = gk::bootstrap_pearson(x, y, {}, {2000, 7, 0.95});
  EXPECT_NE(a.lo, c.lo);  // another seed, another resample
  const auto n90 = gk::bootstrap_pearson(x, y, {}, {2000, 20261215, 0.90});
  EXPECT_GT(n90.lo, a.lo);  // a 90 % interval lies inside the 95 % one
  EXPECT_LT(n90.hi, a.hi);
  // Fewer than 3 pairs, a constant field, NaN pairs and the mask.
  EXPECT_TRUE(std::isnan(gk::bootstrap_pearson({1, 2}, {3, 5}, {}).lo));
  const auto flat = gk::bootstrap_pearson(x, std::vector<double>(100, 2.0), {});
  EXPECT_TRUE(std::isnan(flat.r));
  EXPECT_TRUE(std::isnan(flat.lo));
  EXPECT_TRUE(std::isnan(flat.hi));
  const auto m = gk::bootstrap_pearson({1, 2, 3, NAN, 5}, {2, 4, 6, 1, 7}, {1, 1, 1, 1, 0});
  EXPECT_EQ(m.pairs, 3u);
  EXPECT_NEAR(m.r, 1.0, 1e-12);
}

TEST(Maps, BoxSectionsAverageOverYAndCountEveryGrain) {
  const auto s = lattice(gk::LatticeKind::SC, 4);  // cells of one diameter hold one column each
  const auto g = gk::make_map_grid(s.container, gk::mean_diameter(s.radius));
  EXPECT_FALSE(g.radial);
  ASSERT_EQ(g.n0, 4u);
  ASSERT_EQ(g.nz, 4u);
  std::vector<double> z(s.size());
  for (size_t i = 0; i < s.size(); ++i) z[i] = s.position[i][2];
  const auto m = gk::bin_field(g, s.container, s.position, z, {}, "z");
  for (size_t iz = 0; iz < 4; ++iz)
    for (size_t ix = 0; ix < 4; ++ix) {
      EXPECT_EQ(m.count[iz * 4 + ix], 4);  // the four grains along y
      EXPECT_NEAR(m.mean[iz * 4 + ix], s.container.z_bottom + (2 * iz + 1) * 1e-3, 1e-12);
    }
  const std::string csv = gk::maps_csv(g, {m});
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "x_lo,x_hi,z_lo,z_hi,z_mean,z_count");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 17);
}

TEST(Maps, CylinderUsesRadialDistance) {
  gk::LatticeSpec spec;
  spec.kind = gk::LatticeKind::SC;
  spec.nx = spec.ny = 10;
  spec.nz = 3;
  spec.cylinder = true;
  spec.cylinder_radius = 9e-3;
  const auto s = gk::make_lattice(spec);
  const auto g = gk::make_map_grid(s.container, 2e-3);
  ASSERT_TRUE(g.radial);
  EXPECT_EQ(g.n0, size_t(std::ceil(s.container.radius / 2e-3 - 1e-9)));
  std::vector<double> rho(s.size());
  for (size_t i = 0; i < s.size(); ++i)
    rho[i] = std::hypot(s.position[i][0] - s.container.center_x, s.position[i][1] - s.container.center_y);
  const auto m = gk::bin_field(g, s.container, s.position, rho, {}, "rho");
  int64_t total = 0;
  for (size_t k = 0; k < m.count.size(); ++k) {
    total += m.count[k];
    const size_t i0 = k % g.n0;
    if (m.count[k]) {
      EXPECT_GE(m.mean[k], g.edge0(i0));
      EXPECT_LT(m.mean[k], g.edge0(i0 + 1));
    }
  }
  EXPECT_EQ(total, int64_t(s.size()));
}
