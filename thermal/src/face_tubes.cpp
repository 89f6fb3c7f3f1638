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
