#include "gk/contact_units.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <optional>

#include "gk/error.hpp"
#include "gk/neighbour_query.hpp"
#include "gk/pair.hpp"

namespace gk {

namespace {

ContactUnit wall_unit(const Snapshot& s, int32_t i, int32_t plate) {
  const double r = s.radius[i];
  const double dist = plate == kBottomPlate ? s.position[i][2] - s.container.z_bottom
                                            : s.container.z_top - s.position[i][2];
  ContactUnit u;
  u.i = i;
  u.j = plate;
  u.r_i = r;
  u.overlap = plate_overlap(r, dist);
  u.kind = u.overlap > 0 ? UnitKind::WallContact : UnitKind::WallGap;
  return u;
}

// Pair units of grain i with every j > i, in increasing j. `near` is scratch space.
void pair_units_of(const Snapshot& s, const NeighbourQuery& query, size_t i, double reach, double gap_cutoff,
                   std::vector<Neighbour>& near, std::vector<ContactUnit>& out) {
  const double r_i = s.radius[i];
  query.later_within(i, reach, near);
  for (const Neighbour& nb : near) {
    const size_t j = nb.j;
    const double r_j = s.radius[j];
    // r_ij <= (r_i + r_j) / 2 bounds the reach: most candidates leave before the sqrt and division
    // (with a 1e-12 margin, so a pair exactly at the cutoff is still decided by the exact test below).
    const double bound = (r_i + r_j) * (1 + 0.5 * gap_cutoff) * (1 + 1e-12);
    if (nb.d2 > bound * bound) continue;
    const double r_ij = effective_radius(r_i, r_j);
    const double dist = std::sqrt(nb.d2);
    const double overlap = pair_overlap(r_i, r_j, dist);
    if (!thermally_linked(overlap, r_ij, gap_cutoff)) continue;
    if (overlap >= std::min(r_i, r_j))
      throw InputError("", "position", "grains " + std::to_string(s.id[i]) + " and " +
                                           std::to_string(s.id[j]) +
                                           " interpenetrate by more than a radius (coincident centres?)",
                       "check the packing for duplicated grains");
    ContactUnit u;
    u.i = static_cast<int32_t>(i);
    u.j = static_cast<int32_t>(j);
    u.r_i = r_i;
    u.r_j = r_j;
    u.overlap = overlap;
    u.kind = overlap > 0 ? UnitKind::PairContact : UnitKind::PairGap;
    out.push_back(u);
  }
}

}  // namespace

std::vector<ContactUnit> find_contact_units(const Snapshot& s, double gap_cutoff, bool plate_units) {
  const size_t n = s.size();
  const double r_max = *std::max_element(s.radius.begin(), s.radius.end());
  // Cells as wide as the largest reach of any pair; each grain searches only its own reach (with
  // a 1e-12 margin: a pair exactly at the cutoff is decided by the exact test in pair_units_of).
  const auto reach = [&](double r_i) { return link_reach(r_i, r_max, gap_cutoff) * (1 + 1e-12); };
  const NeighbourQuery query(s.container, s.position, reach(r_max));

  // Grains are split into contiguous chunks (as many whatever the thread count), searched in
  // parallel, each into its thread's own buffer, and appended in chunk order: the same units in
  // the same order (i, then j) on any thread count. An append runs while the other threads
  // search on, so the one list is written once, without a second copy of the units.
  const bool parallel = n > kParallelAboveGrains;
  const int chunks = parallel ? 64 : 1;
  std::vector<std::optional<InputError>> error(chunks);  // exceptions must not leave a thread
  std::vector<ContactUnit> units;
  // Room reserved is address space only until written. Dense packings have ~6 pair units per
  // grain (j > i); 8 leaves a margin.
  const size_t per_grain = 8;
  units.reserve(n * per_grain + n / 4);
#pragma omp parallel num_threads(parallel ? omp_get_max_threads() : 1)
  {
    std::vector<Neighbour> near;
    std::vector<ContactUnit> mine;
    mine.reserve((n / chunks + 1) * per_grain);
#pragma omp for ordered schedule(dynamic, 1)
    for (int k = 0; k < chunks; ++k) {
      mine.clear();
      try {
        for (size_t i = n * k / chunks; i < n * (k + 1) / chunks; ++i)
          pair_units_of(s, query, i, reach(s.radius[i]), gap_cutoff, near, mine);
      } catch (const InputError& e) {
        error[k] = e;
      }
#pragma omp ordered
      units.insert(units.end(), mine.begin(), mine.end());
    }
  }
  for (const auto& e : error)
    if (e) throw *e;
  if (!plate_units || !s.container.has_plates()) return units;
  for (size_t i = 0; i < n; ++i)
    for (int32_t plate : {kBottomPlate, kTopPlate}) {
      ContactUnit u = wall_unit(s, static_cast<int32_t>(i), plate);
      if (thermally_linked(u.overlap, u.r_eff(), gap_cutoff)) units.push_back(u);
    }
  return units;
}

GrainLayers find_grain_layers(const Snapshot& s) {
  GrainLayers layers;
  const size_t n = s.size();
  layers.held.assign(n, HeldAt::Free);
  if (n == 0) return layers;
  double r_mean = 0, z_min = s.position[0][2], z_max = s.position[0][2];
  for (size_t i = 0; i < n; ++i) {
    r_mean += s.radius[i];
    z_min = std::min(z_min, s.position[i][2]);
    z_max = std::max(z_max, s.position[i][2]);
  }
  r_mean /= n;
  double sum_bottom = 0, sum_top = 0;
  for (size_t i = 0; i < n; ++i) {
    const double z = s.position[i][2];
    const bool low = z - z_min <= r_mean, high = z_max - z <= r_mean;
    if (low && high) {
      ++layers.shared;
    } else if (low) {
      layers.held[i] = HeldAt::Bottom;
      ++layers.bottom;
      sum_bottom += z;
    } else if (high) {
      layers.held[i] = HeldAt::Top;
      ++layers.top;
      sum_top += z;
    }
  }
  layers.z_bottom = layers.bottom ? sum_bottom / layers.bottom : z_min;
  layers.z_top = layers.top ? sum_top / layers.top : z_max;
  return layers;
}

Vec3 unit_normal(const Domain& domain, const std::vector<Vec3>& position, const ContactUnit& u) {
  if (u.is_wall()) return {0, 0, u.j == kBottomPlate ? -1.0 : 1.0};
  const Vec3 d = domain.displacement(position[u.i], position[u.j]);
  const double dist = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
  return {d[0] / dist, d[1] / dist, d[2] / dist};
}

UnitCounts count_units(const std::vector<ContactUnit>& units) {
  UnitCounts c;
  for (const auto& u : units) {
    switch (u.kind) {
      case UnitKind::PairContact: ++c.pair_contact; break;
      case UnitKind::PairGap: ++c.pair_gap; break;
      case UnitKind::WallContact: ++c.wall_contact; break;
      case UnitKind::WallGap: ++c.wall_gap; break;
    }
  }
  return c;
}

}  // namespace gk
