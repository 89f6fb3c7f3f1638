#include "gk/structure.hpp"
#include "gk/pair.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <string>

#include "gk/bond_order.hpp"
#include "gk/elapsed.hpp"
#include "gk/error.hpp"
#include "gk/neighbours.hpp"
#include "gk/statistics.hpp"
#include "gk/voronoi.hpp"

namespace gk {
namespace {

std::string grain_label(const Snapshot& s, size_t i) {
  return "grain id " + std::to_string(s.id.empty() ? int64_t(i) : s.id[i]) + " (row " +
         std::to_string(i) + ")";
}

void check_input(const Snapshot& s, const std::string& source) {
  constexpr size_t kMin = NeighbourTable::kNearest + 1;
  if (s.size() < kMin)
    throw InputError(source, "radius",
                     "has " + std::to_string(s.size()) + " grains; S6 needs at least " +
                         std::to_string(kMin) + " (a grain and its 12 neighbours)",
                     "analyse a larger packing");
  if (s.position.size() != s.size())
    throw InputError(source, "position", "row count differs from radius");
  for (size_t i = 0; i < s.size(); ++i) {
    const auto& p = s.position[i];
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]))
      throw InputError(source, "position", "non-finite centre at " + grain_label(s, i));
    if (!std::isfinite(s.radius[i]) || !(s.radius[i] > 0))
      throw InputError(source, "radius", "non-positive or non-finite radius at " + grain_label(s, i));
  }
}

void check_distinct_centres(const Snapshot& s, const NeighbourTable& t, const std::string& source) {
  for (size_t i = 0; i < s.size(); ++i)
    if (t.nearest_dist[i * NeighbourTable::kNearest] <= 1e-9 * s.radius[i]) {
      const size_t j = t.nearest[i * NeighbourTable::kNearest];
      throw InputError(source, "position",
                       "coincident centres: " + grain_label(s, i) + " and " + grain_label(s, j),
                       "remove duplicated grains");
    }
}

}  // namespace

double wall_distance(const Domain& c, const Vec3& p) {
  return c.wall_clearance(p);
}

double voronoi_packing_fraction(double radius, double cell_volume) {
  return sphere_volume(radius) / cell_volume;
}

// The shared overlap limit over the pairs the neighbour table links (every overlapping pair is
// linked) and over the plates, before any cell is computed.
void check_linked_overlaps(const Snapshot& s, const NeighbourTable& table, const OverlapLimit& limit,
                           const std::string& source) {
  if (limit.allowed) return;
  for (size_t i = 0; i < s.size(); ++i) {
    for (uint64_t a = table.linked_offset[i]; a < table.linked_offset[i + 1]; ++a) {
      const uint32_t j = table.linked[a];
      if (j <= i) continue;
      const double d = s.container.distance(s.position[i], s.position[j]);
      check_overlap_share(limit, source, s.id[i], s.id[j], pair_overlap_share(s.radius[i], s.radius[j], d));
    }
  }
  check_plate_overlaps(s, limit, source);
}

StructureResult analyse_structure(const Snapshot& s, const StructureOptions& o,
                                  const std::string& source, StructurePhases* phases) {
  const auto t_start = std::chrono::steady_clock::now();
  StructurePhases ph;
  check_input(s, source);
  const size_t n = s.size();
  auto t0 = std::chrono::steady_clock::now();
  const NeighbourTable table = build_neighbours(s.container, s.position, s.radius, o.gap_epsilon);
  ph.neighbours = seconds_since(t0);
  t0 = std::chrono::steady_clock::now();
  check_distinct_centres(s, table, source);
  check_linked_overlaps(s, table, o.overlap, source);
  ph.checks = seconds_since(t0);

  StructureResult res;
  res.options = o;
  GrainStructure& g = res.grains;
  t0 = std::chrono::steady_clock::now();
  {
    PowerCells cells = radical_cells(s, o.image_depth_diameters);
    g.volume = std::move(cells.volume);
    g.faces = std::move(cells.faces);
    g.cell_flags = std::move(cells.flags);
  }
  ph.cells = seconds_since(t0);
  t0 = std::chrono::steady_clock::now();
  BondOrder bo = bond_order(s.position, table, o.s6_threshold);
  g.s6 = std::move(bo.s6);
  g.q6 = std::move(bo.q6);
  ph.bond_order = seconds_since(t0);

  t0 = std::chrono::steady_clock::now();
  g.phi_v.resize(n);
  g.near_wall.resize(n);
  g.interior.resize(n);
  g.contacts.assign(n, 0);
  g.gap_neighbours.assign(n, 0);
  ExclusionCounts& ec = res.globals.counts;
  for (size_t i = 0; i < n; ++i) {
    g.phi_v[i] = voronoi_packing_fraction(s.radius[i], g.volume[i]);
    g.near_wall[i] = wall_distance(s.container, s.position[i]) <
                     o.wall_exclusion_diameters * 2 * s.radius[i];
    g.interior[i] = !g.near_wall[i] && g.cell_flags[i] == 0;
    for (uint64_t a = table.linked_offset[i]; a < table.linked_offset[i + 1]; ++a) {
      const uint32_t j = table.linked[a];
      const double d = s.container.distance(s.position[i], s.position[j]);
      if (pair_overlap(s.radius[i], s.radius[j], d) > 0)
        ++g.contacts[i];
      else
        ++g.gap_neighbours[i];
    }
    const uint8_t f = g.cell_flags[i];
    ec.unbounded += (f & kCellUnbounded) != 0;
    ec.cut_by_wall += (f & kCellCutByWall) != 0;
    ec.outside += (f & kCellOutside) != 0;
    ec.hidden += (f & kCellHidden) != 0;
    ec.near_wall += g.near_wall[i];
    ec.interior += g.interior[i];
  }
  ec.excluded = n - ec.interior;

  StructureGlobals& gl = res.globals;
  gl.grains = n;
  gl.container_packing_fraction = container_packing_fraction(s);
  gl.mean_phi_v = masked_mean(g.phi_v, g.interior).mean;
  gl.mean_s6 = masked_mean(as_doubles(g.s6), g.interior).mean;
  gl.mean_q6 = masked_mean(g.q6, g.interior).mean;
  std::vector<double> ordered(n);
  for (size_t i = 0; i < n; ++i) ordered[i] = g.s6[i] >= o.ordered_s6;
  gl.ordered_fraction = masked_mean(ordered, g.interior).mean;
  gl.mean_coordination = masked_mean(as_doubles(g.contacts), g.interior).mean;
  gl.mean_gap_neighbours = masked_mean(as_doubles(g.gap_neighbours), g.interior).mean;
  ph.per_grain = seconds_since(t0);
  ph.total = seconds_since(t_start);
  if (phases) *phases = ph;
  return res;
}

namespace {
// "gap_epsilon" as the caller spells it: "--gap-epsilon" on the command line.
std::string option_name(std::string key, OptionSpelling spelling) {
  if (spelling == OptionSpelling::Python) return key;
  for (char& c : key)
    if (c == '_') c = '-';
  return "--" + key;
}
}  // namespace

void check_structure_options(const StructureOptions& o, OptionSpelling spelling) {
  const auto name = [&](const char* key) { return option_name(key, spelling); };
  if (!(o.s6_threshold > -1 && o.s6_threshold <= 1))
    throw InputError("", name("threshold"), fmt::format("{:g} is outside (-1, 1]", o.s6_threshold),
                     "d6 is a normalised correlation; the paper uses 0.7");
  if (o.ordered_s6 < 1 || o.ordered_s6 > 64)
    throw InputError("", name("ordered_s6"), fmt::format("{} is outside [1, 64]", o.ordered_s6),
                     "a count of ordered bonds; the default is 10");
  if (!(o.gap_epsilon >= 0) || !std::isfinite(o.gap_epsilon))
    throw InputError("", name("gap_epsilon"), fmt::format("must be a number >= 0 (got {:g})", o.gap_epsilon),
                     "gaps h <= eps r_ij count as neighbours; the thermal stage uses 0.5");
  if (!(o.overlap.max_share >= 0 && o.overlap.max_share < 1))
    throw InputError("", name("max_overlap"), fmt::format("{:g} is outside [0, 1)", o.overlap.max_share),
                     "a share of the smaller diameter; the default is 0.05");
  if (!(o.wall_exclusion_diameters >= 0) || !std::isfinite(o.wall_exclusion_diameters))
    throw InputError("", name("wall_exclusion"),
                     fmt::format("must be a number >= 0 (got {:g})", o.wall_exclusion_diameters),
                     "give a distance in grain diameters, e.g. 1");
}

void check_interior_left(const StructureResult& r, const std::string& source, OptionSpelling spelling) {
  if (r.globals.counts.interior > 0) return;
  const std::string option = option_name("wall_exclusion", spelling);
  throw InputError(source, option,
                   fmt::format("no interior grain is left: of {} grains, {} are within {:g} diameters of a wall "
                               "and {} have cells that are unbounded or cut by the container",
                               r.globals.grains, r.globals.counts.near_wall, r.options.wall_exclusion_diameters,
                               r.globals.counts.unbounded + r.globals.counts.cut_by_wall),
                   "use a smaller " + option + " or a larger packing");
}

}  // namespace gk
