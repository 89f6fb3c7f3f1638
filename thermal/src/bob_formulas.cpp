#include "gk/bob_formulas.hpp"

#include <algorithm>
#include <cmath>

namespace gk::bob {

double hertz_rescale_factor(double e_dem, double nu_dem, double e_real, double nu_real) {
  // E* of two like bodies is E / (2 (1 - nu^2)): the factor 2 cancels in the ratio.
  const double estar_dem = e_dem / (1 - nu_dem * nu_dem);
  const double estar_real = e_real / (1 - nu_real * nu_real);
  return std::cbrt(estar_dem / estar_real);
}

double gap_factor(double alpha, double h, double r_ij) {
  const double lambda = alpha * alpha * h / r_ij;
  const double near = std::log(alpha * alpha);
  if (lambda < 0.01) return near;
  const double far = std::log1p(r_ij / h);
  if (lambda > 100) return far;
  return std::min(near, far);
}

namespace {
// The two outer branches of eq. 2-2; the middle is interpolated between their ends.
double contact_factor_small(double alpha, double beta) {
  return 0.22 * beta * beta - 0.05 * beta * beta + std::log(alpha * alpha);
}
double contact_factor_large(double alpha, double beta) {
  return 2 * beta / M_PI - 2 * std::log(beta) + std::log(alpha * alpha);
}
}  // namespace

double contact_factor(double alpha, double beta) {
  if (beta < 1) return contact_factor_small(alpha, beta);
  if (beta > 100) return contact_factor_large(alpha, beta);
  const double f1 = contact_factor_small(alpha, 1.0), f100 = contact_factor_large(alpha, 100.0);
  return f1 + (beta - 1) / 99.0 * (f100 - f1);
}

double contact_beta(double alpha, double r_cont, double r_ij) { return alpha * r_cont / r_ij; }

double cylinder_resistance(double r, double k_s, double r_eff) {
  return r / (M_PI * k_s * r_eff * r_eff);
}

double chi(double alpha) { return 1.3121 * std::pow(alpha, -0.19); }

double chi_from_conductances(double h_fem, double h_bob, double k_s, double r) {
  if (!(h_fem > 0) || !(h_bob > 0)) return NAN;  // no gas conductance (alpha = 1): undefined
  const double excess = 1 / h_fem - 1 / h_bob;  // resistance the cylinders must supply
  if (excess == 0) return INFINITY;
  return std::copysign(1.0 / std::sqrt(std::abs(excess) * M_PI * k_s * r / 2), excess);
}

double chi_sensitivity(double h_fem, double h_bob) { return 0.5 / std::abs(1 - h_fem / h_bob); }

double gamma_coefficient(double m_s, double m_g) {
  const double mr = m_s / m_g;
  return (2 * (1 + mr) * (1 + mr) - 2.4 * mr) / (2.4 * mr);
}

double knudsen(double t, double d_g, double p, double length) {
  return kBoltzmann * t / (std::sqrt(2.0) * M_PI * d_g * d_g * p * length);
}

double smoluchowski_conductivity(double k_g, double gamma, double kn) {
  return k_g / (1 + 2 * gamma * kn);
}

namespace {
// One hemisphere's share of eq. 2-9/2-10: r (asin(a) - asin(c) - a + c) / (asin(a) - asin(c)),
// a = r_min / r, c = r_cont / r. As c -> a the ratio tends to 1 - sqrt(1 - a^2).
double hemisphere_length(double r, double r_min, double r_cont) {
  const double a = std::min(r_min / r, 1.0), c = std::min(r_cont / r, a);
  const double den = std::asin(a) - std::asin(c);
  if (den < 1e-12) return r * (1 - std::sqrt(std::max(0.0, 1 - a * a)));
  return r * (den - a + c) / den;
}
}  // namespace

double feature_length_pair_contact(double r_i, double r_j, double r_cont) {
  const double r_min = std::min(r_i, r_j);
  const double own = hemisphere_length(r_i, r_min, r_cont);
  return own + (r_j == r_i ? own : hemisphere_length(r_j, r_min, r_cont));  // equal grains: the same bits, once
}

double feature_length_pair_gap(double r_i, double r_j, double h) {
  return h + feature_length_pair_contact(r_i, r_j, 0.0);
}

double feature_length_wall_contact(double r_i, double r_cont) {
  return hemisphere_length(r_i, r_i, r_cont);
}

double feature_length_wall_gap(double r_i, double h) { return h + hemisphere_length(r_i, r_i, 0.0); }

double power_law_conductivity(double coeff, double exponent, double t) {
  return coeff * std::pow(t, exponent);
}

double polynomial_celsius_conductivity(const double* c, int n, double t_k) {
  const double t = t_k - 273.15;
  double v = 0;
  for (int i = n - 1; i >= 0; --i) v = v * t + c[i];
  return v;
}

double power_law_mean_conductivity(double coeff, double exponent, double a, double b) {
  // relative width below 1e-6: the value at the midpoint (the difference quotient loses digits)
  if (std::abs(b - a) <= 1e-6 * std::abs(a + b)) return power_law_conductivity(coeff, exponent, 0.5 * (a + b));
  const double e1 = exponent + 1;
  return coeff * (std::pow(b, e1) - std::pow(a, e1)) / (e1 * (b - a));
}

double polynomial_celsius_mean_conductivity(const double* c, int n, double a_k, double b_k) {
  if (std::abs(b_k - a_k) <= 1e-6 * std::abs(a_k + b_k)) return polynomial_celsius_conductivity(c, n, 0.5 * (a_k + b_k));
  const double a = a_k - 273.15, b = b_k - 273.15;
  double ia = 0, ib = 0;  // antiderivative sum c_i t^(i+1) / (i+1), by Horner
  for (int i = n - 1; i >= 0; --i) {
    ia = ia * a + c[i] / (i + 1);
    ib = ib * b + c[i] / (i + 1);
  }
  return (ib * b - ia * a) / (b - a);
}

double vacuum_contact_conductance(double k_s, double r_cont) { return 2 * k_s * r_cont; }

}  // namespace gk::bob
