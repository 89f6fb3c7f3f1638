// Monte Carlo view factors (issue 20, radiation): two distant spheres against the point-source
// formula, closure in a dense periodic FCC lattice, a grain between plates with re-radiating
// walls, exposed areas of overlapping grains, honest errors, bit-identical results for any
// thread count, and the refusal of a ray count below 1.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <vector>

#include "gk/contact_units.hpp"
#include "gk/error.hpp"
#include "gk/lattice.hpp"
#include "gk/view_factors.hpp"

namespace {

constexpr double kR = 1e-3;

gk::Snapshot spheres(const std::vector<gk::Vec3>& p, const std::vector<double>& r, const gk::Domain& d) {
  gk::Snapshot s;
  s.position = p;
  s.radius = r;
  for (size_t i = 0; i < p.size(); ++i) s.id.push_back(static_cast<int64_t>(i + 1));
  s.container = d;
  return s;
}

gk::Snapshot periodic_fcc(int cells, double gap) {
  gk::LatticeSpec spec;
  spec.kind = gk::LatticeKind::FCC;
  spec.radius = kR;
  spec.gap = gap;
  spec.nx = spec.ny = spec.nz = cells;
  spec.periodic = true;
  return gk::make_lattice(spec);
}

// One patch per grain: the geometry tests look at whole-grain links.
gk::ViewFactors view_factors(const gk::Snapshot& s, long rays, uint64_t seed = 1, int patches = 1) {
  gk::ViewFactorOptions o;
  o.rays_per_grain = rays;
  o.seed = seed;
  o.patches = patches;
  return gk::compute_view_factors(s, o);
}

// View factor from a sphere (or a point) to a sphere of radius r at centre distance c: the
// solid angle share of the sphere seen from the centre (exact for a point source).
double point_source_view_factor(double r, double c) { return 0.5 * (1 - std::sqrt(1 - (r / c) * (r / c))); }

// Area share of a sphere of radius r outside a cap of height h (the cap's area is 2 pi r h).
double share_outside_cap(double r, double h) { return 1 - 2 * M_PI * r * h / (4 * M_PI * r * r); }

const gk::RadiativeLink* find_link(const gk::ViewFactors& vf, int32_t i, int32_t j) {
  for (const auto& l : vf.links)
    if (l.i == i && l.j == j) return &l;
  return nullptr;
}

double norm(const gk::Vec3& v) { return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }

// Two spheres of radii r and 1.5 r, 10 r apart, between far plates in a laterally periodic box:
// the direct link (no image shift) against the point-source formula from both sides.
TEST(ViewFactors, DistantPairMatchesThePointSourceFormulaFromBothSides) {
  const double r1 = kR, r2 = 1.5 * kR, c = 10 * kR;
  const auto s = spheres({{-0.5 * c, 0, 0}, {0.5 * c, 0, 0}}, {r1, r2},
                         gk::Domain::laterally_periodic_box(-0.02, 0.02, -0.02, 0.02, -0.02, 0.02));
  const long rays = 400000;
  const auto vf = view_factors(s, rays);
  // Rays almost parallel to the far plates run out of cell steps; a few in 1e5.
  EXPECT_LT(vf.escaped, 1e-5);
  int direct = 0;
  const gk::RadiativeLink* link = nullptr;
  for (const auto& l : vf.links) {
    if (l.j >= 0) EXPECT_LE(l.i, l.j);
    if (l.i == 0 && l.j == 1 && std::abs(l.offset[0] - c) < 1e-12 && std::abs(l.offset[1]) < 1e-12) {
      ++direct;
      link = &l;
    }
  }
  ASSERT_EQ(direct, 1);  // one link for both directions
  const double a1 = vf.exposed_area[0], a2 = vf.exposed_area[1];
  EXPECT_DOUBLE_EQ(a1, 4 * M_PI * r1 * r1);
  EXPECT_DOUBLE_EQ(a2, 4 * M_PI * r2 * r2);
  const double f12 = point_source_view_factor(r2, c), f21 = point_source_view_factor(r1, c);
  EXPECT_NEAR(link->area_factor / a1, f12, 3 * link->area_factor_error / a1);
  EXPECT_NEAR(link->area_factor / a2, f21, 3 * link->area_factor_error / a2);
  // The error pools both sides' binomial counts at the common value (the symmetric mean).
  const double g = link->area_factor, fa = g / a1, fb = g / a2;
  const double pooled = 0.5 * std::sqrt(a1 * a1 * fa * (1 - fa) / rays + a2 * a2 * fb * (1 - fb) / rays);
  EXPECT_NEAR(link->area_factor_error, pooled, 1e-9 * pooled);
  // Plates: the rest, alike up and down (the pair lies in the mid-plane).
  for (int32_t i = 0; i < 2; ++i) {
    EXPECT_NEAR(vf.sum[i], 1, 1e-4);
    const auto* bottom = find_link(vf, i, gk::kBottomPlate);
    const auto* top = find_link(vf, i, gk::kTopPlate);
    ASSERT_TRUE(bottom && top);
    EXPECT_DOUBLE_EQ(bottom->offset[2], -0.02 - s.position[i][2]);
    EXPECT_DOUBLE_EQ(top->offset[2], 0.02 - s.position[i][2]);
    const double fb = bottom->area_factor / vf.exposed_area[i], ft = top->area_factor / vf.exposed_area[i];
    EXPECT_GT(fb + ft, 0.98);
    EXPECT_NEAR(fb, ft, 3 * std::sqrt((fb + ft) / rays));
  }
}

// The reported error is the scatter over seeds.
TEST(ViewFactors, ReportedErrorMatchesTheScatterOverSeeds) {
  const double c = 4 * kR;
  const auto s = spheres({{-0.5 * c, 0, 0}, {0.5 * c, 0, 0}}, {kR, 0.7 * kR},
                         gk::Domain::laterally_periodic_box(-0.01, 0.01, -0.01, 0.01, -0.01, 0.01));
  std::vector<double> g;
  double reported = 0;
  const int seeds = 40;
  for (int seed = 1; seed <= seeds; ++seed) {
    const auto vf = view_factors(s, 4000, static_cast<uint64_t>(seed));
    for (const auto& l : vf.links)
      if (l.i == 0 && l.j == 1 && l.offset == gk::Vec3{c, 0, 0}) {
        g.push_back(l.area_factor);
        reported += l.area_factor_error / seeds;
      }
  }
  ASSERT_EQ(g.size(), size_t(seeds));
  double mean = 0, var = 0;
  for (double x : g) mean += x / seeds;
  for (double x : g) var += (x - mean) * (x - mean) / (seeds - 1);
  // 40 samples: the sample standard deviation lies within ~ +-35 % of the truth at 3 sigma.
  EXPECT_GT(std::sqrt(var) / reported, 0.65);
  EXPECT_LT(std::sqrt(var) / reported, 1.35);
}

// Dense FCC (gap 1e-3 r), fully periodic: every ray ends on a grain image, sum_j F_ij = 1, each
// grain's exchange adds up to its area, and the 12 nearest neighbours share alike.
TEST(ViewFactors, DensePeriodicFccIsClosed) {
  const double gap = 1e-3 * kR;
  const auto s = periodic_fcc(2, gap);
  const auto vf = view_factors(s, 4000);
  EXPECT_EQ(vf.escaped, 0);
  std::vector<double> incident(s.size(), 0), incident_var(s.size(), 0), nearest(s.size(), 0);
  std::vector<int> nn_count(s.size(), 0);
  std::vector<double> nn;
  for (const auto& l : vf.links) {
    ASSERT_GE(l.j, 0);  // no plates
    ASSERT_LE(l.i, l.j);
    // The offset reaches the image hit: nearest images sit one neighbour distance away.
    const double dist = norm(l.offset);
    EXPECT_GE(dist, 2 * kR + gap - 1e-12);
    // A self-image link serves +offset and -offset: it is counted twice for its grain.
    for (int32_t g : {l.i, l.j}) {
      incident[g] += l.area_factor;
      incident_var[g] += std::pow(l.area_factor_error, 2);
      if (std::abs(dist - (2 * kR + gap)) < 1e-9) {
        nearest[g] += l.area_factor;
        ++nn_count[g];
      }
    }
    if (std::abs(dist - (2 * kR + gap)) < 1e-9) nn.push_back(l.area_factor);
  }
  double nn_mean = 0;
  for (double x : nn) nn_mean += x / nn.size();
  for (const auto& l : vf.links)
    if (std::abs(norm(l.offset) - (2 * kR + gap)) < 1e-9) {
      EXPECT_NEAR(l.area_factor, nn_mean, 5 * l.area_factor_error);
    }
  for (size_t i = 0; i < s.size(); ++i) {
    EXPECT_NEAR(vf.sum[i], 1, 3 * vf.sum_error[i] + 1e-15);
    EXPECT_EQ(nn_count[i], 12) << i;
    EXPECT_DOUBLE_EQ(vf.exposed_area[i], vf.area[i]);  // gaps: nothing hidden
    EXPECT_NEAR(incident[i], vf.area[i], 3 * std::sqrt(incident_var[i]));
  }
  EXPECT_NEAR(vf.exchange, 0.5 * s.size() * 4 * M_PI * kR * kR, 1e-9 * vf.exchange);
}

// A periodic length below a diameter: the grain overlaps its own six nearest images and sees
// only its images.
TEST(ViewFactors, GrainInACellShorterThanItsDiameterSeesItsImages) {
  const double l = 1.5 * kR;
  const auto s = spheres({{0.3 * l, 0.5 * l, 0.6 * l}}, {kR}, gk::Domain::periodic_box(0, l, 0, l, 0, l));
  const auto vf = view_factors(s, 20000);
  EXPECT_EQ(vf.escaped, 0);
  EXPECT_EQ(vf.sum[0], 1);
  // Six caps of height r - l / 2, disjoint (half-angle 41 degrees, 90 degrees apart).
  const double share = 1 - 6 * (1 - share_outside_cap(kR, kR - 0.5 * l));
  EXPECT_NEAR(vf.exposed_area[0] / vf.area[0], share, 3 * vf.exposed_area_error[0] / vf.area[0]);
  double total = 0, var = 0;
  for (const auto& a : vf.links) {
    EXPECT_EQ(a.i, 0);
    EXPECT_EQ(a.j, 0);
    EXPECT_GT(norm(a.offset), 0.5 * l);
    for (const auto& b : vf.links)
      if (&a != &b) {
        EXPECT_GT(norm({a.offset[0] + b.offset[0], a.offset[1] + b.offset[1], a.offset[2] + b.offset[2]}), 1e-12);
      }
    total += 2 * a.area_factor;
    var += std::pow(2 * a.area_factor_error, 2);
  }
  EXPECT_NEAR(total, vf.exposed_area[0], 3 * std::sqrt(var + std::pow(vf.exposed_area_error[0], 2)));
}

// One grain between plates in a walled box: the walls re-radiate, so all goes to the plates,
// half to each when centred.
TEST(ViewFactors, WalledBoxSendsEverythingToThePlates) {
  const auto s = spheres({{0, 0, 0}}, {kR}, gk::Domain::box(-0.004, 0.004, -0.003, 0.003, -0.005, 0.005));
  const long rays = 100000;
  const auto vf = view_factors(s, rays);
  EXPECT_EQ(vf.escaped, 0);
  EXPECT_EQ(vf.sum[0], 1);
  const auto* bottom = find_link(vf, 0, gk::kBottomPlate);
  const auto* top = find_link(vf, 0, gk::kTopPlate);
  ASSERT_TRUE(bottom && top);
  const double a = vf.exposed_area[0], fb = bottom->area_factor / a, ft = top->area_factor / a;
  // Rays that come back to the grain through the walls make no link but count in the sum.
  EXPECT_GT(vf.returned[0], 0);
  EXPECT_LT(vf.returned[0], 0.2);
  EXPECT_NEAR(fb + ft + vf.returned[0], 1, 1e-12);
  EXPECT_NEAR(fb, ft, 3 * std::sqrt((fb + ft) / rays));
  EXPECT_DOUBLE_EQ(top->offset[2], 0.005);
  EXPECT_EQ(vf.links.size(), 2u);
}

// The same grain in a cylinder (re-emission from the mantle) and off-centre in a laterally
// periodic bed: its images lie in its own plane, and a Lambertian sphere emits isotropically,
// so as much goes down as up wherever it sits between the plates.
TEST(ViewFactors, CylinderAndPeriodicBedsSendEverythingToThePlates) {
  const long rays = 100000;
  for (const auto& d : {gk::Domain::cylinder(0, 0, 0.003, -0.002, 0.002),
                        gk::Domain::laterally_periodic_box(-0.002, 0.002, -0.002, 0.002, -0.002, 0.006)}) {
    const auto s = spheres({{0.0005, -0.0003, 0}}, {kR}, d);
    const auto vf = view_factors(s, rays);
    EXPECT_EQ(vf.escaped, 0);
    const auto* bottom = find_link(vf, 0, gk::kBottomPlate);
    const auto* top = find_link(vf, 0, gk::kTopPlate);
    ASSERT_TRUE(bottom && top);
    const double a = vf.exposed_area[0], fb = bottom->area_factor / a, ft = top->area_factor / a;
    EXPECT_EQ(vf.sum[0], 1);
    double images = 0;  // A F to its own images, both ways
    for (const auto& l : vf.links)
      if (l.j == 0) images += 2 * l.area_factor / a;
    EXPECT_NEAR(fb + ft + images + vf.returned[0], 1, 1e-12);
    EXPECT_NEAR(fb, ft, 3 * std::sqrt((fb + ft) / rays));
    if (d.is_cylinder()) {
      EXPECT_GT(vf.returned[0], 0);
      EXPECT_EQ(images, 0);
    } else {
      EXPECT_EQ(vf.returned[0], 0);
      EXPECT_GT(images, 0.05);
    }
  }
}

// Overlapping grains, and a grain sunk into the bottom plate: the hidden caps radiate nothing.
TEST(ViewFactors, ExposedAreaOfOverlappingGrainsMatchesTheCapFormula) {
  const double c = 1.6 * kR, sunk = 0.3 * kR;
  const auto s = spheres({{-0.5 * c, 0, 0}, {0.5 * c, 0, 0}, {0, 0.004, -0.005 + kR - sunk}}, {kR, kR, kR},
                         gk::Domain::laterally_periodic_box(-0.01, 0.01, -0.01, 0.01, -0.005, 0.005));
  const auto vf = view_factors(s, 50000);
  for (int32_t i = 0; i < 2; ++i)
    EXPECT_NEAR(vf.exposed_area[i] / vf.area[i], share_outside_cap(kR, kR - 0.5 * c),
                3 * vf.exposed_area_error[i] / vf.area[i]);
  EXPECT_NEAR(vf.exposed_area[2] / vf.area[2], share_outside_cap(kR, sunk), 3 * vf.exposed_area_error[2] / vf.area[2]);
  EXPECT_LT(vf.exposed_area_error[0], 0.01 * vf.exposed_area[0]);
  // The pair sees itself at the neck; its link is one link.
  const auto* pair = find_link(vf, 0, 1);
  ASSERT_NE(pair, nullptr);
  EXPECT_GT(pair->area_factor, 0);
  EXPECT_EQ(find_link(vf, 1, 0), nullptr);
}

bool identical(const gk::ViewFactors& a, const gk::ViewFactors& b) {
  if (a.links.size() != b.links.size() || a.sum != b.sum || a.exposed_area != b.exposed_area ||
      a.escaped != b.escaped || a.exchange != b.exchange || a.exchange_error != b.exchange_error)
    return false;
  for (size_t k = 0; k < a.links.size(); ++k) {
    const auto &x = a.links[k], &y = b.links[k];
    if (x.i != y.i || x.j != y.j || x.offset != y.offset || x.area_factor != y.area_factor ||
        x.area_factor_error != y.area_factor_error)
      return false;
  }
  return true;
}

// Bit-identical for 1 and 2 threads and for repeated runs; another seed gives other numbers.
TEST(ViewFactors, ReproducibleForAnyThreadCount) {
  auto s = periodic_fcc(3, 1e-3 * kR);  // 108 grains x 2000 rays: the parallel path
  s.container = gk::Domain::laterally_periodic_box(0, s.container.lengths()[0], 0, s.container.lengths()[1],
                                                   s.container.z_bottom - 0.2 * kR, s.container.z_top);
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  const auto one = view_factors(s, 2000);
  omp_set_num_threads(2);
  const auto two = view_factors(s, 2000);
  const auto again = view_factors(s, 2000);
  const auto other = view_factors(s, 2000, 2);
  omp_set_num_threads(threads);
  EXPECT_TRUE(identical(one, two));
  EXPECT_TRUE(identical(two, again));
  EXPECT_FALSE(identical(one, other));
  EXPECT_TRUE(std::any_of(one.links.begin(), one.links.end(), [](const auto& l) { return l.j == gk::kBottomPlate; }));
  for (size_t k = 1; k < one.links.size(); ++k) {  // sorted by (i, j, offset), each once
    const auto &p = one.links[k - 1], &q = one.links[k];
    EXPECT_TRUE(p.i < q.i || (p.i == q.i && (p.j < q.j || (p.j == q.j && p.offset < q.offset))));
  }
}

TEST(ViewFactors, RefusesRayCountBelowOne) {
  const auto s = spheres({{0, 0, 0}}, {kR}, gk::Domain::box(-0.004, 0.004, -0.004, 0.004, -0.004, 0.004));
  for (long rays : {0L, -5L}) {
    try {
      view_factors(s, rays);
      FAIL() << "rays_per_grain = " << rays << " accepted";
    } catch (const gk::InputError& e) {
      EXPECT_EQ(e.field(), "radiation.rays");
    }
  }
}

// Six patches split each link by the faces of the normal's cube the ray leaves and lands on;
// the rays are the same (the patch takes no random number), so the patch links of a pair sum to
// its one-patch link, and the patch areas to the exposed area, 1/6 each on a free sphere.
TEST(ViewFactors, PatchesSplitLinksWithoutChangingThem) {
  const gk::Snapshot s = periodic_fcc(2, 1e-3 * kR);
  const gk::ViewFactors one = view_factors(s, 600, 3, 1), six = view_factors(s, 600, 3, 6);
  EXPECT_EQ(six.patches, 6);
  ASSERT_EQ(six.patch_area.size(), 6 * s.size());
  std::map<std::pair<int32_t, int32_t>, double> whole, split;
  for (const auto& l : one.links) whole[{l.i, l.j}] += l.area_factor;
  for (const auto& l : six.links) split[{l.i, l.j}] += l.area_factor;
  ASSERT_EQ(whole.size(), split.size());
  for (const auto& [key, af] : whole) EXPECT_NEAR(split[key] / af - 1, 0, 1e-12);
  EXPECT_GT(six.links.size(), 3 * one.links.size());
  for (size_t i = 0; i < s.size(); ++i) {
    double sum = 0;
    for (int p = 0; p < 6; ++p) sum += six.patch_area[6 * i + p];
    EXPECT_NEAR(sum / six.exposed_area[i] - 1, 0, 1e-12);
  }
  // by symmetry of the FCC cell each face's share is 1/6 within its binomial error
  for (int p = 0; p < 6; ++p) EXPECT_NEAR(six.patch_area[p] / six.exposed_area[0], 1.0 / 6, 4 * std::sqrt(5.0 / 36 / 600));
  gk::ViewFactorOptions bad;
  bad.patches = 4;
  EXPECT_THROW(gk::compute_view_factors(s, bad), gk::InputError);
}

}  // namespace
