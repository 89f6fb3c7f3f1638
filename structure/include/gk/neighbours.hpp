#pragma once
// One neighbour query per grain, shared by S6, q6 and the contact counts.
#include <cstdint>
#include <vector>

#include "gk/packing.hpp"

namespace gk {

struct NeighbourTable {
  static constexpr int kNearest = 12;  // the bond-order neighbourhood
  size_t n = 0;
  std::vector<uint32_t> nearest;       // [n * 12], closest first
  std::vector<double> nearest_dist;    // [n * 12], centre distances
  // Every grain j whose surface gap to i is at most gap_epsilon * r_ij (contacts included), CSR.
  std::vector<uint64_t> linked_offset;  // [n + 1]
  std::vector<uint32_t> linked;        // ascending j per grain
  Domain domain;                       // the displacements to neighbours are its minimum images
  const uint32_t* nearest_of(size_t i) const { return nearest.data() + i * kNearest; }
};

// Surface overlap of a pair: d = r_i + r_j - D_ij (> 0: contacting).
inline double pair_overlap(double r_i, double r_j, double distance) { return r_i + r_j - distance; }
// Effective radius of a pair: r_ij = 2 r_i r_j / (r_i + r_j).
inline double effective_radius(double r_i, double r_j) { return 2 * r_i * r_j / (r_i + r_j); }
// Thermal link criterion of the thermal stage: contact, or gap h = -d <= eps * r_ij.
inline bool thermally_linked(double r_i, double r_j, double distance, double gap_epsilon) {
  return -pair_overlap(r_i, r_j, distance) <= gap_epsilon * effective_radius(r_i, r_j);
}

// Needs at least 13 grains. Runs on all cores. Ties in distance go to the smaller index.
NeighbourTable build_neighbours(const Domain& domain, const std::vector<Vec3>& position,
                                const std::vector<double>& radius, double gap_epsilon);

}  // namespace gk
