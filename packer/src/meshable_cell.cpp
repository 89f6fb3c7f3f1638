#include "gk/meshable_cell.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <stdexcept>
#include <vector>

#include "gk/neighbour_query.hpp"
#include "gk/pair.hpp"

namespace gk {

namespace {

constexpr double kMargin = 1.05;  // a moved pair lands 5 % beyond the limit
constexpr int kMaxSweeps = 200;
constexpr int kFlipAfter = 20;  // moves of one pair before its side is changed

bool meshable_pair(double r_i, double r_j, double distance, const MeshableLimits& l) {
  const double overlap = pair_overlap(r_i, r_j, distance), r_ij = effective_radius(r_i, r_j);
  if (overlap > 0) return lens_contact_radius(r_i, r_j, overlap) >= l.neck_ratio * r_ij;
  return -overlap >= l.gap_ratio * r_ij;
}

// Root of the increasing f on [lo, hi] (f(lo) <= 0 <= f(hi)) by bisection to round-off.
double bisect(const std::function<double(double)>& f, double lo, double hi) {
  for (int k = 0; k < 200 && hi - lo > 1e-15 * std::max(std::abs(lo), std::abs(hi)); ++k) {
    const double mid = (lo + hi) / 2;
    (f(mid) < 0 ? lo : hi) = mid;
  }
  return (lo + hi) / 2;
}

// The change dr of both radii (r_i + dr, r_j + dr) that gives the pair a neck of kMargin times
// the limit (close = true), or the one that opens a gap of kMargin times the limit.
double radius_step(double r_i, double r_j, double distance, const MeshableLimits& l, bool close) {
  const double tangent = (distance - r_i - r_j) / 2;  // dr at which the spheres just touch
  const double r_min = std::min(r_i, r_j);
  if (close)
    return bisect(
        [&](double dr) {
          const double a = r_i + dr, b = r_j + dr;
          return lens_contact_radius(a, b, pair_overlap(a, b, distance)) - kMargin * l.neck_ratio * effective_radius(a, b);
        },
        tangent, tangent + r_min / 2);
  return bisect(
      [&](double dr) {  // > 0 while the gap is below the target
        const double a = r_i + dr, b = r_j + dr;
        return kMargin * l.gap_ratio * effective_radius(a, b) + pair_overlap(a, b, distance);
      },
      tangent - r_min / 2, tangent);
}

}  // namespace

size_t unmeshable_pairs(const Snapshot& s, const MeshableLimits& limits) {
  double r_max = 0;
  for (double r : s.radius) r_max = std::max(r_max, r);
  const NeighbourQuery q(s.container, s.position, 2 * r_max * (1 + limits.gap_ratio));
  size_t bad = 0;
  for_each_pair_within(q, 2 * r_max * (1 + limits.gap_ratio), [&](size_t i, size_t j, const Vec3&, double d2) {
    if (!meshable_pair(s.radius[i], s.radius[j], std::sqrt(d2), limits)) ++bad;
  });
  return bad;
}

MeshableReport make_meshable(Snapshot& s, const MeshableLimits& limits) {
  if (!limits.valid())
    throw std::invalid_argument("make_meshable: neck ratio must be in (0, 0.4) and gap ratio in (0, 0.5)");
  const std::vector<double> before = s.radius;
  double r_max = 0;
  for (double r : s.radius) r_max = std::max(r_max, r);
  // Radii move by a few per cent at most (4.8 % in the densest cell measured): a search to twice
  // the largest radius plus the gap limit and 10 % covers every pair that can enter the band.
  const double reach = 2 * r_max * (1.1 + limits.gap_ratio);
  const NeighbourQuery q(s.container, s.position, reach);
  MeshableReport rep;
  // A pair's side (neck or gap) is decided the first time it is moved, as the nearer one, and kept:
  // moves of its neighbours that push it back into the band then push it out on the same side
  // (each move is the projection onto the pair's constraint on r_i + r_j, so the sweeps converge
  // where the chosen sides leave room). A pair pushed back kFlipAfter times has sides that leave
  // none (a triangle of two necks and a gap): it changes to the other side, once.
  struct Side {
    bool neck = false, flipped = false;
    int moves = 0;
  };
  std::map<std::pair<size_t, size_t>, Side> side;
  for (rep.sweeps = 1; rep.sweeps <= kMaxSweeps; ++rep.sweeps) {
    size_t moved = 0;
    for_each_pair_within(q, reach, [&](size_t i, size_t j, const Vec3&, double d2) {
      const double distance = std::sqrt(d2);
      if (meshable_pair(s.radius[i], s.radius[j], distance, limits)) return;
      auto it = side.find({i, j});
      if (it == side.end()) {
        const double close = radius_step(s.radius[i], s.radius[j], distance, limits, true);
        const double open = radius_step(s.radius[i], s.radius[j], distance, limits, false);
        it = side.emplace(std::make_pair(i, j), Side{std::abs(close) < std::abs(open)}).first;
      }
      Side& sd = it->second;
      if (++sd.moves > kFlipAfter && !sd.flipped) {
        sd.neck = !sd.neck;
        sd.flipped = true;
      }
      const double dr = radius_step(s.radius[i], s.radius[j], distance, limits, sd.neck);
      s.radius[i] += dr;
      s.radius[j] += dr;
      ++moved;
    });
    rep.pairs_moved += moved;
    if (moved == 0) break;
  }
  if (rep.sweeps > kMaxSweeps)
    throw std::runtime_error(fmt::format("make_meshable: {} sweeps left {} pair(s) between a neck of {} r_ij and a gap "
                                         "of {} r_ij; use smaller limits",
                                         kMaxSweeps, unmeshable_pairs(s, limits), limits.neck_ratio, limits.gap_ratio));
  for (size_t i = 0; i < s.size(); ++i) {
    const double change = std::abs(s.radius[i] / before[i] - 1);
    rep.grains_changed += change > 0;
    rep.max_radius_change = std::max(rep.max_radius_change, change);
  }
  return rep;
}

}  // namespace gk
