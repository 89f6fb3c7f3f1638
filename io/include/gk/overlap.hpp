#pragma once
// Overlaps of spheres with each other and with the plates, and the one check every stage applies:
// an overlap larger than a share of the smaller diameter (default 5 %) is geometry the contact
// models cannot represent, and is refused unless the run opts in (--allow-overlap; the
// artificial media of the paper's Fig. 11 scale radii through each other on purpose).
#include <cstdint>
#include <functional>
#include <string>

#include "gk/packing.hpp"

namespace gk {

// Pair overlap as a share of the smaller diameter: (r_i + r_j - D) / (2 min(r_i, r_j)).
double pair_overlap_share(double r_i, double r_j, double centre_distance);
// Plate overlap as a share of the diameter: (r - distance to the plane) / (2 r).
double plate_overlap_share(double radius, double centre_to_plane);

struct OverlapLimit {
  double max_share = 0.05;  // of the smaller diameter
  bool allowed = false;     // --allow-overlap: larger overlaps pass (recorded in provenance)
};

// Whether the limit refuses an overlap of this share (the rule check_overlap_share applies).
inline bool overlap_share_refused(const OverlapLimit& limit, double share) {
  return !limit.allowed && share > limit.max_share;
}

// Throws gk::InputError naming `file`, the grain ids (other_id < 0: kBottomPlate/kTopPlate)
// and the share, unless the limit allows it. The one place the limit is applied.
void check_overlap_share(const OverlapLimit& limit, const std::string& file, int64_t id, int64_t other_id,
                         double share);

// Calls visit(i, j, centre distance) once for every pair of rows i < j whose spheres overlap, in
// increasing (i, j) (the shared NeighbourQuery: minimum image across periodic faces).
void for_each_overlapping_pair(const Snapshot& s, const std::function<void(size_t, size_t, double)>& visit);

struct OverlapStats {
  double max_pair = 0;    // largest grain-grain overlap / diameter of the smaller grain
  double mean_pair = 0;   // over contacting pairs
  double max_plate = 0;   // largest grain-plate overlap / diameter
  size_t contacts = 0;
};
OverlapStats overlap_stats(const Snapshot& s);

// Every grain's overlap with the two plates through check_overlap_share.
void check_plate_overlaps(const Snapshot& s, const OverlapLimit& limit, const std::string& file);
// Every pair and plate overlap of the snapshot through check_overlap_share.
void check_overlaps(const Snapshot& s, const OverlapLimit& limit, const std::string& file);

}  // namespace gk
