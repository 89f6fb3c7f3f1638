#include "gk/neighbour_query.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "gk/error.hpp"

namespace gk {

NeighbourQuery::NeighbourQuery(const Domain& domain, const std::vector<Vec3>& p, double cell)
    : p_(p), domain_(domain), len_(domain.lengths()) {
  if (!(cell > 0) || !std::isfinite(cell)) throw std::invalid_argument("NeighbourQuery: cell must be positive");
  const Vec3 dlo = domain.lower(), dlen = len_;
  // Walled axes span the grains' bounding box, periodic axes the box itself.
  Vec3 lo = p.empty() ? dlo : p[0], hi = lo;
  for (size_t i = 0; i < p.size(); ++i)
    if (!std::isfinite(p[i][0]) || !std::isfinite(p[i][1]) || !std::isfinite(p[i][2]))
      throw InputError("", "position", "NaN or infinite coordinate (row " + std::to_string(i) + ")");
  for (const auto& q : p)
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], q[k]);
      hi[k] = std::max(hi[k], q[k]);
    }
  double extent[3];
  for (int k = 0; k < 3; ++k) {
    if (domain.periodic(k) && !(len_[k] > 0 && std::isfinite(len_[k])))
      throw std::invalid_argument("NeighbourQuery: a periodic length must be positive");
    extent[k] = domain.periodic(k) ? dlen[k] : hi[k] - lo[k] + cell;
  }
  // Sparse packings would make too many empty cells: keep at most ~4 cells per grain.
  cell = std::max(cell, std::cbrt(extent[0] * extent[1] * extent[2] / (4.0 * std::max<size_t>(p.size(), 1))));
  // That bound holds the product of the extents, not of the cell counts: one grain far out on
  // a walled axis (z = 1e300 m in an imported table) still made more cells than an int64 or
  // memory holds. Far beyond any real packing's count, coarser cells (same pairs, found in
  // more distance tests) keep the grid small.
  const double max_cells = 16.0 * double(p.size()) + double(1 << 20);
  auto cells_for = [&](double c) {
    double total = 1;
    for (int k = 0; k < 3; ++k)
      total *= domain.periodic(k) ? std::max(1.0, std::floor(dlen[k] / c)) : std::floor((hi[k] - lo[k]) / c) + 1;
    return total;
  };
  while (!(cells_for(cell) <= max_cells)) cell *= 2;
  cell_ = cell;
  for (int k = 0; k < 3; ++k) {
    if (domain.periodic(k)) {
      lo_[k] = dlo[k];
      n_[k] = std::max<int64_t>(1, static_cast<int64_t>(len_[k] / cell));
      width_[k] = len_[k] / n_[k];
    } else {
      lo_[k] = lo[k];
      n_[k] = static_cast<int64_t>((hi[k] - lo[k]) / cell) + 1;
      width_[k] = cell;
    }
    inv_width_[k] = 1 / width_[k];
  }
  start_.assign(n_[0] * n_[1] * n_[2] + 1, 0);
  std::vector<int64_t> flat(p.size());
  for (size_t i = 0; i < p.size(); ++i) {
    flat[i] = (coord(p[i][2], 2) * n_[1] + coord(p[i][1], 1)) * n_[0] + coord(p[i][0], 0);
    ++start_[flat[i] + 1];
  }
  for (size_t c = 1; c < start_.size(); ++c) start_[c] += start_[c - 1];
  members_.resize(p.size());
  std::vector<int64_t> fill(start_.begin(), start_.end() - 1);
  for (size_t i = 0; i < p.size(); ++i) members_[fill[flat[i]]++] = static_cast<uint32_t>(i);
  member_position_.resize(p.size());
  for (size_t m = 0; m < p.size(); ++m) member_position_[m] = p[members_[m]];
}

int64_t NeighbourQuery::coord(double x, int k) const {
  if (domain_.periodic(k)) x = wrap_coordinate(x, lo_[k], len_[k]);
  // x >= lo_ (the grains' minimum or the wrapped box), so truncation is the floor.
  return std::min(static_cast<int64_t>((x - lo_[k]) * inv_width_[k]), n_[k] - 1);
}

int64_t NeighbourQuery::block_reach(double radius) const {
  return std::max<int64_t>(1, static_cast<int64_t>(std::ceil(radius / cell_)));
}

NeighbourQuery::Runs NeighbourQuery::runs(int64_t centre, int64_t reach, int k) const {
  Runs r;
  const int64_t n = n_[k], lo = centre - reach, hi = centre + reach;
  auto add = [&](int64_t a, int64_t b) { r.lo[r.count] = a, r.hi[r.count] = b, ++r.count; };
  if (!domain_.periodic(k)) {
    add(std::max<int64_t>(lo, 0), std::min(hi, n - 1));
  } else if (2 * reach + 1 >= n) {
    add(0, n - 1);  // every cell once, however far the block reaches
  } else if (lo < 0) {
    add(lo + n, n - 1), add(0, hi);
  } else if (hi >= n) {
    add(lo, n - 1), add(0, hi - n);
  } else {
    add(lo, hi);
  }
  return r;
}

double NeighbourQuery::covered_radius(size_t i, int64_t reach) const {
  double covered = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 3; ++k) {
    const int64_t c = coord(p_[i][k], k);
    const bool spans = domain_.periodic(k) ? 2 * reach + 1 >= n_[k] : c - reach <= 0 && c + reach >= n_[k] - 1;
    if (spans) continue;
    const double x = (domain_.periodic(k) ? wrap_coordinate(p_[i][k], lo_[k], len_[k]) : p_[i][k]) - lo_[k];
    // A walled side clamped at the grid edge has no grain beyond it.
    if (domain_.periodic(k) || c - reach > 0) covered = std::min(covered, x - (c - reach) * width_[k]);
    if (domain_.periodic(k) || c + reach < n_[k] - 1) covered = std::min(covered, (c + reach + 1) * width_[k] - x);
  }
  return std::max(covered, 0.0);
}

void NeighbourQuery::check_radius(double radius) const {
  for (int k = 0; k < 3; ++k)
    if (domain_.periodic(k) && radius > 0.5 * len_[k])
      throw InputError("", "container",
                       "periodic length along " + std::string(1, "xyz"[k]) + " (" + std::to_string(len_[k]) +
                           " m) is less than twice the neighbour search radius (" + std::to_string(radius) +
                           " m): a grain would meet two images of one neighbour",
                       "enlarge the periodic box");
}

void NeighbourQuery::later_within(size_t i, double radius, std::vector<Neighbour>& out) const {
  check_radius(radius);
  const double r2 = radius * radius;
  const uint32_t self = static_cast<uint32_t>(i);
  thread_local std::vector<Neighbour> slots;
  std::vector<Neighbour>& mine = slots;  // the thread-local's address, once
  const size_t kept = gather(
      i, block_reach(radius), mine, [](uint32_t j, const Vec3& d, double d2) { return Neighbour{j, d, d2}; },
      [r2, self](uint32_t j, double d2) { return (d2 <= r2) & (j > self); });
  out.assign(mine.begin(), mine.begin() + kept);
  std::sort(out.begin(), out.end(), [](const Neighbour& a, const Neighbour& b) { return a.j < b.j; });
}

void NeighbourQuery::nearest(size_t i, size_t k, std::vector<Neighbour>& out, double likely_radius) const {
  out.clear();
  k = std::min(k, p_.empty() ? 0 : p_.size() - 1);
  if (k == 0) return;
  const Vec3& p = p_[i];
  // Candidates as (d2, j): equal distances order by index, so the result never depends on the cells.
  thread_local std::vector<std::pair<double, uint32_t>> candidates;
  std::vector<std::pair<double, uint32_t>>& sure = candidates;  // the thread-local's address, once
  // Keep only grains within the radius the block surely covers (no grain outside it is nearer);
  // widen the block until k of them are found.
  const uint32_t self = static_cast<uint32_t>(i);
  size_t kept = 0;
  for (int64_t reach = likely_radius > 0 ? block_reach(likely_radius) : 1;; ++reach) {
    const double c = covered_radius(i, reach), c2 = c * c;
    kept = gather(
        i, reach, sure, [](uint32_t j, const Vec3&, double d2) { return std::pair<double, uint32_t>{d2, j}; },
        [c2, self](uint32_t j, double d2) { return (d2 <= c2) & (j != self); });
    if (kept >= k) break;
  }
  const auto first = sure.begin(), last = sure.begin() + kept;
  std::nth_element(first, first + (k - 1), last);
  std::sort(first, first + k);
  for (auto it = first; it != first + k; ++it) out.push_back({it->second, domain_.displacement(p, p_[it->second]), it->first});
}

}  // namespace gk
