#pragma once
// A pair of spheres, or a sphere and a plate, once for every stage (thermal units, structure
// links, packer's LIGGGHTS network, overlap checks): effective radius, overlap, the thermal link
// criterion, the contact radii, the LIGGGHTS contact conductance and the sphere volumes. Section
// numbers of Dai, Hanaor & Gan (docs/thermal-model.md). SI units.
#include <algorithm>
#include <cmath>

namespace gk {

// r_ij = 2 r_i r_j / (r_i + r_j) (sec. 2.1).
inline double effective_radius(double r_i, double r_j) { return 2 * r_i * r_j / (r_i + r_j); }
// A flat plate: r_iw = lim(r_w -> inf) 2 r_i r_w / (r_i + r_w) = 2 r_i (sec. 2.1).
inline double plate_effective_radius(double r_i) { return 2 * r_i; }

// d = r_i + r_j - D_ij: > 0 the spheres overlap, < 0 a surface gap h = -d.
inline double pair_overlap(double r_i, double r_j, double distance) { return r_i + r_j - distance; }
// d = r_i - (distance from the centre to the plate's plane).
inline double plate_overlap(double r_i, double centre_to_plane) { return r_i - centre_to_plane; }

// The thermal link criterion (sec. 2.1): a contact (d > 0) or a gap h = -d <= eps r_eff, with
// r_eff = r_ij or r_iw and eps >= 0 (model.gap_cutoff; structure's link count uses the same).
inline bool thermally_linked(double overlap, double r_eff, double gap_epsilon) {
  return -overlap <= gap_epsilon * r_eff;
}

// Largest centre distance at which grain i can still be linked to any grain of radius <= r_max:
// r_i + r_max + eps r_eff (r_eff grows with both radii).
inline double link_reach(double r_i, double r_max, double gap_epsilon) {
  return r_i + r_max + gap_epsilon * effective_radius(r_i, r_max);
}

// Hertz contact radius a = sqrt(r_ij d / 2) (sec. 2.1); 0 without overlap.
inline double hertz_contact_radius(double r_ij, double overlap) {
  return std::sqrt(r_ij * std::max(overlap, 0.0) / 2);
}

// Radius a of the circle in which two undeformed spheres overlapping by d intersect (the "lens"
// radius of the published resistor-network codes and of LIGGGHTS); 0 without overlap.
// Centres D = r_i + r_j - d apart; the circle lies where both surfaces meet, at x from centre i:
// r_i^2 - x^2 = r_j^2 - (D - x)^2, so x = (D^2 + r_i^2 - r_j^2) / (2D) and
// a^2 = (r_i - x)(r_i + x) with r_i - x = d (D - r_i + r_j) / (2D) and
// r_i + x = (D + r_i - r_j)(D + r_i + r_j) / (2D): written with d itself, so small overlaps do not
// cancel nearly equal numbers. Equal radii: a^2 = d (4r - d) / 4, sqrt(2) times Hertz as d -> 0.
inline double lens_contact_radius(double r_i, double r_j, double d) {
  if (!(d > 0)) return 0.0;
  const double D = r_i + r_j - d;
  return std::sqrt(d * (D - r_i + r_j) * (D + r_i - r_j) * (D + r_i + r_j)) / (2 * D);
}
// A plane at r_i - d from the centre cuts the sphere in a circle of a^2 = r_i^2 - (r_i - d)^2 =
// d (2 r_i - d) (the r_j -> infinity limit of the pair formula); 0 without overlap.
inline double plane_lens_contact_radius(double r_i, double d) {
  if (!(d > 0)) return 0.0;
  return std::sqrt(d * (2 * r_i - d));
}

// LIGGGHTS `fix heat/gran/conduction` (and FixWallGran::addHeatFlux for a wall): contact
// conductance 4 k_i k_j / (k_i + k_j) sqrt(A) with A = pi a^2 the contact area, W/K.
inline double liggghts_contact_conductance(double k_i, double k_j, double a) {
  return 4 * k_i * k_j / (k_i + k_j) * std::sqrt(M_PI) * a;
}

// 4/3 pi r^3, as (4/3 pi) r r r: the form every stage's results were computed with.
inline double sphere_volume(double r) { return 4.0 / 3.0 * M_PI * r * r * r; }

// Volume of the lens two spheres overlapping by d share (the two caps beyond the plane of their
// intersection circle): pi d^2 (D^2 + 2 D (r_i + r_j) - 3 (r_i - r_j)^2) / (12 D), D = r_i + r_j - d
// the centre distance; 0 without overlap. Equal radii: pi d^2 (6 r - d) / 12, two caps of
// height d / 2.
inline double lens_volume(double r_i, double r_j, double d) {
  if (!(d > 0)) return 0.0;
  const double D = r_i + r_j - d;
  return M_PI * d * d * (D * D + 2 * D * (r_i + r_j) - 3 * (r_i - r_j) * (r_i - r_j)) / (12 * D);
}

// The cap of a sphere of radius r beyond a plane at distance d from its centre (0 for d >= r):
// pi h^2 (3r - h) / 3 with h = r - d.
inline double sphere_cap_volume(double r, double d) {
  if (d >= r) return 0;
  const double h = r - d;
  return M_PI * h * h * (3 * r - h) / 3;
}

}  // namespace gk
