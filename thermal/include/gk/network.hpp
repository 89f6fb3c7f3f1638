#pragma once
// Solving, part 1: the reduced Laplacian of the unit network. Plates are Dirichlet values;
// grains in clusters with no path to a plate are excluded (their block would be singular).
#include <cstdint>
#include <vector>

#include "gk/contact_units.hpp"

namespace gk {

struct ReducedNetwork {
  size_t n_grains = 0;
  std::vector<int64_t> unknown_of_grain;  // -1: excluded
  std::vector<int32_t> grain_of_unknown;
  size_t excluded_grains = 0, excluded_clusters = 0;
  // Kept grains by the plates their cluster reaches: a network with no spanning cluster carries
  // no heat from one plate to the other.
  size_t grains_bottom_only = 0, grains_top_only = 0, grains_spanning = 0;
  // Lower triangle (diagonal included) in compressed-column form, rows sorted.
  std::vector<int64_t> col_ptr, row_idx;
  // Slots of each unit's contributions in the value array (-1 where none).
  std::vector<int64_t> slot_diag_i, slot_diag_j, slot_off;
  std::vector<uint8_t> active;  // unit linked in the network (conductance > 0, grain kept)
  size_t unknowns() const { return grain_of_unknown.size(); }
  size_t nonzeros() const { return row_idx.size(); }
};

// Pattern from the units whose conductance is positive.
ReducedNetwork build_reduced_network(size_t n_grains, const std::vector<ContactUnit>& units,
                                     const std::vector<double>& conductance);
// True when the same pattern serves these conductances (same set of positive ones).
bool same_active_set(const ReducedNetwork& net, const std::vector<ContactUnit>& units,
                     const std::vector<double>& conductance);

struct PlateTemperatures {
  double bottom = 0, top = 1;
};

// Matrix values (aligned with row_idx) and right-hand side for these conductances.
void assemble(const ReducedNetwork& net, const std::vector<ContactUnit>& units,
              const std::vector<double>& conductance, const PlateTemperatures& plates,
              std::vector<double>& values, std::vector<double>& rhs);

// || A x - b ||_2 / || b ||_2 with A the symmetric matrix stored as its lower triangle.
double relative_residual(const ReducedNetwork& net, const std::vector<double>& values,
                         const std::vector<double>& x, const std::vector<double>& b);

}  // namespace gk
