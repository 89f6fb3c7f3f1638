#include "gk/network.hpp"

#include <omp.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>

namespace gk {

namespace {

// Union by size keeps the trees shallow (plain linking made `find` a fifth of the pattern time).
struct DisjointSets {
  std::vector<int32_t> parent, size;
  explicit DisjointSets(size_t n) : parent(n), size(n, 1) { std::iota(parent.begin(), parent.end(), 0); }
  int32_t find(int32_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  }
  void unite(int32_t a, int32_t b) {
    a = find(a);
    b = find(b);
    if (a == b) return;
    if (size[a] < size[b]) std::swap(a, b);
    parent[b] = a;
    size[a] += size[b];
  }
};

// Position of the stored entry (row, col) in a.valuePtr().
int64_t value_slot(const SymmetricLower& a, int64_t row, int64_t col) {
  const int64_t* rows = a.innerIndexPtr();
  return std::lower_bound(rows + a.outerIndexPtr()[col], rows + a.outerIndexPtr()[col + 1], row) - rows;
}

// The unknown at the far end of a unit (-1: a plate, a held or an excluded grain).
int64_t unknown_j(const ReducedNetwork& net, const ContactUnit& c) {
  return c.is_wall() ? int64_t{-1} : net.unknown_of_grain[c.j];
}

// Threads for a pass over `count` units.
int threads_for_units(size_t count) { return units_in_parallel(count) ? std::max(1, omp_get_max_threads()) : 1; }

// Unit ranges for threads, each boundary moved forward to where grain i changes (or a plate
// unit is reached), so that every column of the pattern is written by one range only.
std::vector<size_t> unit_ranges(const std::vector<ContactUnit>& units) {
  const size_t count = units.size();
  const int threads = threads_for_units(count);
  std::vector<size_t> cut{0};
  for (int t = 1; t < threads; ++t) {
    size_t u = std::max(cut.back(), count * t / threads);
    while (u > 0 && u < count && !units[u].is_wall() && !units[u - 1].is_wall() && units[u].i == units[u - 1].i) ++u;
    cut.push_back(u);
  }
  cut.push_back(count);
  return cut;
}

// The lower triangle laid out column by column when the pair units come as find_contact_units
// makes them, by grain i and then increasing j > i (unknowns keep the grain order, so each
// column's rows arrive sorted): no triplets, no search for a slot, and each thread's range of
// units fills its own columns. Returns false, having changed nothing, for any other order.
bool lay_out_in_unit_order(ReducedNetwork& net, const std::vector<ContactUnit>& units) {
  const size_t m = net.unknowns();
  const std::vector<size_t> cut = unit_ranges(units);
  const int ranges = static_cast<int>(cut.size()) - 1;
  std::vector<int64_t> outer(m + 1, 0);
  for (size_t k = 0; k < m; ++k) outer[k + 1] = 1;  // the diagonal
  // Per range: its pair units in order, and the first and last pair it holds (-1: none).
  std::vector<uint8_t> ordered(ranges, 1);
  std::vector<std::array<int32_t, 4>> ends(ranges, {-1, -1, -1, -1});
  // A pair (i, j) listed more than once (periodic images) has one entry, whichever of its units
  // are active.
#pragma omp parallel for num_threads(ranges) schedule(static, 1)
  for (int t = 0; t < ranges; ++t) {
    int32_t last_i = -1, last_j = -1;
    bool entered = false;
    for (size_t u = cut[t]; u < cut[t + 1]; ++u) {
      const ContactUnit& c = units[u];
      if (c.is_wall()) continue;
      if (c.j <= c.i || c.i < last_i || (c.i == last_i && c.j < last_j)) {
        ordered[t] = 0;
        break;
      }
      if (ends[t][0] < 0) ends[t][0] = c.i, ends[t][1] = c.j;
      if (c.i != last_i || c.j != last_j) {
        last_i = c.i;
        last_j = c.j;
        entered = false;
      }
      if (!net.active[u] || entered) continue;
      const int64_t a = net.unknown_of_grain[c.i], b = unknown_j(net, c);
      if (a >= 0 && b >= 0) {
        ++outer[a + 1];
        entered = true;
      }
    }
    ends[t][2] = last_i;
    ends[t][3] = last_j;
  }
  int32_t last_i = -1;
  for (int t = 0; t < ranges; ++t) {
    if (!ordered[t]) return false;
    if (ends[t][0] < 0) continue;
    if (ends[t][0] <= last_i) return false;  // ranges part where i changes: i must grow across them
    last_i = ends[t][2];
  }
  for (size_t k = 0; k < m; ++k) outer[k + 1] += outer[k];
  net.matrix.resize(static_cast<int64_t>(m), static_cast<int64_t>(m));
  net.matrix.resizeNonZeros(outer[m]);
  std::copy(outer.begin(), outer.end(), net.matrix.outerIndexPtr());
  int64_t* rows = net.matrix.innerIndexPtr();
  double* values = net.matrix.valuePtr();
  std::vector<int64_t> next(m);
  // Each column's values zeroed and its diagonal placed first, by all threads: the first touch
  // of the matrix's pages (0.06 s of the 10^6-grain pattern on one thread).
#pragma omp parallel for num_threads(ranges) schedule(static)
  for (int64_t k = 0; k < static_cast<int64_t>(m); ++k) {
    std::fill(values + outer[k], values + outer[k + 1], 0.0);
    rows[outer[k]] = k;
    next[k] = outer[k] + 1;
  }
  net.slot_off.assign(units.size(), -1);
#pragma omp parallel for num_threads(ranges) schedule(static, 1)
  for (int t = 0; t < ranges; ++t) {
    int32_t last_i = -1, last_j = -1;
    int64_t slot = -1;  // the entry of the current pair, once made
    for (size_t u = cut[t]; u < cut[t + 1]; ++u) {
      const ContactUnit& c = units[u];
      if (!c.is_wall() && (c.i != last_i || c.j != last_j)) {
        last_i = c.i;
        last_j = c.j;
        slot = -1;
      }
      if (!net.active[u]) continue;
      const int64_t a = net.unknown_of_grain[c.i], b = unknown_j(net, c);
      if (a >= 0 && b >= 0) {
        if (slot < 0) {
          slot = next[a]++;
          rows[slot] = b;
        }
        net.slot_off[u] = slot;
      }
    }
  }
  return true;
}

// Any unit order: Eigen merges the triplets, and each unit's slots are found by search.
void lay_out_by_triplets(ReducedNetwork& net, const std::vector<ContactUnit>& units) {
  const size_t m = net.unknowns();
  std::vector<Eigen::Triplet<double, int64_t>> entries;
  entries.reserve(m + units.size());
  for (size_t k = 0; k < m; ++k) entries.emplace_back(k, k, 0.0);
  for (size_t u = 0; u < units.size(); ++u) {
    if (!net.active[u]) continue;
    const int64_t a = net.unknown_of_grain[units[u].i], b = unknown_j(net, units[u]);
    if (a >= 0 && b >= 0) entries.emplace_back(std::max(a, b), std::min(a, b), 0.0);
  }
  net.matrix.resize(static_cast<int64_t>(m), static_cast<int64_t>(m));
  net.matrix.setFromTriplets(entries.begin(), entries.end());  // compressed, rows sorted
  net.slot_off.assign(units.size(), -1);
  for (size_t u = 0; u < units.size(); ++u) {
    if (!net.active[u]) continue;
    const int64_t a = net.unknown_of_grain[units[u].i], b = unknown_j(net, units[u]);
    if (a >= 0 && b >= 0) net.slot_off[u] = value_slot(net.matrix, std::max(a, b), std::min(a, b));
  }
}

}  // namespace

ReducedNetwork build_reduced_network(size_t n, const std::vector<ContactUnit>& units,
                                     const std::vector<double>& g, const std::vector<HeldAt>& held) {
  ReducedNetwork net;
  net.n_grains = n;
  net.held = held.empty() ? std::vector<HeldAt>(n, HeldAt::Free) : held;
  // Clusters, and which boundaries they reach (bit 1: bottom, bit 2: top; a plate unit or a
  // held grain).
  DisjointSets sets(n);
  for (size_t u = 0; u < units.size(); ++u)
    if (g[u] > 0 && !units[u].is_wall()) sets.unite(units[u].i, units[u].j);
  std::vector<uint8_t> root_has_boundary(n, 0), root_seen(n, 0);
  for (size_t u = 0; u < units.size(); ++u)
    if (g[u] > 0 && units[u].is_wall())
      root_has_boundary[sets.find(units[u].i)] |= units[u].j == kBottomPlate ? 1 : 2;
  for (size_t i = 0; i < n; ++i)
    if (net.held[i] != HeldAt::Free)
      root_has_boundary[sets.find(static_cast<int32_t>(i))] |= net.held[i] == HeldAt::Bottom ? 1 : 2;
  for (size_t i = 0; i < n; ++i)
    if (root_has_boundary[i] == 3) net.boundaries_joined = true;
  net.unknown_of_grain.assign(n, -1);
  for (size_t i = 0; i < n; ++i) {
    if (net.held[i] != HeldAt::Free) continue;  // a known temperature, not an unknown
    const int32_t root = sets.find(static_cast<int32_t>(i));
    if (root_has_boundary[root]) {
      net.unknown_of_grain[i] = static_cast<int64_t>(net.grain_of_unknown.size());
      net.grain_of_unknown.push_back(static_cast<int32_t>(i));
      ++(root_has_boundary[root] == 1 ? net.grains_bottom_only
         : root_has_boundary[root] == 2 ? net.grains_top_only
                                        : net.grains_spanning);
    } else {
      ++net.excluded_grains;
      if (!root_seen[root]) {
        root_seen[root] = 1;
        ++net.excluded_clusters;
      }
    }
  }

  // Lower-triangle pattern: the diagonal of every unknown plus one entry per active pair of two
  // unknowns (repeated pairs share it). A unit to a plate or a held grain adds to its unknown's
  // diagonal only.
  net.active.resize(units.size());
#pragma omp parallel for num_threads(threads_for_units(units.size())) schedule(static)
  for (int64_t u = 0; u < static_cast<int64_t>(units.size()); ++u)
    net.active[u] = g[u] > 0 && net.kept(units[u].i);  // else both ends share a cluster
  net.one_pass_layout = lay_out_in_unit_order(net, units);
  if (!net.one_pass_layout) lay_out_by_triplets(net, units);
  return net;
}

bool same_active_set(const ReducedNetwork& net, const std::vector<ContactUnit>& units,
                     const std::vector<double>& g) {
  if (net.active.size() != units.size()) return false;
  for (size_t u = 0; u < units.size(); ++u) {
    const bool kept = net.kept(units[u].i);
    if (kept && (g[u] > 0) != static_cast<bool>(net.active[u])) return false;
    if (!kept && g[u] > 0) return false;  // might connect an excluded cluster
  }
  return true;
}

void assemble(ReducedNetwork& net, const std::vector<ContactUnit>& units,
              const std::vector<double>& g, const PlateTemperatures& plates,
              std::vector<double>& rhs) {
  net.matrix.coeffs().setZero();
  double* values = net.matrix.valuePtr();
  rhs.assign(net.unknowns(), 0.0);
  const int64_t* diagonal = net.matrix.outerIndexPtr();  // each column's first entry
  for (size_t u = 0; u < units.size(); ++u) {
    if (!net.active[u]) continue;
    const ContactUnit& c = units[u];
    const int64_t a = net.unknown_of_grain[c.i], b = unknown_j(net, c);
    if (a >= 0) values[diagonal[a]] += g[u];
    if (b >= 0) values[diagonal[b]] += g[u];
    if (net.slot_off[u] >= 0) {
      values[net.slot_off[u]] -= g[u];
    } else if (a >= 0) {  // j is a plate or a held grain
      const double t_j = c.is_wall() ? (c.j == kBottomPlate ? plates.bottom : plates.top) : plates.of(net.held[c.j]);
      rhs[a] += g[u] * t_j;
    } else if (b >= 0) {  // i is a held grain
      rhs[b] += g[u] * plates.of(net.held[c.i]);
    }
  }
}

double relative_residual(const SymmetricLower& a, const std::vector<double>& x, const std::vector<double>& b) {
  const Eigen::Map<const Eigen::VectorXd> xv(x.data(), static_cast<Eigen::Index>(x.size())),
      bv(b.data(), static_cast<Eigen::Index>(b.size()));
  return relative_residuals(a, xv, bv)[0];
}

Eigen::VectorXd relative_residuals(const SymmetricLower& a, const Eigen::MatrixXd& x, const Eigen::MatrixXd& b) {
  const Eigen::MatrixXd r = a.selfadjointView<Eigen::Lower>() * x - b;
  Eigen::VectorXd out(b.cols());
  for (Eigen::Index k = 0; k < b.cols(); ++k) {
    const double bn = b.col(k).norm();
    out[k] = bn > 0 ? r.col(k).norm() / bn : r.col(k).norm();
  }
  return out;
}

}  // namespace gk
