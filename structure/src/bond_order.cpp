#include "gk/bond_order.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "gk/parallel.hpp"

namespace gk {

// Y_6m(u) = N_m D_m(z) (x + i y)^m for a unit vector u = (x, y, z): the associated Legendre
// function P_6^m(cos theta) = (-1)^m sin^m theta d^m P_6 / dz^m (Condon-Shortley phase) with
// sin^m theta e^{i m phi} = (x + i y)^m, so no trigonometry and no special function per bond
// (std::sph_legendre took 17 % of the structure stage at 10^6 grains). D_m = (-1)^m d^m P_6/dz^m,
// N_m = sqrt(13 / (4 pi) (6 - m)! / (6 + m)!).
Q6 spherical_harmonics_6(const Vec3& u) {
  static const std::array<double, 7> norm = [] {
    std::array<double, 7> n{};
    for (int m = 0; m <= 6; ++m) {
      double ratio = 1;  // (6 - m)! / (6 + m)!
      for (int k = 6 - m + 1; k <= 6 + m; ++k) ratio /= k;
      n[m] = std::sqrt(13.0 / (4 * M_PI) * ratio);
    }
    return n;
  }();
  const double z = std::clamp(u[2], -1.0, 1.0), z2 = z * z;
  const std::array<double, 7> d = {
      (((231 * z2 - 315) * z2 + 105) * z2 - 5) / 16,
      -21.0 / 8 * ((33 * z2 - 30) * z2 + 5) * z,
      105.0 / 8 * ((33 * z2 - 18) * z2 + 1),
      -315.0 / 2 * (11 * z2 - 3) * z,
      945.0 / 2 * (11 * z2 - 1),
      -10395 * z,
      10395};
  const std::complex<double> xy(u[0], u[1]);
  Q6 y;
  std::complex<double> power = 1.0;  // (x + i y)^m
  for (int m = 0; m <= 6; ++m) {
    y[m] = norm[m] * d[m] * power;
    power *= xy;
  }
  return y;
}

Q6 local_q6m(const std::vector<Vec3>& position, const NeighbourTable& t, size_t i) {
  Q6 q{};
  const uint32_t* nb = t.nearest_of(i);
  for (int a = 0; a < NeighbourTable::kNearest; ++a) {
    const Vec3 r = t.domain.displacement(position[i], position[nb[a]]);
    const double d = t.nearest_dist[i * NeighbourTable::kNearest + a];
    const Vec3 u = {r[0] / d, r[1] / d, r[2] / d};
    const Q6 y = spherical_harmonics_6(u);
    for (int m = 0; m <= 6; ++m) q[m] += y[m];
  }
  for (auto& v : q) v /= double(NeighbourTable::kNearest);
  return q;
}

double q6_dot(const Q6& a, const Q6& b) {
  double s = (a[0] * std::conj(b[0])).real();
  for (int m = 1; m <= 6; ++m) s += 2 * (a[m] * std::conj(b[m])).real();
  return s;
}

double steinhardt_q6(const Q6& q) { return std::sqrt(4 * M_PI / 13 * q6_dot(q, q)); }

double bond_similarity_d6(const Q6& a, const Q6& b) {
  return q6_dot(a, b) / std::sqrt(q6_dot(a, a) * q6_dot(b, b));
}

BondOrder bond_order(const std::vector<Vec3>& position, const NeighbourTable& t, double threshold) {
  const size_t n = t.n;
  std::vector<Q6> q(n);
  BondOrder out;
  out.q6.resize(n);
  out.s6.resize(n);
  parallel_for(n, [&](size_t b, size_t e) {
    for (size_t i = b; i < e; ++i) {
      q[i] = local_q6m(position, t, i);
      out.q6[i] = steinhardt_q6(q[i]);
    }
  });
  parallel_for(n, [&](size_t b, size_t e) {
    for (size_t i = b; i < e; ++i) {
      int count = 0;
      const uint32_t* nb = t.nearest_of(i);
      for (int a = 0; a < NeighbourTable::kNearest; ++a)
        count += bond_similarity_d6(q[i], q[nb[a]]) > threshold;
      out.s6[i] = count;
    }
  });
  return out;
}

}  // namespace gk
