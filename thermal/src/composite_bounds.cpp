#include "gk/composite_bounds.hpp"

#include <algorithm>

namespace gk {

double hashin_shtrikman(double k_a, double k_b, double phi_a) {
  if (k_a == 0) return 0;  // a non-conducting matrix phase bounds nothing above zero
  return k_a + 3 * (1 - phi_a) * k_a * (k_b - k_a) / (3 * k_a + phi_a * (k_b - k_a));
}

double hashin_shtrikman_upper(double k_solid, double k_gas, double phi_solid) {
  return k_solid >= k_gas ? hashin_shtrikman(k_solid, k_gas, phi_solid)
                          : hashin_shtrikman(k_gas, k_solid, 1 - phi_solid);
}

double hashin_shtrikman_lower(double k_solid, double k_gas, double phi_solid) {
  return k_solid >= k_gas ? hashin_shtrikman(k_gas, k_solid, 1 - phi_solid)
                          : hashin_shtrikman(k_solid, k_gas, phi_solid);
}

}  // namespace gk
