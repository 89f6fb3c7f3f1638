// Radical cells pinned to the bits of their volumes, faces and flags: a digest per domain kind, so
// a change of a single site, of the site order or of the summation order fails here. The digests
// are those of the canonical order (power centres from vertices in site order, rings started and
// turned by site indices, faces summed by the other site's index; issue 21), which the parallel
// triangulation needs: the values moved from those of the walled/periodic merge by round-off only
// (volumes <= 1.1e-15 relative on these cases, 5.6e-14 on a 5000-grain cylinder), faces and
// flags not at all. The same digests for 1, 2 and 4 threads (ThreadCount below).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>

#include <tbb/task_arena.h>

#include "gk/packing.hpp"
#include "gk/voronoi.hpp"

namespace {

// FNV-1a over the bytes of every value.
struct Digest {
  uint64_t h = 1469598103934665603ull;
  void add(const void* p, size_t n) {
    const auto* b = static_cast<const unsigned char*>(p);
    for (size_t i = 0; i < n; ++i) h = (h ^ b[i]) * 1099511628211ull;
  }
  void add(double x) { add(&x, sizeof x); }  // NaN is hashed by its bits: a NaN volume stays pinned
  void add(uint64_t x) { add(&x, sizeof x); }
};

uint64_t digest(const gk::PowerCells& c) {
  Digest d;
  for (size_t i = 0; i < c.volume.size(); ++i) {
    d.add(c.volume[i]);
    d.add(uint64_t(c.faces[i]));
    d.add(uint64_t(c.flags[i]));
  }
  for (const gk::CellFace& f : c.face_list) {
    d.add(uint64_t(f.grain) << 32 | f.other);
    d.add(uint64_t(f.other_copy) << 1 | uint64_t(f.other_wall));
    d.add(f.area);
    for (int k = 0; k < 3; ++k) d.add(f.grain_centre[k]), d.add(f.other_centre[k]);
    d.add(uint64_t(f.n_vertices));
  }
  for (const gk::Vec3& v : c.face_vertices)
    for (double x : v) d.add(x);
  return d.h;
}

// A reproducible stream in [0, 1) (no std distribution: their algorithms are the library's).
struct Stream {
  uint64_t s;
  double next() {
    s += 0x9e3779b97f4a7c15ull;
    uint64_t z = s;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return double((z ^ (z >> 31)) >> 11) * 0x1.0p-53;
  }
};

// A simple-cubic lattice of spacing a in `d`'s bounds, moved by up to 0.2 a, radii 0.4 a or
// 0.45 a at random; a cylinder keeps the sites inside its mantle.
gk::Snapshot grains(const gk::Domain& d, double a, uint64_t seed) {
  gk::Snapshot s;
  s.container = d;
  Stream rng{seed};
  const gk::Vec3 lo = d.lower(), hi = d.upper();
  for (double z = lo[2] + 0.5 * a; z < hi[2]; z += a)
    for (double y = lo[1] + 0.5 * a; y < hi[1]; y += a)
      for (double x = lo[0] + 0.5 * a; x < hi[0]; x += a) {
        gk::Vec3 p = {x, y, z};
        for (double& c : p) c += 0.4 * a * (rng.next() - 0.5);
        const double r = rng.next() < 0.5 ? 0.4 * a : 0.45 * a;
        if (d.is_cylinder() && d.lateral_clearance(p) < 0.3 * a) continue;
        s.position.push_back(p);
        s.radius.push_back(r);
        s.id.push_back(int64_t(s.size()));
      }
  return s;
}

std::string hex(uint64_t h) {
  char b[24];
  std::snprintf(b, sizeof b, "0x%016llx", static_cast<unsigned long long>(h));
  return b;
}

void expect_pinned(const gk::Snapshot& s, uint64_t volumes_only, uint64_t with_faces) {
  EXPECT_EQ(hex(digest(gk::radical_cells(s, 3.0, false))), hex(volumes_only));
  EXPECT_EQ(hex(digest(gk::radical_cells(s, 3.0, true))), hex(with_faces));
}

const double kA = 2e-3;  // lattice spacing, m

TEST(RadicalCellsPinned, WalledBox) {
  expect_pinned(grains(gk::Domain::box(0, 8 * kA, 0, 7 * kA, 0, 9 * kA), kA, 1), 0x2890b5f9e75cbe3bull, 0x1786abfb74457693ull);
}

TEST(RadicalCellsPinned, Cylinder) {
  expect_pinned(grains(gk::Domain::cylinder(0.001, -0.002, 5 * kA, 0, 8 * kA), kA, 2), 0x1c6aac4878028509ull, 0x682052bb00bbed54ull);
}

TEST(RadicalCellsPinned, LaterallyPeriodicBox) {
  expect_pinned(grains(gk::Domain::laterally_periodic_box(-kA, 7 * kA, 0, 6 * kA, 0, 8 * kA), kA, 3), 0xc168851003a734e9ull, 0xf29b4e6d34e69d6full);
}

TEST(RadicalCellsPinned, PeriodicBox) {
  expect_pinned(grains(gk::Domain::periodic_box(0, 7 * kA, 0, 7 * kA, -kA, 6 * kA), kA, 4), 0x6dfc304abcf7ca76ull, 0x9722516b6a9ec897ull);
}

// The stored regression packings (walled boxes), as the structure and thermal stages read them.
TEST(RadicalCellsPinned, RegressionPackings) {
  const std::string data = GK_SOURCE_DIR "/data/regression/";
  expect_pinned(gk::read_snapshot(data + "fcc_lattice.h5"), 0x771a7a5cc0b10ef2ull, 0x9ab6f42e19cefafaull);
  expect_pinned(gk::read_snapshot(data + "pebbles_cut.h5"), 0x7f5254a34acef147ull, 0xac4a6f8c7699ab1dull);
  expect_pinned(gk::read_snapshot(data + "packer_small.h5"), 0xe82dba16b0be18d3ull, 0xa650cc969a62b4d2ull);
}

// Thread count and repetition change no bit: 20^3 jittered grains (so CGAL's parallel insertion
// and the per-grain loops split the work) and a perfect simple-cubic lattice of 16^3 (eight
// co-spherical sites per cube, where the triangulation is decided by CGAL's symbolic
// perturbation), on 1, 2 and 4 threads and twice on 2 in one process.
TEST(RadicalCellsPinned, ThreadCountChangesNoBit) {
  const gk::Snapshot jittered = grains(gk::Domain::box(0, 20 * kA, 0, 20 * kA, 0, 20 * kA), kA, 5);
  ASSERT_GT(jittered.size(), 7000u);
  gk::Snapshot lattice;
  lattice.container = gk::Domain::box(0, 16 * kA, 0, 16 * kA, 0, 16 * kA);
  for (int z = 0; z < 16; ++z)
    for (int y = 0; y < 16; ++y)
      for (int x = 0; x < 16; ++x) {
        lattice.position.push_back({(x + 0.5) * kA, (y + 0.5) * kA, (z + 0.5) * kA});
        lattice.radius.push_back(0.45 * kA);
        lattice.id.push_back(int64_t(lattice.size()));
      }
  for (const gk::Snapshot* s : {&jittered, static_cast<const gk::Snapshot*>(&lattice)}) {
    const auto on = [&](int threads, bool faces) {
      tbb::task_arena arena(threads);
      uint64_t h = 0;
      arena.execute([&] { h = digest(gk::radical_cells(*s, 3.0, faces)); });
      return hex(h);
    };
    const std::string one = on(1, false), one_faces = on(1, true);
    EXPECT_EQ(on(2, false), one);
    EXPECT_EQ(on(2, false), one);
    EXPECT_EQ(on(4, false), one);
    EXPECT_EQ(on(4, true), one_faces);
  }
  // A lattice cell is the cube a^3 whatever the triangulation's choices.
  const gk::PowerCells cells = gk::radical_cells(lattice, 3.0, false);
  for (double v : cells.volume) ASSERT_NEAR(v, kA * kA * kA, 1e-12 * kA * kA * kA);
}

// Slabs whose first halo is too thin: grains of radius 0.05 a have cells of size a, so the halo
// of two diameters (0.2 a) leaves cell vertices that a site beyond it could reach, and a slab
// is redone deeper. With images 10 diameters deep no grain is on the hull, so only the vertex
// test guards the cells; with 3 diameters some grains are (their infinite cells send a slab on
// until it holds every site). On 2 and 4 threads (2 and 4 slabs) the same bits as on one thread
// (one triangulation of every site), faces too.
TEST(RadicalCellsPinned, SlabsDeepenTheirHaloUntilEveryCellCloses) {
  gk::Snapshot sparse = grains(gk::Domain::box(0, 20 * kA, 0, 20 * kA, 0, 20 * kA), kA, 6);
  for (double& r : sparse.radius) r = 0.05 * kA;
  ASSERT_GT(sparse.size(), 7000u);
  for (const double depth : {10.0, 3.0}) {
    const auto on = [&](int threads, bool faces) {
      tbb::task_arena arena(threads);
      gk::PowerCells c;
      arena.execute([&] { c = gk::radical_cells(sparse, depth, faces); });
      return c;
    };
    const gk::PowerCells one = on(1, true);
    size_t unbounded = 0, bounded = 0;
    double sum = 0;
    for (size_t i = 0; i < one.flags.size(); ++i) {
      unbounded += (one.flags[i] & gk::kCellUnbounded) != 0;
      if (one.flags[i] == 0) ++bounded, sum += one.volume[i];
    }
    if (depth == 10.0) EXPECT_EQ(unbounded, 0u);
    else EXPECT_GT(unbounded, 0u);
    EXPECT_GT(bounded, 4000u);
    EXPECT_EQ(hex(digest(on(2, true))), hex(digest(one))) << "images " << depth << " diameters deep";
    EXPECT_EQ(hex(digest(on(4, false))), hex(digest(on(1, false)))) << "images " << depth << " diameters deep";
    // The interior cells tile the space their grains' lattice spans: mean volume a^3 to 2 %.
    EXPECT_NEAR(sum / bounded, kA * kA * kA, 0.02 * kA * kA * kA);
  }
}

}  // namespace
