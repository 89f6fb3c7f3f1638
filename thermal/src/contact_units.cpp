#include "gk/contact_units.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <optional>

#include "gk/bob_formulas.hpp"
#include "gk/error.hpp"

namespace gk {

namespace {

// Uniform grid of cells at least as wide as the largest reach: every admissible partner of a
// grain lies in its own or the 26 adjacent cells. For this fixed-radius all-pairs query on
// near mono-disperse packings it costs about a fifth of k-d tree queries (measured).
class CellGrid {
 public:
  CellGrid(const std::vector<Vec3>& p, double cell) : p_(p) {
    Vec3 lo = p[0], hi = p[0];
    for (const auto& q : p)
      for (int k = 0; k < 3; ++k) {
        lo[k] = std::min(lo[k], q[k]);
        hi[k] = std::max(hi[k], q[k]);
      }
    // Sparse packings would make too many empty cells: keep at most ~4 cells per grain.
    const double volume = (hi[0] - lo[0] + cell) * (hi[1] - lo[1] + cell) * (hi[2] - lo[2] + cell);
    cell = std::max(cell, std::cbrt(volume / (4.0 * p.size())));
    for (int k = 0; k < 3; ++k) {
      lo_[k] = lo[k];
      n_[k] = static_cast<int64_t>((hi[k] - lo[k]) / cell) + 1;
    }
    inv_ = 1.0 / cell;
    start_.assign(n_[0] * n_[1] * n_[2] + 1, 0);
    std::vector<int64_t> cell_of(p.size());
    for (size_t i = 0; i < p.size(); ++i) ++start_[(cell_of[i] = cell_index(p[i])) + 1];
    for (size_t c = 1; c < start_.size(); ++c) start_[c] += start_[c - 1];
    members_.resize(p.size());
    std::vector<int64_t> fill(start_.begin(), start_.end() - 1);
    for (size_t i = 0; i < p.size(); ++i) members_[fill[cell_of[i]]++] = static_cast<uint32_t>(i);
  }

  // Calls f(j) for every grain j in the cells around grain i (including i itself).
  template <class F>
  void for_each_near(size_t i, F f) const {
    int64_t c[3];
    for (int k = 0; k < 3; ++k) c[k] = coord(p_[i][k], k);
    for (int64_t z = std::max<int64_t>(c[2] - 1, 0); z <= std::min(c[2] + 1, n_[2] - 1); ++z)
      for (int64_t y = std::max<int64_t>(c[1] - 1, 0); y <= std::min(c[1] + 1, n_[1] - 1); ++y) {
        const int64_t row = (z * n_[1] + y) * n_[0];
        const int64_t x0 = std::max<int64_t>(c[0] - 1, 0), x1 = std::min(c[0] + 1, n_[0] - 1);
        for (int64_t m = start_[row + x0]; m < start_[row + x1 + 1]; ++m) f(members_[m]);
      }
  }

 private:
  int64_t coord(double x, int k) const {
    return std::min(static_cast<int64_t>((x - lo_[k]) * inv_), n_[k] - 1);
  }
  int64_t cell_index(const Vec3& q) const {
    return (coord(q[2], 2) * n_[1] + coord(q[1], 1)) * n_[0] + coord(q[0], 0);
  }
  const std::vector<Vec3>& p_;
  double lo_[3], inv_;
  int64_t n_[3];
  std::vector<int64_t> start_;    // cells in x-fastest order: members_[start_[c] .. start_[c+1])
  std::vector<uint32_t> members_;
};

ContactUnit wall_unit(const Snapshot& s, int32_t i, int32_t plate) {
  const double r = s.radius[i];
  const double dist = plate == kBottomPlate ? s.position[i][2] - s.container.z_bottom
                                            : s.container.z_top - s.position[i][2];
  ContactUnit u;
  u.i = i;
  u.j = plate;
  u.r_i = r;
  u.r_eff = 2 * r;  // r_iw = lim 2 r_i r_w / (r_i + r_w)
  u.overlap = r - dist;
  u.kind = u.overlap > 0 ? UnitKind::WallContact : UnitKind::WallGap;
  u.normal = {0, 0, plate == kBottomPlate ? -1.0 : 1.0};
  return u;
}

// Pair units of grain i with every j > i, in increasing j.
void pair_units_of(const Snapshot& s, const CellGrid& grid, size_t i, double gap_cutoff,
                   std::vector<ContactUnit>& out) {
  const double r_i = s.radius[i];
  const Vec3& p_i = s.position[i];
  const size_t first = out.size();
  grid.for_each_near(i, [&](uint32_t j) {
    if (j <= i) return;  // each pair once
    const Vec3& p_j = s.position[j];
    const double dx = p_j[0] - p_i[0], dy = p_j[1] - p_i[1], dz = p_j[2] - p_i[2];
    const double d2 = dx * dx + dy * dy + dz * dz;
    const double r_j = s.radius[j];
    // r_ij <= (r_i + r_j) / 2 bounds the reach: most candidates leave before the sqrt and division
    // (with a 1e-12 margin, so a pair exactly at the cutoff is still decided by the exact test below).
    const double bound = (r_i + r_j) * (1 + 0.5 * gap_cutoff) * (1 + 1e-12);
    if (d2 > bound * bound) return;
    const double r_ij = bob::effective_radius(r_i, r_j);
    const double dist = std::sqrt(d2);
    const double overlap = r_i + r_j - dist;
    if (overlap <= 0 && -overlap > gap_cutoff * r_ij) return;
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
    u.r_eff = r_ij;
    u.overlap = overlap;
    u.kind = overlap > 0 ? UnitKind::PairContact : UnitKind::PairGap;
    u.normal = {dx / dist, dy / dist, dz / dist};
    out.push_back(u);
  });
  // Only the few kept units are ordered (cells are visited in grid order).
  std::sort(out.begin() + first, out.end(),
            [](const ContactUnit& a, const ContactUnit& b) { return a.j < b.j; });
}

}  // namespace

std::vector<ContactUnit> find_contact_units(const Snapshot& s, double gap_cutoff, bool plate_units) {
  const size_t n = s.size();
  const double r_max = *std::max_element(s.radius.begin(), s.radius.end());
  // Largest reach of any pair: r_i + r_j + eps r_ij <= 2 r_max (1 + eps).
  const CellGrid grid(s.position, 2 * r_max * (1 + gap_cutoff));

  // Grains are split into contiguous blocks, one per thread; concatenating the blocks in order
  // gives the same units, in the same order (i, then j), whatever the thread count.
  const int blocks = std::max(1, std::min<int>(omp_get_max_threads(), static_cast<int>(n / 2000) + 1));
  std::vector<std::vector<ContactUnit>> part(blocks);
  std::vector<std::optional<InputError>> error(blocks);  // exceptions must not leave a thread
#pragma omp parallel for num_threads(blocks) schedule(static, 1)
  for (int b = 0; b < blocks; ++b) {
    part[b].reserve(n / blocks * 6);  // dense packings: ~5 pair units per grain (j > i)
    try {
      for (size_t i = n * b / blocks; i < n * (b + 1) / blocks; ++i)
        pair_units_of(s, grid, i, gap_cutoff, part[b]);
    } catch (const InputError& e) {
      error[b] = e;
    }
  }
  for (const auto& e : error)
    if (e) throw *e;
  size_t total = 0;
  for (const auto& p : part) total += p.size();
  std::vector<ContactUnit> units = std::move(part[0]);
  units.reserve(total + n / 4);
  for (int b = 1; b < blocks; ++b) units.insert(units.end(), part[b].begin(), part[b].end());
  if (!plate_units) return units;
  for (size_t i = 0; i < n; ++i)
    for (int32_t plate : {kBottomPlate, kTopPlate}) {
      ContactUnit u = wall_unit(s, static_cast<int32_t>(i), plate);
      if (u.overlap > 0 || -u.overlap <= gap_cutoff * u.r_eff) units.push_back(u);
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
