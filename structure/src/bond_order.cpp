#include "gk/bond_order.hpp"

#include <algorithm>
#include <cmath>

#include "gk/parallel.hpp"

namespace gk {

Q6 spherical_harmonics_6(const Vec3& u) {
  const double theta = std::acos(std::clamp(u[2], -1.0, 1.0));
  const double rho = std::hypot(u[0], u[1]);
  // e^{i phi} without trigonometry; on the pole every m > 0 term vanishes anyway.
  const std::complex<double> e_phi = rho > 0 ? std::complex<double>(u[0] / rho, u[1] / rho) : 1.0;
  Q6 y;
  std::complex<double> e_mphi = 1.0;
  for (unsigned m = 0; m <= 6; ++m) {
    y[m] = std::sph_legendre(6, m, theta) * e_mphi;  // Y_6m(theta, phi)
    e_mphi *= e_phi;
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
