#include "gk/face_tubes.hpp"

#include "gk/vec3.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace gk::face {
namespace {

double wrap_angle(double a) { return std::remainder(a, 2 * M_PI); }

}  // namespace

Polygon polygon_about_foot(const std::vector<Vec3>& ring, const Vec3& foot, const Vec3& normal) {
  const Vec3 n = unit_vector(normal);
  const Vec3 e1 = unit_vector(cross(n, std::fabs(n[0]) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0}));
  const Vec3 e2 = cross(n, e1);
  std::vector<std::array<double, 2>> v;
  for (const Vec3& x : ring) v.push_back({dot(sub(x, foot), e1), dot(sub(x, foot), e2)});
  Polygon f;
  f.inradius = INFINITY;
  for (size_t k = 0; k < v.size(); ++k) {
    const auto& a = v[k];
    const auto& b = v[(k + 1) % v.size()];
    double nx = b[1] - a[1], ny = a[0] - b[0];
    const double len = std::hypot(nx, ny);
    if (!(len > 0)) continue;  // repeated vertex
    nx /= len;
    ny /= len;
    double p = a[0] * nx + a[1] * ny;
    if (p < 0) { nx = -nx; ny = -ny; p = -p; }
    const double phin = std::atan2(ny, nx);
    double f0 = wrap_angle(std::atan2(a[1], a[0]) - phin), f1 = wrap_angle(std::atan2(b[1], b[0]) - phin);
    if (f0 > f1) std::swap(f0, f1);
    f.edges.push_back({p, f0, f1});
    f.inradius = std::min(f.inradius, p);
    f.kinks.push_back(p);
    f.outradius = std::max(f.outradius, std::hypot(a[0], a[1]));
    f.kinks.push_back(std::hypot(a[0], a[1]));
  }
  double turned = 0;  // the edges' angles add up to 2 pi when the foot is inside
  for (const Edge& e : f.edges) turned += e.phi1 - e.phi0;
  if (f.edges.size() < 3 || std::fabs(turned - 2 * M_PI) > 1e-6)
    throw std::invalid_argument("partitioned-bob: the line of centres misses its radical face");
  std::sort(f.kinks.begin(), f.kinks.end());
  return f;
}

double arc_length_inside(const Polygon& face, double rho) {
  double inside = 0;  // angle
  for (const Edge& e : face.edges) {
    double covered = e.phi1 - e.phi0;
    if (rho > e.p) {  // the circle is outside the edge's line for |phi| < acos(p / rho)
      const double c = std::acos(e.p / rho);
      covered -= std::max(0.0, std::min(e.phi1, c) - std::max(e.phi0, -c));
    }
    inside += covered;
  }
  return rho * inside;
}

double area_inside_disc(const Polygon& face, double R) {
  double twice = 0;  // twice the area: the integral of min(R, p / cos phi)^2 d phi over the edges
  for (const Edge& e : face.edges) {
    const double span = e.phi1 - e.phi0;
    if (R <= e.p) {
      twice += R * R * span;
      continue;
    }
    const double c = std::acos(e.p / R);  // the edge's line lies inside the circle for |phi| < c
    const double lo = std::max(e.phi0, -c), hi = std::min(e.phi1, c);
    if (hi > lo)
      twice += e.p * e.p * (std::tan(hi) - std::tan(lo)) + R * R * (span - (hi - lo));
    else
      twice += R * R * span;
  }
  return 0.5 * twice;
}

double solid_under_face(const Polygon& face, double r, double d) {
  // M(rho) = integral of rho' s(rho') from 0 to rho: d rho^2 / 2 inside the neck rim rho_n, then
  // M(rho_n) + (e^3 - (r^2 - rho^2)^1.5) / 3 with e = min(d, r), constant M(r) beyond r; the face
  // integral is the sum over edges of the integral of M(p / cos phi) over the edge's angles.
  const double e = std::min(d, r), rho_n = d < r ? std::sqrt(r * r - d * d) : 0.0;
  const double m_n = 0.5 * d * rho_n * rho_n, m_r = m_n + e * e * e / 3;
  double total = 0;
  for (const Edge& ed : face.edges) {
    const double p = ed.p;
    const double c_r = p < r ? std::acos(p / r) : 0.0;          // |phi| < c_r: the edge lies inside r
    const double c_n = p < rho_n ? std::acos(p / rho_n) : 0.0;  // |phi| < c_n: inside the neck rim
    auto clip = [&](double lo, double hi) { return std::pair{std::max(lo, ed.phi0), std::min(hi, ed.phi1)}; };
    double covered = 0;  // the edge's angle integrated so far; the rest sees M(r)
    if (c_n > 0) {
      const auto [lo, hi] = clip(-c_n, c_n);
      if (hi > lo) {
        total += 0.5 * d * p * p * (std::tan(hi) - std::tan(lo));
        covered += hi - lo;
      }
    }
    for (const auto& [band_lo, band_hi] : {std::pair{-c_r, -c_n}, std::pair{c_n, c_r}}) {
      const auto [lo, hi] = clip(band_lo, band_hi);
      if (!(hi > lo)) continue;
      // in t = tan phi (p / cos phi = p sqrt(1 + t^2), d phi = dt / (1 + t^2)): no cosine per node
      const double t_lo = std::tan(lo), t_hi = std::tan(hi);
      for_each_node(std::vector<double>{t_lo, 0.5 * (t_lo + t_hi), t_hi}, [&](double t, double w) {
        const double rr = std::max(0.0, r * r - p * p * (1 + t * t));
        total += w * (m_n + (e * e * e - rr * std::sqrt(rr)) / 3) / (1 + t * t);
      });
      covered += hi - lo;
    }
    total += m_r * ((ed.phi1 - ed.phi0) - covered);
  }
  return total;
}

std::vector<double> quadrature_pieces(const Polygon* face, double lo, double hi,
                                      const std::vector<double>& extra_breaks, double grade_from) {
  if (!(hi > lo)) return {};
  std::vector<double> cut = {lo, hi};
  auto add = [&](double x) { if (x > lo && x < hi) cut.push_back(x); };
  if (face)
    for (double x : face->kinks) add(x);
  for (double x : extra_breaks) add(x);
  if (grade_from >= lo) {  // 4^-k above grade_from, down to 1e-6 of the span
    const double span = hi - grade_from;
    for (double step = span / 4; step > 1e-6 * span; step /= 4) add(grade_from + step);
  }
  std::sort(cut.begin(), cut.end());
  return cut;
}

double integrate(const std::function<double(double)>& g, const Polygon* face, double lo, double hi,
                 const std::vector<double>& extra_breaks, double grade_from) {
  double total = 0;
  for_each_node(quadrature_pieces(face, lo, hi, extra_breaks, grade_from), [&](double rho, double weight) {
    total += weight * g(rho) * (face ? arc_length_inside(*face, rho) : 2 * M_PI * rho);
  });
  return total;
}

}  // namespace gk::face
