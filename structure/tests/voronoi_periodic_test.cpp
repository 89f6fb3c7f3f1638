// Radical cells in periodic boxes against exact lattice answers, a hand-computed radical plane,
// the box volume, and CGAL's periodic triangulation (the cross-check of the explicit copies).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "gk/error.hpp"
#include "gk/structure.hpp"
#include "gk/voronoi.hpp"
#include "gk/voronoi_periodic.hpp"

namespace {

// radical_cells (explicit copies), or CGAL's periodic triangulation as a cross-check.
enum class Route { Images, Periodic };

struct Grains {
  std::vector<gk::Vec3> position;
  std::vector<double> radius;
  gk::Domain box;
};

// n[0] x n[1] x n[2] cubic cells of side a, sites at (cell + basis + 1/4) a: a box [0, n a).
Grains lattice(const std::vector<gk::Vec3>& basis, double a, double r, std::array<int, 3> n) {
  Grains g;
  for (int i = 0; i < n[0]; ++i)
    for (int j = 0; j < n[1]; ++j)
      for (int k = 0; k < n[2]; ++k)
        for (const auto& b : basis) {
          g.position.push_back(
              {(i + b[0] + 0.25) * a, (j + b[1] + 0.25) * a, (k + b[2] + 0.25) * a});
          g.radius.push_back(r);
        }
  g.box = gk::Domain::periodic_box(0, n[0] * a, 0, n[1] * a, 0, n[2] * a);
  return g;
}

const double kR = 1e-3;  // grain radius, m
Grains sc(std::array<int, 3> n) { return lattice({{0, 0, 0}}, 2 * kR, kR, n); }
Grains bcc(int n) {
  return lattice({{0, 0, 0}, {.5, .5, .5}}, 4 * kR / std::sqrt(3.0), kR, {n, n, n});
}
Grains fcc(int n) {
  const double a = 2 * std::sqrt(2.0) * kR;
  return lattice({{0, 0, 0}, {.5, .5, 0}, {.5, 0, .5}, {0, .5, .5}}, a, kR, {n, n, n});
}

gk::PowerCells cells(const Grains& g, Route route = Route::Images) {
  if (route == Route::Periodic) return gk::periodic_cube_radical_cells(g.box, g.position, g.radius);
  return gk::radical_cells(g.box, g.position, g.radius, 3.0);
}

double box_volume(const gk::Domain& b) {
  const gk::Vec3 len = b.lengths();
  return len[0] * len[1] * len[2];
}

// Every grain has the lattice cell: phi_V, face count and flags.
void expect_lattice_cells(const Grains& g, const gk::PowerCells& c, double phi, int faces) {
  ASSERT_EQ(c.volume.size(), g.position.size());
  for (size_t i = 0; i < g.position.size(); ++i) {
    EXPECT_NEAR(gk::voronoi_packing_fraction(g.radius[i], c.volume[i]), phi, 1e-10) << i;
    EXPECT_EQ(c.faces[i], faces) << "grain " << i;
    EXPECT_EQ(c.flags[i], 0) << "grain " << i;
  }
}

void expect_tiles_box(const Grains& g, const gk::PowerCells& c) {
  double total = 0;
  for (double v : c.volume) total += v;
  EXPECT_NEAR(total / box_volume(g.box), 1.0, 1e-10);
}

// Lattice points moved by up to `jitter` lattice spacings, some of them across the box faces
// (wrapped), radii from `radii` at random.
Grains jittered(Grains g, double jitter, const std::vector<double>& radii, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  const double a = 2 * kR;
  for (size_t i = 0; i < g.position.size(); ++i) {
    for (auto& x : g.position[i]) x += jitter * a * u(rng);
    g.radius[i] = radii[rng() % radii.size()];
  }
  return g;
}

const double kPi = M_PI;

TEST(PeriodicCells, FccEveryGrainHasTheRhombicDodecahedron) {
  const double phi = kPi / (3 * std::sqrt(2.0));
  const Grains small = fcc(3);  // 108 grains
  ASSERT_EQ(small.position.size(), 108u);
  expect_lattice_cells(small, cells(small), phi, 12);
  expect_lattice_cells(small, cells(small, Route::Images), phi, 12);
  const Grains large = fcc(5);  // 500 grains: CGAL's periodic triangulation can take them
  expect_lattice_cells(large, cells(large, Route::Periodic), phi, 12);
  expect_lattice_cells(large, cells(large, Route::Images), phi, 12);
}

TEST(PeriodicCells, ScEveryGrainHasTheCube) {
  const Grains small = sc({4, 4, 4});  // CGAL's 1-sheeted cover needs 7^3 or more
  expect_lattice_cells(small, cells(small), kPi / 6, 6);
  const Grains large = sc({8, 8, 8});
  expect_lattice_cells(large, cells(large, Route::Periodic), kPi / 6, 6);
  const Grains dense = sc({14, 14, 14});
  expect_lattice_cells(dense, cells(dense), kPi / 6, 6);
}

// A dense periodic cube, which CGAL's periodic triangulation can take too: the explicit copies
// give its cells (to round-off: its faces add up in another order).
TEST(PeriodicCells, DensePeriodicCubeMatchesCgalsPeriodicTriangulation) {
  const Grains g = jittered(sc({14, 14, 14}), 0.2, {0.9 * kR, kR}, 17);
  const auto images = cells(g), p3 = cells(g, Route::Periodic);
  for (size_t i = 0; i < g.position.size(); ++i) EXPECT_NEAR(p3.volume[i] / images.volume[i], 1.0, 1e-10) << i;
  EXPECT_EQ(p3.faces, images.faces);
}

TEST(PeriodicCells, BccEveryGrainHasTheTruncatedOctahedron) {
  const double phi = kPi * std::sqrt(3.0) / 8;
  const Grains small = bcc(3);
  expect_lattice_cells(small, cells(small), phi, 14);
  const Grains large = bcc(5);
  expect_lattice_cells(large, cells(large, Route::Periodic), phi, 14);
}

TEST(PeriodicCells, NonCubicBoxUsesImages) {
  const Grains g = sc({4, 3, 5});
  expect_lattice_cells(g, cells(g), kPi / 6, 6);
  EXPECT_THROW(cells(g, Route::Periodic), gk::InputError);
}

TEST(PeriodicCells, JitteredSetTilesTheBoxAndBothRoutesAgree) {
  const Grains g = jittered(sc({10, 10, 10}), 0.3, {kR}, 11);
  const auto p3 = cells(g, Route::Periodic), images = cells(g, Route::Images);
  expect_tiles_box(g, p3);
  expect_tiles_box(g, images);
  for (size_t i = 0; i < g.position.size(); ++i) {
    EXPECT_NEAR(images.volume[i] / p3.volume[i], 1.0, 1e-10) << i;
    EXPECT_EQ(images.faces[i], p3.faces[i]) << i;
  }
  const Grains flat = jittered(sc({6, 5, 4}), 0.3, {kR}, 12);  // non-cubic
  expect_tiles_box(flat, cells(flat));
}

// Two identical calls in one process give bit-identical volumes on both routes (see
// RadicalCells.TwoIdenticalCallsGiveBitIdenticalVolumes in structure_test.cpp).
TEST(PeriodicCells, TwoIdenticalCallsGiveBitIdenticalVolumes) {
  const Grains g = jittered(sc({22, 22, 22}), 0.2, {0.9 * kR, kR}, 17);  // 10 648 grains
  for (Route route : {Route::Periodic, Route::Images}) {
    const auto a = cells(g, route), b = cells(g, route);
    size_t differ = 0;
    for (size_t i = 0; i < a.volume.size(); ++i) differ += !(a.volume[i] == b.volume[i]);
    EXPECT_EQ(differ, 0u) << (route == Route::Periodic ? "P3RT3" : "images") << ", of " << a.volume.size();
    EXPECT_EQ(a.faces, b.faces);
  }
}

TEST(PeriodicCells, TwoRadiiTileTheBoxAndBothRoutesAgree) {
  const Grains g = jittered(sc({8, 8, 8}), 0.2, {0.8 * kR, kR}, 13);
  const auto p3 = cells(g, Route::Periodic), images = cells(g, Route::Images);
  expect_tiles_box(g, p3);
  expect_tiles_box(g, images);
  double big = 0, small = 0;
  for (size_t i = 0; i < g.position.size(); ++i) {
    EXPECT_NEAR(images.volume[i] / p3.volume[i], 1.0, 1e-10) << i;
    (g.radius[i] == kR ? big : small) += p3.volume[i];
  }
  EXPECT_GT(big, small);  // about half each, and the large grains get the larger cells
}

TEST(PeriodicCells, RadicalPlaneSitsWherePowersAreEqual) {
  // Grains A (r = 1) at x = 0 and B (r = 0.5) at x = 1.6, repeated with period 3.2 along x and
  // 2 along y and z: the cells are slabs 2 x 2 wide between the radical planes. By hand, the
  // plane at x = t has t^2 - 1 = (1.6 - t)^2 - 0.25, so t = 3.31 / 3.2 = 1.034375.
  Grains g;
  g.position = {{0, 0, 0}, {1.6, 0, 0}};
  g.radius = {1.0, 0.5};
  g.box = gk::Domain::periodic_box(-0.5, 2.7, -1, 1, -1, 1);
  const auto c = cells(g);
  const double t = 1.034375;
  EXPECT_NEAR(c.volume[0], 2 * t * 2 * 2, 1e-12);
  EXPECT_NEAR(c.volume[1], 2 * (1.6 - t) * 2 * 2, 1e-12);
  EXPECT_EQ(c.faces[0], 6);
  EXPECT_EQ(c.faces[1], 6);
}

TEST(PeriodicCells, LateralPeriodicBedBetweenPlates) {
  // SC layers at one radius from the plates: the plate mirrors continue the lattice, so every
  // cell is the cube; only the plates cut cells, nothing laterally.
  Grains g = sc({4, 4, 5});
  const double a = 2 * kR;
  // lateral box shifted: the bed crosses it
  g.box = gk::Domain::laterally_periodic_box(-1.3 * a, 2.7 * a, -0.6 * a, 3.4 * a, 0.25 * a - kR, 4.25 * a + kR);
  const auto c = cells(g);
  for (size_t i = 0; i < g.position.size(); ++i) {
    EXPECT_NEAR(gk::voronoi_packing_fraction(kR, c.volume[i]), kPi / 6, 1e-10) << i;
    EXPECT_EQ(c.faces[i], 6) << i;
    const double z = g.position[i][2];
    const bool plate_layer = z < a || z > 4 * a;
    EXPECT_EQ(c.flags[i], plate_layer ? gk::kCellCutByWall : 0) << i;
  }
  expect_tiles_box(g, c);
}

TEST(PeriodicCells, CentresOutsideThePeriodicBoxAreWrapped) {
  for (const Grains& g :
       {jittered(sc({4, 3, 5}), 0.3, {kR}, 21), jittered(sc({8, 8, 8}), 0.3, {kR}, 22)}) {
    Grains moved = g;
    for (size_t i = 0; i < g.position.size(); i += 3)
      for (int axis = 0; axis < 3; ++axis)
        moved.position[i][axis] += (int(i % 7) - 3) * g.box.lengths()[axis];
    const auto a = cells(g), b = cells(moved);
    for (size_t i = 0; i < g.position.size(); ++i)
      EXPECT_NEAR(b.volume[i] / a.volume[i], 1.0, 1e-10) << i;
  }
  EXPECT_DOUBLE_EQ(gk::wrap_coordinate(-0.25, 0, 1), 0.75);
  EXPECT_DOUBLE_EQ(gk::wrap_coordinate(3.0, 1, 2), 1.0);
  EXPECT_LT(gk::wrap_coordinate(-1e-18, 0, 1), 1.0);  // round-off onto the upper face goes to lo
}

TEST(PeriodicCells, OneGrainFillsTheBox) {
  Grains g;
  g.position = {{0.3, 0.2, 0.9}};
  g.radius = {0.1};
  g.box = gk::Domain::periodic_box(0, 1, 0, 1, 0, 1);
  const auto c = cells(g);
  EXPECT_NEAR(c.volume[0], 1.0, 1e-12);
  EXPECT_EQ(c.faces[0], 6);
}

TEST(PeriodicCells, RefusesAnEmptyBox) {
  Grains g = sc({2, 2, 2});
  g.box.y_max = g.box.y_min;
  EXPECT_THROW(cells(g), gk::InputError);
}

}  // namespace
