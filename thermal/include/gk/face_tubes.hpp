#pragma once
// Geometry and formulas of partitioned-bob (docs/thermal-model.md, "partitioned-bob", eqs. P1-P5):
// a pair owns the gas of the radical face it shares; the face is crossed by axial flux tubes
// from one centre plane to the other, each tube solid inside the spheres and gas between them.
// Lengths in m, conductivities in W/mK.
#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <vector>

#include "gk/packing.hpp"

namespace gk::face {

// A convex face polygon in polar coordinates (rho, phi) about the foot of the line of centres
// (the point where it crosses the face plane): each edge's line at distance p from the foot,
// the edge seen under angles [phi0, phi1] measured from the line's normal.
struct Edge {
  double p = 0, phi0 = 0, phi1 = 0;
};
struct Polygon {
  std::vector<Edge> edges;
  double inradius = 0;   // min p: the disc of this radius about the foot lies in the face
  double outradius = 0;  // largest vertex distance
  std::vector<double> kinks;  // the p's and vertex distances: where L(rho) has a kink
};

// The face with vertices `ring` (in order, in the plane through `foot` normal to `normal`).
// Throws std::invalid_argument when the foot lies outside the polygon (a grain hidden behind
// its neighbour's face, which a radical face of two spheres never has).
Polygon polygon_about_foot(const std::vector<Vec3>& ring, const Vec3& foot, const Vec3& normal);

// L(rho): the length of the circle of radius rho about the foot inside the face (eq. P1), so that
// the integral of g(rho) over the face is the integral of g(rho) L(rho) d rho.
double arc_length_inside(const Polygon& face, double rho);

// The area of the face inside the circle of radius R about the foot (the integral of L(rho) from 0
// to R, exact: per edge, the triangle's sector under min(R, p / cos phi)); the face's area at
// R >= outradius.
double area_inside_disc(const Polygon& face, double R);

// Eq. P4's measure of one side: the integral over the face of its tubes' solid length
// min(sqrt(r^2 - rho^2), d) (eq. P2), for a sphere of radius r whose centre lies d from the face
// plane. Per edge in the angle: exact where the tubes end in the face plane (rho below the neck
// rim, solid length d) or miss the sphere, Gauss-Legendre where they end on the sphere.
double solid_under_face(const Polygon& face, double r, double d);

// A pair's two sides: radius r and distance d from the centre to the face plane.
struct TubeSides {
  double r_i = 0, d_i = 0, r_j = 0, d_j = 0;
  double length() const { return d_i + d_j; }
};

// Solid length of one side's tube at distance rho from the axis: sqrt(r^2 - rho^2), at most d
// (past d the tube is in the neck: solid throughout); 0 beyond r (eq. P2).
// (inline: the face integrals call it at every node, per pressure)
inline double tube_solid_length(double r, double d, double rho) {
  if (rho >= r) return 0;
  return std::min(std::sqrt(r * r - rho * rho), d);
}

// The tube's gas share at rho: gamma = gas length / D, the gas of both sides over the tube's length.
inline double tube_gas_share(const TubeSides& t, double rho) {
  const double s_i = tube_solid_length(t.r_i, t.d_i, rho), s_j = tube_solid_length(t.r_j, t.d_j, rho);
  return ((t.d_i - s_i) + (t.d_j - s_j)) / t.length();
}

// Eq. P3 for a tube of length D and gas share gamma: its conductance per area
// f = 1 / (D (1 - gamma) / k_s + D gamma / k_g) = (k_s / D) / x, with x = 1 + (k_s / k_g - 1) gamma
// the tube's resistance over that of its solid alone (P4's weight takes x). In a vacuum (k_g = 0)
// only tubes through the neck (gamma = 0) conduct, and x = 1.
struct TubeConductance {
  double f, x;
};
inline TubeConductance tube_conductance(double gamma, double D, double k_s, double k_g) {
  if (k_g <= 0) return {gamma > 1e-12 ? 0.0 : k_s / (D * (1 - gamma)), 1.0};
  const double x = 1 + (k_s / k_g - 1) * gamma;
  return {k_s / (D * x), x};
}

// Eq. P3 at rho of the tube of sides t.
inline double tube_conductance_per_area(const TubeSides& t, double k_s, double k_g, double rho) {
  return tube_conductance(tube_gas_share(t, rho), t.length(), k_s, k_g).f;
}

// Eq. P4 (weight): the share of a tube's excess over the gas that P4's solid-sharing factor c
// takes, 1 - (1 - c) times this weight, (D f / k_s)^p. D f / k_s is the share of the tube's
// resistance in its solid over the share of its length in solid: 1 at alpha = 1 (where P4 is
// exact to first order) and through a neck, -> 0 where the gas limits the tube and the grain is
// nearly isothermal, so a solid counted twice weighs as much as its resistance does. The exponent
// is the model's one fitted number: over the 72 lattice rows of the FEM table (SC, BCC, FCC) the
// largest error is 10.2, 6.3, 5.5, 4.8, 5.4, 8.4 % for 0 (no weight), 0.1, 0.125, 0.15, 0.2, 0.3.
// Argument: x = k_s / (D f) = 1 + (alpha - 1) gas / D, the tube's resistance over its solid's.
constexpr double kTwiceCountedSolidExponent = 0.15;
inline double twice_counted_solid_weight(double x) {
  // exp(-p ln x): three quarters of std::pow's time in the model's profile
  return x <= 1 ? 1.0 : std::exp(-kTwiceCountedSolidExponent * std::log(x));
}

// Integral over rho in [lo, hi] of g(rho) w(rho) with w = L(rho) of `face` (or 2 pi rho when
// face is null: a disc), Gauss-Legendre on pieces split at every kink of L, at `extra_breaks`
// and, with `grade_from` >= lo, on pieces shrinking by 4 towards grade_from from above (where g
// varies fastest: just outside the neck rim, or at the axis of a thin gap).
double integrate(const std::function<double(double)>& g, const Polygon* face, double lo, double hi,
                 const std::vector<double>& extra_breaks, double grade_from = -1);

// The pieces of that rule: [lo, hi] split at the kinks of L (with a face), at extra_breaks and
// by the grading.
std::vector<double> quadrature_pieces(const Polygon* face, double lo, double hi,
                                      const std::vector<double>& extra_breaks, double grade_from);

// Its nodes: node(rho, weight) for every node, the weight including the map's Jacobian (the
// caller multiplies by L(rho) or 2 pi rho). One pass serves several integrals.
template <class Node>
void for_each_node(const std::vector<double>& pieces, Node&& node) {
  // 8-point Gauss-Legendre on [-1, 1]; on each piece rho = a + (b - a) S(u), S = 3u^2 - 2u^3:
  // S' vanishes at both ends, which smooths the square-root ends of L(rho) (at an edge's
  // distance) and of the tubes' solid length (at a sphere's radius) for the Gauss rule.
  static constexpr std::array<double, 8> kNode = {-0.9602898564975363, -0.7966664774136267, -0.5255324099163290,
                                                  -0.1834346424956498, 0.1834346424956498,  0.5255324099163290,
                                                  0.7966664774136267,  0.9602898564975363};
  static constexpr std::array<double, 8> kWeight = {0.1012285362903763, 0.2223810344533745, 0.3137066458778873,
                                                    0.3626837833783620, 0.3626837833783620, 0.3137066458778873,
                                                    0.2223810344533745, 0.1012285362903763};
  for (size_t k = 0; k + 1 < pieces.size(); ++k) {
    const double a = pieces[k], b = pieces[k + 1];
    for (size_t q = 0; q < kNode.size(); ++q) {
      const double u = 0.5 * (1 + kNode[q]);
      node(a + (b - a) * u * u * (3 - 2 * u), 0.5 * kWeight[q] * (b - a) * 6 * u * (1 - u));
    }
  }
}

}  // namespace gk::face
