#pragma once
// Zehner-Schluender (1970) correlation for the stagnant effective conductivity of a packed bed
// of spheres without radiation, flattening or pressure dependence (Zehner & Schluender,
// Chem. Ing. Tech. 42 (1970) 933-941; as written in VDI Heat Atlas, 2nd ed., ch. D6.3):
//   k_eff/k_g = 1 - sqrt(1-eps) + 2 sqrt(1-eps)/(1 - B/kappa) *
//               [ (1 - 1/kappa) B / (1 - B/kappa)^2 * ln(kappa/B) - (B+1)/2 - (B-1)/(1 - B/kappa) ]
//   kappa = k_s/k_g, B = C ((1-eps)/eps)^(10/9), C = 1.25 for spheres.
namespace gk {

// Effective conductivity (W/mK) for solid k_s, gas k_g (W/mK) and solid fraction phi.
// Throws std::invalid_argument outside 0 < phi < 1, k_s, k_g > 0, shape_factor > 0.
double zehner_schlunder(double k_s, double k_g, double phi, double shape_factor = 1.25);

}  // namespace gk
