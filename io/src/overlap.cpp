#include "gk/overlap.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "gk/error.hpp"
#include "gk/neighbour_query.hpp"
#include "gk/pair.hpp"

namespace gk {

double pair_overlap_share(double r_i, double r_j, double d) { return pair_overlap(r_i, r_j, d) / (2 * std::min(r_i, r_j)); }

double plate_overlap_share(double r, double centre_to_plane) { return plate_overlap(r, centre_to_plane) / (2 * r); }

void check_overlap_share(const OverlapLimit& limit, const std::string& file, int64_t id, int64_t other_id,
                         double share) {
  if (!overlap_share_refused(limit, share)) return;
  const std::string other = other_id == kBottomPlate ? "the bottom plate"
                            : other_id == kTopPlate    ? "the top plate"
                                                       : "grain id " + std::to_string(other_id);
  char shares[64];
  std::snprintf(shares, sizeof shares, "%.3g %% of the smaller diameter, more than the %.3g %%", 100 * share,
                100 * limit.max_share);
  throw InputError(file, "position/radius",
                   "grain id " + std::to_string(id) + " overlaps " + other + " by " + shares +
                       " the contact models represent",
                   "check the radii and units; for deliberately overlapping media (radii scaled as in Fig. 11) "
                   "pass --allow-overlap");
}

void for_each_overlapping_pair(const Snapshot& s, const std::function<void(size_t, size_t, double)>& visit) {
  if (s.size() == 0) return;
  const double reach = 2 * *std::max_element(s.radius.begin(), s.radius.end());
  const NeighbourQuery query(s.container, s.position, reach);
  for_each_pair_within(query, reach, [&](size_t i, size_t j, const Vec3&, double d2) {
    const double d = std::sqrt(d2);
    if (pair_overlap(s.radius[i], s.radius[j], d) > 0) visit(i, j, d);
  });
}

OverlapStats overlap_stats(const Snapshot& s) {
  OverlapStats st;
  double sum = 0;
  for_each_overlapping_pair(s, [&](size_t i, size_t j, double d) {
    const double rel = pair_overlap_share(s.radius[i], s.radius[j], d);
    st.max_pair = std::max(st.max_pair, rel);
    sum += rel;
    ++st.contacts;
  });
  for (size_t i = 0; i < s.size() && s.container.has_plates(); ++i) {
    const double z = s.position[i][2];
    st.max_plate = std::max({st.max_plate, plate_overlap_share(s.radius[i], z - s.container.z_bottom),
                             plate_overlap_share(s.radius[i], s.container.z_top - z)});
  }
  st.mean_pair = st.contacts ? sum / st.contacts : 0;
  return st;
}

void check_overlaps(const Snapshot& s, const OverlapLimit& limit, const std::string& file) {
  if (limit.allowed) return;
  // The worst pair is named, so a user sees the largest problem first.
  double worst = 0;
  size_t wi = 0, wj = 0;
  for_each_overlapping_pair(s, [&](size_t i, size_t j, double d) {
    const double share = pair_overlap_share(s.radius[i], s.radius[j], d);
    if (share > worst) worst = share, wi = i, wj = j;
  });
  if (worst > 0) check_overlap_share(limit, file, s.id[wi], s.id[wj], worst);
  check_plate_overlaps(s, limit, file);
}

void check_plate_overlaps(const Snapshot& s, const OverlapLimit& limit, const std::string& file) {
  if (limit.allowed || !s.container.has_plates()) return;
  for (size_t i = 0; i < s.size(); ++i) {
    const double z = s.position[i][2];
    check_overlap_share(limit, file, s.id[i], kBottomPlate, plate_overlap_share(s.radius[i], z - s.container.z_bottom));
    check_overlap_share(limit, file, s.id[i], kTopPlate, plate_overlap_share(s.radius[i], s.container.z_top - z));
  }
}

}  // namespace gk
