// Issue 13: the Domain (minimum image, wrapping), the one neighbour query (pairs and k nearest,
// periodic-aware) against brute force, and packing format version 2 (periodic boxes; version 1
// still read).
#include <gtest/gtest.h>
#include <hdf5.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <random>
#include <string>
#include <tuple>
#include <vector>

#include "gk/contact_units.hpp"
#include "gk/error.hpp"
#include "gk/h5.hpp"
#include "gk/neighbour_query.hpp"
#include "gk/overlap.hpp"
#include "gk/packing.hpp"
#include "gk/provenance.hpp"

namespace {

std::string tmp(const std::string& name) { return ::testing::TempDir() + "gk_domain_" + name; }

std::vector<gk::Vec3> random_points(size_t n, const gk::Domain& d, unsigned seed) {
  std::mt19937_64 rng(seed);
  const gk::Vec3 lo = d.lower(), len = d.lengths();
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<gk::Vec3> p(n);
  for (auto& q : p)
    for (int k = 0; k < 3; ++k) q[k] = lo[k] + len[k] * u(rng);
  return p;
}

// (i, j, delta) of every pair i < j within `radius`, by trying all 27 images of j.
struct Found {
  size_t i, j;
  gk::Vec3 delta;
};
std::vector<Found> brute_force_pairs(const gk::Domain& d, const std::vector<gk::Vec3>& p, double radius) {
  const gk::Vec3 len = d.lengths();
  std::vector<Found> out;
  for (size_t i = 0; i < p.size(); ++i)
    for (size_t j = i + 1; j < p.size(); ++j)
      for (int a = -1; a <= 1; ++a)
        for (int b = -1; b <= 1; ++b)
          for (int c = -1; c <= 1; ++c) {
            const int shift[3] = {a, b, c};
            bool allowed = true;
            gk::Vec3 delta;
            for (int k = 0; k < 3; ++k) {
              allowed = allowed && (shift[k] == 0 || d.periodic(k));
              delta[k] = (p[j][k] + shift[k] * len[k]) - p[i][k];
            }
            if (allowed && delta[0] * delta[0] + delta[1] * delta[1] + delta[2] * delta[2] <= radius * radius)
              out.push_back({i, j, delta});
          }
  return out;
}

std::vector<Found> query_pairs(const gk::Domain& d, const std::vector<gk::Vec3>& p, double radius) {
  const gk::NeighbourQuery q(d, p, radius);
  std::vector<Found> out;
  gk::for_each_pair_within(q, radius, [&](size_t i, size_t j, const gk::Vec3& delta, double) {
    out.push_back({i, j, delta});
  });
  return out;
}

void expect_same_pairs(const std::vector<Found>& want, const std::vector<Found>& got) {
  ASSERT_EQ(want.size(), got.size());
  for (size_t a = 0; a < want.size(); ++a) {
    ASSERT_EQ(std::tie(want[a].i, want[a].j), std::tie(got[a].i, got[a].j)) << a;
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(want[a].delta[k], got[a].delta[k], 1e-15) << a;
  }
}

gk::Snapshot periodic_snapshot(const gk::Domain& d, size_t n, double r, unsigned seed) {
  gk::Snapshot s;
  s.container = d;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  const gk::Vec3 lo = d.lower(), len = d.lengths();
  for (size_t i = 0; i < n; ++i) {
    gk::Vec3 p;
    for (int k = 0; k < 3; ++k)
      p[k] = d.periodic(k) ? lo[k] + len[k] * u(rng) : lo[k] + r + (len[k] - 2 * r) * u(rng);
    s.position.push_back(p);
    s.radius.push_back(r);
    s.id.push_back(int64_t(i) + 100);
  }
  return s;
}

gk::InputError read_error(const std::string& path) {
  try {
    gk::read_packing(path);
  } catch (const gk::InputError& e) {
    return e;
  }
  ADD_FAILURE() << "no error reading " << path;
  return gk::InputError("", "", "");
}

}  // namespace

// ---- Domain ----------------------------------------------------------------------------------

TEST(Domain, MinimumImageHandValues) {
  const gk::Domain d = gk::Domain::laterally_periodic_box(-1, 1, 0, 4, 0, 10);  // L = 2, 4; z walled
  auto disp = [&](gk::Vec3 a, gk::Vec3 b) { return d.displacement(a, b); };
  const gk::Vec3 across = disp({-0.9, 0.5, 1}, {0.9, 3.5, 9});  // across both faces; z as is
  EXPECT_NEAR(across[0], -0.2, 1e-15);
  EXPECT_EQ(across[1], -1.0);
  EXPECT_EQ(across[2], 8.0);
  EXPECT_EQ(disp({0.25, 1, 0}, {0.5, 2, 0}), (gk::Vec3{0.25, 1, 0}));          // near: unchanged
  // Exactly half the box: p_j - p_i = +L/2 maps to -L/2, and the reverse to +L/2 (antisymmetric).
  EXPECT_EQ(disp({-1, 0, 0}, {0, 2, 0}), (gk::Vec3{-1, -2, 0}));
  EXPECT_EQ(disp({0, 2, 0}, {-1, 0, 0}), (gk::Vec3{1, 2, 0}));
  EXPECT_NEAR(d.distance({-0.95, 0, 5}, {0.95, 0, 5}), 0.1, 1e-15);
  // A walled box leaves displacements alone.
  const gk::Domain w = gk::Domain::box(-1, 1, 0, 4, 0, 10);
  EXPECT_EQ(w.displacement({-0.9, 0.5, 1}, {0.9, 3.5, 9}), (gk::Vec3{1.8, 3.0, 8}));
  EXPECT_EQ(gk::minimum_image(3.0, 2.0), -1.0);
  EXPECT_EQ(gk::minimum_image(-3.5, 2.0), 0.5);
}

TEST(Domain, WrapHandValues) {
  const gk::Domain d = gk::Domain::periodic_box(-1, 1, 0, 1, 0, 2);
  EXPECT_EQ(d.wrap({1, 1, 2}), (gk::Vec3{-1, 0, 0}));        // on the upper faces: the lower ones
  EXPECT_EQ(d.wrap({-1, 0, 0}), (gk::Vec3{-1, 0, 0}));       // on the lower faces: unchanged
  EXPECT_EQ(d.wrap({1.5, -0.25, 5}), (gk::Vec3{-0.5, 0.75, 1}));
  EXPECT_EQ(d.wrap({-3.25, 7.5, -0.5}), (gk::Vec3{0.75, 0.5, 1.5}));
  // A hair below the lower face rounds onto the upper one, which is the lower one's image.
  const gk::Vec3 w = d.wrap({-1, -1e-17, 0});
  EXPECT_EQ(w[1], 0.0);
  // Walled axes are never moved.
  const gk::Domain lat = gk::Domain::laterally_periodic_box(0, 1, 0, 1, 0, 1);
  EXPECT_EQ(lat.wrap({1.25, -0.5, 3}), (gk::Vec3{0.25, 0.5, 3}));
}

TEST(Domain, AnswersWhatTheStagesAsk) {
  const gk::Domain cyl = gk::Domain::cylinder(0, 0, 0.02, 0, 0.04);
  EXPECT_EQ(cyl.kind_name(), "cylinder");
  EXPECT_NEAR(cyl.cross_section(), M_PI * 4e-4, 1e-18);
  EXPECT_NEAR(cyl.lateral_clearance({0.01, 0, 0.02}), 0.01, 1e-15);
  EXPECT_NEAR(cyl.wall_clearance({0.01, 0, 0.005}), 0.005, 1e-15);
  EXPECT_EQ(cyl.describe(), "cylinder R=20 mm");

  const gk::Domain box = gk::Domain::box(0, 0.02, 0, 0.01, 0, 0.03);
  EXPECT_EQ(box.kind_name(), "box");
  EXPECT_NEAR(box.inner_cross_section(0.001), 0.018 * 0.008, 1e-18);
  EXPECT_NEAR(box.lateral_circumradius(), 0.5 * std::hypot(0.02, 0.01), 1e-18);
  EXPECT_EQ(box.describe(), "box 20x10 mm");

  const gk::Domain lat = gk::Domain::laterally_periodic_box(0, 0.02, 0, 0.01, 0, 0.03);
  EXPECT_EQ(lat.kind_name(), "periodic-box");
  EXPECT_TRUE(lat.has_plates());
  EXPECT_TRUE(std::isinf(lat.lateral_clearance({0, 0, 0.01})));
  EXPECT_NEAR(lat.wall_clearance({0, 0, 0.01}), 0.01, 1e-18);
  EXPECT_NEAR(lat.inner_cross_section(0.001), 0.02 * 0.01, 1e-18);  // no lateral wall to keep clear of
  EXPECT_NEAR(lat.volume(), 0.02 * 0.01 * 0.03, 1e-18);

  const gk::Domain bulk = gk::Domain::periodic_box(0, 0.02, 0, 0.01, 0, 0.03);
  EXPECT_FALSE(bulk.has_plates());
  EXPECT_TRUE(std::isinf(bulk.wall_clearance({0, 0, 0})));
  EXPECT_EQ(bulk.describe(), "periodic-box 20x10x30 mm (xyz)");
}

// ---- neighbour query -------------------------------------------------------------------------

TEST(NeighbourQuery, PeriodicPairsMatchAllImages) {
  for (const gk::Domain& d : {gk::Domain::periodic_box(0, 1, -0.5, 0.3, 2, 3.1),
                              gk::Domain::laterally_periodic_box(0, 1, -0.5, 0.3, 2, 3.1)}) {
    auto p = random_points(1500, d, 7);
    p[0] = {0, -0.5, 2};     // on the lower faces
    p[1] = {0.99, 0.29, 2.05};  // its neighbour across the x and y faces
    const auto want = brute_force_pairs(d, p, 0.12);
    ASSERT_GT(want.size(), 1000u);
    expect_same_pairs(want, query_pairs(d, p, 0.12));
    EXPECT_EQ(want[0].i, 0u);
    EXPECT_EQ(want[0].j, 1u);
  }
}

TEST(NeighbourQuery, WalledPairsMatchBruteForce) {
  const gk::Domain d = gk::Domain::box(0, 1, 0, 2, 0, 0.5);
  const auto p = random_points(3000, d, 3);
  expect_same_pairs(brute_force_pairs(d, p, 0.06), query_pairs(d, p, 0.06));
}

// Issue 21: one centre far out on a walled axis (an imported table with z = 1e300 m) made more
// cells than memory (std::length_error); the grid coarsens instead and finds the same pairs.
TEST(NeighbourQuery, OneFarGrainDoesNotBlowUpTheGrid) {
  const gk::Domain d = gk::Domain::box(0, 1, 0, 1, 0, 1);
  auto p = random_points(2000, d, 4);
  p.push_back({0.5, 0.5, 1e300});
  p.push_back({0.5, 0.5, -1e300});
  expect_same_pairs(brute_force_pairs(d, p, 0.05), query_pairs(d, p, 0.05));
}

// 1e5 grains of a dense walled packing: the pairs the query finds are those of a sweep over x
// (sorted centres, each checked against all within the radius along x).
TEST(NeighbourQuery, HundredThousandWalledGrainsMatchSweep) {
  const gk::Domain d = gk::Domain::box(0, 0.05, 0, 0.05, 0, 0.05);
  const auto p = random_points(100000, d, 11);
  const double radius = 1e-3;
  std::vector<size_t> order(p.size());
  for (size_t i = 0; i < p.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return p[a][0] < p[b][0]; });
  std::vector<std::pair<size_t, size_t>> want;
  for (size_t a = 0; a < order.size(); ++a)
    for (size_t b = a + 1; b < order.size() && p[order[b]][0] - p[order[a]][0] <= radius; ++b) {
      const size_t i = std::min(order[a], order[b]), j = std::max(order[a], order[b]);
      const gk::Vec3 delta = d.displacement(p[i], p[j]);
      if (delta[0] * delta[0] + delta[1] * delta[1] + delta[2] * delta[2] <= radius * radius) want.push_back({i, j});
    }
  std::sort(want.begin(), want.end());
  std::vector<std::pair<size_t, size_t>> got;
  const gk::NeighbourQuery q(d, p, radius);
  gk::for_each_pair_within(q, radius, [&](size_t i, size_t j, const gk::Vec3&, double) { got.push_back({i, j}); });
  ASSERT_GT(want.size(), 100000u);
  EXPECT_EQ(want, got);
}

TEST(NeighbourQuery, NearestMatchBruteForce) {
  for (const gk::Domain& d : {gk::Domain::periodic_box(0, 1, 0, 0.7, 0, 1.3), gk::Domain::box(0, 1, 0, 0.7, 0, 1.3),
                              gk::Domain::laterally_periodic_box(0, 1, 0, 0.7, 0, 1.3)}) {
    const auto p = random_points(2000, d, 5);
    const gk::NeighbourQuery q(d, p, 0.05);  // finer than the 12th neighbour: blocks must widen
    std::vector<gk::Neighbour> got;
    for (size_t i = 0; i < p.size(); i += 7) {
      std::vector<std::pair<double, size_t>> all;
      for (size_t j = 0; j < p.size(); ++j) {
        if (j == i) continue;
        const gk::Vec3 r = d.displacement(p[i], p[j]);
        all.push_back({r[0] * r[0] + r[1] * r[1] + r[2] * r[2], j});
      }
      std::sort(all.begin(), all.end());
      q.nearest(i, 12, got);
      ASSERT_EQ(got.size(), 12u);
      for (size_t a = 0; a < 12; ++a) {
        EXPECT_EQ(got[a].j, all[a].second) << d.kind_name() << " grain " << i << " rank " << a;
        EXPECT_EQ(got[a].d2, all[a].first);
      }
    }
  }
}

TEST(NeighbourQuery, RadiusAboveHalfAPeriodIsRefused) {
  const gk::Domain d = gk::Domain::periodic_box(0, 1, 0, 1, 0, 0.2);
  const auto p = random_points(50, d, 1);
  const gk::NeighbourQuery q(d, p, 0.05);
  std::vector<gk::Neighbour> near;
  EXPECT_THROW(q.later_within(0, 0.11, near), gk::InputError);
  EXPECT_NO_THROW(q.later_within(0, 0.1, near));
}

TEST(NeighbourQuery, GrainPairAcrossThePeriodicFace) {
  gk::Snapshot s;
  s.container = gk::Domain::laterally_periodic_box(0, 0.01, 0, 0.01, 0, 0.004);
  s.position = {{0.0004, 0.005, 0.002}, {0.0092, 0.005, 0.002}, {0.005, 0.005, 0.002}};
  s.radius = {1e-3, 1e-3, 1e-3};
  s.id = {1, 2, 3};
  std::vector<std::tuple<size_t, size_t, double>> pairs;
  gk::for_each_overlapping_pair(s, [&](size_t i, size_t j, double d) { pairs.push_back({i, j, d}); });
  ASSERT_EQ(pairs.size(), 1u);
  EXPECT_EQ(std::get<0>(pairs[0]), 0u);
  EXPECT_EQ(std::get<1>(pairs[0]), 1u);
  EXPECT_NEAR(std::get<2>(pairs[0]), 0.0012, 1e-15);

  const auto units = gk::find_contact_units(s, 0.0, false);
  ASSERT_EQ(units.size(), 1u);
  EXPECT_EQ(units[0].kind, gk::UnitKind::PairContact);
  EXPECT_NEAR(units[0].overlap, 2e-3 - 1.2e-3, 1e-15);
  const gk::Vec3 normal = gk::unit_normal(s.container, s.position, units[0]);
  EXPECT_NEAR(normal[0], -1, 1e-12);  // from grain 0 back across x = 0 to grain 1
  EXPECT_NEAR(normal[1], 0, 1e-12);
}

// A unit's normal is computed where it is used, not stored: it must be the very bits of the
// search's delta over its distance (the heat moments and the tensor's arms were made from those),
// on walled axes (where the search takes a plain difference) and across periodic faces alike.
TEST(NeighbourQuery, UnitNormalIsTheSearchsDeltaToTheBit) {
  for (const gk::Domain& d : {gk::Domain::box(0, 0.02, 0, 0.02, 0, 0.02), gk::Domain::periodic_box(0, 0.02, 0, 0.02, 0, 0.02),
                              gk::Domain::laterally_periodic_box(0, 0.02, 0, 0.02, 0, 0.02),
                              gk::Domain::cylinder(0.01, 0.01, 0.01, 0, 0.02)}) {
    // a cubic grid of 1 mm spacing jittered by up to 0.05 mm: contacts and gaps, wrapped centres
    gk::Snapshot s;
    s.container = d;
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> jitter(-5e-5, 5e-5);
    for (int x = 0; x < 20; ++x)
      for (int y = 0; y < 20; ++y)
        for (int z = 1; z < 19; ++z) {
          gk::Vec3 c = {1e-3 * x + jitter(rng), 1e-3 * y + jitter(rng), 1e-3 * z + jitter(rng)};
          for (int k = 0; k < 3; ++k)
            if (d.periodic(k)) c[k] = gk::wrap_coordinate(c[k], 0, 0.02);
          s.position.push_back(c);
          s.radius.push_back(4.8e-4);
          s.id.push_back(int64_t(s.id.size()) + 1);
        }
    const auto units = gk::find_contact_units(s, 0.5);
    const gk::NeighbourQuery q(s.container, s.position, 2e-3);
    std::vector<gk::Neighbour> near;
    size_t pairs = 0;
    for (const gk::ContactUnit& u : units) {
      const gk::Vec3 n = gk::unit_normal(s.container, s.position, u);
      if (u.is_wall()) {
        EXPECT_EQ(n[2], u.j == gk::kBottomPlate ? -1.0 : 1.0);
        continue;
      }
      q.later_within(size_t(u.i), 2e-3, near);
      const auto it = std::find_if(near.begin(), near.end(), [&](const gk::Neighbour& nb) { return nb.j == uint32_t(u.j); });
      ASSERT_NE(it, near.end());
      const double dist = std::sqrt(it->d2);
      for (int k = 0; k < 3; ++k) EXPECT_EQ(n[k], it->delta[k] / dist) << "unit " << u.i << "-" << u.j;
      ++pairs;
    }
    EXPECT_GT(pairs, 15000u);  // about three pairs a grain: every axis of the grid
  }
}

// The query keeps the domain it was built on (a copy: the caller's may go), and asks it for
// periodicity and minimum images.
TEST(NeighbourQuery, HoldsTheDomainItWasBuiltOn) {
  const std::vector<gk::Vec3> p = {{0.0004, 0.005, 0.002}, {0.0092, 0.005, 0.002}};
  const auto query = [&] {
    const gk::Domain d = gk::Domain::laterally_periodic_box(0, 0.01, 0, 0.01, 0, 0.004);
    return std::make_unique<gk::NeighbourQuery>(d, p, 0.002);
  }();
  EXPECT_TRUE(query->domain().periodic(0) && query->domain().periodic(1) && !query->domain().periodic(2));
  EXPECT_EQ(query->domain().x_max, 0.01);
  std::vector<gk::Neighbour> near;
  query->later_within(0, 0.002, near);
  ASSERT_EQ(near.size(), 1u);
  EXPECT_NEAR(near[0].delta[0], -0.0012, 1e-15);  // across x = 0
}

// ---- packing format version 2 ------------------------------------------------------------------

TEST(PackingFormatV2, PeriodicFlagsRoundTrip) {
  for (const gk::Domain& d : {gk::Domain::laterally_periodic_box(0, 0.01, 0, 0.012, 0, 0.01),
                              gk::Domain::periodic_box(0, 0.01, 0, 0.012, 0, 0.01)}) {
    gk::PackingFile f;
    f.provenance = gk::make_provenance("test", "periodic", 1);
    f.snapshots.push_back(periodic_snapshot(d, 40, 5e-4, 2));
    const std::string path = tmp("v2_" + std::to_string(d.has_plates()) + ".h5");
    gk::write_packing(path, f);
    {
      gk::h5::Handle file = gk::h5::open_read(path);
      EXPECT_EQ(gk::h5::get_int(file.id(), "format_version"), 2);
    }
    const gk::Snapshot s = gk::read_snapshot(path);
    EXPECT_EQ(s.container.kind_name(), "periodic-box");
    EXPECT_EQ(s.container.periodic_axes, d.periodic_axes);
    EXPECT_EQ(s.container.x_max, 0.01);
    EXPECT_EQ(s.container.y_max, 0.012);
    EXPECT_EQ(s.position, f.snapshots[0].position);
  }
}

TEST(PackingFormatV2, VersionOneFilesReadAsWalled) {
  // The stored regression lattice was written by a version 1 build.
  {
    gk::h5::Handle file = gk::h5::open_read("data/regression/fcc_lattice.h5");
    ASSERT_EQ(gk::h5::get_int(file.id(), "format_version"), 1);
  }
  const gk::Snapshot old = gk::read_snapshot("data/regression/fcc_lattice.h5");
  EXPECT_FALSE(old.container.any_periodic());

  // A version 1 layout made from a version 2 file: no periodic flags, format_version 1.
  gk::PackingFile f;
  f.snapshots.push_back(periodic_snapshot(gk::Domain::box(0, 0.01, 0, 0.01, 0, 0.01), 30, 5e-4, 4));
  const std::string path = tmp("v1.h5");
  gk::write_packing(path, f);
  {
    gk::h5::Handle file(H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT), H5Fclose);
    H5Adelete(file.id(), "format_version");
    gk::h5::set_attr(file.id(), "format_version", int64_t{1});
    hid_t c = H5Gopen2(file.id(), "/snapshots/000/container", H5P_DEFAULT);
    for (const char* a : {"periodic_x", "periodic_y", "periodic_z"}) EXPECT_GE(H5Adelete(c, a), 0);
    H5Gclose(c);
  }
  const gk::Snapshot s = gk::read_snapshot(path);
  EXPECT_EQ(s.container.kind_name(), "box");
  EXPECT_FALSE(s.container.any_periodic());
  EXPECT_EQ(s.position, f.snapshots[0].position);
  EXPECT_EQ(s.radius, f.snapshots[0].radius);
}

TEST(PackingFormatV2, BadPeriodicInputIsANamedError) {
  const gk::Domain d = gk::Domain::laterally_periodic_box(0, 0.01, 0, 0.01, 0, 0.01);
  auto write_edited = [&](const std::string& name, auto edit) {
    gk::PackingFile f;
    f.snapshots.push_back(periodic_snapshot(d, 30, 5e-4, 6));
    const std::string path = tmp(name);
    gk::write_packing(path, f);
    gk::h5::Handle file(H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT), H5Fclose);
    hid_t c = H5Gopen2(file.id(), "/snapshots/000/container", H5P_DEFAULT);
    edit(file.id(), c);
    H5Gclose(c);
    return path;
  };
  auto set_int = [](hid_t c, const char* name, int64_t v) {
    H5Adelete(c, name);
    gk::h5::set_attr(c, name, v);
  };
  {
    const auto e = read_error(write_edited("flag2.h5", [&](hid_t, hid_t c) { set_int(c, "periodic_x", 2); }));
    EXPECT_EQ(e.field(), "/snapshots/000/container/periodic_x");
  }
  {
    const auto e = read_error(write_edited("boxflag.h5", [&](hid_t, hid_t c) {
      H5Adelete(c, "kind");
      gk::h5::set_attr(c, "kind", "box");
    }));
    EXPECT_EQ(e.field(), "/snapshots/000/container/kind");
    EXPECT_NE(std::string(e.what()).find("fix:"), std::string::npos);
  }
  {
    const auto e = read_error(write_edited("v1periodic.h5", [&](hid_t f, hid_t) { set_int(f, "format_version", 1); }));
    EXPECT_NE(std::string(e.what()).find("unknown container kind 'periodic-box'"), std::string::npos) << e.what();
  }
  // A centre outside [min, max) of a periodic axis is refused before writing, naming the fix.
  gk::PackingFile f;
  f.snapshots.push_back(periodic_snapshot(d, 30, 5e-4, 6));
  f.snapshots[0].position[3][0] = 0.01;  // on x_max: must be stored as x_min
  try {
    gk::write_packing(tmp("unwrapped.h5"), f);
    ADD_FAILURE() << "unwrapped centre accepted";
  } catch (const gk::InputError& e) {
    EXPECT_EQ(e.field(), "/snapshots/000/position");
    EXPECT_NE(std::string(e.what()).find("wrap"), std::string::npos) << e.what();
  }
  f.snapshots[0].position[3] = d.wrap(f.snapshots[0].position[3]);
  EXPECT_NO_THROW(gk::write_packing(tmp("wrapped.h5"), f));
  // A periodic length of two diameters is too short for unique minimum images.
  f.snapshots[0].container.x_max = 0.002;
  for (auto& p : f.snapshots[0].position) p = f.snapshots[0].container.wrap(p);
  EXPECT_THROW(gk::write_packing(tmp("short.h5"), f), gk::InputError);
}

TEST(Domain, NanIsNotWrappedAway) {
  const gk::Domain d = gk::Domain::periodic_box(0, 1, 0, 1, 0, 1);
  EXPECT_TRUE(std::isnan(d.wrap({NAN, 0.5, 0.5})[0]));
  const std::vector<gk::Vec3> p = {{0.5, 0.5, 0.5}, {NAN, 0.5, 0.5}};
  EXPECT_THROW(gk::NeighbourQuery(d, p, 0.1), gk::InputError);
}

TEST(PackingFormatV2, UnwrappedCentreInAFileIsRefusedOnRead) {
  const gk::Domain d = gk::Domain::laterally_periodic_box(0, 0.01, 0, 0.01, 0, 0.01);
  gk::PackingFile f;
  f.snapshots.push_back(periodic_snapshot(d, 30, 5e-4, 8));
  const std::string path = tmp("unwrapped_read.h5");
  gk::write_packing(path, f);
  {
    gk::h5::Handle file(H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT), H5Fclose);
    std::vector<double> pos;
    for (const auto& p : f.snapshots[0].position) pos.insert(pos.end(), p.begin(), p.end());
    pos[3 * 5 + 1] = 0.0125;  // grain row 5: y beyond y_max
    hid_t ds = H5Dopen2(file.id(), "/snapshots/000/position", H5P_DEFAULT);
    ASSERT_GE(H5Dwrite(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, pos.data()), 0);
    H5Dclose(ds);
  }
  const auto e = read_error(path);
  EXPECT_EQ(e.file(), path);
  EXPECT_EQ(e.field(), "/snapshots/000/position");
  EXPECT_NE(std::string(e.what()).find("row 5"), std::string::npos) << e.what();
  EXPECT_NE(e.fix().find("wrap"), std::string::npos) << e.what();
}
