#include "gk/zehner_schlunder.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace gk {

double zehner_schlunder(double k_s, double k_g, double phi, double shape_factor) {
  if (!(k_s > 0) || !(k_g > 0) || !(phi > 0 && phi < 1) || !(shape_factor > 0))
    throw std::invalid_argument("zehner_schlunder: need k_s, k_g, shape_factor > 0 and 0 < phi < 1 (got k_s " +
                                std::to_string(k_s) + ", k_g " + std::to_string(k_g) + ", phi " +
                                std::to_string(phi) + ")");
  const double eps = 1 - phi;
  const double kappa = k_s / k_g;
  const double B = shape_factor * std::pow(phi / eps, 10.0 / 9.0);
  const double s = std::sqrt(1 - eps);
  const double n = 1 - B / kappa;
  double bracket;
  if (std::abs(n) < 1e-8) {
    // kappa -> B: the bracket has a removable singularity; use its limit via a tiny offset.
    const double kp = kappa * (1 + 1e-6);
    return 0.5 * (zehner_schlunder(kp * k_g, k_g, phi, shape_factor) +
                  zehner_schlunder(kappa * (1 - 1e-6) * k_g, k_g, phi, shape_factor));
  }
  bracket = (1 - 1 / kappa) * B / (n * n) * std::log(kappa / B) - (B + 1) / 2 - (B - 1) / n;
  return k_g * (1 - s + 2 * s / n * bracket);
}

}  // namespace gk
