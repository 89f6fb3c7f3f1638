#include "gk/neighbours.hpp"

#include <algorithm>
#include <cmath>
#include <nanoflann.hpp>

#include "gk/parallel.hpp"

namespace gk {
namespace {

struct Cloud {
  const std::vector<Vec3>& p;
  size_t kdtree_get_point_count() const { return p.size(); }
  double kdtree_get_pt(size_t i, size_t dim) const { return p[i][dim]; }
  template <class B>
  bool kdtree_get_bbox(B&) const { return false; }
};
using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, Cloud>, Cloud,
                                                 3, uint32_t>;

// Largest centre distance at which grain i can still be linked to any grain (radius <= r_max).
double link_reach(double r_i, double r_max, double gap_epsilon) {
  return r_i + r_max + gap_epsilon * effective_radius(r_i, r_max);
}

}  // namespace

NeighbourTable build_neighbours(const std::vector<Vec3>& position, const std::vector<double>& radius,
                                double gap_epsilon) {
  constexpr int k = NeighbourTable::kNearest;
  const size_t n = position.size();
  NeighbourTable t;
  t.n = n;
  t.nearest.resize(n * k);
  t.nearest_dist.resize(n * k);
  const Cloud cloud{position};
  const Tree tree(3, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(16));
  const double r_max = *std::max_element(radius.begin(), radius.end());

  std::vector<std::vector<uint32_t>> linked(n);
  // A few more than 12 + self, so that the thermal links of a dense mono-disperse packing
  // (up to ~14) nearly always come from this one query without a radius search.
  constexpr int kQuery = k + 6;
  const size_t query = std::min<size_t>(kQuery, n);
  parallel_for(n, [&](size_t begin, size_t end) {
    uint32_t idx[kQuery];
    double d2[kQuery];
    std::vector<std::pair<uint32_t, double>> found;
    for (size_t i = begin; i < end; ++i) {
      const size_t got = tree.knnSearch(position[i].data(), query, idx, d2);
      // The query point itself comes first unless another centre coincides with it.
      int out = 0;
      for (size_t a = 0; a < got && out < k; ++a) {
        if (idx[a] == i) continue;
        t.nearest[i * k + out] = idx[a];
        t.nearest_dist[i * k + out] = std::sqrt(d2[a]);
        ++out;
      }
      const double reach = link_reach(radius[i], r_max, gap_epsilon);
      auto& li = linked[i];
      if (got == n || std::sqrt(d2[got - 1]) > reach) {  // every candidate is in hand
        for (size_t a = 0; a < got; ++a)
          if (idx[a] != i && thermally_linked(radius[i], radius[idx[a]], std::sqrt(d2[a]), gap_epsilon))
            li.push_back(idx[a]);
      } else {
        tree.radiusSearch(position[i].data(), reach * reach, found, nanoflann::SearchParams(0, 0, true));
        for (const auto& [j, dd] : found)
          if (j != i && thermally_linked(radius[i], radius[j], std::sqrt(dd), gap_epsilon))
            li.push_back(j);
      }
    }
  });
  t.linked_offset.assign(n + 1, 0);
  for (size_t i = 0; i < n; ++i) t.linked_offset[i + 1] = t.linked_offset[i] + linked[i].size();
  t.linked.reserve(t.linked_offset[n]);
  for (auto& li : linked) {
    t.linked.insert(t.linked.end(), li.begin(), li.end());
    std::vector<uint32_t>().swap(li);
  }
  return t;
}

}  // namespace gk
