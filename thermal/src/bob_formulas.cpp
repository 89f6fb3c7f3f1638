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
