// `thermal tensor` on laterally periodic beds between plates: jump problems along x and y with
// adiabatic plates, the plate problem along z (issue 13, second step). Symmetry and heat
// balance on random beds, K_zz against k_eff of eq. 2-13 and 2-14, hand sums on an ordered
// stack, pressure sweeps and the refusals.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>

#include "cli_run.hpp"
#include "tensor_test_configs.hpp"
#include "gk/error.hpp"
#include "gk/h5.hpp"
#include "gk/lattice.hpp"
#include "gk/thermal_tensor.hpp"

namespace {

using gk::test::config;
using gk::test::kR;
using gk::test::vacuum_config;

// A fully periodic FCC cell of `cells` x `cells` x `layers` / 2 conventional cells made a bed:
// x and y stay periodic, plates just below the lowest and above the highest (001) layer. Every
// grain moves by up to `jitter` r and its radius by up to `spread` r; the outer layers are then
// put `plate_overlap` into their plate (times 0.5 ... 1.5, at random), so they all touch it.
gk::Snapshot random_bed(int cells, int layers, double jitter, double spread, unsigned seed) {
  gk::LatticeSpec spec;
  spec.kind = gk::LatticeKind::FCC;
  spec.radius = kR;
  spec.gap = -2e-6;
  spec.nx = spec.ny = cells;
  spec.nz = layers / 2;
  spec.periodic = true;
  gk::Snapshot s = gk::make_lattice(spec);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  const double z_low = std::min_element(s.position.begin(), s.position.end(),
                                        [](const gk::Vec3& a, const gk::Vec3& b) { return a[2] < b[2]; })->at(2);
  const double z_high = std::max_element(s.position.begin(), s.position.end(),
                                         [](const gk::Vec3& a, const gk::Vec3& b) { return a[2] < b[2]; })->at(2);
  const gk::Vec3 l = s.container.lengths();
  const double z_bottom = z_low - kR, z_top = z_high + kR, plate_overlap = 2e-6;
  s.container = gk::Domain::laterally_periodic_box(0, l[0], 0, l[1], z_bottom, z_top);
  for (size_t i = 0; i < s.size(); ++i) {
    gk::Vec3& p = s.position[i];
    s.radius[i] = kR * (1 + spread * u(rng));
    const bool bottom = p[2] < z_low + 0.1 * kR, top = p[2] > z_high - 0.1 * kR;
    p = s.container.wrap({p[0] + jitter * kR * u(rng), p[1] + jitter * kR * u(rng), p[2] + jitter * kR * u(rng)});
    const double into = plate_overlap * (1 + 0.5 * u(rng));
    if (bottom) p[2] = z_bottom + s.radius[i] - into;
    if (top) p[2] = z_top - s.radius[i] + into;
  }
  return s;
}

// An SC stack between plates, x and y periodic: pitch `ax` along x, `a` along y and z; the
// outer layers 2 um into the plates.
gk::Snapshot sc_stack(int n, int layers, double ax, double a) {
  gk::Snapshot s;
  const double z_bottom = 0, z_top = (layers - 1) * a + 2 * kR - 4e-6;
  for (int k = 0; k < layers; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) s.position.push_back({(i + 0.5) * ax, (j + 0.5) * a, kR - 2e-6 + k * a});
  s.radius.assign(s.position.size(), kR);
  for (size_t i = 0; i < s.size(); ++i) s.id.push_back(static_cast<int64_t>(i + 1));
  s.container = gk::Domain::laterally_periodic_box(0, n * ax, 0, n * a, z_bottom, z_top);
  return s;
}

gk::TensorResult tensor(const gk::Snapshot& s, const gk::ThermalConfig& c, double pressure = NAN) {
  const gk::ThermalProblem p(s, c, "bed");
  return gk::solve_tensor(p, std::isnan(pressure) ? c.pressure : pressure, "bed");
}

// Every solve balances heat at round-off: the two jump problems (one factorisation) and the
// plate problem (one more).
void expect_balanced(const gk::TensorResult& r, double limit) {
  EXPECT_EQ(r.cell, gk::TensorCell::LaterallyPeriodic);
  EXPECT_EQ(r.factorizations, 2);
  for (int a = 0; a < 3; ++a) {
    EXPECT_LT(r.axes[a].heat_balance, limit) << "axis " << a;
    EXPECT_LT(r.axes[a].residual, limit) << "axis " << a;
  }
  EXPECT_LT(r.plate.plate_heat_balance, limit);
}

// The one conductance of the units `which` picks (all equal on a lattice).
double conductance_of(const gk::Snapshot& s, const gk::ThermalConfig& c,
                      const std::function<bool(const gk::Snapshot&, const gk::ContactUnit&)>& which) {
  const gk::ThermalProblem p(s, c, "bed");
  gk::ModelStats stats;
  const std::vector<double> g = p.conductances(c.pressure, stats);
  double found = NAN;
  for (size_t u = 0; u < g.size(); ++u)
    if (which(s, p.units()[u])) {
      if (std::isnan(found)) found = g[u];
      EXPECT_NEAR(g[u] / found, 1, 1e-12);  // sqrt of a 2 um overlap: distances' round-off grows
    }
  return found;
}

bool along(const gk::Snapshot& s, const gk::ContactUnit& u, int axis) {
  return !u.is_wall() && std::abs(std::abs(gk::unit_normal(s.container, s.position, u)[axis]) - 1) < 1e-12;
}

}  // namespace

TEST(ThermalTensorLateral, RandomBedIsSymmetricAndBalanced) {
  // 5 x 5 conventional FCC cells, 8 (001) layers: 400 grains, 2 % radius spread, 1 % jitter, in helium.
  const gk::Snapshot s = random_bed(5, 8, 0.01, 0.02, 20261215);
  ASSERT_EQ(s.size(), 400u);
  const gk::TensorResult r = tensor(s, config());
  expect_balanced(r, 1e-10);
  EXPECT_GT(r.units.wall_contact, 90u);  // both outer layers (50 grains each) on their plate
  // Adiabatic plates: no mean heat crosses a horizontal plane in the x and y problems, so
  // K_zx = K_zy = 0 (sum_bonds q_ij (z_j - z_i) = 0 when every grain balances); the asymmetry is
  // the plate problem's lateral flux K_xz, K_yz. Were K the symmetric tensor of the medium, the
  // adiabatic x, y columns would be short by K_az K_zb / K_zz: printed, not asserted.
  const double correction = std::max(std::abs(r.k(0, 2) * r.k(0, 2)), std::abs(r.k(1, 2) * r.k(1, 2))) /
                            (r.k(2, 2) * r.k(0, 0));
  std::printf("random bed (400 grains): asymmetry %.3g, K_xx %.6g K_yy %.6g K_zz %.6g W/mK, K_xz / K_xx %.3g, "
              "K_yz / K_xx %.3g, K_zx / K_xx %.3g, K_az^2 / (K_zz K_xx) %.3g, heat balances %.2g %.2g %.2g "
              "(plates %.2g)\n",
              r.asymmetry, r.k(0, 0), r.k(1, 1), r.k(2, 2), r.k(0, 2) / r.k(0, 0), r.k(1, 2) / r.k(0, 0),
              r.k(2, 0) / r.k(0, 0), correction, r.axes[0].heat_balance, r.axes[1].heat_balance,
              r.axes[2].heat_balance, r.plate.plate_heat_balance);
  EXPECT_LT(r.asymmetry, 0.01);
  EXPECT_LT(std::abs(r.k(2, 0)), 1e-12 * r.k(0, 0));
  EXPECT_LT(std::abs(r.k(2, 1)), 1e-12 * r.k(0, 0));
  // The x and y problems share one matrix: their cross terms agree to round-off.
  EXPECT_NEAR(r.k(0, 1), r.k(1, 0), 1e-10 * r.k(0, 0));
  // Off the lattice, the off-diagonals are real, not round-off.
  EXPECT_GT(std::abs(r.k(0, 2)), 1e-6 * r.k(0, 0));
  EXPECT_GT(r.eigenvalues[0], 0);
  EXPECT_EQ(r.excluded_grains, 0u);
}

TEST(ThermalTensorLateral, TallBedKzzIsTheKeffOfThermalSolve) {
  // K_zz equals the heat-flow k_eff (2-13) by sum_units q_u (z_j - z_i) = -Q H on any bed. The
  // interior-gradient k_eff (2-14) leaves out the plates' contact resistance, a fixed share of
  // a few layers: K_zz / k_eff(2-14) - 1 falls as 1 / height, 6 % at 40 layers, below 1 % at 400.
  const gk::ThermalConfig c = config();
  double gap_times_layers[2] = {0, 0};
  int k = 0;
  for (int layers : {40, 400}) {
    const gk::Snapshot s = random_bed(3, layers, 0.01, 0.02, 5);
    const gk::TensorResult r = tensor(s, c);
    expect_balanced(r, 1e-10);
    std::printf("tall bed (%zu grains, %d layers): K_zz %.10g, k_eff(2-13) %.10g (gap %.3g), k_eff(2-14) %.10g "
                "(gap %.3g), asymmetry %.3g\n",
                s.size(), layers, r.k(2, 2), r.plate.k_eff_flux, r.plate.flux_gap, r.plate.k_eff_gradient,
                r.plate.gradient_gap, r.asymmetry);
    EXPECT_NEAR(r.plate.flux_gap, 0, 1e-10);
    EXPECT_LT(r.plate.gradient_gap, 0);  // the plates only add resistance
    EXPECT_LT(r.asymmetry, 0.01);
    gap_times_layers[k++] = r.plate.gradient_gap * layers;
    if (layers == 400) {
      EXPECT_NEAR(r.plate.gradient_gap, 0, 0.01);
      // and thermal solve on the same bed gives the same k_eff
      const gk::ThermalProblem p(s, c, "bed");
      const gk::SolveResult z = p.solve({c.pressure}).front();
      EXPECT_EQ(z.k_eff_flux, r.plate.k_eff_flux);
      EXPECT_EQ(z.k_eff_gradient, r.plate.k_eff_gradient);
    }
  }
  std::printf("gap x layers: %.3g at 40, %.3g at 400\n", gap_times_layers[0], gap_times_layers[1]);
  EXPECT_NEAR(gap_times_layers[1] / gap_times_layers[0], 1, 0.25);  // a boundary resistance: 1 / height
}

TEST(ThermalTensorLateral, OrderedStackFollowsItsSeriesSums) {
  // SC stack in helium, a gas gap along x, contacts along y and z: theta = 0 (every bond star is
  // symmetric), so along x each grain sends g_x ax through its x bond: K_xx = N g_x ax^2 / V =
  // nz g_x ax / (a H); along y, K_yy = nz g_c a / (ax H). Along z the columns are series of
  // nz - 1 pair contacts and two plate contacts: K_zz = H / (ax a ((nz - 1) / g_c + 2 / g_p)).
  const int n = 4, nz = 6;
  const double ax = 2 * kR + 0.2 * kR, a = 2 * kR - 2e-6;
  const gk::ThermalConfig c = config();
  const gk::Snapshot s = sc_stack(n, nz, ax, a);
  const double g_x = conductance_of(s, c, [](const gk::Snapshot& g, const gk::ContactUnit& u) { return along(g, u, 0); });
  const double g_c = conductance_of(s, c, [](const gk::Snapshot& g, const gk::ContactUnit& u) { return along(g, u, 1); });
  const double g_p = conductance_of(s, c, [](const gk::Snapshot&, const gk::ContactUnit& u) { return u.is_wall(); });
  ASSERT_GT(std::abs(g_c / g_x - 1), 0.1);
  const double h = s.container.height();
  const gk::TensorResult r = tensor(s, c);
  expect_balanced(r, 1e-12);
  EXPECT_NEAR(r.k(0, 0) / (nz * g_x * ax / (a * h)), 1, 1e-10);
  EXPECT_NEAR(r.k(1, 1) / (nz * g_c * a / (ax * h)), 1, 1e-10);
  EXPECT_NEAR(r.k(2, 2) / (h / (ax * a * ((nz - 1) / g_c + 2 / g_p))), 1, 1e-10);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (i != j) {
        EXPECT_LT(std::abs(r.k(i, j)), 1e-12 * r.k(1, 1)) << i << j;
      }
  // Over the interior slab, x: each of the N_in layers inside sends n^2 g_x ax^2 per 1 K/m
  // through a slab of volume A (z_b - z_a), so K_bulk,xx = N_in g_x ax / (a (z_b - z_a)); y
  // likewise. Along z the bulk is the pair series alone, K_zz = g_c / ax, where the whole bed adds
  // two plate contacts (eq. 2-14's bin centres stand 1 bin width apart where the layers stand a
  // apart: w / a - 1 = -1.7e-4 here).
  ASSERT_TRUE(r.bulk.valid);
  const gk::InteriorSlab& slab = r.bulk.slab;
  int inside = 0;
  for (int k = 0; k < nz; ++k) {
    const double z = kR - 2e-6 + k * a;
    inside += z >= slab.z_a && z <= slab.z_b;
  }
  ASSERT_EQ(inside, 4);  // 6 bins: the two outer layers sit in the plate bins
  const double thick = slab.z_b - slab.z_a;
  EXPECT_NEAR(r.bulk.k(0, 0) / (inside * g_x * ax / (a * thick)), 1, 1e-10);
  EXPECT_NEAR(r.bulk.k(1, 1) / (inside * g_c * a / (ax * thick)), 1, 1e-10);
  const double w_over_a = slab.width / a;
  EXPECT_NEAR(r.bulk.k(2, 2) / (g_c / ax * w_over_a), 1, 1e-10);
  EXPECT_NEAR(r.bulk.k(2, 2) / r.plate.k_eff_gradient, 1, 1e-12);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (i != j) {
        EXPECT_LT(std::abs(r.bulk.k(i, j)), 1e-12 * r.bulk.k(1, 1)) << i << j;
      }
  EXPECT_NEAR(r.plate.flux_gap, 0, 1e-12);
  // A hot bottom plate reverses G_z and the heat: the same K.
  gk::Snapshot hot_bottom = s;
  hot_bottom.container.hot_plate = gk::Plate::Bottom;
  const gk::TensorResult b = tensor(hot_bottom, c);
  EXPECT_LT(b.plate.nominal_gradient, 0);
  EXPECT_LT((b.k - r.k).norm(), 1e-12 * r.k.norm());
  // In a vacuum (contacts only, no x gap) K_xx = K_yy = nz g / H by the same sum.
  const gk::Snapshot t = sc_stack(n, nz, a, a);
  const gk::ThermalConfig v = vacuum_config();
  const double g = conductance_of(t, v, [](const gk::Snapshot& g, const gk::ContactUnit& u) { return along(g, u, 0); });
  const gk::TensorResult w = tensor(t, v);
  expect_balanced(w, 1e-12);
  EXPECT_NEAR(w.k(0, 0) / (nz * g / t.container.height()), 1, 1e-10);
  EXPECT_NEAR(w.k(1, 1) / (nz * g / t.container.height()), 1, 1e-10);
}

TEST(ThermalTensorBulk, SlabPartClipsSegmentsToTheSlab) {
  // slab 1 <= z <= 3; by hand: the fraction of the segment inside, times d
  auto expect_part = [](double z, gk::Vec3 d, gk::Vec3 want) {
    const gk::Vec3 got = gk::slab_part(z, d, 1.0, 3.0);
    for (int k = 0; k < 3; ++k) EXPECT_DOUBLE_EQ(got[k], want[k]) << "z " << z << " component " << k;
  };
  expect_part(1.5, {2, 0, 1}, {2, 0, 1});              // inside
  expect_part(0.0, {0, 0, 2}, {0, 0, 1});              // enters at z = 1
  expect_part(2.5, {1, 1, 1}, {0.5, 0.5, 0.5});        // leaves at z = 3
  expect_part(0.0, {4, 0, 4}, {2, 0, 2});              // crosses the whole slab
  expect_part(4.0, {0, 0, -4}, {0, 0, -2});            // downwards
  expect_part(2.0, {1, 0, 0}, {1, 0, 0});              // horizontal, inside
  expect_part(0.5, {1, 0, 0}, {0, 0, 0});              // horizontal, outside
  expect_part(3.5, {0, 0, 1}, {0, 0, 0});              // above
}

TEST(ThermalTensorBulk, TensorFromMeansInvertsTheGradients) {
  Eigen::Matrix3d k;
  k << 2, 0.1, -0.3, 0.2, 1.5, 0.05, -0.1, 0.4, 3;
  Eigen::Matrix3d g;  // the gradient columns of a laterally periodic bed: e_x, e_y with a dT/dz, and (0, 0, G_z)
  g << 1, 0, 0, 0, 1, 0, 0.02, -0.03, -7;
  const Eigen::Matrix3d flux = -k * g;
  EXPECT_LT((gk::tensor_from_means(flux, g) - k).norm(), 1e-14 * k.norm());
}

TEST(ThermalTensorBulk, RandomBedBulkIsSymmetricAndKzzIsEq214) {
  const gk::Snapshot s = random_bed(5, 8, 0.01, 0.02, 20261215);
  const gk::TensorResult r = tensor(s, config());
  ASSERT_TRUE(r.bulk.valid);
  // Every horizontal plane carries the plates' heat Q, so the slab mean of q_z is Q / A and,
  // divided by eq. 2-14's gradient, K_zz is k_eff (2-14) to round-off.
  EXPECT_NEAR(r.bulk.k(2, 2) / r.plate.k_eff_gradient, 1, 1e-10);
  std::printf("random bed bulk (slab %.4g..%.4g mm of %.4g): K_xx %.6g K_yy %.6g K_zz %.6g W/mK, asymmetry %.3g; "
              "whole bed K_xx %.6g K_zz %.6g; dT/dz of the x, y problems %.3g %.3g\n",
              r.bulk.slab.z_a * 1e3, r.bulk.slab.z_b * 1e3, s.container.height() * 1e3, r.bulk.k(0, 0),
              r.bulk.k(1, 1), r.bulk.k(2, 2), r.bulk.asymmetry, r.k(0, 0), r.k(2, 2), r.bulk.gradient(2, 0),
              r.bulk.gradient(2, 1));
  EXPECT_LT(r.bulk.asymmetry, 0.01);
  EXPECT_GT(r.bulk.asymmetry, 1e-8);  // a real bed: not round-off
  // The whole bed averages the lateral bonds over the plate layers too, where the grains reach
  // only one neighbour layer: its K_xx is lower.
  EXPECT_GT(r.bulk.k(0, 0), r.k(0, 0));
  EXPECT_GT(r.bulk.eigenvalues[0], 0);
}

TEST(ThermalTensorBulk, AThinBedHasNoBulkAndSaysWhy) {
  // 4 (001) layers: H = 3.1 d, 3 bins: a one-bin slab and no eq. 2-14 fit (it needs two
  // bins); the whole-bed K is still there.
  const gk::Snapshot s = random_bed(3, 4, 0.01, 0.02, 4);
  const gk::ThermalProblem p(s, config(), "bed");
  const gk::TensorResult r = gk::solve_tensor(p, 1e5, "bed");
  EXPECT_FALSE(r.bulk.valid);
  EXPECT_EQ(r.bulk.slab.bins, 3);
  EXPECT_TRUE(std::isnan(r.plate.k_eff_gradient));
  EXPECT_NE(r.bulk.absent_reason.find("too thin"), std::string::npos) << r.bulk.absent_reason;
  EXPECT_NE(gk::tensor_table(p, {r}).find("K_bulk: none (the bed is too thin"), std::string::npos);
  // issue 21: no eq. 2-14 fit prints "-" in the K_zz line and the row, never nan
  const std::string table = gk::tensor_table(p, {r});
  EXPECT_EQ(table.find("nan"), std::string::npos) << table;
  EXPECT_NE(table.find("k_eff(2-14) - (K_zz / k_eff - 1 = -)"), std::string::npos) << table;
  EXPECT_EQ(nlohmann::json::parse(gk::tensor_json(p, {r}))["tensors"][0].count("K_bulk"), 0u);
  EXPECT_GT(r.k(0, 0), 0);
}

TEST(ThermalTensorBulk, BulkDoesNotDependOnTheBedHeight) {
  // The same jittered FCC at 40 and 400 layers: the whole bed's K_xx and K_zz move with the
  // plates' share (1 / height), the bulk's do not; and the bulk of a cubic structure is isotropic.
  const gk::ThermalConfig c = config();
  std::vector<gk::TensorResult> r;
  for (int layers : {40, 400}) r.push_back(tensor(random_bed(3, layers, 0.01, 0.02, 5), c));
  for (const auto& t : r) ASSERT_TRUE(t.bulk.valid);
  const double whole_xx = r[0].k(0, 0) / r[1].k(0, 0) - 1, bulk_xx = r[0].bulk.k(0, 0) / r[1].bulk.k(0, 0) - 1;
  const double whole_zz = r[0].k(2, 2) / r[1].k(2, 2) - 1, bulk_zz = r[0].bulk.k(2, 2) / r[1].bulk.k(2, 2) - 1;
  const double iso = r[1].bulk.k(0, 0) / r[1].bulk.k(2, 2) - 1;
  std::printf("40 vs 400 layers, K / K(400) - 1: whole bed xx %.3g zz %.3g; bulk xx %.3g zz %.3g; bulk at 400 "
              "layers K_xx / K_zz - 1 = %.3g, K_yy / K_zz - 1 = %.3g\n",
              whole_xx, whole_zz, bulk_xx, bulk_zz, iso, r[1].bulk.k(1, 1) / r[1].bulk.k(2, 2) - 1);
  EXPECT_LT(std::abs(bulk_xx), 0.01);
  EXPECT_LT(std::abs(bulk_zz), 0.01);
  EXPECT_LT(std::abs(bulk_xx), 0.5 * std::abs(whole_xx));
  EXPECT_LT(std::abs(bulk_zz), 0.5 * std::abs(whole_zz));
  EXPECT_LT(std::abs(iso), 0.01);
}

TEST(ThermalTensorLateral, SweepSolvesEveryPressure) {
  const gk::Snapshot s = random_bed(3, 6, 0.01, 0.02, 9);
  const gk::ThermalConfig c = config();
  const gk::ThermalProblem p(s, c, "bed");
  std::vector<std::string> lines;
  const auto r = gk::solve_tensor_sweep(p, {10, 1e3, 1e5}, "bed", [&](const std::string& l) { lines.push_back(l); });
  ASSERT_EQ(r.size(), 3u);
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_NE(lines[2].find("tensor 3/3 (P = 100000 Pa)"), std::string::npos) << lines[2];
  EXPECT_NE(lines[0].find("ETA"), std::string::npos) << lines[0];
  for (int a = 0; a < 3; ++a) {
    EXPECT_LT(r[0].k(a, a), r[1].k(a, a));  // the Smoluchowski gas conducts more at higher pressure
    EXPECT_LT(r[1].k(a, a), r[2].k(a, a));
  }
  // each pressure is the single solve at that pressure
  EXPECT_EQ((r[1].k - tensor(s, c, 1e3).k).norm(), 0.0);
}

TEST(ThermalTensorLateral, RefusesBedsThatDoNotWrapLaterally) {
  // In a vacuum with a gap along x, the grains touch only along y and z: nothing wraps along x.
  const gk::Snapshot s = sc_stack(4, 4, 2 * kR + 0.2 * kR, 2 * kR - 2e-6);
  try {
    tensor(s, vacuum_config());
    FAIL() << "a bed that does not wrap along x was accepted";
  } catch (const gk::InputError& e) {
    EXPECT_EQ(e.field(), "position");
    EXPECT_NE(std::string(e.what()).find("does not wrap around the bed along both x and y"), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("faces only along ("), std::string::npos) << e.what();
  }
  // grain layers are no plate problem
  EXPECT_THROW(tensor(s, config({"boundary.kind=grain-layers"})), gk::InputError);
}

TEST(ThermalTensorLateralCli, SweepThenRefusals) {
  using gk::test::bin;
  using gk::test::run;
  const std::string dir = (std::filesystem::temp_directory_path() / "gk_tensor_lateral_cli").string();
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  auto write = [&](const gk::Snapshot& s, const std::string& name) {
    gk::PackingFile f;
    f.snapshots.push_back(s);
    gk::write_packing(dir + "/" + name, f);
  };
  write(random_bed(3, 6, 0.01, 0.02, 3), "bed.h5");
  const auto r = run(bin("thermal/thermal") + " tensor " + dir +
                   "/bed.h5 --set model.contact_radius=overlap --pressures 100,1e5 --out " + dir + "/K.h5");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("[tensor] tensor 2/2 (P = 100000 Pa)"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("k_eff(2-14)"), std::string::npos) << r.output;
  std::ifstream json(dir + "/K.json");
  const nlohmann::json j = nlohmann::json::parse(json);
  ASSERT_EQ(j["tensors"].size(), 2u);
  EXPECT_EQ(j["tensors"][1]["cell"], "laterally-periodic");
  EXPECT_NEAR(j["tensors"][1]["kzz_vs_k_eff_flux"].get<double>(), 0, 1e-10);
  EXPECT_LT(j["tensors"][0]["K"][2][2].get<double>(), j["tensors"][1]["K"][2][2].get<double>());
  EXPECT_NEAR(j["tensors"][1]["K_bulk"][2][2].get<double>() / j["tensors"][1]["k_eff_gradient"].get<double>(), 1, 1e-10);
  EXPECT_EQ(j["tensors"][1]["slab"].size(), 2u);
  {  // the HDF5 file: one group per pressure, the same K as the JSON line
    const gk::h5::Handle f = gk::h5::open_read(dir + "/K.h5");
    EXPECT_EQ(gk::h5::get_int(f.id(), "format_version"), 2);
    const gk::h5::Handle t = gk::h5::open_group(f.id(), "tensors");
    EXPECT_EQ(gk::h5::get_int(t.id(), "count"), 2);
    EXPECT_EQ(gk::h5::read_doubles(f.id(), "tensors/001/K")[8], j["tensors"][1]["K"][2][2].get<double>());
    EXPECT_EQ(gk::h5::dims(f.id(), "tensors/000/theta"), (std::vector<hsize_t>{108, 3}));  // 3 x 3 x 3 FCC cells
  }

  // Not wrapping laterally (vacuum, gaps along x): exit 2 naming the file and the field.
  write(sc_stack(4, 4, 2 * kR + 0.2 * kR, 2 * kR - 2e-6), "columns.h5");
  const auto columns = run(bin("thermal/thermal") + " tensor " + dir +
                           "/columns.h5 --set gas.name=vacuum --set model.contact_radius=overlap --out " + dir + "/K2.h5");
  EXPECT_EQ(columns.code, 2) << columns.output;
  EXPECT_NE(columns.output.find("columns.h5: position:"), std::string::npos) << columns.output;
  EXPECT_NE(columns.output.find("along both x and y"), std::string::npos) << columns.output;
  EXPECT_FALSE(std::filesystem::exists(dir + "/K2.h5"));

  // A cylinder: exit 2 naming the container flags.
  ASSERT_EQ(run(bin("packer/packer") + " lattice --kind sc --n 4,4,3 --gap -2e-6 --plate-gap -2e-6 --cylinder 0.004 "
                "--out " + dir + "/cyl.h5").code, 0);
  const auto cyl = run(bin("thermal/thermal") + " tensor " + dir + "/cyl.h5 --out " + dir + "/K3.h5");
  EXPECT_EQ(cyl.code, 2) << cyl.output;
  EXPECT_NE(cyl.output.find("cyl.h5: container (periodic_x, periodic_y, periodic_z)"), std::string::npos)
      << cyl.output;
  EXPECT_FALSE(std::filesystem::exists(dir + "/K3.h5"));
  std::filesystem::remove_all(dir);
}
