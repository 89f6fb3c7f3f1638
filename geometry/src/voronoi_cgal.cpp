// Power cells from a 3-D regular triangulation (CGAL; the periodic one: voronoi_periodic_cgal.cpp).
// Large inputs are cut into slabs, one per thread: each slab's grains get their cells from a
// sequential triangulation of the sites within a halo of the slab, and a cell counts only when
// every one of its vertices is provably closer in power to its own sites than to any site left
// out (else the slab is redone with a deeper halo). The regular triangulation of a point set is
// unique (CGAL breaks ties by symbolic perturbation), so such a cell is the cell of the whole
// set: nothing below depends on the slab count or on storage order. Every cell's power centre is
// computed from its vertices in site order, every face's ring starts and turns by site indices,
// and every grain sums its faces in the order of the other site's index. The volumes are thus
// the same bits for any thread count and any run.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Regular_triangulation_3.h>
#include <CGAL/Regular_triangulation_cell_base_3.h>
#include <CGAL/Regular_triangulation_vertex_base_3.h>
#include <CGAL/Triangulation_cell_base_with_info_3.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>
#include <CGAL/hilbert_sort.h>
#include <CGAL/Spatial_sort_traits_adapter_3.h>
#include <CGAL/property_map.h>
#ifdef CGAL_LINKED_WITH_TBB
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#endif

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>

#include "gk/voronoi.hpp"
#include "power_face.hpp"

namespace gk {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using WPoint = K::Weighted_point_3;

using Vb0 = CGAL::Regular_triangulation_vertex_base_3<K>;
using Vb = CGAL::Triangulation_vertex_base_with_info_3<uint32_t, K, Vb0>;
// A cell's position in the list of cells around the grain now walked, valid while `walk` is that
// walk's number: finding a cell again is a read of memory the walk has just touched (a hash of
// its address was a seventh of the walk at 10^6 grains, before that a linear search). No power
// centre is stored: a grain computes those of its own cells (each is then computed by each of
// its four vertices, in the same way, so to the same bits).
struct WalkMark {
  uint32_t walk = 0, position = 0;
};
using Cb0 = CGAL::Regular_triangulation_cell_base_3<K, CGAL::Triangulation_cell_base_3<K>, CGAL::Discard_hidden_points>;
using Cb = CGAL::Triangulation_cell_base_with_info_3<WalkMark, K, Cb0>;
using Tds = CGAL::Triangulation_data_structure_3<Vb, Cb>;  // sequential: one slab per thread
using Regular = CGAL::Regular_triangulation_3<K, Tds>;
using Cell = Regular::Cell_handle;
using Vertex = Regular::Vertex_handle;

// Slabs hold at least this many grains: below it a halo costs more than a second thread saves.
constexpr size_t kMinSlabGrains = 2000;

// The cells around vertex v (a breadth-first walk over the cells that share a face with v),
// each marked with walk number `walk` and its position in `cells`.
void incident_cells(Vertex v, uint32_t walk, std::vector<Cell>& cells) {
  cells.clear();
  cells.push_back(v->cell());
  v->cell()->info() = {walk, 0};
  for (size_t k = 0; k < cells.size(); ++k) {
    const Cell c = cells[k];
    for (int f = 0; f < 4; ++f) {
      if (c->vertex(f) == v) continue;  // the face opposite v does not hold v
      const Cell nb = c->neighbor(f);
      if (nb->info().walk == walk) continue;
      nb->info() = {walk, static_cast<uint32_t>(cells.size())};
      // Its memory is read when the walk reaches it: fetch it now (the walk waited on these
      // loads; single thread, 3 * 10^5 grains: cells 3.98 s without, 3.79 s with).
      __builtin_prefetch(&*nb);
      __builtin_prefetch(reinterpret_cast<const char*>(&*nb) + 64);
      cells.push_back(nb);
    }
  }
}

// The face between sites i and j (one of them real), of area `area`, in out.face_list, seen
// from a real grain.
void record_face(PowerCells& out, const PowerSites& sites, uint32_t i, uint32_t j,
                 const std::vector<Vec3>& ring, double area) {
  if (sites.origin.size() != sites.centre.size())
    throw std::logic_error("power_cells: record_faces needs PowerSites::origin");
  const size_t n = sites.n_real, first_wall = n + sites.n_periodic;
  if (i >= n) std::swap(i, j);
  CellFace f;
  f.grain = i;
  f.other = sites.origin[j];
  f.other_copy = j >= n && j < first_wall;
  f.other_wall = j >= first_wall;
  f.grain_centre = sites.centre[i];
  f.other_centre = sites.centre[j];
  f.area = area;
  f.first_vertex = static_cast<uint32_t>(out.face_vertices.size());
  f.n_vertices = static_cast<uint32_t>(ring.size());
  out.face_vertices.insert(out.face_vertices.end(), ring.begin(), ring.end());
  out.face_list.push_back(f);
}

// The grains whose cells one slab computes: centres with lo <= x[axis] < hi (the outer slabs
// open-ended), in grain order.
struct Slab {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  std::vector<uint32_t> grains;
};

struct SlabPlan {
  int axis = 0;
  double site_min = 0, site_max = 0;  // of all sites along axis
  double w_max = 0;                   // largest weight of all sites
  std::vector<Slab> slabs;
};

// `count` slabs of about equal grain counts across the widest extent of the grains.
SlabPlan plan_slabs(const PowerSites& sites, size_t count) {
  const size_t n = sites.n_real;
  SlabPlan plan;
  Vec3 lo = sites.centre[0], hi = sites.centre[0];
  for (size_t i = 0; i < n; ++i)
    for (int a = 0; a < 3; ++a) lo[a] = std::min(lo[a], sites.centre[i][a]), hi[a] = std::max(hi[a], sites.centre[i][a]);
  for (int a = 1; a < 3; ++a)
    if (hi[a] - lo[a] > hi[plan.axis] - lo[plan.axis]) plan.axis = a;
  const int axis = plan.axis;
  plan.site_min = plan.site_max = sites.centre[0][axis];
  for (const Vec3& c : sites.centre) plan.site_min = std::min(plan.site_min, c[axis]), plan.site_max = std::max(plan.site_max, c[axis]);
  plan.w_max = *std::max_element(sites.weight.begin(), sites.weight.end());
  std::vector<double> x(n);
  for (size_t i = 0; i < n; ++i) x[i] = sites.centre[i][axis];
  plan.slabs.resize(count);
  for (size_t k = 1; k < count; ++k) {
    std::nth_element(x.begin(), x.begin() + k * n / count, x.end());
    plan.slabs[k].lo = plan.slabs[k - 1].hi = x[k * n / count];
  }
  for (uint32_t i = 0; i < n; ++i) {
    const double c = sites.centre[i][axis];
    size_t k = 0;
    while (k + 1 < count && c >= plan.slabs[k + 1].lo) ++k;
    plan.slabs[k].grains.push_back(i);
  }
  return plan;
}

// The cells of one slab's grains from the sites within `halo` of it. Writes the slab's grains
// of `out` (and their faces to `recorded`); returns false when a cell may reach a site left out,
// and then what it wrote does not count.
bool slab_cells(const PowerSites& sites, const SlabPlan& plan, const Slab& slab, double halo,
                const VertexFlags& vertex_flags, bool record_faces, PowerCells& out, PowerCells& recorded) {
  const size_t n = sites.n_real, first_wall = n + sites.n_periodic;
  const int axis = plan.axis;
  const double from = slab.lo - halo, to = slab.hi + halo;  // sites kept: from <= x < to
  const bool all_below = from <= plan.site_min, all_above = to > plan.site_max;
  for (uint32_t i : slab.grains) out.volume[i] = 0, out.faces[i] = 0, out.flags[i] = kCellHidden;
  recorded.face_list.clear();
  recorded.face_vertices.clear();

  Regular rt;
  {
    std::vector<std::pair<WPoint, uint32_t>> points;
    for (size_t k = 0; k < sites.centre.size(); ++k) {
      const auto& p = sites.centre[k];
      if (p[axis] >= from && p[axis] < to)
        points.emplace_back(WPoint(K::Point_3(p[0], p[1], p[2]), sites.weight[k]), static_cast<uint32_t>(k));
    }
    rt.insert(points.begin(), points.end());  // spatially sorted insertion
  }
  std::vector<Vertex> vertex_of(n, Vertex());  // of the slab's grains
  enum : uint8_t { kElsewhere = 0, kToWalk = 1, kWalked = 2 };
  std::vector<uint8_t> state(n, kElsewhere);
  std::vector<uint32_t> visit;  // the slab's visible grains
  visit.reserve(slab.grains.size());
  for (auto v = rt.finite_vertices_begin(); v != rt.finite_vertices_end(); ++v) {
    const uint32_t i = v->info();
    if (i >= n || sites.centre[i][axis] < slab.lo || sites.centre[i][axis] >= slab.hi) continue;
    vertex_of[i] = v;
    state[i] = kToWalk;
    out.flags[i] = 0;
    visit.push_back(i);
  }
  // Grains are visited in Hilbert order (neighbours' cells lie near each other in memory, and few
  // faces wait for their second grain at a time: 2.6 * 10^4 of 3e5 grains' 2.1 * 10^6), or in
  // grain order when faces are recorded (the face list comes out in grain order, each face
  // recorded with its ring by its lower grain, so none is kept); no grain's result depends on
  // the order.
  if (record_faces) {
    std::sort(visit.begin(), visit.end());
  } else {
    std::vector<std::pair<K::Point_3, uint32_t>> order;
    order.reserve(visit.size());
    for (uint32_t i : visit) order.emplace_back(K::Point_3(sites.centre[i][0], sites.centre[i][1], sites.centre[i][2]), i);
    using Map = CGAL::First_of_pair_property_map<std::pair<K::Point_3, uint32_t>>;
    CGAL::hilbert_sort(order.begin(), order.end(), CGAL::Spatial_sort_traits_adapter_3<K, Map>());
    for (size_t k = 0; k < order.size(); ++k) visit[k] = order[k].second;
  }

  // A cell vertex x of power `power` is one of the whole set's when every site left out is
  // farther in power: those lie beyond from or to along axis, so |x - p|^2 - w >= reach^2 - w_max.
  const auto closed = [&](const Vec3& x, double power) {
    double reach = std::numeric_limits<double>::infinity();
    if (!all_below) reach = std::min(reach, x[axis] - from);
    if (!all_above) reach = std::min(reach, to - x[axis]);
    // (with room for round-off in power and reach)
    return reach > 0 && reach * reach * (1 - 1e-9) > (power + plan.w_max) * (1 + 1e-9) + 1e-9 * plan.w_max;
  };
  auto end_of = [&](uint32_t k) -> power_face::End {
    return {sites.centre[k], sites.weight[k], k < n ? int64_t(k) : -1, k >= first_wall};
  };
  const auto weighted_circumcentre = rt.geom_traits().construct_weighted_circumcenter_3_object();
  std::vector<Cell> cells;
  uint32_t walk = 0;  // cells are made with 0
  std::vector<Vec3> centre;                             // of cells[k]
  std::vector<std::pair<uint32_t, size_t>> neighbours;  // (site j, a cell holding i and j)
  std::vector<std::pair<uint64_t, size_t>> keyed;
  std::vector<Vec3> ring;
  // Faces measured and kept for their other grain: per grain a list in a pool whose entries are
  // reused (with grains walked in Hilbert order, a few 10^4 at a time).
  struct Kept {
    uint32_t from, next;
    power_face::Measure face;
  };
  constexpr uint32_t kNone = std::numeric_limits<uint32_t>::max();
  std::vector<uint32_t> kept_head(n, kNone);
  std::vector<Kept> kept_pool;
  uint32_t kept_free = kNone;
  // The faces of grain i, one per neighbour site j: the ring of power centres around the edge
  // (i, j) starts at the cell of the lowest pair of other vertices and turns towards the lower of
  // its two neighbours, and the face is measured from the lower of i and j, so both grains of a
  // face see the same area bits. i's volume sums its pyramids in the order of j.
  for (const uint32_t i : visit) {
    const Vertex v = vertex_of[i];
    incident_cells(v, ++walk, cells);
    centre.assign(cells.size(), Vec3{0, 0, 0});
    uint8_t bad = 0;
    neighbours.clear();
    for (size_t m = 0; m < cells.size(); ++m) {
      const Cell c = cells[m];
      if (rt.is_infinite(c)) {
        if (!(all_below && all_above)) return false;  // the hull of the slab's sites, maybe not of all
        bad |= kCellUnbounded;
        continue;
      }
      // The power centre from the vertices in site order (a sorting network of four).
      Vertex w[4] = {c->vertex(0), c->vertex(1), c->vertex(2), c->vertex(3)};
      const auto swap_if = [&](int a, int b) {
        if (w[b]->info() < w[a]->info()) std::swap(w[a], w[b]);
      };
      swap_if(0, 1), swap_if(2, 3), swap_if(0, 2), swap_if(1, 3), swap_if(1, 2);
      const auto& p0 = w[0]->point();
      const auto x = weighted_circumcentre(p0, w[1]->point(), w[2]->point(), w[3]->point());
      centre[m] = {x.x(), x.y(), x.z()};
      const double power = power_face::power(centre[m], {p0.x(), p0.y(), p0.z()}, p0.weight());
      if (!closed(centre[m], power)) return false;
      bad |= vertex_flags(centre[m], power);
      for (const Vertex u : w) {
        if (u == v) continue;
        const uint32_t j = u->info();
        if (std::none_of(neighbours.begin(), neighbours.end(), [&](const auto& e) { return e.first == j; }))
          neighbours.emplace_back(j, m);
      }
    }
    out.flags[i] |= bad;
    state[i] = kWalked;
    if (bad & kCellUnbounded) continue;  // no volume: NaN below
    std::sort(neighbours.begin(), neighbours.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    for (const auto& [j, m0] : neighbours) {
      const uint32_t lo = std::min(i, j), hi = std::max(i, j);
      // A face whose other grain is walked later in this slab is kept for it (the second walk
      // finds the same ring, so the same bits): each is measured once, not twice.
      const bool shared = !record_faces && j < n && state[j] != kElsewhere;
      if (shared && state[j] == kWalked) {
        uint32_t* link = &kept_head[i];
        while (*link != kNone && kept_pool[*link].from != j) link = &kept_pool[*link].next;
        if (*link != kNone) {
          const uint32_t e = *link;
          power_face::add_to_cell(out, end_of(i), end_of(j), kept_pool[e].face);
          *link = kept_pool[e].next;
          kept_pool[e].next = kept_free;
          kept_free = e;
          continue;
        }
      }
      // The ring around edge (i, j), each cell keyed by its two other sites (low, high).
      keyed.clear();
      const Cell c0 = cells[m0];
      const int ia = c0->index(v);
      int ja = 0;
      while (c0->vertex(ja) == v || c0->vertex(ja)->info() != j) ++ja;
      auto cc = rt.incident_cells(c0, ia, ja), done = cc;
      do {
        const Cell h = cc;  // finite: a grain with an infinite cell was left above
        uint32_t other[2], k = 0;
        for (int a = 0; a < 4; ++a) {
          const Vertex u = h->vertex(a);
          if (u != v && u->info() != j) other[k++] = u->info();
        }
        const uint32_t lo = std::min(other[0], other[1]), hi = std::max(other[0], other[1]);
        if (h->info().walk != walk) throw std::logic_error("power_cells: a ring cell is not among the grain's cells");
        keyed.emplace_back(uint64_t(lo) << 32 | hi, size_t(h->info().position));
      } while (++cc != done);
      const size_t m = keyed.size();
      size_t first = 0;
      for (size_t k = 1; k < m; ++k)
        if (keyed[k].first < keyed[first].first) first = k;
      const bool forward = keyed[(first + 1) % m].first < keyed[(first + m - 1) % m].first;
      ring.clear();
      for (size_t k = 0; k < m; ++k) ring.push_back(centre[keyed[forward ? (first + k) % m : (first + m - k) % m].second]);
      const power_face::Measure f = power_face::measure(end_of(lo), end_of(hi), ring);
      if (shared && state[j] == kToWalk) {
        uint32_t e = kept_free;
        if (e != kNone) {
          kept_free = kept_pool[e].next;
        } else {
          e = static_cast<uint32_t>(kept_pool.size());
          kept_pool.emplace_back();
        }
        kept_pool[e] = {i, kept_head[j], f};
        kept_head[j] = e;
      }
      // only grain i's entries: each grain is written by the one slab that holds it
      power_face::add_to_cell(out, end_of(i), end_of(j), f);
      if (record_faces && (j >= n || i < j)) record_face(recorded, sites, i, j, ring, f.area);
    }
  }
  return true;
}

size_t thread_count() {
#ifdef CGAL_LINKED_WITH_TBB
  return size_t(std::max(1, tbb::this_task_arena::max_concurrency()));
#else
  return 1;
#endif
}

}  // namespace

PowerCells power_cells(const PowerSites& sites, const VertexFlags& vertex_flags, bool record_faces) {
  const size_t n = sites.n_real;
  PowerCells out;
  out.volume.assign(n, 0.0);
  out.faces.assign(n, 0);
  out.flags.assign(n, kCellHidden);
  if (n == 0) return out;
  const SlabPlan plan = plan_slabs(sites, std::clamp<size_t>(n / kMinSlabGrains, 1, thread_count()));
  std::vector<PowerCells> recorded(plan.slabs.size());
  const auto one = [&](size_t k) {
    const double extent = plan.site_max - plan.site_min;
    // Two largest diameters, doubled until every cell closes (at the latest when all sites are in).
    for (double halo = std::max(4 * std::sqrt(std::max(plan.w_max, 0.0)), 1e-6 * extent);; halo *= 2) {
      if (slab_cells(sites, plan, plan.slabs[k], halo, vertex_flags, record_faces, out, recorded[k])) return;
      if (!(halo <= 2 * extent)) throw std::logic_error("power_cells: a slab did not close with every site in it");
    }
  };
#ifdef CGAL_LINKED_WITH_TBB
  tbb::parallel_for(size_t{0}, plan.slabs.size(), one, tbb::simple_partitioner());
#else
  for (size_t k = 0; k < plan.slabs.size(); ++k) one(k);
#endif
  if (record_faces) {  // the slabs' faces in grain order (each grain's own are in the order of j)
    std::vector<std::pair<const CellFace*, const PowerCells*>> faces;
    for (const PowerCells& r : recorded)
      for (const CellFace& f : r.face_list) faces.emplace_back(&f, &r);
    std::stable_sort(faces.begin(), faces.end(), [](const auto& a, const auto& b) { return a.first->grain < b.first->grain; });
    for (const auto& [f, r] : faces) {
      out.face_list.push_back(*f);
      out.face_list.back().first_vertex = static_cast<uint32_t>(out.face_vertices.size());
      const auto first = r->face_vertices.begin() + f->first_vertex;
      out.face_vertices.insert(out.face_vertices.end(), first, first + f->n_vertices);
    }
  }
  for (size_t i = 0; i < n; ++i)
    if (out.flags[i] & (kCellUnbounded | kCellHidden))
      out.volume[i] = std::numeric_limits<double>::quiet_NaN();
  return out;
}

}  // namespace gk
