#include "gk/neighbours.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>

#include "gk/neighbour_query.hpp"
#include "gk/parallel.hpp"

namespace gk {
namespace {

// Radius of a sphere holding `count` centres at the grains' mean density (bounding box widened
// by a diameter, so a flat layer gives a finite value): a grid this coarse finds the 12 nearest
// neighbours of an interior grain in its 27 cells.
double sphere_radius_holding(size_t count, const std::vector<Vec3>& position, double r_max) {
  Vec3 lo = position[0], hi = position[0];
  for (const auto& p : position)
    for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], p[k]), hi[k] = std::max(hi[k], p[k]);
  double volume = 1;
  for (int k = 0; k < 3; ++k) volume *= hi[k] - lo[k] + 2 * r_max;
  return std::cbrt(3.0 * count * volume / (4 * M_PI * position.size()));
}

}  // namespace

NeighbourTable build_neighbours(const Domain& domain, const std::vector<Vec3>& position,
                                const std::vector<double>& radius, double gap_epsilon) {
  constexpr int k = NeighbourTable::kNearest;
  const size_t n = position.size();
  NeighbourTable t;
  t.n = n;
  t.domain = domain;
  t.nearest.resize(n * k);
  t.nearest_dist.resize(n * k);
  const double r_max = *std::max_element(radius.begin(), radius.end());
  // A few more than 12, so that the thermal links of a dense mono-disperse packing (up to ~14)
  // nearly always come from this one query without a radius search.
  constexpr size_t kQuery = k + 5;
  // ~1.5 x kQuery centres on average inside the cell radius: few grains need a wider block.
  const double cell =
      std::max(link_reach(r_max, r_max, gap_epsilon), sphere_radius_holding(3 * kQuery / 2, position, r_max));
  // Cells half as wide, the first block two cells each way: it covers the same radius with 125/216
  // of the volume, so fewer candidates (one thread, 3e5 grains: neighbours 0.51-0.52 -> 0.44-0.51 s).
  const NeighbourQuery query(domain, position, 0.5 * cell);

  // Each thread's grains write their sorted links to one list of its own (no vector per grain);
  // the lists are joined in grain order.
  t.linked_offset.assign(n + 1, 0);
  std::mutex joined;
  std::map<size_t, std::vector<uint32_t>> chunk_links;  // by the chunk's first grain
  parallel_for(n, [&](size_t begin, size_t end) {
    std::vector<Neighbour> near;
    std::vector<uint32_t> links;
    links.reserve((end - begin) * 8);
    for (size_t i = begin; i < end; ++i) {
      query.nearest(i, kQuery, near, cell);
      for (int a = 0; a < k; ++a) {
        t.nearest[i * k + a] = near[a].j;
        t.nearest_dist[i * k + a] = std::sqrt(near[a].d2);
      }
      const size_t first = links.size();
      auto link = [&](uint32_t j, double d2) {
        if (thermally_linked(pair_overlap(radius[i], radius[j], std::sqrt(d2)), effective_radius(radius[i], radius[j]), gap_epsilon))
          links.push_back(j);
      };
      const double reach = link_reach(radius[i], r_max, gap_epsilon);
      if (near.size() == n - 1 || near.back().d2 > reach * reach) {  // every candidate is in hand
        for (const Neighbour& nb : near) link(nb.j, nb.d2);
      } else {
        query.for_each_within(i, reach, [&](uint32_t j, const Vec3&, double d2) { link(j, d2); });
      }
      std::sort(links.begin() + first, links.end());  // independent of the cell layout
      t.linked_offset[i + 1] = links.size() - first;
    }
    const std::lock_guard<std::mutex> lock(joined);
    chunk_links[begin] = std::move(links);
  });
  for (size_t i = 0; i < n; ++i) t.linked_offset[i + 1] += t.linked_offset[i];
  t.linked.reserve(t.linked_offset[n]);
  for (auto& [begin, links] : chunk_links) {
    t.linked.insert(t.linked.end(), links.begin(), links.end());
    std::vector<uint32_t>().swap(links);
  }
  return t;
}

}  // namespace gk
