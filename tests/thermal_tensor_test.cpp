// `thermal tensor`: the homogenised conductivity tensor of fully periodic cells against exact
// lattice answers, symmetry, tiling, heat balance and the refusals (issue 13).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>

#include "cli_run.hpp"
#include "tensor_test_configs.hpp"
#include "gk/error.hpp"
#include "gk/lattice.hpp"
#include "gk/thermal_tensor.hpp"

namespace {

using gk::test::config;
using gk::test::kR;
using gk::test::vacuum_config;

gk::Snapshot periodic_lattice(gk::LatticeKind kind, int cells, double gap) {
  gk::LatticeSpec s;
  s.kind = kind;
  s.radius = kR;
  s.gap = gap;
  s.nx = s.ny = s.nz = cells;
  s.periodic = true;
  return gk::make_lattice(s);
}

gk::TensorResult tensor(const gk::Snapshot& s, const gk::ThermalConfig& c) {
  const gk::ThermalProblem p(s, c, "cell");
  return gk::solve_tensor(p, c.pressure, "cell");
}

// Every solve balances heat at round-off, with one factorisation for the three gradients.
void expect_round_off(const gk::TensorResult& r) {
  EXPECT_EQ(r.factorizations, 1);
  for (int a = 0; a < 3; ++a) {
    EXPECT_LT(r.axes[a].heat_balance, 1e-12) << "axis " << a;
    EXPECT_LT(r.axes[a].residual, 1e-12) << "axis " << a;
  }
}

void expect_isotropic(const gk::TensorResult& r) {
  const double k = r.k(0, 0);
  ASSERT_GT(k, 0);
  EXPECT_NEAR(r.k(1, 1) / k, 1, 1e-10);
  EXPECT_NEAR(r.k(2, 2) / k, 1, 1e-10);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (i != j) {
        EXPECT_LT(std::abs(r.k(i, j)), 1e-12 * k) << i << j;
      }
  EXPECT_NEAR(r.anisotropy, 1, 1e-10);
}

// Positions jittered by up to `amplitude` along each axis, wrapped back into the cell.
gk::Snapshot jittered(gk::Snapshot s, double amplitude, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-amplitude, amplitude);
  for (gk::Vec3& p : s.position) p = s.container.wrap({p[0] + u(rng), p[1] + u(rng), p[2] + u(rng)});
  return s;
}

// The cell repeated copies x copies x copies times (a larger cell of the same periodic medium).
gk::Snapshot tiled(const gk::Snapshot& s, int copies) {
  const gk::Vec3 l = s.container.lengths();
  gk::Snapshot t = s;
  t.position.clear();
  t.radius.clear();
  t.id.clear();
  for (int cz = 0; cz < copies; ++cz)
    for (int cy = 0; cy < copies; ++cy)
      for (int cx = 0; cx < copies; ++cx)
        for (size_t i = 0; i < s.size(); ++i) {
          const gk::Vec3& p = s.position[i];
          t.position.push_back({p[0] + cx * l[0], p[1] + cy * l[1], p[2] + cz * l[2]});
          t.radius.push_back(s.radius[i]);
          t.id.push_back(static_cast<int64_t>(t.id.size() + 1));
        }
  t.container = gk::Domain::periodic_box(0, copies * l[0], 0, copies * l[1], 0, copies * l[2]);
  return t;
}

// An SC cell with pitch `ax` along x and `a` along y and z (gap along x, contacts along y, z),
// or with the roles of x and y swapped.
gk::Snapshot sc_anisotropic(int n, double ax, double a, bool swap_xy) {
  gk::Snapshot s;
  const double lx = n * ax, ly = n * a;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const double x = (i + 0.5) * ax, y = (j + 0.5) * a;
        s.position.push_back(swap_xy ? gk::Vec3{y, x, (k + 0.5) * a} : gk::Vec3{x, y, (k + 0.5) * a});
      }
  s.radius.assign(s.position.size(), kR);
  for (size_t i = 0; i < s.size(); ++i) s.id.push_back(static_cast<int64_t>(i + 1));
  s.container = swap_xy ? gk::Domain::periodic_box(0, ly, 0, lx, 0, n * a) : gk::Domain::periodic_box(0, lx, 0, ly, 0, n * a);
  return s;
}

// Conductance of the units whose normal lies along `axis` (all equal on a lattice).
double conductance_along(const gk::Snapshot& s, const gk::ThermalConfig& c, int axis) {
  const gk::ThermalProblem p(s, c, "cell");
  gk::ModelStats stats;
  const std::vector<double> g = p.conductances(c.pressure, stats);
  double found = NAN;
  for (size_t u = 0; u < g.size(); ++u)
    if (std::abs(std::abs(gk::unit_normal(s.container, s.position, p.units()[u])[axis]) - 1) < 1e-12) {
      if (std::isnan(found)) found = g[u];
      EXPECT_NEAR(g[u] / found, 1, 1e-14);
    }
  return found;
}

}  // namespace

TEST(ThermalTensor, SimpleCubicIsGPairOverPitch) {
  const double gap = -2e-6, a = 2 * kR + gap;
  const gk::Snapshot s = periodic_lattice(gk::LatticeKind::SC, 4, gap);
  const gk::TensorResult r = tensor(s, vacuum_config());
  expect_round_off(r);
  expect_isotropic(r);
  std::printf("SC: K_xx %.12g W/mK, K_yy / K_xx - 1 %.3g, asymmetry %.3g\n", r.k(0, 0), r.k(1, 1) / r.k(0, 0) - 1,
              r.asymmetry);
  EXPECT_EQ(r.bonds, 3 * s.size());  // six contacts per grain, each shared
  EXPECT_EQ(r.excluded_grains, 0u);
  // By hand: one column of n bonds in series (g / n) over n a, a column per a^2: K = g / a, with
  // g = 2 k_s r_cont (vacuum constriction) and r_cont^2 = r^2 - (a/2)^2 (the lens circle).
  const double g_pair = 2 * 1.0 * std::sqrt(kR * kR - 0.25 * a * a);
  EXPECT_NEAR(r.k(0, 0) / (g_pair / a), 1, 1e-12);
  EXPECT_NEAR(r.k(0, 0), 0.04475493275, 1e-11);  // 2 sqrt(1.999e-9) / 1.998e-3
  // Grain moments use arms r_i + r_j = 2r instead of the bond length a: they agree only when a = 2r.
  EXPECT_NEAR(r.k_grain_moment(0, 0) / r.k(0, 0), 2 * kR / a, 1e-12);
}

TEST(ThermalTensor, FaceCentredCubicIsIsotropic) {
  const gk::TensorResult r = tensor(periodic_lattice(gk::LatticeKind::FCC, 3, -2e-6), config());
  expect_round_off(r);
  expect_isotropic(r);
  EXPECT_LT(r.asymmetry, 1e-12);
}

TEST(ThermalTensor, CloseLatticesAgreeWithTheirBondSums) {
  // Bravais-like bond stars (every grain's bonds sum to zero) leave theta = 0, and
  // K = g sum_nn d d^T / (2 V_site): FCC (12 bonds, V_site = a^3 / sqrt 2) gives 2 sqrt(2) g / a,
  // 2 sqrt 2 times SC's g / a; HCP has the same bonds and volume per grain as FCC.
  const double gap = -2e-6, a = 2 * kR + gap;
  const gk::TensorResult sc = tensor(periodic_lattice(gk::LatticeKind::SC, 4, gap), vacuum_config());
  const gk::TensorResult fcc = tensor(periodic_lattice(gk::LatticeKind::FCC, 3, gap), vacuum_config());
  const gk::TensorResult hcp = tensor(periodic_lattice(gk::LatticeKind::HCP, 4, gap), vacuum_config());
  expect_round_off(hcp);
  expect_isotropic(hcp);
  const double g_pair = 2 * std::sqrt(kR * kR - 0.25 * a * a);
  EXPECT_NEAR(fcc.k(0, 0) / (2 * std::sqrt(2.0) * g_pair / a), 1, 1e-12);
  EXPECT_NEAR(fcc.k(2, 2) / sc.k(2, 2), 2 * std::sqrt(2.0), 1e-11);
  EXPECT_LT((hcp.k - fcc.k).norm() / fcc.k.norm(), 1e-12);
}

TEST(ThermalTensor, SymmetricOnAJitteredCell) {
  // In a vacuum a contact conducts 2 k_s r_cont, r_cont ~ sqrt(overlap): the jitter (3 % of the
  // overlap, so every contact stays one) makes the conductances differ bond by bond.
  const double gap = -2e-6;
  const gk::Snapshot s = jittered(periodic_lattice(gk::LatticeKind::FCC, 3, gap), 0.03 * std::abs(gap), 7);
  const gk::TensorResult r = tensor(s, vacuum_config());
  expect_round_off(r);
  EXPECT_EQ(r.units.pair_contact, 6 * s.size());
  EXPECT_LT(r.asymmetry, 1e-12);
  const gk::TensorResult lattice = tensor(periodic_lattice(gk::LatticeKind::FCC, 3, gap), vacuum_config());
  const double change = (r.k - lattice.k).norm() / lattice.k.norm();
  std::printf("jittered FCC: asymmetry %.3g, |K - K_lattice| / |K_lattice| %.3g, K_xy / K_xx %.3g\n", r.asymmetry,
              change, r.k(0, 1) / r.k(0, 0));
  EXPECT_GT(change, 1e-4);
  EXPECT_LT(change, 0.1);
  // off the lattice, the off-diagonals are real (not round-off) and still symmetric
  EXPECT_GT(std::abs(r.k(0, 1)), 1e-6 * r.k(0, 0));
}

TEST(ThermalTensor, AnisotropicSimpleCubicFollowsItsSeriesSums) {
  const double gx = 0.2 * kR, overlap = 2e-6;  // a gas gap along x, contacts along y and z
  const double ax = 2 * kR + gx, a = 2 * kR - overlap;
  const gk::ThermalConfig c = config();
  const gk::Snapshot s = sc_anisotropic(4, ax, a, false);
  const double g_x = conductance_along(s, c, 0), g_c = conductance_along(s, c, 1);
  ASSERT_GT(std::abs(g_c / g_x - 1), 0.1);  // the entries differ visibly
  const gk::TensorResult r = tensor(s, c);
  expect_round_off(r);
  // Columns of bonds in series: along x, g_x / n over n ax per a^2; along y, g_c / n over n a per a ax.
  EXPECT_NEAR(r.k(0, 0) / (g_x * ax / (a * a)), 1, 1e-12);
  EXPECT_NEAR(r.k(1, 1) / (g_c / ax), 1, 1e-12);
  EXPECT_NEAR(r.k(2, 2) / (g_c / ax), 1, 1e-12);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (i != j) {
        EXPECT_LT(std::abs(r.k(i, j)), 1e-12 * r.k(1, 1));
      }
  const double ratio = r.k(1, 1) / r.k(0, 0);
  EXPECT_NEAR(r.anisotropy, std::max(ratio, 1 / ratio), 1e-9 * r.anisotropy);
  // x is the principal direction of the single eigenvalue: first or last in ascending order
  EXPECT_NEAR(std::abs(r.principal(0, ratio > 1 ? 0 : 2)), 1, 1e-12);
  // The same lattice with x and y swapped swaps the entries.
  const gk::TensorResult w = tensor(sc_anisotropic(4, ax, a, true), c);
  EXPECT_NEAR(w.k(1, 1) / r.k(0, 0), 1, 1e-12);
  EXPECT_NEAR(w.k(0, 0) / r.k(1, 1), 1, 1e-12);
  EXPECT_NEAR(w.k(2, 2) / r.k(2, 2), 1, 1e-12);
}

TEST(ThermalTensor, TiledCellGivesTheSameTensor) {
  // A jittered 2 x 2 x 2 FCC cell and 2 x 2 x 2 copies of it: the same periodic medium. The
  // smaller gap cutoff keeps the neighbour search inside half the small cell.
  const gk::ThermalConfig c = config({"model.gap_cutoff=0.2"});
  const gk::Snapshot base = jittered(periodic_lattice(gk::LatticeKind::FCC, 2, -2e-6), 6e-8, 11);
  const gk::TensorResult small = tensor(base, c), large = tensor(tiled(base, 2), c);
  expect_round_off(small);
  expect_round_off(large);
  EXPECT_EQ(large.bonds, 8 * small.bonds);
  std::printf("tiled FCC: |K_large - K_small| / |K_small| %.3g\n", (large.k - small.k).norm() / small.k.norm());
  EXPECT_LT((large.k - small.k).norm() / small.k.norm(), 1e-12) << small.k << "\n" << large.k;
  EXPECT_LT((large.k_grain_moment - small.k_grain_moment).norm() / small.k.norm(), 1e-12);
}

TEST(ThermalTensor, RefusesCellsThatDoNotPercolateInThreeDirections) {
  // Contacts along x and y only (a vacuum gap between the z layers): heat cannot cross along z.
  gk::Snapshot s = sc_anisotropic(4, 2 * kR - 2e-6, 2 * kR - 2e-6, false);
  for (gk::Vec3& p : s.position) p[2] *= (2 * kR + 1e-5) / (2 * kR - 2e-6);
  s.container.z_top *= (2 * kR + 1e-5) / (2 * kR - 2e-6);
  try {
    tensor(s, vacuum_config());
    FAIL() << "a layered cell was accepted";
  } catch (const gk::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("does not percolate in all three directions"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("wrap around the cell only along ("), std::string::npos) << e.what();
  }
  // Separated grains in a vacuum: no bond at all.
  EXPECT_THROW(tensor(periodic_lattice(gk::LatticeKind::SC, 3, 1e-5), vacuum_config()), gk::InputError);
}

TEST(ThermalTensor, RefusesBondsAcrossHalfTheCell) {
  // 2 x 2 x 2 SC built by hand: each neighbour is half a period away, through both faces.
  gk::Snapshot s = sc_anisotropic(2, 2 * kR - 2e-6, 2 * kR - 2e-6, false);
  EXPECT_THROW(tensor(s, vacuum_config()), gk::InputError);
}

TEST(ThermalTensor, AcceptsPeriodicCellsAndLaterallyPeriodicBedsOnly) {
  EXPECT_EQ(gk::check_tensor_domain(gk::Domain::laterally_periodic_box(0, 1, 0, 1, 0, 1), "bed.h5"),
            gk::TensorCell::LaterallyPeriodic);
  EXPECT_THROW(gk::check_tensor_domain(gk::Domain::box(0, 1, 0, 1, 0, 1), "box.h5"), gk::InputError);
  EXPECT_THROW(gk::check_tensor_domain(gk::Domain::cylinder(0, 0, 1, 0, 1), "cyl.h5"), gk::InputError);
  EXPECT_EQ(gk::check_tensor_domain(gk::Domain::periodic_box(0, 1, 0, 1, 0, 1), "cell.h5"),
            gk::TensorCell::FullyPeriodic);
}

TEST(ThermalTensorCli, PeriodicLatticeThenTensor) {
  using gk::test::bin;
  using gk::test::run;
  const std::string dir = (std::filesystem::temp_directory_path() / "gk_tensor_cli").string();
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const auto made = run(bin("packer/packer") + " lattice --periodic --kind sc --n 3,3,3 --radius 1e-3 --gap -2e-6 --out " +
                        dir + "/sc.h5");
  ASSERT_EQ(made.code, 0) << made.output;
  const std::string tensor_cmd = bin("thermal/thermal") + " tensor " + dir +
                                 "/sc.h5 --set gas.name=vacuum --set model.contact_radius=lens --set material.k_s=1 "
                                 "--quiet --out " + dir + "/K.h5";
  const auto r = run(tensor_cmd);
  ASSERT_EQ(r.code, 0) << r.output;
  std::ifstream json(dir + "/K.json");
  const nlohmann::json j = nlohmann::json::parse(json);
  ASSERT_EQ(j["tensors"].size(), 1u);  // one entry per pressure
  EXPECT_NEAR(j["tensors"][0]["K"][0][0].get<double>(), 0.04475493275, 1e-11);
  EXPECT_NEAR(j["tensors"][0]["K"][2][2].get<double>(), 0.04475493275, 1e-11);
  EXPECT_TRUE(std::filesystem::exists(dir + "/K.h5"));

  // A bed between plates is refused with exit 2, naming the file, the field and the fix.
  ASSERT_EQ(run(bin("packer/packer") + " lattice --kind sc --n 3,3,3 --gap -2e-6 --plate-gap -2e-6 --out " + dir +
                "/bed.h5").code, 0);
  const auto refused = run(bin("thermal/thermal") + " tensor " + dir + "/bed.h5 --out " + dir + "/K2.h5");
  EXPECT_EQ(refused.code, 2) << refused.output;
  EXPECT_NE(refused.output.find("bed.h5: container (periodic_x, periodic_y, periodic_z)"), std::string::npos)
      << refused.output;
  EXPECT_NE(refused.output.find("packer lattice --periodic"), std::string::npos) << refused.output;
  EXPECT_FALSE(std::filesystem::exists(dir + "/K2.h5"));
  // and thermal solve points a periodic cell to thermal tensor
  const auto solve = run(bin("thermal/thermal") + " solve " + dir + "/sc.h5 --out " + dir + "/S.h5");
  EXPECT_EQ(solve.code, 2) << solve.output;
  EXPECT_NE(solve.output.find("use thermal tensor"), std::string::npos) << solve.output;
  std::filesystem::remove_all(dir);
}
