// The pair header (io/include/gk/pair.hpp) against values worked out by hand, to 1e-15 relative.
#include <gtest/gtest.h>

#include <cmath>

#include "gk/pair.hpp"

namespace {

void expect_rel(double got, double want) { EXPECT_NEAR(got, want, 1e-15 * std::abs(want)) << got; }

TEST(Pair, EffectiveRadius) {
  expect_rel(gk::effective_radius(1.0, 3.0), 1.5);         // 2 * 3 / 4
  expect_rel(gk::effective_radius(1e-3, 2e-3), 4e-3 / 3);  // 2 * 2e-6 / 3e-3
  expect_rel(gk::effective_radius(0.5, 0.5), 0.5);         // equal radii: r
  expect_rel(gk::plate_effective_radius(0.75), 1.5);       // 2 r
}

TEST(Pair, Overlap) {
  EXPECT_EQ(gk::pair_overlap(1.0, 2.0, 2.75), 0.25);    // contact
  EXPECT_EQ(gk::pair_overlap(1.0, 2.0, 3.5), -0.5);     // gap h = 0.5
  EXPECT_EQ(gk::plate_overlap(1.0, 0.625), 0.375);
  EXPECT_EQ(gk::plate_overlap(1.0, 1.25), -0.25);
}

TEST(Pair, ThermalLinkCriterion) {
  EXPECT_TRUE(gk::thermally_linked(0.125, 1.0, 0.0));    // a contact always
  EXPECT_TRUE(gk::thermally_linked(-0.25, 1.0, 0.25));   // h = eps r_eff: on the boundary, linked
  EXPECT_FALSE(gk::thermally_linked(-0.25, 1.0, 0.24));  // h just beyond
  EXPECT_TRUE(gk::thermally_linked(-0.5, 2.0, 0.25));    // h = 0.5 = 0.25 * 2
  EXPECT_FALSE(gk::thermally_linked(-1e-300, 1.0, 0.0)); // any gap, eps = 0: contacts only
}

// By hand: r_i = 1, r_max = 1.5, eps = 0.5: 1 + 1.5 + 0.5 * (2 * 1 * 1.5 / 2.5) = 3.1; a pair of
// those radii that far apart is just linked, and no smaller partner reaches further.
TEST(Pair, LinkReach) {
  EXPECT_DOUBLE_EQ(gk::link_reach(1.0, 1.5, 0.5), 3.1);
  EXPECT_DOUBLE_EQ(gk::link_reach(1.0, 1.0, 0.0), 2.0);  // contacts only
  EXPECT_TRUE(gk::thermally_linked(gk::pair_overlap(1.0, 1.5, 3.1 - 1e-12), gk::effective_radius(1.0, 1.5), 0.5));
  EXPECT_FALSE(gk::thermally_linked(gk::pair_overlap(1.0, 1.5, 3.1 + 1e-9), gk::effective_radius(1.0, 1.5), 0.5));
  for (double r_j : {0.5, 1.0, 1.25})
    EXPECT_FALSE(gk::thermally_linked(gk::pair_overlap(1.0, r_j, 3.1 - 1e-9), gk::effective_radius(1.0, r_j), 0.5));
}

TEST(Pair, HertzContactRadius) {
  expect_rel(gk::hertz_contact_radius(2.0, 0.25), 0.5);  // sqrt(2 * 0.25 / 2)
  expect_rel(gk::hertz_contact_radius(1e-3, 2e-6), std::sqrt(1e-9));
  EXPECT_EQ(gk::hertz_contact_radius(1.0, -0.1), 0.0);
}

TEST(Pair, LensContactRadius) {
  // r_i = 3, r_j = 4, D = 5 (d = 2): the 3-4-5 triangle, a = its altitude 3 * 4 / 5.
  expect_rel(gk::lens_contact_radius(3.0, 4.0, 2.0), 2.4);
  expect_rel(gk::lens_contact_radius(4.0, 3.0, 2.0), 2.4);
  // Equal radii 1, d = 0.5: the circle at D / 2 = 0.75, a^2 = 1 - 0.75^2 = 7 / 16.
  expect_rel(gk::lens_contact_radius(1.0, 1.0, 0.5), std::sqrt(7.0) / 4);
  EXPECT_EQ(gk::lens_contact_radius(1.0, 1.0, 0.0), 0.0);
  EXPECT_EQ(gk::lens_contact_radius(1.0, 1.0, -0.1), 0.0);
  // A plane 0.6 from the centre of a unit sphere: a = sqrt(1 - 0.36) = 0.8.
  expect_rel(gk::plane_lens_contact_radius(1.0, 0.4), 0.8);
  EXPECT_EQ(gk::plane_lens_contact_radius(1.0, -0.4), 0.0);
}

TEST(Pair, LiggghtsContactConductance) {
  // Equal k = 2: 4 * 2 * 2 / 4 = 4; A = pi a^2 with a = 0.5: 4 sqrt(pi / 4) = 2 sqrt(pi).
  expect_rel(gk::liggghts_contact_conductance(2.0, 2.0, 0.5), 2 * std::sqrt(M_PI));
  // k 1 and 3: harmonic 4 * 3 / 4 = 3; a = 1: 3 sqrt(pi).
  expect_rel(gk::liggghts_contact_conductance(1.0, 3.0, 1.0), 3 * std::sqrt(M_PI));
}

TEST(Pair, SphereVolumes) {
  expect_rel(gk::sphere_volume(1.5), 4.5 * M_PI);           // 4/3 pi 3.375
  expect_rel(gk::sphere_volume(1e-3), 4e-9 / 3 * M_PI);
  expect_rel(gk::sphere_cap_volume(1.0, 0.0), 2 * M_PI / 3);  // a hemisphere
  expect_rel(gk::sphere_cap_volume(2.0, 1.0), 5 * M_PI / 3);  // h = 1: pi (6 - 1) / 3
  EXPECT_EQ(gk::sphere_cap_volume(1.0, 1.0), 0.0);
}

TEST(Pair, LensVolumeIsTheTwoCaps) {
  // Equal radii 1, overlap 0.1: two caps of height 0.05, pi 0.01 (6 - 0.1) / 12.
  expect_rel(gk::lens_volume(1.0, 1.0, 0.1), M_PI * 0.01 * 5.9 / 12);
  // r 1 and 2, overlap 0.3 (D = 2.7): the circle lies x = (D^2 + 1 - 4) / (2 D) = 0.794444 from
  // the small centre; caps of height 0.205556 and 0.094444, pi h^2 (3 r - h) / 3 each.
  const double x = (2.7 * 2.7 + 1 - 4) / (2 * 2.7), h1 = 1 - x, h2 = 2 - (2.7 - x);
  const double caps = gk::sphere_cap_volume(1.0, x) + gk::sphere_cap_volume(2.0, 2.7 - x);
  EXPECT_NEAR(gk::lens_volume(1.0, 2.0, 0.3), caps, 1e-13 * caps);  // the caps' form cancels in the last bits
  EXPECT_NEAR(gk::lens_volume(2.0, 1.0, 0.3), M_PI * (h1 * h1 * (3 - h1) + h2 * h2 * (6 - h2)) / 3, 1e-13 * caps);
  EXPECT_NEAR(gk::lens_volume(1.0, 2.0, 0.3), 0.178809, 1e-6);  // by hand: pi 0.0569169
  EXPECT_EQ(gk::lens_volume(1.0, 1.0, 0.0), 0.0);
  EXPECT_EQ(gk::lens_volume(1.0, 1.0, -0.2), 0.0);  // a gap
}

}  // namespace
