#pragma once
// Bond-order parameters of the 12-neighbour shell: q_6m, Steinhardt q6, d6 and S6.
#include <array>
#include <complex>
#include <vector>

#include "gk/neighbours.hpp"

namespace gk {

// q_6m for m = 0..6; negative m follow from q_6,-m = (-1)^m conj(q_6m).
using Q6 = std::array<std::complex<double>, 7>;

// Orthonormal Y_6m(unit vector) for m = 0..6 (Condon-Shortley phase, as boost::math).
Q6 spherical_harmonics_6(const Vec3& unit);
// q_6m(i) = (1/12) sum_j Y_6m(r_ij / |r_ij|) over the 12 nearest neighbours.
Q6 local_q6m(const std::vector<Vec3>& position, const NeighbourTable& t, size_t i);
// sum over m = -6..6 of a_m conj(b_m), real part (the m < 0 terms mirror the m > 0 ones).
double q6_dot(const Q6& a, const Q6& b);
// Steinhardt q6 = sqrt(4 pi / 13 * sum_m |q_6m|^2).
double steinhardt_q6(const Q6& q);
// d6(i, j) = Re sum_m q_6m(i) q_6m(j)* / (|q6(i)| |q6(j)|).
double bond_similarity_d6(const Q6& a, const Q6& b);

struct BondOrder {
  std::vector<double> q6;   // Steinhardt q6 per grain
  std::vector<int32_t> s6;  // S6 = number of the 12 neighbours with d6 > threshold, 0..12
};
BondOrder bond_order(const std::vector<Vec3>& position, const NeighbourTable& t, double threshold);

}  // namespace gk
