// Results that cannot be right are refused: bad conductances, spanning-path counts, solution
// checks (residual, heat direction, slope sign) and the gas database's validation.
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "gk/error.hpp"
#include "gk/gas_database.hpp"
#include "gk/network.hpp"
#include "gk/thermal_solve.hpp"

namespace fs = std::filesystem;

namespace {

gk::ContactUnit unit(int32_t i, int32_t j, gk::UnitKind kind) {
  gk::ContactUnit u;
  u.i = i;
  u.j = j;
  u.kind = kind;
  return u;
}

gk::Snapshot ids(std::vector<int64_t> id) {
  gk::Snapshot s;
  s.id = std::move(id);
  s.radius.assign(s.id.size(), 1e-3);
  s.position.assign(s.id.size(), gk::Vec3{0, 0, 0});
  return s;
}

std::string refusal(const std::function<void()>& f) {
  try {
    f();
  } catch (const gk::InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(Checks, ANanInfiniteOrNegativeConductanceNamesTheUnit) {
  const std::vector<gk::ContactUnit> units{unit(0, 1, gk::UnitKind::PairContact), unit(1, gk::kTopPlate, gk::UnitKind::WallGap)};
  const gk::Snapshot s = ids({41, 42});
  EXPECT_EQ(refusal([&] { gk::check_conductances(units, s, {1e-3, 0.0}, 1e5, "p.h5"); }), "");  // 0: no link
  EXPECT_EQ(refusal([&] { gk::check_conductances(units, s, {NAN, 1.0}, 1e5, "p.h5"); }),
            "p.h5: unit 0 (grain id 41 - grain id 42, pair contact): conductance nan W/K at 100000 Pa "
            "(fix: check the material's k_s, the gas conductivity and the grain radii)");
  EXPECT_NE(refusal([&] { gk::check_conductances(units, s, {1.0, -1e-9}, 10, "p.h5"); })
                .find("unit 1 (grain id 42 - top plate, plate gap): conductance -1e-09 W/K at 10 Pa"),
            std::string::npos);
  EXPECT_NE(refusal([&] { gk::check_conductances(units, s, {INFINITY, 1.0}, 10, "p.h5"); }), "");
}

TEST(Checks, NetworkCountsGrainsByThePlatesTheirClusterReaches) {
  // 0-1 on the bottom plate, 2-3 on the top plate, 4 alone, 5-6-7 spanning.
  using K = gk::UnitKind;
  const std::vector<gk::ContactUnit> units{
      unit(0, gk::kBottomPlate, K::WallContact), unit(0, 1, K::PairContact), unit(2, 3, K::PairGap),
      unit(3, gk::kTopPlate, K::WallGap),        unit(5, gk::kBottomPlate, K::WallContact),
      unit(5, 6, K::PairContact),                unit(6, 7, K::PairContact), unit(7, gk::kTopPlate, K::WallContact)};
  const auto net = gk::build_reduced_network(8, units, std::vector<double>(units.size(), 1.0));
  EXPECT_EQ(net.grains_bottom_only, 2u);
  EXPECT_EQ(net.grains_top_only, 2u);
  EXPECT_EQ(net.grains_spanning, 3u);
  EXPECT_EQ(net.excluded_grains, 1u);
  // Without the spanning cluster's middle link nothing spans.
  std::vector<double> g(units.size(), 1.0);
  g[6] = 0;
  const auto cut = gk::build_reduced_network(8, units, g);
  EXPECT_EQ(cut.grains_spanning, 0u);
  EXPECT_EQ(cut.grains_bottom_only, 4u);
  EXPECT_EQ(cut.grains_top_only, 3u);
}

// The one-pass layout of units in find_contact_units' order (by i, then increasing j > i) and
// Eigen's triplets for any other order give the same matrix and right-hand side: a repeated pair
// (periodic images: three units, the first inactive), plate units, a held grain at each end, an
// excluded grain.
// Eight grains' units in find_contact_units' order, with their conductances.
std::pair<std::vector<gk::ContactUnit>, std::vector<double>> layout_block() {
  using K = gk::UnitKind;
  return {{unit(0, gk::kBottomPlate, K::WallContact), unit(0, 1, K::PairContact), unit(0, 2, K::PairGap),
           unit(1, 2, K::PairContact), unit(1, 2, K::PairGap), unit(1, 2, K::PairGap), unit(1, 4, K::PairContact),
           unit(2, 3, K::PairContact), unit(3, 5, K::PairGap), unit(4, 5, K::PairContact),
           unit(5, gk::kTopPlate, K::WallContact), unit(6, 7, K::PairContact)},
          {2.0, 1.0, 0.5, 0.0, 0.25, 0.125, 3.0, 1.5, 0.75, 1.25, 4.0, 1.0}};
}

TEST(Checks, NetworkLayoutDoesNotDependOnUnitOrder) {
  const auto [ordered, g] = layout_block();
  std::vector<gk::HeldAt> held(8, gk::HeldAt::Free);
  held[3] = gk::HeldAt::Top;
  held[4] = gk::HeldAt::Bottom;
  // The same units in another order: pairs (j, i) swapped and the list reversed.
  std::vector<gk::ContactUnit> shuffled(ordered.rbegin(), ordered.rend());
  std::vector<double> g_shuffled(g.rbegin(), g.rend());
  for (gk::ContactUnit& u : shuffled)
    if (!u.is_wall() && u.i == 1 && u.j == 4) std::swap(u.i, u.j);
  gk::PlateTemperatures plates;
  plates.bottom = 1;
  plates.top = 0;
  auto net_a = gk::build_reduced_network(8, ordered, g, held);
  auto net_b = gk::build_reduced_network(8, shuffled, g_shuffled, held);
  std::vector<double> rhs_a, rhs_b;
  gk::assemble(net_a, ordered, g, plates, rhs_a);
  gk::assemble(net_b, shuffled, g_shuffled, plates, rhs_b);
  EXPECT_TRUE(net_a.one_pass_layout);
  EXPECT_FALSE(net_b.one_pass_layout);
  ASSERT_EQ(net_a.unknowns(), 4u);  // 0, 1, 2, 5 (3, 4 held; 6, 7 reach no boundary)
  EXPECT_EQ(net_a.excluded_grains, 2u);
  const Eigen::MatrixXd a = Eigen::MatrixXd(net_a.matrix), b = Eigen::MatrixXd(net_b.matrix);
  EXPECT_EQ(a, b);
  EXPECT_EQ(rhs_a, rhs_b);
  EXPECT_EQ(net_a.nonzeros(), net_b.nonzeros());
  // By hand: unknowns 0, 1, 2, 5 are grains 0, 1, 2, 5. Grain 1's diagonal: 1.0 (0-1) + 0.25 +
  // 0.125 (the active units of pair 1-2) + 3.0 (to held grain 4); pair 1-2 stored once, -0.375.
  EXPECT_DOUBLE_EQ(a(1, 1), 4.375);
  EXPECT_DOUBLE_EQ(a(2, 1), -0.375);
  EXPECT_DOUBLE_EQ(a(0, 0), 3.5);              // plate 2.0, pairs 1.0 and 0.5
  EXPECT_DOUBLE_EQ(rhs_a[0], 2.0);             // bottom plate at 1
  EXPECT_DOUBLE_EQ(rhs_a[1], 3.0);             // held grain 4 at the bottom temperature
  EXPECT_DOUBLE_EQ(rhs_a[3], 1.25 * 1 + 0.0);  // grain 5: held 4 (bottom) and the top plate at 0
}

// Above the parallel threshold the one-pass layout splits the units among threads where grain i
// changes: 1, 2 and 3 threads (3: a cut that would fall inside a grain's units moves on) and the
// triplets of the reversed list give the same matrix, right-hand side and slots. The 8-grain block
// of the test above, repeated 40000 times (480 000 units), its plate units where they were.
TEST(Checks, NetworkLayoutIsTheSameOnEveryThreadCount) {
  const auto [block, g_block] = layout_block();
  const int copies = 40000;
  std::vector<gk::ContactUnit> units;
  std::vector<double> g;
  std::vector<gk::HeldAt> held(8 * copies, gk::HeldAt::Free);
  for (int c = 0; c < copies; ++c) {
    for (size_t k = 0; k < block.size(); ++k) {
      gk::ContactUnit u = block[k];
      u.i += 8 * c;
      if (!u.is_wall()) u.j += 8 * c;
      units.push_back(u);
      g.push_back(g_block[k] * (1 + 1e-3 * (c % 7)));
    }
    held[8 * c + 3] = gk::HeldAt::Top;
    held[8 * c + 4] = gk::HeldAt::Bottom;
  }
  gk::PlateTemperatures plates;
  plates.bottom = 1;
  plates.top = 0;
  const int threads_before = omp_get_max_threads();
  std::vector<gk::ReducedNetwork> nets;
  std::vector<std::vector<double>> rhs;
  for (int threads : {1, 2, 3}) {
    omp_set_num_threads(threads);
    nets.push_back(gk::build_reduced_network(held.size(), units, g, held));
    rhs.emplace_back();
    gk::assemble(nets.back(), units, g, plates, rhs.back());
    EXPECT_TRUE(nets.back().one_pass_layout) << threads << " threads";
  }
  omp_set_num_threads(threads_before);
  std::vector<gk::ContactUnit> reversed(units.rbegin(), units.rend());
  std::vector<double> g_reversed(g.rbegin(), g.rend());
  auto by_triplets = gk::build_reduced_network(held.size(), reversed, g_reversed, held);
  std::vector<double> rhs_triplets;
  gk::assemble(by_triplets, reversed, g_reversed, plates, rhs_triplets);
  EXPECT_FALSE(by_triplets.one_pass_layout);
  ASSERT_EQ(nets[0].unknowns(), 4u * copies);
  ASSERT_EQ(nets[0].nonzeros(), 7u * copies);  // 4 diagonals, pairs 0-1, 0-2, 1-2 per block
  auto same_matrix = [](const gk::SymmetricLower& a, const gk::SymmetricLower& b) {
    if (a.nonZeros() != b.nonZeros() || a.rows() != b.rows()) return false;
    return std::equal(a.outerIndexPtr(), a.outerIndexPtr() + a.cols() + 1, b.outerIndexPtr()) &&
           std::equal(a.innerIndexPtr(), a.innerIndexPtr() + a.nonZeros(), b.innerIndexPtr()) &&
           std::equal(a.valuePtr(), a.valuePtr() + a.nonZeros(), b.valuePtr());
  };
  for (size_t k = 1; k < nets.size(); ++k) {
    EXPECT_TRUE(same_matrix(nets[0].matrix, nets[k].matrix)) << k + 1 << " threads";
    EXPECT_EQ(rhs[0], rhs[k]);
    EXPECT_EQ(nets[0].slot_off, nets[k].slot_off);
  }
  // The triplets sum each entry in the reversed order: the same pattern, values to round-off.
  const gk::SymmetricLower& t = by_triplets.matrix;
  ASSERT_EQ(t.nonZeros(), nets[0].matrix.nonZeros());
  EXPECT_TRUE(std::equal(t.innerIndexPtr(), t.innerIndexPtr() + t.nonZeros(), nets[0].matrix.innerIndexPtr()));
  for (Eigen::Index k = 0; k < t.nonZeros(); ++k)
    ASSERT_NEAR(t.valuePtr()[k], nets[0].matrix.valuePtr()[k], 1e-14) << "entry " << k;
  ASSERT_EQ(rhs_triplets.size(), rhs[0].size());
  for (size_t k = 0; k < rhs[0].size(); ++k) ASSERT_NEAR(rhs_triplets[k], rhs[0][k], 1e-14) << "unknown " << k;
  // The last block's grain 1, worked by hand as in the test above, scaled by its factor.
  const double f = 1 + 1e-3 * ((copies - 1) % 7);
  const Eigen::Index last = 4 * copies - 3;  // unknowns 4c .. 4c+3 are grains 8c+0, 1, 2, 5
  EXPECT_NEAR(nets[2].matrix.coeff(last, last), 4.375 * f, 1e-12);
}

TEST(Checks, SolutionsThatCannotBeRightAreRefused) {
  gk::SolveResult good;
  good.pressure = 1e3;
  good.solver = "cholmod";
  good.residual = 3e-15;
  good.heat_in = 2e-3;
  good.heat_out = 2e-3;
  good.heat_balance = 1e-15;
  good.gradient = 150;  // K/m, top hot: temperature rises upwards
  good.k_eff_flux = 0.5;
  good.k_eff_gradient = 0.52;
  const gk::Domain top_hot = gk::Domain::box(0, 1, 0, 1, 0, 1);
  gk::Domain bottom_hot = top_hot;
  bottom_hot.hot_plate = gk::Plate::Bottom;
  EXPECT_EQ(refusal([&] { gk::check_solution(good, top_hot, 1e-12, "p.h5"); }), "");
  auto with = [&](const std::function<void(gk::SolveResult&)>& edit, const gk::Domain& c) {
    gk::SolveResult r = good;
    edit(r);
    return refusal([&] { gk::check_solution(r, c, 1e-12, "p.h5"); });
  };
  EXPECT_NE(with([](gk::SolveResult& r) { r.residual = 2e-9; }, top_hot).find("relative residual 2e-09 of the cholmod solve exceeds 1e-09"),
            std::string::npos);
  EXPECT_NE(with([](gk::SolveResult& r) { r.residual = NAN; }, top_hot), "");
  EXPECT_NE(with([](gk::SolveResult& r) { r.heat_in = 0; r.heat_balance = NAN; }, top_hot).find("heat does not run from the hot"),
            std::string::npos);
  EXPECT_NE(with([](gk::SolveResult& r) { r.heat_in = -1e-3; }, top_hot), "");
  EXPECT_NE(with([](gk::SolveResult& r) { r.gradient = -150; }, top_hot).find("heat would run up the gradient"),
            std::string::npos);
  EXPECT_NE(with([](gk::SolveResult& r) {}, bottom_hot).find("heat would run up the gradient"), std::string::npos);
  EXPECT_EQ(with([](gk::SolveResult& r) { r.gradient = -150; }, bottom_hot), "");
  // A bed too thin for the eq. 2-14 fit has no gradient: that is not an error.
  EXPECT_EQ(with([](gk::SolveResult& r) { r.gradient = NAN; r.k_eff_gradient = NAN; }, top_hot), "");
  EXPECT_NE(with([](gk::SolveResult& r) { r.k_eff_flux = INFINITY; }, top_hot), "");
  // An iterative solver's own tolerance sets the bound when it is looser.
  EXPECT_EQ(refusal([&] {
              gk::SolveResult r = good;
              r.residual = 5e-7;
              gk::check_solution(r, top_hot, 1e-8, "p.h5");
            }),
            "");
}

namespace {

std::string gases_file(const std::string& name, const std::string& text) {
  const fs::path d = fs::path(::testing::TempDir()) / "gk_gas_db";
  fs::create_directories(d);
  const std::string p = (d / name).string();
  std::ofstream(p) << text;
  return p;
}

const char* kHelium = R"([helium]
correlation = "power"
coeff = 3.366e-3
exponent = 0.668
molecular_diameter = 2.15e-10
molar_mass = 4.0
t_min_K = 50.0
t_max_K = 1500.0
)";

std::string edited(const std::string& from, const std::string& to) {
  std::string s = kHelium;
  s.replace(s.find(from), from.size(), to);
  return s;
}

}  // namespace

TEST(GasDatabase, TheShippedFileReadsAndGivesTableOne) {
  const gk::Gas he = gk::read_gas("configs/gases.toml", "helium", "cfg.toml");
  EXPECT_NEAR(he.conductivity(293.15), 0.1497, 5e-5);  // Table 1
  const gk::Gas air = gk::read_gas("configs/gases.toml", "air", "cfg.toml");
  EXPECT_NEAR(air.conductivity(293.15), 0.0257, 5e-5);
  EXPECT_LT(air.t_min, 293.15);
  EXPECT_GT(air.t_max, 293.15);
}

TEST(GasDatabase, EveryMistakeInAnEntryIsNamed) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {edited("coeff =", "coef ="), "helium.coef: unknown key (fix: known keys of [helium]: "},
      {edited("\"power\"", "\"powerlaw\""), "helium.correlation: unknown correlation 'powerlaw'"},
      {edited("molar_mass = 4.0\n", ""), "helium.molar_mass: is missing"},
      {edited("coeff = 3.366e-3", "coeff = -3.366e-3"), "helium.coeff: must be a positive number"},
      {edited("molar_mass = 4.0", "molar_mass = \"4\""), "helium.molar_mass: must be a number"},
      {edited("molecular_diameter = 2.15e-10", "molecular_diameter = 2.15"), "larger than any gas molecule"},
      {edited("t_min_K = 50.0\n", ""), "helium.t_min_K: is missing"},
      {edited("t_max_K = 1500.0", "t_max_K = 40.0"), "helium.t_max_K: must exceed t_min_K"},
      {std::string(kHelium) + "[argon]\ncorrelation = \"constant\"\n", "argon.conductivity: is missing"},
      {std::string(kHelium) + "[air]\ncorrelation = \"polynomial_celsius\"\ncoeffs = [-0.02]\nmolecular_diameter = 3.66e-10\n"
                              "molar_mass = 28.96\nt_min_K = 200.0\nt_max_K = 700.0\n",
       "air: the correlation gives k_g = -0.02 W/mK at 200 K"},
      {"helium = 3\n", "helium: is not a gas table"},
      {"[helium\n", "line 1: "},
  };
  int i = 0;
  for (const auto& [text, expected] : cases) {
    const std::string p = gases_file("g" + std::to_string(i++) + ".toml", text);
    const std::string m = refusal([&] { gk::read_gas(p, "helium", "cfg.toml"); });
    EXPECT_NE(m.find(p), std::string::npos) << m;
    EXPECT_NE(m.find(expected), std::string::npos) << expected << " / " << m;
  }
  EXPECT_NE(refusal([&] { gk::read_gas(gases_file("ok.toml", kHelium), "neon", "cfg.toml"); })
                .find("cfg.toml: gas.name: unknown gas 'neon'"),
            std::string::npos);
}

TEST(GasDatabase, TemperaturesOutsideTheCorrelationAreRefusedWithAHint) {
  const gk::Gas he = gk::read_gas(gases_file("he.toml", kHelium), "helium", "cfg.toml");
  EXPECT_EQ(refusal([&] { gk::check_gas_temperature(he, 293.15, "cfg.toml", "gas.temperature"); }), "");
  EXPECT_EQ(refusal([&] { gk::check_gas_temperature(he, 20, "cfg.toml", "gas.temperature"); }),
            "cfg.toml: gas.temperature: 20 K is outside the range of the helium conductivity correlation (fix: did "
            "you mean 293.15 K? the helium correlation holds from 50 K to 1500 K)");
  const std::string hot = refusal([&] { gk::check_gas_temperature(he, 1e4, "cfg.toml", "gas.temperature"); });
  EXPECT_NE(hot.find("10000 K is outside"), std::string::npos);
  EXPECT_EQ(hot.find("did you mean"), std::string::npos);
}
