// Whole-network tests with exact answers: lattices, heat balance, symmetry, exclusion, sweeps.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>

#include "gk/bob_formulas.hpp"
#include "gk/error.hpp"
#include "gk/import.hpp"
#include "gk/lattice.hpp"
#include "gk/linear_solver.hpp"
#include "gk/thermal_solve.hpp"

namespace {

// 2^-10 m and 2^-19 m: binary-exact, so "touching" lattices touch to the last bit.
constexpr double kR = 0.0009765625, kGap = 1.9073486328125e-06;

// The bundled D40 dump is a soft DEM packing (E = 5 MPa): 64 of its 14 310 contacts overlap by
// more than the default 5 % of a diameter, the largest by 7.99 %. Tests on it raise the limit.
constexpr const char* kSoftDemOverlap = "packing.max_overlap=0.1";

gk::ThermalConfig config(const std::vector<std::string>& sets = {}) {
  std::vector<std::string> all = {"model.contact_radius=overlap", kSoftDemOverlap};
  all.insert(all.end(), sets.begin(), sets.end());
  return gk::load_thermal_config("", all, gk::default_database_dir());
}

gk::Snapshot sc_column(int layers, double radius, double gap, int nx = 1) {
  gk::LatticeSpec s;
  s.kind = gk::LatticeKind::SC;
  s.radius = radius;
  s.gap = gap;
  s.plate_gap = gap / 2;
  s.nx = s.ny = nx;
  s.nz = layers;
  return gk::make_lattice(s);
}

// Conductance of one unit computed straight from the formulas (independent of the network).
double unit_conductance(const gk::ThermalConfig& c, bool wall, double r, double overlap, double p) {
  using namespace gk::bob;
  const double r_eff = wall ? 2 * r : r;
  const double r_cont = overlap > 0 ? gk::hertz_contact_radius(r_eff, overlap) : 0;
  const double h = overlap > 0 ? 0 : -overlap;
  const double lf = wall ? (overlap > 0 ? feature_length_wall_contact(r, r_cont) : feature_length_wall_gap(r, h))
                         : (overlap > 0 ? feature_length_pair_contact(r, r, r_cont) : feature_length_pair_gap(r, r, h));
  const double kg = smoluchowski_conductivity(
      c.k_gas(), gamma_coefficient(c.material.molar_mass, c.gas.molar_mass),
      knudsen(c.temperature, c.gas.molecular_diameter, p, lf));
  const double alpha = c.material.k_s / kg;
  const double f = overlap > 0 ? contact_factor(alpha, contact_beta(alpha, r_cont, r_eff)) : gap_factor(alpha, h, r_eff);
  double res = 1 / (M_PI * kg * r_eff * f);
  const double rc = chi(alpha) * r;
  res += (wall ? 1 : 2) * cylinder_resistance(r, c.material.k_s, rc);
  return 1 / res;
}

double series_keff(const gk::ThermalConfig& c, int layers, double r, double gap, double p) {
  const double gp = unit_conductance(c, false, r, -gap, p);
  const double gw = unit_conductance(c, true, r, -gap / 2, p);
  const double g_total = 1 / ((layers - 1) / gp + 2 / gw);
  const double pitch = 2 * r + gap;  // the box is one lattice pitch wide
  return g_total * layers * pitch / (pitch * pitch);
}

}  // namespace

TEST(Network, ScColumnEqualsSeriesSum) {
  for (double gap : {0.0, kGap, -kGap}) {  // touching, small gap, small overlap
    const auto cfg = config({"model.cylinders=on"});
    gk::ThermalProblem prob(sc_column(8, kR, gap), cfg, "column");
    auto r = prob.solve({1e3}).front();
    const double expected = series_keff(cfg, 8, kR, gap, 1e3);
    EXPECT_NEAR(r.k_eff_flux / expected, 1.0, 1e-12) << "gap " << gap;
    EXPECT_LE(r.heat_balance, 1e-10);
    EXPECT_EQ(r.units.pair_contact + r.units.pair_gap, 7u);
    EXPECT_EQ(r.units.wall_contact + r.units.wall_gap, 2u);
    EXPECT_EQ(gap < 0 ? r.units.pair_contact : r.units.pair_gap, 7u);
  }
}

TEST(Network, ParallelColumnsGiveTheSameConductivity) {
  const auto cfg = config({"model.cylinders=on"});
  gk::ThermalProblem one(sc_column(6, kR, -kGap, 1), cfg, "1x1");
  gk::ThermalProblem nine(sc_column(6, kR, -kGap, 3), cfg, "3x3");
  const auto a = one.solve({1e5}).front(), b = nine.solve({1e5}).front();
  EXPECT_NEAR(b.k_eff_flux / a.k_eff_flux, 1.0, 1e-12);
  EXPECT_NEAR(b.heat_in / a.heat_in, 9.0, 1e-11);
  EXPECT_NEAR(b.k_eff_flux / series_keff(cfg, 6, kR, -kGap, 1e5), 1.0, 1e-12);
  // lateral contacts carry no heat in a perfect lattice
  for (size_t u = 0; u < nine.units().size(); ++u) {
    if (!nine.units()[u].is_wall() && std::abs(gk::unit_normal(nine.snapshot().container, nine.snapshot().position, nine.units()[u])[2]) < 0.5) {
      EXPECT_NEAR(b.unit_heat_flow[u], 0.0, 1e-15);
    }
  }
}

TEST(Network, GradientDefinitionOnLongColumn) {
  // In a long column the inner bins see only pair units: eq. 2-14 gives the pair-only value
  // k = g_pair d / d^2, without the plate units that lower eq. 2-13.
  const auto cfg = config({"model.cylinders=on"});
  const int n = 20;
  gk::ThermalProblem prob(sc_column(n, kR, 0.0), cfg, "column");
  auto r = prob.solve({1e5}).front();
  const double gp = unit_conductance(cfg, false, kR, 0.0, 1e5);
  const double k_inner = gp / (2 * kR);
  EXPECT_GT(r.k_eff_gradient, r.k_eff_flux);
  EXPECT_NEAR(r.k_eff_gradient / k_inner, 1.0, 1e-10);
  EXPECT_GT(r.gradient, 0);  // top plate hot
}

TEST(Network, HeatBalanceOnRealPackings) {
  auto dump = gk::read_liggghts_dump("data/external/D40_glass_E5MPa_10kPa.dump").front();
  dump.container = gk::Domain::cylinder(0, 0, 0.020, 0, 0.0410900972);
  dump.dem = {"glass", 5e6, 0.24};
  auto box = gk::read_xyzr("data/external/box_1mm_pebbles_FFSN1_05.dat");
  box.container = gk::Domain::box(-0.0125, 0.0125, -0.0125, 0.0125, 0, 0.0272882);
  for (const auto* s : {&dump, &box}) {
    gk::ThermalProblem prob(*s, config({"material.name=glass", "gas.name=air"}), "real");
    auto r = prob.solve({1e5}).front();
    EXPECT_LE(r.heat_balance, 1e-10);
    EXPECT_LE(r.residual, 1e-12);
    EXPECT_EQ(r.excluded_grains, 0u);
    // glass beads in air: k_eff between k_g and k_s, near the measured 0.15-0.25 W/mK
    EXPECT_GT(r.k_eff_flux, 0.1);
    EXPECT_LT(r.k_eff_flux, 0.35);
    // every grain conserves heat
    std::vector<double> net(s->size(), 0.0);
    for (size_t u = 0; u < prob.units().size(); ++u) {
      net[prob.units()[u].i] += r.unit_heat_flow[u];
      if (!prob.units()[u].is_wall()) net[prob.units()[u].j] -= r.unit_heat_flow[u];
    }
    double worst = 0;
    for (double v : net) worst = std::max(worst, std::abs(v));
    EXPECT_LE(worst / r.heat_in, 1e-10);
  }
}

TEST(Network, MirrorSymmetry) {
  auto s = gk::read_liggghts_dump("data/external/D40_glass_E5MPa_10kPa.dump").front();
  s.container = gk::Domain::cylinder(0, 0, 0.020, 0, 0.0410900972);
  auto m = s;  // mirror z and swap the hot plate: the same physical problem
  for (auto& p : m.position) p[2] = s.container.z_top - p[2];
  m.container.hot_plate = gk::Plate::Bottom;
  auto x = s;  // mirror x: the same k_eff
  for (auto& p : x.position) p[0] = -p[0];
  const auto cfg = config();
  auto a = gk::ThermalProblem(s, cfg, "a").solve({1e4}).front();
  auto b = gk::ThermalProblem(m, cfg, "b").solve({1e4}).front();
  auto c = gk::ThermalProblem(x, cfg, "c").solve({1e4}).front();
  EXPECT_NEAR(b.heat_in / a.heat_in, 1.0, 1e-12);
  EXPECT_NEAR(c.heat_in / a.heat_in, 1.0, 1e-12);
  EXPECT_NEAR(b.k_eff_gradient / a.k_eff_gradient, 1.0, 1e-9);
  for (size_t i = 0; i < s.size(); i += 97) EXPECT_NEAR(b.temperature[i], a.temperature[i], 1e-12);
}

TEST(Network, DisconnectedGrainIsExcludedAndReported) {
  auto s = sc_column(5, 1e-3, 0.0, 1);
  // widen the box and put a lone grain (and a lone pair) far from everything
  s.container.x_max = 0.02;
  const std::vector<gk::Vec3> extra = {{0.010, 1e-3, 5e-3}, {0.016, 1e-3, 5e-3}, {0.018, 1e-3, 5e-3}};
  for (const auto& p : extra) {
    s.position.push_back(p);
    s.radius.push_back(1e-3);
    s.id.push_back(static_cast<int64_t>(s.id.size() + 1));
  }
  const auto cfg = config();
  auto r = gk::ThermalProblem(s, cfg, "lonely").solve({1e5}).front();
  EXPECT_EQ(r.excluded_grains, 3u);
  EXPECT_EQ(r.excluded_clusters, 2u);
  EXPECT_FALSE(r.included[5]);
  EXPECT_TRUE(std::isnan(r.temperature[5]));
  auto column = gk::ThermalProblem(sc_column(5, 1e-3, 0.0, 1), cfg, "col").solve({1e5}).front();
  EXPECT_NEAR(r.heat_in / column.heat_in, 1.0, 1e-12);
  EXPECT_LE(r.heat_balance, 1e-10);
}

TEST(Network, GrainsLinkedToOnePlateTakeItsTemperature) {
  auto s = sc_column(4, 1e-3, 0.0, 1);
  s.container.x_max = 0.01;
  s.position.push_back({0.008, 1e-3, 1e-3});  // sits on the cold plate, touches nobody else
  s.radius.push_back(1e-3);
  s.id.push_back(99);
  auto r = gk::ThermalProblem(s, config(), "one-plate").solve({1e5}).front();
  EXPECT_EQ(r.excluded_grains, 0u);
  EXPECT_NEAR(r.temperature.back(), 0.0, 1e-14);
}

// Overlaps beyond the shared limit are refused by name unless the run raises or lifts it.
TEST(Network, OverlapsBeyondTheLimitAreRefusedNamingTheGrains) {
  auto s = gk::read_liggghts_dump("data/external/D40_glass_E5MPa_10kPa.dump").front();
  s.container = gk::Domain::cylinder(0, 0, 0.020, 0, 0.0410900972);
  s.dem = {"glass", 5e6, 0.24};
  try {
    gk::ThermalProblem(s, gk::load_thermal_config("", {}, gk::default_database_dir()), "d40.h5");
    ADD_FAILURE() << "7.99 % overlap accepted";
  } catch (const gk::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("d40.h5: position/radius: grain id"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("% of the smaller diameter, more than the 5 %"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(gk::ThermalProblem(s, config(), "d40.h5"));
  EXPECT_NO_THROW(gk::ThermalProblem(
      s, gk::load_thermal_config("", {"packing.allow_overlap=true"}, gk::default_database_dir()), "d40.h5"));
  // A column whose grains overlap by 0.9 r (45 % of a diameter) is refused, as is a grain
  // pushed 0.1 r into a plate beyond the limit.
  auto deep = sc_column(4, kR, -0.9 * kR);
  EXPECT_THROW(gk::ThermalProblem(deep, config(), "deep"), gk::InputError);
  auto plate = sc_column(4, kR, -kGap);
  plate.container.z_bottom += 0.25 * kR;  // 12.5 % of the diameter into the bottom plate
  try {
    gk::ThermalProblem(plate, config(), "plate");
    ADD_FAILURE();
  } catch (const gk::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("overlaps the bottom plate by 12.5 %"), std::string::npos) << e.what();
  }
}

TEST(Network, SweepEqualsSeparateSolves) {
  auto s = gk::read_liggghts_dump("data/external/D40_glass_E5MPa_10kPa.dump").front();
  s.container = gk::Domain::cylinder(0, 0, 0.020, 0, 0.0410900972);
  s.dem = {"glass", 5e6, 0.24};
  const auto cfg = gk::load_thermal_config("", {kSoftDemOverlap}, gk::default_database_dir());  // hertz-rescaled
  const std::vector<double> ps = {10, 1e3, 1e5};
  gk::ThermalProblem sweep(s, cfg, "sweep");
  auto all = sweep.solve(ps);
  ASSERT_EQ(all.size(), 3u);
  for (size_t k = 0; k < ps.size(); ++k) {
    auto one = gk::ThermalProblem(s, cfg, "one").solve({ps[k]}).front();
    EXPECT_NEAR(all[k].k_eff_flux / one.k_eff_flux, 1.0, 1e-13);
    EXPECT_NEAR(all[k].k_eff_gradient / one.k_eff_gradient, 1.0, 1e-12);
  }
  // lower pressure, lower gas conductivity, higher alpha, lower k_eff (Fig. 7a)
  EXPECT_GT(all[0].model.mean_alpha, all[2].model.mean_alpha);
  EXPECT_LT(all[0].k_eff_flux, all[1].k_eff_flux);
  EXPECT_LT(all[1].k_eff_flux, all[2].k_eff_flux);
  EXPECT_GT(all[0].model.mean_alpha, 300);   // ~1e4 at 1 Pa down to ~10 at 1e5 Pa
  EXPECT_LT(all[2].model.mean_alpha, 10);
}

// The iterative solvers against the direct one on the D40 packing, at a low pressure (gaps
// 1e3x weaker than contacts: alpha ~ 500) and at 1e5 Pa (started from the 10 Pa solution); and
// for the contact-only model.
TEST(Network, CholmodAmgAndPcgAgree) {
  auto s = gk::read_liggghts_dump("data/external/D40_glass_E5MPa_10kPa.dump").front();
  s.container = gk::Domain::cylinder(0, 0, 0.020, 0, 0.0410900972);
  s.dem = {"glass", 5e6, 0.24};
  for (const std::string model : {"modified-bob", "liggghts-contact"}) {
    auto a = gk::ThermalProblem(s, config({"solver.name=cholmod", "model.name=" + model}), "c").solve({10, 1e5});
    for (const std::string solver : {"amg", "pcg"}) {
      auto b = gk::ThermalProblem(s, config({"solver.name=" + solver, "model.name=" + model}), "i").solve({10, 1e5});
      for (size_t k = 0; k < 2; ++k) {
        EXPECT_EQ(a[k].solver, "cholmod");
        EXPECT_EQ(b[k].solver, solver);
        // The contact-only model's conductances do not depend on the pressure: the second solve
        // starts from its own solution and has nothing left to do (hypre's PCG still takes one).
        if (k == 0 || model == "modified-bob")
          EXPECT_GT(b[k].timings.iterations, 1) << model << " " << solver;
        else
          EXPECT_LE(b[k].timings.iterations, 1) << model << " " << solver;
        EXPECT_NEAR(b[k].k_eff_flux / a[k].k_eff_flux, 1.0, 1e-8) << model << " " << solver;
        EXPECT_NEAR(b[k].k_eff_gradient / a[k].k_eff_gradient, 1.0, 1e-8) << model << " " << solver;
        EXPECT_LE(b[k].heat_balance, 1e-10) << model << " " << solver;
        double dt = 0;
        for (size_t i = 0; i < s.size(); ++i)
          if (std::isfinite(a[k].temperature[i])) dt = std::max(dt, std::abs(b[k].temperature[i] - a[k].temperature[i]));
        EXPECT_LT(dt, 1e-8) << model << " " << solver;  // K, plates 1 K apart
      }
    }
  }
}

// A = B^T B + 0.01 I with B a random sparse n x n matrix (unit diagonal, 3 more entries a row):
// symmetric positive definite, off-diagonals of both signs, rows not dominant. Stored as its lower
// triangle; `rhs` gets `columns` random right-hand sides.
gk::SymmetricLower random_spd(int n, Eigen::MatrixXd& rhs, int columns = 1) {
  uint64_t seed = 12345;
  auto uniform = [&] {
    seed = seed * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(seed >> 11) / 9007199254740992.0;
  };
  Eigen::SparseMatrix<double> b(n, n);
  std::vector<Eigen::Triplet<double>> entries;
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < 3; ++k) entries.emplace_back(i, static_cast<int>(uniform() * n), 2 * uniform() - 1);
    entries.emplace_back(i, i, 1.0);
  }
  b.setFromTriplets(entries.begin(), entries.end());
  Eigen::SparseMatrix<double> a = b.transpose() * b;
  for (int i = 0; i < n; ++i) a.coeffRef(i, i) += 0.01;
  rhs.resize(n, columns);
  for (int c = 0; c < columns; ++c)
    for (int i = 0; i < n; ++i) rhs(i, c) = uniform() - 0.5;
  return gk::SymmetricLower(a.triangularView<Eigen::Lower>());
}

// The DIC-preconditioned CG on a symmetric positive definite matrix that is not an M-matrix,
// where dropped fill can spoil pivots: it must still reach the requested true residual and agree
// with CHOLMOD.
TEST(Network, PcgSolvesAnSpdMatrixThatIsNotAnMMatrix) {
  Eigen::MatrixXd b;
  const gk::SymmetricLower a = random_spd(200, b);
  size_t positive_off_diagonals = 0;
  for (int c = 0; c < a.outerSize(); ++c)
    for (gk::SymmetricLower::InnerIterator it(a, c); it; ++it) positive_off_diagonals += it.row() != c && it.value() > 0;
  ASSERT_GT(positive_off_diagonals, 50u);
  const std::vector<double> rhs(b.data(), b.data() + b.size());
  auto pcg = gk::make_pcg_solver(1e-12), direct = gk::make_cholmod_solver();
  pcg->analyse(a);
  pcg->factorize(a);
  direct->analyse(a);
  direct->factorize(a);
  const std::vector<double> x = pcg->solve(rhs), x_direct = direct->solve(rhs);
  EXPECT_GT(pcg->timings().iterations, 10);
  EXPECT_LE(gk::relative_residual(a, x, rhs), 1e-12);
  double err = 0, norm = 0;
  for (size_t i = 0; i < x.size(); ++i) {
    err = std::max(err, std::abs(x[i] - x_direct[i]));
    norm = std::max(norm, std::abs(x_direct[i]));
  }
  EXPECT_LT(err / norm, 1e-8);
  // A tolerance below round-off cannot be met: the solver must say so, not return its iterate.
  auto unreachable = gk::make_pcg_solver(1e-30);
  unreachable->analyse(a);
  unreachable->factorize(a);
  EXPECT_THROW(unreachable->solve(rhs), std::runtime_error);
}

// Each solver reports the name its registry row has (the AMG module spells it as a literal).
TEST(Solvers, NamesAreTheRegistryNames) {
  for (gk::SolverKind kind : {gk::SolverKind::Cholmod, gk::SolverKind::Amg, gk::SolverKind::Pcg})
    EXPECT_EQ(gk::make_linear_solver(kind, 10, 1000, 1e-10)->name(), gk::solver_choices().name(kind));
}

// Several right-hand sides share one factorisation and give what one solve each gives.
TEST(Network, SolvingThreeRightHandSidesAtOnceEqualsThreeSolves) {
  Eigen::MatrixXd b;
  const gk::SymmetricLower a = random_spd(300, b, 3);
  for (auto& solver : {gk::make_cholmod_solver(), gk::make_pcg_solver(1e-12), gk::make_amg_solver(1e-10)}) {
    solver->analyse(a);
    solver->factorize(a);
    const Eigen::MatrixXd x = solver->solve(b);
    ASSERT_EQ(x.cols(), 3) << solver->name();
    for (int c = 0; c < 3; ++c) {
      const std::vector<double> column(b.col(c).data(), b.col(c).data() + b.rows());
      const std::vector<double> one = solver->solve(column);
      const Eigen::VectorXd single = Eigen::Map<const Eigen::VectorXd>(one.data(), x.rows());
      EXPECT_LE((x.col(c) - single).norm(), 1e-14 * single.norm()) << solver->name() << " column " << c;
      EXPECT_LE(gk::relative_residual(a, one, column), 1e-9) << solver->name();
    }
    EXPECT_EQ(solver->factorizations(), 1) << solver->name();
  }
}

// A conduction network's reduced Laplacian: a 3-D grid of unknowns, each edge a conductance
// `scale(edge) * g`, g in [1, 2), and a conductance to a held boundary on the grid's faces.
gk::SymmetricLower grid_laplacian(int n, const std::function<double(int)>& scale) {
  uint64_t seed = 777;
  auto uniform = [&] {
    seed = seed * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(seed >> 11) / 9007199254740992.0;
  };
  const int size = n * n * n;
  std::vector<Eigen::Triplet<double, int64_t>> entries;
  int edge = 0;
  auto index = [n](int i, int j, int k) { return (k * n + j) * n + i; };
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const int a = index(i, j, k);
        const int next[3] = {i + 1 < n ? index(i + 1, j, k) : -1, j + 1 < n ? index(i, j + 1, k) : -1,
                             k + 1 < n ? index(i, j, k + 1) : -1};
        for (int b : next) {
          const double g = (1 + uniform()) * scale(edge++);
          if (b < 0) {
            entries.emplace_back(a, a, g);  // to the boundary
            continue;
          }
          entries.emplace_back(a, a, g);
          entries.emplace_back(b, b, g);
          entries.emplace_back(std::max(a, b), std::min(a, b), -g);
        }
      }
  gk::SymmetricLower m(size, size);
  m.setFromTriplets(entries.begin(), entries.end());
  return m;
}

// A nonlinear loop's solves (issue 20): after a factorisation or AMG set-up, a matrix whose
// values moved a little is solved on the old one as preconditioner, to the tolerance asked
// and without a new factorisation; values that moved far make the solver set up afresh,
// still to the tolerance. pcg cannot reuse and says so.
TEST(Network, SolversReuseTheirFactorisationWhenTheValuesMoveLittle) {
  const int n = 12;
  uint64_t seed = 99;
  auto uniform = [&] {
    seed = seed * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(seed >> 11) / 9007199254740992.0;
  };
  std::vector<double> near(3 * n * n * n), far(near.size());
  for (size_t e = 0; e < near.size(); ++e) {
    near[e] = 1 + 0.2 * uniform();                // a Picard step: conductances within 20 %
    far[e] = std::pow(10.0, 8 * uniform() - 4);  // a different network: 1e-4 .. 1e4
  }
  const gk::SymmetricLower a = grid_laplacian(n, [](int) { return 1.0; });
  const gk::SymmetricLower a_near = grid_laplacian(n, [&](int e) { return near[static_cast<size_t>(e)]; });
  const gk::SymmetricLower a_far = grid_laplacian(n, [&](int e) { return far[static_cast<size_t>(e)]; });
  std::vector<double> rhs(static_cast<size_t>(a.rows()));
  for (double& v : rhs) v = uniform();
  auto exact = [&](const gk::SymmetricLower& m) {
    auto d = gk::make_cholmod_solver();
    d->analyse(m);
    d->factorize(m);
    return d->solve(rhs);
  };
  auto largest_difference = [](const std::vector<double>& x, const std::vector<double>& y) {
    double err = 0, norm = 0;
    for (size_t i = 0; i < x.size(); ++i) {
      err = std::max(err, std::abs(x[i] - y[i]));
      norm = std::max(norm, std::abs(y[i]));
    }
    return err / norm;
  };
  const std::vector<double> x_near = exact(a_near), x_far = exact(a_far);
  for (auto& solver : {gk::make_cholmod_solver(), gk::make_amg_solver(1e-12)}) {
    solver->analyse(a);
    solver->factorize(a);
    (void)solver->solve(rhs);
    ASSERT_TRUE(solver->update_values(a_near)) << solver->name();
    solver->set_tolerance(1e-11);
    const std::vector<double> x = solver->solve(rhs);
    EXPECT_LE(gk::relative_residual(a_near, x, rhs), 1e-10) << solver->name();
    EXPECT_LT(largest_difference(x, x_near), 1e-8) << solver->name();
    EXPECT_GT(solver->timings().iterations, 0) << solver->name();  // it iterated on the old factor
    EXPECT_EQ(solver->factorizations(), 1) << solver->name();
    EXPECT_EQ(solver->reuses(), 1) << solver->name();
    // A second update from the same preconditioner, starting from a guess.
    ASSERT_TRUE(solver->update_values(a_far)) << solver->name();
    solver->set_initial_guess(x);
    const std::vector<double> y = solver->solve(rhs);
    EXPECT_LE(gk::relative_residual(a_far, y, rhs), 1e-10) << solver->name();
    EXPECT_LT(largest_difference(y, x_far), 1e-6) << solver->name();
    EXPECT_EQ(solver->factorizations(), 2) << solver->name() << ": values 1e8 apart must be set up afresh";
  }
  auto pcg = gk::make_pcg_solver(1e-12);
  pcg->analyse(a);
  pcg->factorize(a);
  EXPECT_FALSE(pcg->update_values(a_near));
}

// CHOLMOD names the column (of the reordered matrix) where one not positive definite fails.
TEST(Network, CholmodNamesTheColumnOfAMatrixThatIsNotPositiveDefinite) {
  std::vector<Eigen::Triplet<double, int64_t>> entries = {{0, 0, 2.0}, {1, 0, -1.0}, {1, 1, -1.0}, {2, 2, 1.0}};
  gk::SymmetricLower a(3, 3);
  a.setFromTriplets(entries.begin(), entries.end());
  auto solver = gk::make_cholmod_solver();
  solver->analyse(a);
  try {
    solver->factorize(a);
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("not positive definite (column "), std::string::npos) << e.what();
  }
}

TEST(Network, LiggghtsContactModelOnATwoGrainColumn) {
  auto s = sc_column(2, 1e-3, -4e-5, 1);  // overlaps 40 um between grains, 20 um at plates
  const auto cfg = config({"model.name=liggghts-contact", "material.name=glass"});
  auto r = gk::ThermalProblem(s, cfg, "ligg").solve({1e5}).front();
  // by hand: k_s = 1.2; pair lens a^2 = r^2 - (D/2)^2, plate a^2 = r^2 - (r - 20 um)^2
  const double r0 = 1e-3, d = 2e-3 - 4e-5;
  const double gp = 2 * 1.2 * std::sqrt(M_PI * (r0 * r0 - d * d / 4));
  const double gw = 2 * 1.2 * std::sqrt(M_PI * (r0 * r0 - (r0 - 2e-5) * (r0 - 2e-5)));
  EXPECT_NEAR(r.heat_in / (1 / (1 / gp + 2 / gw)), 1.0, 1e-12);
}

// The published resistor-network codes' conventions, by hand. Equal grains r overlapping by d:
// lens radius a^2 = d (4r - d) / 4 (plate overlap d_w: a^2 = d_w (2r - d_w)); in a vacuum the
// contact conducts 2 k_s a, in series with cylinders r / (pi k_s (chi r)^2) on each side.
namespace {
double vacuum_lens_pair(double k_s, double chi, double r, double d) {
  const double a = std::sqrt(d * (4 * r - d) / 4);
  return 1 / (1 / (2 * k_s * a) + 2 * r / (M_PI * k_s * chi * chi * r * r));
}
double vacuum_lens_plate(double k_s, double chi, double r, double d_w) {
  const double a = std::sqrt(d_w * (2 * r - d_w));
  return 1 / (1 / (2 * k_s * a) + r / (M_PI * k_s * chi * chi * r * r));
}
const std::vector<std::string> kPublishedConventions = {"gas.name=vacuum", "model.contact_radius=lens", "model.chi=0.71"};
}  // namespace

TEST(Network, ScColumnInVacuumWithLensRadiiAndConstantChiIsASeriesSum) {
  // 8 grains, overlaps kGap between grains and kGap / 2 at the plates; SiO2, k_s = 1.38.
  const int n = 8;
  const auto cfg = config(kPublishedConventions);
  auto r = gk::ThermalProblem(sc_column(n, kR, -kGap), cfg, "vacuum").solve({1e5}).front();
  const double gp = vacuum_lens_pair(1.38, 0.71, kR, kGap), gw = vacuum_lens_plate(1.38, 0.71, kR, kGap / 2);
  const double pitch = 2 * kR - kGap;
  const double expected = 1 / ((n - 1) / gp + 2 / gw) * n * pitch / (pitch * pitch);
  EXPECT_NEAR(r.k_eff_flux / expected, 1.0, 1e-12);
  EXPECT_NEAR(expected, 0.0493553456277, 1e-13);  // the hand value, W/mK (a = a_w = 43.1478 um)
  EXPECT_FALSE(r.model.has_gas);
  EXPECT_EQ(r.model.mean_chi, 0.71);
  EXPECT_EQ(r.model.units_with_cylinders, 9u);
  // a vacuum is the limit of a vanishing gas (gap units then carry next to nothing)
  auto faint = gk::ThermalProblem(sc_column(n, kR, -kGap),
                                  config({"gas.conductivity=1e-12", "model.smoluchowski=false",
                                          "model.contact_radius=lens", "model.chi=0.71"}),
                                  "faint").solve({1e5}).front();
  EXPECT_NEAR(faint.k_eff_flux / r.k_eff_flux, 1.0, 1e-8);
}

TEST(Network, GrainLayersOnAnScLatticeGivePairConductanceOverPitch) {
  // 3 x 3 columns of 8 grains: the bottom and top layers (9 grains each) are held, no plates;
  // L = 7 pitches, H = g_pair / 7 per column, so k_eff = g_pair / pitch in every convention.
  const int n = 8;
  const double pitch = 2 * kR - kGap;
  for (bool published : {true, false}) {
    std::vector<std::string> sets = {"boundary.kind=grain-layers"};
    if (published) sets.insert(sets.end(), kPublishedConventions.begin(), kPublishedConventions.end());
    const auto cfg = config(sets);
    gk::ThermalProblem prob(sc_column(n, kR, -kGap, 3), cfg, "layers");
    auto r = prob.solve({1e5}).front();
    const double gp = published ? vacuum_lens_pair(1.38, 0.71, kR, kGap) : unit_conductance(cfg, false, kR, kGap, 1e5);  // overlap kGap
    EXPECT_NEAR(r.k_eff_flux / (gp / pitch), 1.0, 1e-12) << published;
    if (published) EXPECT_NEAR(gp / pitch, 0.0549053951462, 1e-13);  // the hand value, W/mK
    EXPECT_NEAR(r.k_eff_gradient / (gp / pitch), 1.0, 1e-10) << published;  // eq. 2-14 over the free grains
    EXPECT_NEAR(r.length / (7 * pitch), 1.0, 1e-14);
    EXPECT_NEAR(r.heat_in / (9 * gp / 7), 1.0, 1e-12);
    EXPECT_LE(r.heat_balance, 1e-12);
    EXPECT_EQ(r.units.wall_contact + r.units.wall_gap, 0u);  // no plates
    EXPECT_EQ(prob.layers().bottom, 9u);
    EXPECT_EQ(prob.layers().top, 9u);
    for (size_t i = 0; i < prob.snapshot().size(); ++i) {
      const double z = prob.snapshot().position[i][2];
      const bool held = prob.layers().held[i] != gk::HeldAt::Free;
      EXPECT_EQ(r.included[i], held ? 0 : 1);  // held grains are boundary values, not solved for
      if (held) EXPECT_EQ(r.temperature[i], prob.layers().held[i] == gk::HeldAt::Top ? 1.0 : 0.0);
      else EXPECT_NEAR(r.temperature[i], (z - prob.layers().z_bottom) / (7 * pitch), 1e-12);
    }
  }
}

TEST(Network, GrainLayersExcludeGrainsWithNoPathToALayer) {
  auto s = sc_column(5, kR, -kGap, 1);
  s.container.x_max = 0.02;
  s.position.push_back({0.012, kR, 5 * kR});  // a lone grain half-way up, far from the column
  s.radius.push_back(kR);
  s.id.push_back(99);
  const auto cfg = config({"boundary.kind=grain-layers"});
  auto r = gk::ThermalProblem(s, cfg, "lonely").solve({1e5}).front();
  EXPECT_EQ(r.excluded_grains, 1u);
  EXPECT_EQ(r.excluded_clusters, 1u);
  EXPECT_TRUE(std::isnan(r.temperature.back()));
  auto column = gk::ThermalProblem(sc_column(5, kR, -kGap, 1), cfg, "column").solve({1e5}).front();
  EXPECT_NEAR(r.heat_in / column.heat_in, 1.0, 1e-12);
}

TEST(Network, GrainLayersRefuseBedsWithNothingToSolve) {
  const auto cfg = config({"boundary.kind=grain-layers"});
  for (int layers : {1, 2}) {  // one layer: both at once; two layers: no grain left unknown
    try {
      gk::ThermalProblem(sc_column(layers, kR, -kGap, 2), cfg, "thin");
      ADD_FAILURE() << layers;
    } catch (const gk::InputError& e) {
      EXPECT_EQ(e.field(), "boundary.kind");
      EXPECT_NE(std::string(e.what()).find(layers == 1 ? "too thin for two layers" : "no grain is left unknown"),
                std::string::npos) << e.what();
    }
  }
  // a column cut in two: each half touches one layer only, so no heat can flow
  auto s = sc_column(4, kR, -kGap, 1);
  s.container.z_top += kR;
  for (int k : {2, 3}) s.position[k][2] += 0.8 * kR;  // gap 0.8 r > eps r_ij
  try {
    gk::ThermalProblem(s, cfg, "cut").solve({1e5});
    ADD_FAILURE();
  } catch (const gk::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no thermal path from the hot to the cold grain layer at 100000 Pa: 1 free "
                                         "grains reach only the bottom layer, 1 only the top layer, 0 neither"),
              std::string::npos) << e.what();
  }
}

// The bundled FFSN1_05 bed against the published code's own output for it (their vacuum run:
// grain layers, lens radii, chi = 0.71, k_s = 2.5533 W/mK of Li4SiO4 at 25 C; they print
// k_eff = 0.076275, five digits). Same 53375 contacts (coordination 5.3375 in their file).
TEST(Network, Ffsn105BedMatchesThePublishedVacuumResult) {
  auto box = gk::read_xyzr("data/external/box_1mm_pebbles_FFSN1_05.dat");
  box.container = gk::Domain::box(-0.0125, 0.0125, -0.0125, 0.0125, 0, 0.0272882);
  std::vector<std::string> sets = kPublishedConventions;
  sets.insert(sets.end(), {"boundary.kind=grain-layers", "material.name=Li4SiO4", "material.k_s=2.5533444207"});
  auto r = gk::ThermalProblem(box, config(sets), "FFSN1_05").solve({1e5}).front();
  EXPECT_EQ(r.units.pair_contact, 53375u);
  EXPECT_NEAR(r.k_eff_flux / 0.076275, 1.0, 6.6e-6);  // half a unit of their last digit
  EXPECT_LE(r.heat_balance, 1e-10);
}

TEST(Network, GrainLayersMirrorSymmetry) {
  // Mirroring z swaps the two layers (the selection rule is symmetric); with the hot side swapped
  // too it is the same problem: the same heat, L and temperatures.
  auto s = gk::read_xyzr("data/external/box_1mm_pebbles_FFSN1_05.dat");
  s.container = gk::Domain::box(-0.0125, 0.0125, -0.0125, 0.0125, 0, 0.0272882);
  auto m = s;
  for (auto& p : m.position) p[2] = s.container.z_top - p[2];
  m.container.hot_plate = gk::Plate::Bottom;
  std::vector<std::string> sets = kPublishedConventions;
  sets.push_back("boundary.kind=grain-layers");
  gk::ThermalProblem pa(s, config(sets), "a"), pb(m, config(sets), "b");
  const auto a = pa.solve({1e5}).front(), b = pb.solve({1e5}).front();
  EXPECT_EQ(pa.layers().bottom, pb.layers().top);
  EXPECT_EQ(pa.layers().top, pb.layers().bottom);
  EXPECT_NEAR(b.length / a.length, 1.0, 1e-12);
  EXPECT_NEAR(b.heat_in / a.heat_in, 1.0, 1e-12);
  EXPECT_NEAR(b.k_eff_flux / a.k_eff_flux, 1.0, 1e-12);
  EXPECT_NEAR(b.k_eff_gradient / a.k_eff_gradient, 1.0, 1e-9);
  EXPECT_GT(a.heat_in, 0);
  for (size_t i = 0; i < s.size(); i += 97)
    if (std::isfinite(a.temperature[i])) EXPECT_NEAR(b.temperature[i], a.temperature[i], 1e-10);  // z_top - z rounds
}

TEST(Network, HertzRescaledNeedsTheDemModulus) {
  auto s = sc_column(3, 1e-3, -1e-6);
  auto dem_unknown = s;
  dem_unknown.dem = {};  // a DEM packing (or an import) without its modulus: refused
  EXPECT_THROW(gk::ThermalProblem(dem_unknown, gk::load_thermal_config("", {}, gk::default_database_dir()), "x"),
               gk::InputError);
  // Issue 21: a lattice records geometric overlaps; without a modulus hertz-rescaled is factor 1.
  ASSERT_EQ(s.dem.overlaps, "geometric");
  auto lattice = gk::ThermalProblem(s, gk::load_thermal_config("", {}, gk::default_database_dir()), "l").solve({1e5});
  auto overlap = gk::ThermalProblem(s, config(), "o").solve({1e5});
  EXPECT_EQ(lattice[0].model.contact_radius_factor, 1.0);
  EXPECT_EQ(lattice[0].k_eff_flux, overlap[0].k_eff_flux);
  EXPECT_NE(lattice[0].model.note.find("contact_radius=hertz-rescaled (geometric overlaps: factor 1)"), std::string::npos);
  s.dem = {"SiO2", 72e9, 0.17};  // DEM ran at the real modulus: factor 1, same as overlap
  auto a = gk::ThermalProblem(s, gk::load_thermal_config("", {}, gk::default_database_dir()), "x").solve({1e5});
  auto b = gk::ThermalProblem(s, config(), "y").solve({1e5});
  EXPECT_NEAR(a[0].k_eff_flux / b[0].k_eff_flux, 1.0, 1e-14);
  s.dem = {"SiO2", 72e9 / 1000, 0.17};  // 1000x softer DEM: contact radii shrink by 10
  auto c = gk::ThermalProblem(s, gk::load_thermal_config("", {}, gk::default_database_dir()), "z").solve({1e5});
  EXPECT_NEAR(c[0].model.contact_radius_factor, 0.1, 1e-12);
  EXPECT_LT(c[0].k_eff_flux, a[0].k_eff_flux);
}

TEST(Geometry, ContactUnitSearchFindsExactlyTheBruteForceUnits) {
  // Poly-disperse random centres (radii 0.4-1.6 mm, some overlapping): every pair within the
  // cutoff, found by brute force, must be a unit, in (i, j) order, and nothing else.
  gk::Snapshot s;
  s.container = gk::Domain::box(0, 0.02, 0, 0.02, 0, 0.02);
  uint64_t state = 12345;
  auto uniform = [&] {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return (state >> 11) * (1.0 / 9007199254740992.0);
  };
  // reject grains that would interpenetrate another by more than a radius (a finder error)
  while (s.size() < 1500) {
    const double r = 0.4e-3 + 1.2e-3 * uniform();
    const gk::Vec3 p{r + (0.02 - 2 * r) * uniform(), r + (0.02 - 2 * r) * uniform(), r + (0.02 - 2 * r) * uniform()};
    bool ok = true;
    for (size_t j = 0; j < s.size() && ok; ++j) {
      const double d = std::hypot(p[0] - s.position[j][0], p[1] - s.position[j][1], p[2] - s.position[j][2]);
      ok = r + s.radius[j] - d < std::min(r, s.radius[j]);
    }
    if (!ok) continue;
    s.position.push_back(p);
    s.radius.push_back(r);
    s.id.push_back(static_cast<int64_t>(s.size()));
  }
  for (double eps : {0.0, 0.5, 2.0}) {
    std::vector<std::pair<int32_t, int32_t>> expected;
    for (size_t i = 0; i < s.size(); ++i)
      for (size_t j = i + 1; j < s.size(); ++j) {
        const double d = std::hypot(s.position[i][0] - s.position[j][0], s.position[i][1] - s.position[j][1],
                                    s.position[i][2] - s.position[j][2]);
        const double overlap = s.radius[i] + s.radius[j] - d;
        if (gk::thermally_linked(overlap, gk::effective_radius(s.radius[i], s.radius[j]), eps))
          expected.push_back({static_cast<int32_t>(i), static_cast<int32_t>(j)});
      }
    std::vector<std::pair<int32_t, int32_t>> found;
    for (const auto& u : gk::find_contact_units(s, eps))
      if (!u.is_wall()) found.push_back({u.i, u.j});
    EXPECT_EQ(found, expected) << "eps " << eps;
    EXPECT_GT(expected.size(), 100u);
  }
}

TEST(Geometry, GapCutoffIsEpsilonTimesEffectiveRadius) {
  // Two grains of 1 mm and 2 mm (r_ij = 4/3 mm): a gap of 0.5 r_ij is a unit, a hair more is not.
  for (double factor : {0.999999, 1.000001}) {
    gk::Snapshot s;
    const double r1 = 1e-3, r2 = 2e-3, rij = gk::effective_radius(r1, r2);
    const double gap = 0.5 * rij * factor;
    s.position = {{0.01, 0.01, 0.01}, {0.01 + r1 + r2 + gap, 0.01, 0.01}};
    s.radius = {r1, r2};
    s.id = {1, 2};
    s.container = gk::Domain::box(0, 0.03, 0, 0.03, 0, 0.03);
    const auto units = gk::find_contact_units(s, 0.5);
    EXPECT_EQ(gk::count_units(units).pair_gap, factor < 1 ? 1u : 0u);
    EXPECT_EQ(gk::count_units(units).wall_gap + gk::count_units(units).wall_contact, 0u);  // plates 7-8 mm away
  }
}

TEST(Geometry, GrainLayersByHand) {
  // Radii 0.5, 1.5, 1, 1, 1 mm (mean 1 mm); centres at z = 0, 0.4, 1.2, 3, 3.5 mm. Lowest 0,
  // highest 3.5: bottom layer z <= 1 mm {0, 0.4}, top layer z >= 2.5 mm {3, 3.5}; 1.2 is free.
  // Mean heights 0.2 and 3.25 mm: L = 3.05 mm.
  gk::Snapshot s;
  const std::vector<double> z = {0, 0.4e-3, 1.2e-3, 3e-3, 3.5e-3}, r = {0.5e-3, 1.5e-3, 1e-3, 1e-3, 1e-3};
  for (size_t i = 0; i < z.size(); ++i) {
    s.position.push_back({0.01 * static_cast<double>(i), 0, z[i]});
    s.radius.push_back(r[i]);
    s.id.push_back(static_cast<int64_t>(i));
  }
  const gk::GrainLayers layers = gk::find_grain_layers(s);
  const std::vector<gk::HeldAt> expected = {gk::HeldAt::Bottom, gk::HeldAt::Bottom, gk::HeldAt::Free,
                                            gk::HeldAt::Top, gk::HeldAt::Top};
  EXPECT_EQ(layers.held, expected);
  EXPECT_EQ(layers.bottom, 2u);
  EXPECT_EQ(layers.top, 2u);
  EXPECT_EQ(layers.shared, 0u);
  EXPECT_NEAR(layers.z_bottom, 0.2e-3, 1e-18);
  EXPECT_NEAR(layers.z_top, 3.25e-3, 1e-18);
  EXPECT_NEAR(layers.separation(), 3.05e-3, 1e-18);
  // squeezed to 0.9 mm tall, every grain is within a mean radius of both ends
  for (auto& p : s.position) p[2] *= 0.9 / 3.5;
  EXPECT_EQ(gk::find_grain_layers(s).shared, 5u);
}
