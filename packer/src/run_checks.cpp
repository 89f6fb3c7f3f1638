#include "gk/run_checks.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <unordered_map>

namespace gk {

void for_each_overlapping_pair(const Snapshot& s, const std::function<void(size_t, size_t, double)>& visit) {
  if (s.size() == 0) return;
  const double rmax = *std::max_element(s.radius.begin(), s.radius.end());
  const double cell = 2 * rmax;
  // Exact cell key (no hash collisions, so no pair is seen twice): 21 bits per axis.
  auto key = [](long i, long j, long k) { return ((i + (1L << 20)) << 42) | ((j + (1L << 20)) << 21) | (k + (1L << 20)); };
  auto index = [&](double v) { return static_cast<long>(std::floor(v / cell)); };
  std::unordered_multimap<long, size_t> grid;
  for (size_t i = 0; i < s.size(); ++i)
    grid.emplace(key(index(s.position[i][0]), index(s.position[i][1]), index(s.position[i][2])), i);
  for (size_t i = 0; i < s.size(); ++i) {
    const auto& p = s.position[i];
    const long ci = index(p[0]), cj = index(p[1]), ck = index(p[2]);
    for (long a = -1; a <= 1; ++a)
      for (long b = -1; b <= 1; ++b)
        for (long c = -1; c <= 1; ++c) {
          auto range = grid.equal_range(key(ci + a, cj + b, ck + c));
          for (auto it = range.first; it != range.second; ++it) {
            const size_t j = it->second;
            if (j <= i) continue;
            const auto& q = s.position[j];
            const double d = std::sqrt((p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) +
                                       (p[2] - q[2]) * (p[2] - q[2]));
            if (s.radius[i] + s.radius[j] - d > 0) visit(i, j, d);
          }
        }
  }
}

OverlapStats overlap_stats(const Snapshot& s) {
  OverlapStats st;
  double sum = 0;
  for_each_overlapping_pair(s, [&](size_t i, size_t j, double d) {
    const double rel = (s.radius[i] + s.radius[j] - d) / (2 * std::min(s.radius[i], s.radius[j]));
    st.max_pair = std::max(st.max_pair, rel);
    sum += rel;
    ++st.contacts;
  });
  for (size_t i = 0; i < s.size(); ++i) {
    const double z = s.position[i][2];
    const double bottom = s.radius[i] - (z - s.container.z_bottom);
    const double top = s.radius[i] - (s.container.z_top - z);
    st.max_plate = std::max({st.max_plate, bottom / (2 * s.radius[i]), top / (2 * s.radius[i])});
  }
  st.mean_pair = st.contacts ? sum / st.contacts : 0;
  return st;
}

double interior_packing_fraction(const Snapshot& s, double margin) {
  const Container& c = s.container;
  double solid = 0;
  for (size_t i = 0; i < s.size(); ++i) {
    const Vec3& p = s.position[i];
    if (c.lateral_clearance(p) >= margin && p[2] >= c.z_bottom + margin && p[2] <= c.z_top - margin)
      solid += 4.0 / 3.0 * M_PI * std::pow(s.radius[i], 3);
  }
  double area = 0;
  if (c.kind == Container::Kind::Cylinder)
    area = c.radius > margin ? M_PI * std::pow(c.radius - margin, 2) : 0;
  else
    area = std::max(0.0, c.x_max - c.x_min - 2 * margin) * std::max(0.0, c.y_max - c.y_min - 2 * margin);
  const double volume = area * std::max(0.0, c.height() - 2 * margin);
  return volume > 0 ? solid / volume : 0;
}

}  // namespace gk
