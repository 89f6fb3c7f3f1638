#pragma once
// The paper's formulas, one small function each (equation numbers of Dai, Hanaor & Gan, with
// the corrections listed in docs/thermal-model.md). SI units: m, W/mK, Pa, K. The geometry of a
// pair (effective radius, overlap, link criterion, lens and Hertz radii) is gk/pair.hpp's.
// Those evaluated for every unit of a network are defined here, inline, for the conductance
// loops (10^6 grains make 5 * 10^6 units).
#include <algorithm>
#include <cmath>

#include "gk/pair.hpp"

namespace gk::bob {

constexpr double kBoltzmann = 1.380649e-23;  // J/K

// Equal-force Hertz rescaling: r_cont_real = r_cont_DEM (E*_DEM / E*_real)^(1/3) (docs/thermal-model.md).
double hertz_rescale_factor(double youngs_dem, double poisson_dem, double youngs_real,
                            double poisson_real);

// Gap branch of eq. 2-1 (r* = r_ij): H / (pi k_g r_ij) for a separated unit with gap h >= 0.
inline double gap_factor(double alpha, double h, double r_ij) {
  const double lambda = alpha * alpha * h / r_ij;
  const double near = std::log(alpha * alpha);
  if (lambda < 0.01) return near;
  const double far = std::log1p(r_ij / h);
  if (lambda > 100) return far;
  return std::min(near, far);
}
namespace detail {
// The two outer branches of eq. 2-2; the middle is interpolated between their ends.
inline double contact_factor_small(double alpha, double beta) {
  return 0.22 * beta * beta - 0.05 * beta * beta + std::log(alpha * alpha);
}
inline double contact_factor_large(double alpha, double beta) {
  return 2 * beta / M_PI - 2 * std::log(beta) + std::log(alpha * alpha);
}
}  // namespace detail
// Contact branch of eq. 2-2: H / (pi k_g r_ij) for beta = alpha r_cont / r_ij (-0.05 beta^2).
inline double contact_factor(double alpha, double beta) {
  if (beta < 1) return detail::contact_factor_small(alpha, beta);
  if (beta > 100) return detail::contact_factor_large(alpha, beta);
  const double f1 = detail::contact_factor_small(alpha, 1.0), f100 = detail::contact_factor_large(alpha, 100.0);
  return f1 + (beta - 1) / 99.0 * (f100 - f1);
}
inline double contact_beta(double alpha, double r_cont, double r_ij) { return alpha * r_cont / r_ij; }

// Eq. 2-3: R_cyl = r / (pi k_s r_eff^2).
inline double cylinder_resistance(double r, double k_s, double r_eff) {
  return r / (M_PI * k_s * r_eff * r_eff);
}
// Eq. 2-5: chi = 1.3121 alpha^-0.19.
double chi(double alpha);
// Eq. 2-4: chi from a resolved unit conductance H_FEM and the original BOB one H_BOB (W/K,
// Delta T = 1): the two cylinders of eq. 2-3 make up 1/H_FEM - 1/H_BOB = 2 / (pi k_s r chi^2 r).
// Signed: when H_FEM > H_BOB (BOB alone already too resistive) no cylinder fits and the value
// is -1/sqrt(|...|), the paper's "negative chi"; infinite when the two are equal; NaN
// (callers report it as undefined) when a conductance is not positive.
double chi_from_conductances(double h_fem, double h_bob, double k_s, double r);
// |d chi / chi| per unit relative change of H_FEM: 1 / (2 |1 - H_FEM / H_BOB|). Large where
// eq. 2-4 is ill-conditioned (H_FEM close to H_BOB).
double chi_sensitivity(double h_fem, double h_bob);

// Eq. 2-7: energy transfer coefficient from m_r = m_s / m_g.
double gamma_coefficient(double molar_mass_solid, double molar_mass_gas);
// Eq. 2-8: Kn = k_B T / (sqrt(2) pi d_g^2 P L_f).
inline double knudsen(double t, double d_g, double p, double length) {
  return kBoltzmann * t / (std::sqrt(2.0) * M_PI * d_g * d_g * p * length);
}
// Eq. 2-6: k'_g = k_g / (1 + 2 gamma Kn).
inline double smoluchowski_conductivity(double k_g, double gamma, double kn) {
  return k_g / (1 + 2 * gamma * kn);
}

namespace detail {
// One hemisphere's share of eq. 2-9/2-10: r (asin(a) - asin(c) - a + c) / (asin(a) - asin(c)),
// a = r_min / r, c = r_cont / r. As c -> a the ratio tends to 1 - sqrt(1 - a^2).
inline double hemisphere_length(double r, double r_min, double r_cont) {
  const double a = std::min(r_min / r, 1.0), c = std::min(r_cont / r, a);
  const double den = std::asin(a) - std::asin(c);
  if (den < 1e-12) return r * (1 - std::sqrt(std::max(0.0, 1 - a * a)));
  return r * (den - a + c) / den;
}
}  // namespace detail
// Feature lengths L_f of the interstitial space: eq. 2-9 (pair contact), 2-10 (pair gap),
// 2-11 (wall contact), 2-12 (wall gap, + h).
inline double feature_length_pair_contact(double r_i, double r_j, double r_cont) {
  const double r_min = std::min(r_i, r_j);
  const double own = detail::hemisphere_length(r_i, r_min, r_cont);
  return own + (r_j == r_i ? own : detail::hemisphere_length(r_j, r_min, r_cont));  // equal grains: the same bits, once
}
inline double feature_length_pair_gap(double r_i, double r_j, double h) {
  return h + feature_length_pair_contact(r_i, r_j, 0.0);
}
inline double feature_length_wall_contact(double r_i, double r_cont) {
  return detail::hemisphere_length(r_i, r_i, r_cont);
}
inline double feature_length_wall_gap(double r_i, double h) { return h + detail::hemisphere_length(r_i, r_i, 0.0); }

// Gas correlations of Table 1 (corrected in docs/thermal-model.md): helium k = 3.366e-3 T^0.668 (T in K);
// air k = -1e-11 t^3 - 4e-8 t^2 + 8e-5 t + 0.0241 (t in deg C).
double power_law_conductivity(double coeff, double exponent, double temperature_k);
double polynomial_celsius_conductivity(const double* coeffs, int n, double temperature_k);
// Their means over [a, b] K, (1/(b - a)) integral of k dT (the Kirchhoff transform of a unit whose
// ends sit at a and b); the value itself when a == b.
double power_law_mean_conductivity(double coeff, double exponent, double a, double b);
double polynomial_celsius_mean_conductivity(const double* coeffs, int n, double a, double b);

// Vacuum (k_g = 0): the beta -> infinity limit of eq. 2-2, H = 2 k_s r_cont (two half-spaces
// joined by a disc of radius r_cont). Taken as the limit: pi k_g r_ij f is 0 * infinity at k_g = 0.
double vacuum_contact_conductance(double k_s, double r_cont);

}  // namespace gk::bob
