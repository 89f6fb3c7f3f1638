#pragma once
// Geometry of the network: who touches whom, gaps, and the plate units (no materials here).
#include <cstdint>
#include <vector>

#include "gk/packing.hpp"
#include "gk/pair.hpp"

namespace gk {

enum class UnitKind : int32_t { PairContact = 0, PairGap = 1, WallContact = 2, WallGap = 3 };

struct ContactUnit {
  int32_t i = 0;     // grain row
  int32_t j = 0;     // grain row, or kBottomPlate / kTopPlate
  UnitKind kind = UnitKind::PairGap;
  double r_i = 0, r_j = 0;  // r_j = 0 for a wall
  double overlap = 0;       // d > 0 contacting; gap h = -d
  bool is_wall() const { return j < 0; }
  // r_ij (pair) or r_iw = 2 r_i (wall) and the normal (unit_normal) are computed rather than
  // stored: a unit in 40 bytes, not 72, for every pass over the units (10^6 grains make
  // 5 * 10^6 of them; with the normal stored, 64 bytes, the 10^6 bench's build took 10 % longer
  // and its peak was 122 MB higher)
  double r_eff() const { return is_wall() ? plate_effective_radius(r_i) : effective_radius(r_i, r_j); }
  bool is_contact() const { return overlap > 0; }
  double gap() const { return overlap > 0 ? 0.0 : -overlap; }
};
static_assert(sizeof(ContactUnit) == 40);

// Unit vector from grain i towards grain j (the minimum image) or towards the plate: the bits
// the contact search measured the unit's distance with.
Vec3 unit_normal(const Domain& domain, const std::vector<Vec3>& position, const ContactUnit& u);

struct UnitCounts {
  size_t pair_contact = 0, pair_gap = 0, wall_contact = 0, wall_gap = 0;
};

// Smaller packings are done on one thread (geometry and conductances). A team costs more than
// it saves there: after each region its idle threads spin for milliseconds (libgomp's default
// wait policy), CPU that the rest of a short run needs on a shared machine (issue 21: 13-19 ms
// of libgomp spinning in the 5000-grain D40 `thermal solve`, which took 118 ms at load 3.5 and
// 106 ms with OMP_WAIT_POLICY=passive).
constexpr size_t kParallelAboveGrains = 20000;
// The same rule for a pass over `count` units (~5 units per grain).
constexpr bool units_in_parallel(size_t count) { return count > 5 * kParallelAboveGrains; }

// All pair units with d > 0 or gap h <= cutoff * r_ij, and (with `plate_units`) all plate
// units with h <= cutoff * 2 r_i. The lateral wall is adiabatic and makes no unit.
std::vector<ContactUnit> find_contact_units(const Snapshot& s, double gap_cutoff, bool plate_units = true);
UnitCounts count_units(const std::vector<ContactUnit>& units);

// Grain-layer boundaries: the grains held at the bottom or top temperature instead of plates.
enum class HeldAt : uint8_t { Free = 0, Bottom = 1, Top = 2 };

struct GrainLayers {
  std::vector<HeldAt> held;        // per grain
  size_t bottom = 0, top = 0;      // grains in each layer
  size_t shared = 0;               // grains within reach of both layers (a bed too thin)
  double z_bottom = 0, z_top = 0;  // mean centre height of each layer, m
  double separation() const { return z_top - z_bottom; }
};

// Grains whose centres lie within one mean radius of the lowest (highest) centre form the
// bottom (top) layer; a grain within reach of both is counted in `shared` and held at neither.
GrainLayers find_grain_layers(const Snapshot& s);

}  // namespace gk
