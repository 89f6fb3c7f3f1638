#include "gk/contact_units.hpp"

#include <nanoflann.hpp>

#include <algorithm>
#include <cmath>

#include "gk/bob_formulas.hpp"
#include "gk/error.hpp"

namespace gk {

namespace {

struct CentreCloud {
  const std::vector<Vec3>& p;
  size_t kdtree_get_point_count() const { return p.size(); }
  double kdtree_get_pt(size_t i, size_t d) const { return p[i][d]; }
  template <class BBox>
  bool kdtree_get_bbox(BBox&) const { return false; }
};

using CentreTree =
    nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, CentreCloud>,
                                        CentreCloud, 3, uint32_t>;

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

}  // namespace

std::vector<ContactUnit> find_contact_units(const Snapshot& s, double gap_cutoff) {
  const size_t n = s.size();
  std::vector<ContactUnit> units;
  units.reserve(n * 8);
  const double r_max = *std::max_element(s.radius.begin(), s.radius.end());

  CentreCloud cloud{s.position};
  CentreTree tree(3, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(16));
  tree.buildIndex();
  std::vector<std::pair<uint32_t, double>> found;
  nanoflann::SearchParams params;
  params.sorted = false;
  for (size_t i = 0; i < n; ++i) {
    const double r_i = s.radius[i];
    // r_ij <= 2 min(r_i, r_max): bound the search by the largest admissible gap.
    const double reach = r_i + r_max + gap_cutoff * 2 * std::min(r_i, r_max);
    found.clear();
    tree.radiusSearch(s.position[i].data(), reach * reach, found, params);
    for (const auto& [j, d2] : found) {
      if (j <= i) continue;  // each pair once
      const double r_j = s.radius[j];
      const double dist = std::sqrt(d2);
      const double r_ij = bob::effective_radius(r_i, r_j);
      const double overlap = r_i + r_j - dist;
      if (overlap >= std::min(r_i, r_j))
        throw InputError("", "position", "grains " + std::to_string(s.id[i]) + " and " +
                                             std::to_string(s.id[j]) +
                                             " interpenetrate by more than a radius (coincident centres?)",
                         "check the packing for duplicated grains");
      if (overlap <= 0 && -overlap > gap_cutoff * r_ij) continue;
      ContactUnit u;
      u.i = static_cast<int32_t>(i);
      u.j = static_cast<int32_t>(j);
      u.r_i = r_i;
      u.r_j = r_j;
      u.r_eff = r_ij;
      u.overlap = overlap;
      u.kind = overlap > 0 ? UnitKind::PairContact : UnitKind::PairGap;
      for (int k = 0; k < 3; ++k) u.normal[k] = (s.position[j][k] - s.position[i][k]) / dist;
      units.push_back(u);
    }
  }
  // Keep a deterministic order regardless of the tree's traversal.
  std::sort(units.begin(), units.end(), [](const ContactUnit& a, const ContactUnit& b) {
    return a.i != b.i ? a.i < b.i : a.j < b.j;
  });
  for (size_t i = 0; i < n; ++i)
    for (int32_t plate : {kBottomPlate, kTopPlate}) {
      ContactUnit u = wall_unit(s, static_cast<int32_t>(i), plate);
      if (u.overlap > 0 || -u.overlap <= gap_cutoff * u.r_eff) units.push_back(u);
    }
  return units;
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
