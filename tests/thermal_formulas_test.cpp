// Every formula of the paper against values computed by hand (the paper's numbering; corrections in docs/thermal-model.md).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "gk/bob_formulas.hpp"
#include "gk/chi_provider.hpp"
#include "gk/composite_bounds.hpp"
#include "gk/conductance_model.hpp"
#include "gk/error.hpp"
#include "gk/thermal_config.hpp"

using namespace gk::bob;
using gk::effective_radius, gk::hertz_contact_radius, gk::lens_contact_radius, gk::plane_lens_contact_radius;

TEST(Chi, PaperValues) {  // eq. 2-5, sec. 2.2
  EXPECT_NEAR(chi(120), 0.528, 5e-4);
  EXPECT_NEAR(chi(10), 0.847, 5e-4);
  EXPECT_NEAR(chi(1), 1.3121, 1e-12);
}

TEST(Chi, FromConductancesInvertsTheCylinders) {  // eq. 2-4 is eq. 2-3 solved for chi
  // Build H_FEM from H_BOB and two cylinders of r_eff = 0.6 r (k_s = 2, r = 3): chi = 0.6 back.
  const double k_s = 2, r = 3, h_bob = 5.0;
  const double h_fem = 1 / (1 / h_bob + 2 * cylinder_resistance(r, k_s, 0.6 * r));
  EXPECT_NEAR(chi_from_conductances(h_fem, h_bob, k_s, r), 0.6, 1e-12);
  // BOB below the resolved conductance: no cylinder fits, the value is negative.
  EXPECT_LT(chi_from_conductances(h_bob * 1.01, h_bob, k_s, r), 0);
  EXPECT_TRUE(std::isinf(chi_from_conductances(h_bob, h_bob, k_s, r)));
  // 1 % error in H_FEM where H_FEM = 0.9 H_BOB moves chi by 0.5 / 0.1 = 5 %.
  EXPECT_NEAR(chi_sensitivity(0.9, 1.0), 5.0, 1e-12);
}

TEST(Gas, TableOneCorrelations) {
  const auto cfg = gk::load_thermal_config("", {}, gk::default_database_dir());
  EXPECT_EQ(cfg.gas.name, "helium");
  EXPECT_NEAR(cfg.gas.conductivity(293.15), 0.1497, 5e-5);  // 3.366e-3 * 293.15^0.668
  const auto air = gk::load_thermal_config("", {"gas.name=air"}, gk::default_database_dir());
  // -1e-11*8000 - 4e-8*400 + 8e-5*20 + 0.0241 = 0.02568392
  EXPECT_NEAR(air.gas.conductivity(293.15), 0.02568392, 1e-9);
  EXPECT_NEAR(air.gas.conductivity(293.15), 0.0257, 5e-5);
}

TEST(Smoluchowski, GammaAndKnudsen) {
  // eq. 2-7, SiO2 / He: m_r = 15.02 -> (2 * 16.02^2 - 36.048) / 36.048 = 13.23882
  EXPECT_NEAR(gamma_coefficient(60.08, 4.0), 13.23882, 1e-5);
  // eq. 2-8: k_B T / (sqrt2 pi d^2 P L) at 293.15 K, d = 2.15e-10 m, 1e5 Pa, L = 1 mm
  EXPECT_NEAR(knudsen(293.15, 2.15e-10, 1e5, 1e-3), 1.97075e-4, 1e-8);
  // Kn scales as 1/(P L)
  EXPECT_NEAR(knudsen(293.15, 2.15e-10, 10, 1e-3) / knudsen(293.15, 2.15e-10, 1e5, 1e-3), 1e4, 1e-8);
}

TEST(Smoluchowski, ReducedConductivityTendsToBulk) {  // eq. 2-6
  const double k = 0.15, gam = gamma_coefficient(60.08, 4.0);
  EXPECT_NEAR(smoluchowski_conductivity(k, gam, 0.5), 0.15 / (1 + 13.23882), 1e-6);
  double prev = 0;
  for (double p : {1.0, 10.0, 1e2, 1e3, 1e4, 1e5, 1e8, 1e12}) {
    const double kp = smoluchowski_conductivity(k, gam, knudsen(293.15, 2.15e-10, p, 1e-3));
    EXPECT_GT(kp, prev);
    prev = kp;
  }
  EXPECT_NEAR(prev, k, 1e-9);
}

TEST(FeatureLength, ValuesAndContinuity) {  // eq. 2-9 ... 2-12
  const double r = 1e-3;
  // equal radii, no contact: 2 r (pi/2 - 1)/(pi/2) = 0.7267605 r
  EXPECT_NEAR(feature_length_pair_gap(r, r, 0.0), 0.72676045 * r, 1e-10);
  EXPECT_NEAR(feature_length_pair_gap(r, r, 2e-5), 0.72676045 * r + 2e-5, 1e-10);
  EXPECT_NEAR(feature_length_wall_gap(r, 0.0), 0.36338023 * r, 1e-10);
  // contact opens: L_f(contact, r_cont -> 0) == L_f(gap, h -> 0)
  EXPECT_NEAR(feature_length_pair_contact(r, r, 1e-12), feature_length_pair_gap(r, r, 1e-12), 1e-12);
  EXPECT_NEAR(feature_length_pair_contact(1e-3, 2e-3, 1e-12), feature_length_pair_gap(1e-3, 2e-3, 1e-12), 1e-12);
  EXPECT_NEAR(feature_length_wall_contact(r, 1e-12), feature_length_wall_gap(r, 1e-12), 1e-12);
  // r_cont = 0.1 r, by hand: 2 r (asin 1 - asin 0.1 - 1 + 0.1) / (asin 1 - asin 0.1) = 0.7760339 r
  // (as printed, eq. 2-9 lengthens L_f as the contact grows: the excluded core is the contact)
  EXPECT_NEAR(feature_length_pair_contact(r, r, 0.1 * r), 0.7760339 * r, 1e-10);
  // poly-disperse: the smaller grain sets r_min; by hand for r_i = 1, r_j = 2, r_cont = 0:
  // 1*(pi/2-1)/(pi/2) + 2*(asin(0.5)-0.5)/asin(0.5) = 0.363380 + 2*0.0450703 = 0.453521
  EXPECT_NEAR(feature_length_pair_gap(1.0, 2.0, 0.0), 0.4535210, 1e-6);
}

TEST(GapBranch, LimitsAndMinimum) {  // eq. 2-1, r* = r_ij
  const double r = 1e-3, alpha = 100;
  // lambda = alpha^2 h / r < 0.01 -> ln alpha^2
  EXPECT_DOUBLE_EQ(gap_factor(alpha, 0.0, r), std::log(alpha * alpha));
  EXPECT_DOUBLE_EQ(gap_factor(alpha, 0.009 * r / (alpha * alpha), r), std::log(alpha * alpha));
  // lambda > 100 -> ln(1 + r/h)
  const double h_far = 200 * r / (alpha * alpha);
  EXPECT_DOUBLE_EQ(gap_factor(alpha, h_far, r), std::log1p(r / h_far));
  // between: the smaller of the two
  const double h_mid = 1.0 * r / (alpha * alpha);
  EXPECT_DOUBLE_EQ(gap_factor(alpha, h_mid, r), std::min(std::log(alpha * alpha), std::log1p(r / h_mid)));
  // conductance falls as the gap opens
  EXPECT_GT(gap_factor(alpha, 1e-6, r), gap_factor(alpha, 1e-4, r));
}

TEST(ContactBranch, ContinuousAndIncreasing) {  // eq. 2-2 with -0.05 beta^2
  for (double alpha : {10.0, 100.0, 1e4}) {
    EXPECT_NEAR(contact_factor(alpha, 1 - 1e-12), contact_factor(alpha, 1 + 1e-12), 1e-9);
    EXPECT_NEAR(contact_factor(alpha, 100 - 1e-10), contact_factor(alpha, 100 + 1e-10), 1e-8);
    // by hand: f(1) = 0.17 + ln a^2, f(100) = 200/pi - 2 ln 100 + ln a^2
    EXPECT_NEAR(contact_factor(alpha, 1), 0.17 + std::log(alpha * alpha), 1e-12);
    EXPECT_NEAR(contact_factor(alpha, 100), 63.66197724 - 9.21034037 + std::log(alpha * alpha), 1e-7);
    // the contact branch joins the touching gap branch as the contact vanishes
    EXPECT_NEAR(contact_factor(alpha, 0), gap_factor(alpha, 0, 1e-3), 1e-12);
    double prev = -1e300;
    for (double beta = 1e-3; beta < 1e5; beta *= 1.1) {
      const double f = contact_factor(alpha, beta);
      EXPECT_GT(f, prev) << "beta " << beta;
      prev = f;
    }
  }
}

TEST(ContactBranch, HalfSpaceLimit) {  // beta >> 1: H -> 2 k_s r_cont
  const double k_s = 1.4, k_g = 0.014, alpha = k_s / k_g, r_ij = 1e-3;
  const double r_cont = 1e5 * r_ij / alpha;  // beta = 1e5
  const double h = M_PI * k_g * r_ij * contact_factor(alpha, contact_beta(alpha, r_cont, r_ij));
  EXPECT_NEAR(h / (2 * k_s * r_cont), 1.0, 5e-4);
}

TEST(Geometry, RadiiAndHertz) {
  EXPECT_DOUBLE_EQ(effective_radius(1.0, 1.0), 1.0);
  EXPECT_DOUBLE_EQ(effective_radius(1.0, 3.0), 1.5);
  EXPECT_DOUBLE_EQ(hertz_contact_radius(1e-3, 2e-6), std::sqrt(1e-3 * 2e-6 / 2));
  // (5e6 / 63e9)^(1/3) = 0.0429751 for equal Poisson ratios
  EXPECT_NEAR(hertz_rescale_factor(5e6, 0.24, 63e9, 0.24), 0.0429751, 1e-6);
  EXPECT_DOUBLE_EQ(hertz_rescale_factor(1e9, 0.2, 1e9, 0.2), 1.0);
  EXPECT_NEAR(cylinder_resistance(1e-3, 1.0, 0.5e-3), 1e-3 / (M_PI * 0.25e-6), 1e-9);
}

TEST(Geometry, LensContactRadius) {
  // two unit spheres 1.9 apart (d = 0.1): the circle lies at x = 0.95, a^2 = 1 - 0.95^2 = 0.0975
  EXPECT_NEAR(lens_contact_radius(1.0, 1.0, 0.1), std::sqrt(0.0975), 1e-15);
  // r_i = 1, r_j = 2, D = 2.5 (d = 0.5): x = (6.25 + 1 - 4) / 5 = 0.65, a^2 = 1 - 0.4225 = 0.5775
  EXPECT_NEAR(lens_contact_radius(1.0, 2.0, 0.5), std::sqrt(0.5775), 1e-15);
  EXPECT_NEAR(lens_contact_radius(2.0, 1.0, 0.5), std::sqrt(0.5775), 1e-15);  // symmetric
  // small overlap, equal radii: a^2 = d (4r - d) / 4 = r d - d^2 / 4 (no cancellation at d = 1e-9 r)
  EXPECT_NEAR(lens_contact_radius(1e-3, 1e-3, 1e-12) / std::sqrt(1e-15 - 0.25e-24), 1.0, 1e-15);
  // sqrt(2) times the Hertz radius sqrt(r d / 2) as d -> 0
  EXPECT_NEAR(lens_contact_radius(1e-3, 1e-3, 1e-12) / hertz_contact_radius(1e-3, 1e-12), std::sqrt(2.0), 1e-9);
  EXPECT_EQ(lens_contact_radius(1.0, 1.0, 0.0), 0.0);
  EXPECT_EQ(lens_contact_radius(1.0, 1.0, -0.1), 0.0);
  // a plane 0.9 from the centre of a unit sphere (d = 0.1): a^2 = 1 - 0.81 = 0.19 = d (2r - d)
  EXPECT_NEAR(plane_lens_contact_radius(1.0, 0.1), std::sqrt(0.19), 1e-15);
  EXPECT_EQ(plane_lens_contact_radius(1.0, -0.1), 0.0);
  // the plane is the limit of an ever larger sphere
  EXPECT_NEAR(lens_contact_radius(1.0, 1e8, 0.1) / plane_lens_contact_radius(1.0, 0.1), 1.0, 1e-7);
}

TEST(ContactBranch, VacuumIsTheLimitOfVanishingGas) {  // eq. 2-2, beta -> infinity at k_g -> 0
  const double k_s = 2.5, r_ij = 1e-3, r_cont = 1e-5;
  EXPECT_DOUBLE_EQ(vacuum_contact_conductance(k_s, r_cont), 2 * 2.5 * 1e-5);
  // pi k_g r_ij f = 2 k_s r_cont - 2 pi k_g r_ij ln(r_cont / r_ij): the gas part vanishes with k_g
  for (double k_g : {1e-6, 1e-9, 1e-12}) {
    const double alpha = k_s / k_g;
    const double h = M_PI * k_g * r_ij * contact_factor(alpha, contact_beta(alpha, r_cont, r_ij));
    const double gas_part = -2 * M_PI * k_g * r_ij * std::log(r_cont / r_ij);
    EXPECT_NEAR(h, vacuum_contact_conductance(k_s, r_cont) + gas_part, 1e-12 * h) << k_g;
  }
}

TEST(Chi, RuleParsing) {  // model.chi
  const gk::ChiRule paper = gk::parse_chi_rule("f.toml", std::string("paper"), std::nullopt);
  EXPECT_EQ(paper.kind, gk::ChiRule::Kind::Paper);
  gk::ThermalConfig cfg;
  cfg.chi = paper;
  EXPECT_DOUBLE_EQ(gk::make_chi_provider(cfg)->chi(120, true, 0.01), chi(120));
  const gk::ChiRule constant = gk::parse_chi_rule("f.toml", std::nullopt, 0.71);
  EXPECT_EQ(constant.kind, gk::ChiRule::Kind::Constant);
  cfg.chi = constant;
  EXPECT_EQ(gk::make_chi_provider(cfg)->chi(10, true, 0.01), 0.71);
  EXPECT_EQ(gk::make_chi_provider(cfg)->chi(1e6, false, 0.1), 0.71);
  EXPECT_EQ(constant.describe(), "0.71");
  for (double bad : {0.0, -0.5, 2.5, std::nan("")}) {
    try {
      gk::parse_chi_rule("f.toml", std::nullopt, bad);
      ADD_FAILURE() << bad;
    } catch (const gk::InputError& e) {
      EXPECT_EQ(e.field(), "model.chi");
      EXPECT_NE(std::string(e.what()).find("f.toml: model.chi: a constant chi must lie in (0, 2]"), std::string::npos);
    }
  }
  EXPECT_EQ(gk::parse_chi_rule("f.toml", std::string("fem"), std::nullopt).kind, gk::ChiRule::Kind::Fem);
  EXPECT_THROW(gk::parse_chi_rule("f.toml", std::string("femm"), std::nullopt), gk::InputError);
  // fem without its table is refused when the config is read
  EXPECT_THROW(gk::load_thermal_config("", {"model.chi=fem"}, gk::default_database_dir()), gk::InputError);
  EXPECT_THROW(gk::parse_chi_rule("f.toml", std::nullopt, std::nullopt), gk::InputError);  // e.g. a boolean
  // through the config: the default is the paper's rule, a number or "paper" may be given
  EXPECT_EQ(gk::load_thermal_config("", {}, gk::default_database_dir()).chi.kind, gk::ChiRule::Kind::Paper);
  EXPECT_EQ(gk::load_thermal_config("", {"model.chi=paper"}, gk::default_database_dir()).chi.kind,
            gk::ChiRule::Kind::Paper);
  EXPECT_EQ(gk::load_thermal_config("", {"model.chi=0.5"}, gk::default_database_dir()).chi.constant, 0.5);
  EXPECT_EQ(gk::load_thermal_config("", {"model.chi=1"}, gk::default_database_dir()).chi.constant, 1.0);  // TOML integer
}

namespace {
// The field named by the InputError that loading these overrides throws ("" if none).
std::string refused_field(const std::vector<std::string>& sets) {
  try {
    gk::load_thermal_config("", sets, gk::default_database_dir());
  } catch (const gk::InputError& e) {
    return e.field();
  }
  return "";
}
}  // namespace

TEST(Config, ComparisonConventionsAndTheirBadCombinations) {
  const auto dir = gk::default_database_dir();
  const auto c = gk::load_thermal_config("", {"boundary.kind=grain-layers", "model.contact_radius=lens",
                                              "gas.name=vacuum", "model.chi=0.71"}, dir);
  EXPECT_EQ(c.boundary, gk::BoundaryKind::GrainLayers);
  EXPECT_EQ(c.contact_radius, gk::ContactRadius::Lens);
  EXPECT_TRUE(c.gas.is_vacuum());
  EXPECT_EQ(c.k_gas(), 0.0);
  EXPECT_EQ(gk::load_thermal_config("", {}, dir).boundary, gk::BoundaryKind::Plates);
  EXPECT_EQ(refused_field({"boundary.kind=walls"}), "boundary.kind");
  EXPECT_EQ(refused_field({"boundary.side=top"}), "boundary.side");
  EXPECT_EQ(refused_field({"model.contact_radius=circle"}), "model.contact_radius");
  EXPECT_EQ(refused_field({"model.chi=magic"}), "model.chi");
  EXPECT_EQ(refused_field({"model.chi=fem"}), "model.chi_table");  // fem needs its table
  EXPECT_EQ(refused_field({"gas.name=vacuum", "gas.conductivity=0.1"}), "gas.conductivity");
  EXPECT_EQ(refused_field({"gas.name=vacuum", "sweep.pressures=[10, 100]"}), "sweep.pressures");
  EXPECT_EQ(refused_field({"gas.name=vacuum", "model.cylinders=on"}), "model.chi");  // chi(inf) = 0
  EXPECT_EQ(refused_field({"gas.name=vacuum", "model.cylinders=on", "model.chi=0.71"}), "");
  EXPECT_EQ(refused_field({"gas.name=vacuum"}), "");  // cylinders=auto: original BOB, 2 k_s r_cont
  EXPECT_EQ(refused_field({"model.chi=0.71", "model.cylinders=off"}), "model.chi");
  EXPECT_EQ(refused_field({"model.chi=0.71", "model.name=liggghts-contact"}), "model.chi");
}

namespace {
// One equal-sphere pair (or sphere-plate unit) of radius r through the configured modified-bob
// model, overlap d (> 0 contact, < 0 gap -d); contact radius Hertz from the overlap as given.
struct OneUnit {
  explicit OneUnit(std::vector<std::string> sets) {
    sets.push_back("model.contact_radius=overlap");
    cfg = gk::load_thermal_config("", sets, gk::default_database_dir());
    model = gk::make_conductance_model(cfg, gk::Snapshot{}, "test");
  }
  // Conductances of the units with overlaps d (one call: the model runs its loop in parallel).
  std::vector<double> g(bool wall, double r, const std::vector<double>& d) const {
    std::vector<gk::ContactUnit> units(d.size());
    for (size_t k = 0; k < d.size(); ++k) {
      gk::ContactUnit& u = units[k];
      u.j = wall ? gk::kBottomPlate : 1;
      u.r_i = r;
      u.r_j = wall ? 0 : r;
      u.overlap = d[k];
      u.kind = wall ? (d[k] > 0 ? gk::UnitKind::WallContact : gk::UnitKind::WallGap)
                    : (d[k] > 0 ? gk::UnitKind::PairContact : gk::UnitKind::PairGap);
    }
    gk::ModelStats st;
    return model->conductances(units, cfg.pressure, st);
  }
  double g(bool wall, double r, double d) const { return g(wall, r, std::vector<double>{d})[0]; }
  gk::ThermalConfig cfg;
  std::unique_ptr<gk::ConductanceModel> model;
};
}  // namespace

TEST(ModifiedBobUnit, TouchingValueByHand) {  // eq. 2-1 at h = 0, 2-3, 2-5, 2-6 ... 2-10
  // SiO2 (k_s 1.38, 60.08 g/mol) in helium at 293.15 K (k_g 0.149668, gamma 13.2388), r 1.15 mm.
  // Touching: L_f = 2 r (1 - 2/pi) (pair) or r (1 - 2/pi) (plate), k'_g = k_g / (1 + 2 gamma Kn),
  // alpha = k_s / k'_g, H = pi k'_g r_ij ln alpha^2, chi = 1.3121 alpha^-0.19,
  // g = 1 / (1/H + n r / (pi k_s chi^2 r^2)) with n = 2 cylinders (pair) or 1 (plate).
  //   1e5 Pa: pair alpha 9.27795 chi 0.859312 g 1.0406501e-3; plate alpha 9.33552 g 2.0754551e-3
  //   10 Pa:  pair alpha 584.886 chi 0.391042 g 8.4534366e-5; plate alpha 1160.55 g 1.0051776e-4
  const double r = 1.15e-3;
  const OneUnit p5({"gas.pressure=1e5"}), p1({"gas.pressure=10"});
  EXPECT_NEAR(p5.g(false, r, 0.0) / 1.0406501e-3, 1, 1e-6);
  EXPECT_NEAR(p5.g(true, r, 0.0) / 2.0754551e-3, 1, 1e-6);
  EXPECT_NEAR(p1.g(false, r, 0.0) / 8.4534366e-5, 1, 1e-6);
  EXPECT_NEAR(p1.g(true, r, 0.0) / 1.0051776e-4, 1, 1e-6);
}

// Gap to contact through h = 0 (see "Gap to contact" in docs/thermal-model.md): with chi from
// eq. 2-5 the contact branch starts where the touching gap ends (both f -> ln alpha^2, L_f of
// eq. 2-9 at r_cont = 0 is eq. 2-10 at h = 0), so no jump, and every contact conducts more
// than every gap of the same unit except on the gap branch's plateau f = ln alpha^2
// (h < r_ij / (alpha^2 - 1)), where the only change with h is the Smoluchowski k'_g rising with
// L_f: a gap there conducts up to 3.4e-4 (plate) / 0.44e-4 (pair) more than the touching unit at
// 1e5 Pa (3e-6 at 10 Pa), and a contact overtakes that within d = 1 um.
TEST(ModifiedBobUnit, ContactJoinsTheTouchingGap) {
  const double r = 1.15e-3;
  struct Case {
    std::vector<std::string> sets;
    double plateau_pair, plateau_plate;  // measured max over gaps of g(h) / g(0) - 1
  };
  const std::vector<Case> cases = {
      {{"gas.pressure=1e5"}, 4.43e-5, 3.37e-4},  // alpha ~ 9.3
      {{"gas.pressure=10"}, 2.90e-6, 3.13e-6},   // alpha ~ 585 (pair), 1160 (plate)
      {{"model.smoluchowski=false", "gas.conductivity=0.0138"}, 0, 0},    // alpha 100
      {{"model.smoluchowski=false", "gas.conductivity=0.00138"}, 0, 0},   // alpha 1000
      {{"model.smoluchowski=false", "gas.conductivity=0.000138"}, 0, 0},  // alpha 1e4
  };
  for (const auto& c : cases)
    for (bool wall : {false, true}) {
      const OneUnit m(c.sets);
      const std::string what = c.sets.back() + (wall ? " plate" : " pair");
      // one call per unit kind: 0, 1e-16, 1 um, then the gaps, then the contacts
      const double r_ij = wall ? 2 * r : r;
      std::vector<double> d = {0, 1e-16, 1e-6};
      const size_t first_gap = d.size();
      for (double h = 0.5 * r_ij; h > 1e-9 * r_ij; h /= 1.02) d.push_back(-h);
      const size_t first_contact = d.size();
      for (double x = 1e-14; x < 2e-5; x *= 1.5) d.push_back(x);
      const auto g = m.g(wall, r, d);
      const double g0 = g[0];
      EXPECT_NEAR(g[1] / g0, 1, 1e-6) << what;  // no jump at h = 0
      double rise = 0;
      for (size_t k = first_gap; k < first_contact; ++k) rise = std::max(rise, g[k] / g0 - 1);
      EXPECT_NEAR(rise, wall ? c.plateau_plate : c.plateau_pair, 0.05 * rise + 1e-9) << what;
      EXPECT_GT(g[first_contact], g0 * (1 - 1e-12)) << what;
      for (size_t k = first_contact + 1; k < d.size(); ++k) EXPECT_GT(g[k], g[k - 1]) << what << " d " << d[k];
      EXPECT_GT(g[2], g0 * (1 + rise)) << what;  // a 1 um overlap beats every gap
    }
}

TEST(ModifiedBobUnit, PlateGapAgainstPairContactIsNoJump) {
  // SiO2 / He, 1e5 Pa, r = 1 mm: a plate unit (r_iw = 2 r, one cylinder) 0.4 mm from the plate
  // conducts 1.0989e-3 W/K, more than a grain pair overlapping by 2 um (0.9059e-3): two unit
  // kinds, not a gap and a contact of one unit. The same plate contact conducts 1.8049e-3.
  const OneUnit m({"gas.pressure=1e5"});
  const double r = 1e-3;
  EXPECT_NEAR(m.g(true, r, -0.4e-3) / 1.0989e-3, 1, 1e-4);
  EXPECT_NEAR(m.g(false, r, 2e-6) / 0.9059e-3, 1, 1e-4);
  EXPECT_NEAR(m.g(true, r, 2e-6) / 1.8049e-3, 1, 1e-4);
  EXPECT_NEAR(m.g(false, r, -0.2e-3) / 0.5500e-3, 1, 1e-3);  // the pair 0.2 r apart
}

TEST(HashinShtrikman, HandValues) {
  // k_s = 10, k_g = 1, phi = 0.74 (FCC): upper 10 - 3 * 0.26 * 10 * 9 / (30 - 0.74 * 9) = 6.992288,
  // lower 1 + 3 * 0.74 * 9 / (3 + 0.26 * 9) = 4.741573.
  EXPECT_NEAR(gk::hashin_shtrikman_upper(10, 1, 0.74), 6.992288, 1e-6);
  EXPECT_NEAR(gk::hashin_shtrikman_lower(10, 1, 0.74), 4.741573, 1e-6);
  // The phases' order does not matter: swapping them swaps the fractions.
  EXPECT_DOUBLE_EQ(gk::hashin_shtrikman_upper(1, 10, 0.26), gk::hashin_shtrikman_upper(10, 1, 0.74));
  // Vacuum: upper 2 phi k_s / (3 - phi), lower 0.
  EXPECT_NEAR(gk::hashin_shtrikman_upper(1, 0, 0.74), 2 * 0.74 / 2.26, 1e-15);
  EXPECT_EQ(gk::hashin_shtrikman_lower(1, 0, 0.74), 0.0);
  // Homogeneous and pure limits.
  EXPECT_DOUBLE_EQ(gk::hashin_shtrikman_upper(2, 2, 0.5), 2.0);
  EXPECT_DOUBLE_EQ(gk::hashin_shtrikman_lower(2, 2, 0.5), 2.0);
  EXPECT_DOUBLE_EQ(gk::hashin_shtrikman_upper(10, 1, 1.0), 10.0);
  EXPECT_DOUBLE_EQ(gk::hashin_shtrikman_lower(10, 1, 0.0), 1.0);
}
