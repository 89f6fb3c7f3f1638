// Every formula of the paper against values computed by hand (model-notes numbering).
#include <gtest/gtest.h>

#include <cmath>

#include "gk/bob_formulas.hpp"
#include "gk/thermal_config.hpp"

using namespace gk::bob;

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
  // lens of two unit spheres 1.9 apart: a^2 = 1 - 0.95^2 = 0.0975
  EXPECT_NEAR(lens_radius_sq(1.0, 1.0, 1.9), 0.0975, 1e-12);
  EXPECT_NEAR(plane_lens_radius_sq(1.0, 0.9), 0.19, 1e-12);
}
