#pragma once
// Bounds on the effective conductivity of an isotropic two-phase composite of any
// microstructure (Hashin & Shtrikman 1962, J. Appl. Phys. 33, 3125, eq. 19-20), written without
// a division by k1 - k2 so that the homogeneous limit and k2 = 0 (vacuum) are exact:
//   k_HS(k_a, k_b, phi_a) = k_a + 3 (1 - phi_a) k_a (k_b - k_a) / (3 k_a + phi_a (k_b - k_a)),
// the upper bound with a = the more conductive phase, the lower bound with a = the less
// conductive one. W/mK in, W/mK out; phi_solid is the solid volume fraction.
namespace gk {

double hashin_shtrikman(double k_a, double k_b, double phi_a);
double hashin_shtrikman_upper(double k_solid, double k_gas, double phi_solid);
double hashin_shtrikman_lower(double k_solid, double k_gas, double phi_solid);

}  // namespace gk
