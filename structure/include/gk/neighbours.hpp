#pragma once
// One neighbour query per grain, shared by S6, q6 and the contact counts.
#include <cstdint>
#include <vector>

#include "gk/packing.hpp"
#include "gk/pair.hpp"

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

// Needs at least 13 grains. Runs on all cores. Ties in distance go to the smaller index.
NeighbourTable build_neighbours(const Domain& domain, const std::vector<Vec3>& position,
                                const std::vector<double>& radius, double gap_epsilon);

}  // namespace gk
