#pragma once
// Geometry of the network: who touches whom, gaps, and the plate units (no materials here).
#include <cstdint>
#include <vector>

#include "gk/packing.hpp"

namespace gk {

enum class UnitKind : int32_t { PairContact = 0, PairGap = 1, WallContact = 2, WallGap = 3 };
constexpr int32_t kBottomPlate = -1;
constexpr int32_t kTopPlate = -2;

struct ContactUnit {
  int32_t i = 0;     // grain row
  int32_t j = 0;     // grain row, or kBottomPlate / kTopPlate
  UnitKind kind = UnitKind::PairGap;
  double r_i = 0, r_j = 0;  // r_j = 0 for a wall
  double r_eff = 0;         // r_ij (pair) or r_iw = 2 r_i (wall)
  double overlap = 0;       // d > 0 contacting; gap h = -d
  Vec3 normal{0, 0, 0};     // unit vector from grain i towards j (or the plate)
  bool is_wall() const { return j < 0; }
  bool is_contact() const { return overlap > 0; }
  double gap() const { return overlap > 0 ? 0.0 : -overlap; }
};

struct UnitCounts {
  size_t pair_contact = 0, pair_gap = 0, wall_contact = 0, wall_gap = 0;
};

// All pair units with d > 0 or gap h <= cutoff * r_ij, and all plate units with
// h <= cutoff * 2 r_i. The lateral wall is adiabatic and makes no unit.
std::vector<ContactUnit> find_contact_units(const Snapshot& s, double gap_cutoff);
UnitCounts count_units(const std::vector<ContactUnit>& units);

}  // namespace gk
