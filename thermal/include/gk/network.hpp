#pragma once
// Solving, part 1: the reduced Laplacian of the unit network. Plates and held grain layers are
// Dirichlet values; grains in clusters with no path to either are excluded (their block would
// be singular).
#include <cstdint>
#include <vector>

#include "gk/contact_units.hpp"

namespace gk {

struct ReducedNetwork {
  size_t n_grains = 0;
  std::vector<int64_t> unknown_of_grain;  // -1: excluded or held
  std::vector<HeldAt> held;               // per grain: Free, or held at a boundary temperature
  std::vector<int32_t> grain_of_unknown;
  size_t excluded_grains = 0, excluded_clusters = 0;
  bool boundaries_joined = false;  // some cluster reaches both the bottom and the top boundary
  // Kept grains by the plates their cluster reaches: a network with no spanning cluster carries
  // no heat from one plate to the other.
  size_t grains_bottom_only = 0, grains_top_only = 0, grains_spanning = 0;
  // Lower triangle (diagonal included) in compressed-column form, rows sorted.
  std::vector<int64_t> col_ptr, row_idx;
  // Slots of each unit's contributions in the value array (-1 where none).
  std::vector<int64_t> slot_diag_i, slot_diag_j, slot_off;
  std::vector<uint8_t> active;  // unit linked in the network (conductance > 0, grains kept)
  size_t unknowns() const { return grain_of_unknown.size(); }
  // Grain with a temperature: an unknown or a held grain (not excluded).
  bool kept(int32_t grain) const { return unknown_of_grain[grain] >= 0 || held[grain] != HeldAt::Free; }
  size_t nonzeros() const { return row_idx.size(); }
};

// Pattern from the units whose conductance is positive; `held` (empty: none) marks the grains
// held at the bottom or top temperature.
ReducedNetwork build_reduced_network(size_t n_grains, const std::vector<ContactUnit>& units,
                                     const std::vector<double>& conductance,
                                     const std::vector<HeldAt>& held = {});
// True when the same pattern serves these conductances (same set of positive ones).
bool same_active_set(const ReducedNetwork& net, const std::vector<ContactUnit>& units,
                     const std::vector<double>& conductance);

// Temperatures of the bottom and top boundaries: the plates, or the held grain layers.
struct PlateTemperatures {
  double bottom = 0, top = 1;
  double of(HeldAt side) const { return side == HeldAt::Top ? top : bottom; }
};

// Matrix values (aligned with row_idx) and right-hand side for these conductances.
void assemble(const ReducedNetwork& net, const std::vector<ContactUnit>& units,
              const std::vector<double>& conductance, const PlateTemperatures& plates,
              std::vector<double>& values, std::vector<double>& rhs);

// || A x - b ||_2 / || b ||_2 with A the symmetric matrix stored as its lower triangle.
double relative_residual(const ReducedNetwork& net, const std::vector<double>& values,
                         const std::vector<double>& x, const std::vector<double>& b);

}  // namespace gk
