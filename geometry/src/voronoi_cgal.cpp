// Power cells from a 3-D regular triangulation (CGAL; the periodic one: voronoi_periodic_cgal.cpp).
// The triangulation is built in parallel (TBB) when CGAL is linked with it; its storage order
// then changes from run to run, so nothing below depends on it: every cell's power centre is
// computed from its vertices in site order, every face's ring starts and turns by site indices,
// and every grain sums its faces in the order of the other site's index. The volumes are thus
// the same bits for any thread count and any run.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Regular_triangulation_3.h>
#include <CGAL/Regular_triangulation_cell_base_3.h>
#include <CGAL/Regular_triangulation_vertex_base_3.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>
#ifdef CGAL_LINKED_WITH_TBB
#include <tbb/parallel_for.h>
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

#ifdef CGAL_LINKED_WITH_TBB
using Concurrency = CGAL::Parallel_tag;
#else
using Concurrency = CGAL::Sequential_tag;
#endif
using Vb0 = CGAL::Regular_triangulation_vertex_base_3<K>;
using Vb = CGAL::Triangulation_vertex_base_with_info_3<uint32_t, K, Vb0>;
// No cell info: a grain computes the power centres of its own cells (each is then computed by each
// of its four vertices, in the same way, so to the same bits), which keeps the triangulation
// small and every grain's work in cells it has just read.
using Cb = CGAL::Regular_triangulation_cell_base_3<K, CGAL::Triangulation_cell_base_3<K>,
                                                   CGAL::Discard_hidden_points>;
using Tds = CGAL::Triangulation_data_structure_3<Vb, Cb, Concurrency>;
using Regular = CGAL::Regular_triangulation_3<K, Tds>;
using Cell = Regular::Cell_handle;
using Vertex = Regular::Vertex_handle;

// Grains per task of the per-grain loops: a fixed split, so the face list comes out in grain order.
constexpr size_t kChunk = 2048;

template <class Body>  // body(begin, end) over [0, n) in chunks of kChunk, in parallel when TBB is there
void for_chunks(size_t n, Body body) {
  const size_t chunks = (n + kChunk - 1) / kChunk;
  const auto one = [&](size_t k) { body(k * kChunk, std::min(n, (k + 1) * kChunk)); };
#ifdef CGAL_LINKED_WITH_TBB
  tbb::parallel_for(size_t{0}, chunks, one);
#else
  for (size_t k = 0; k < chunks; ++k) one(k);
#endif
}

// Positions of cells in one grain's list, by address: an open-addressing table whose slots carry
// the stamp of the grain that wrote them, so starting the next grain clears nothing. Replaces a
// linear search of the list (a seventh of the walk's time at 10^6 grains).
class CellIndex {
 public:
  void reset() {
    if (++stamp_ == 0) {  // wrapped: old stamps could match again
      std::fill(slots_.begin(), slots_.end(), Slot{});
      stamp_ = 1;
    }
    size_ = 0;
  }
  // The position of c, inserting it at `position` when it is not there; `inserted` tells which.
  uint32_t find_or_insert(const void* c, uint32_t position, bool& inserted) {
    if (2 * (size_ + 1) > slots_.size()) grow();
    Slot& s = probe(c);
    inserted = s.stamp != stamp_;
    if (inserted) {
      s = {c, position, stamp_};
      ++size_;
    }
    return s.position;
  }
  uint32_t find(const void* c) {
    const Slot& s = probe(c);
    if (s.stamp != stamp_) throw std::logic_error("power_cells: a ring cell is not among the grain's cells");
    return s.position;
  }

 private:
  struct Slot {
    const void* key = nullptr;
    uint32_t position = 0, stamp = 0;
  };
  Slot& probe(const void* c) {
    const size_t mask = slots_.size() - 1;
    size_t h = (reinterpret_cast<uintptr_t>(c) >> 4) * 0x9E3779B97F4A7C15ull >> 20;
    while (true) {
      Slot& s = slots_[h & mask];
      if (s.stamp != stamp_ || s.key == c) return s;
      ++h;
    }
  }
  void grow() {
    std::vector<Slot> old;
    old.swap(slots_);
    slots_.assign(std::max<size_t>(64, 2 * old.size()), Slot{});
    for (const Slot& s : old)
      if (s.stamp == stamp_) probe(s.key) = s;
  }
  std::vector<Slot> slots_;
  uint32_t stamp_ = 0;
  size_t size_ = 0;
};

// The cells around vertex v (a breadth-first walk over the cells that share a face with v),
// each indexed by its position in `cells`.
void incident_cells(Vertex v, std::vector<Cell>& cells, CellIndex& index) {
  cells.clear();
  index.reset();
  bool inserted = false;
  cells.push_back(v->cell());
  index.find_or_insert(&*v->cell(), 0, inserted);
  for (size_t k = 0; k < cells.size(); ++k) {
    const Cell c = cells[k];
    for (int f = 0; f < 4; ++f) {
      if (c->vertex(f) == v) continue;  // the face opposite v does not hold v
      const Cell nb = c->neighbor(f);
      index.find_or_insert(&*nb, static_cast<uint32_t>(cells.size()), inserted);
      if (inserted) cells.push_back(nb);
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

}  // namespace

PowerCells power_cells(const PowerSites& sites, const VertexFlags& vertex_flags, bool record_faces) {
  const size_t n_all = sites.centre.size(), n = sites.n_real;
  std::vector<std::pair<WPoint, uint32_t>> points;
  points.reserve(n_all);
  CGAL::Bbox_3 box;
  for (size_t i = 0; i < n_all; ++i) {
    const auto& p = sites.centre[i];
    points.emplace_back(WPoint(K::Point_3(p[0], p[1], p[2]), sites.weight[i]), static_cast<uint32_t>(i));
    box += points.back().first.bbox();
  }
#ifdef CGAL_LINKED_WITH_TBB
  // The lock grid spans the sites, widened so that no axis is flat (the largest radius, or a
  // millionth of the widest extent for weightless sites).
  const double w_max = sites.weight.empty() ? 0.0 : *std::max_element(sites.weight.begin(), sites.weight.end());
  const double extent = std::max({box.xmax() - box.xmin(), box.ymax() - box.ymin(), box.zmax() - box.zmin(), 1.0});
  const double margin = std::max(std::sqrt(std::max(w_max, 0.0)), 1e-6 * extent);
  box = CGAL::Bbox_3(box.xmin() - margin, box.ymin() - margin, box.zmin() - margin, box.xmax() + margin,
                     box.ymax() + margin, box.zmax() + margin);
  Regular::Lock_data_structure locks(box, 50);
  Regular rt(points.begin(), points.end(), &locks);  // spatially sorted, parallel insertion
  rt.set_lock_data_structure(nullptr);                // read only from here on
#else
  Regular rt(points.begin(), points.end());  // spatially sorted insertion
#endif
  points.clear();
  points.shrink_to_fit();

  PowerCells out;
  out.volume.assign(n, 0.0);
  out.faces.assign(n, 0);
  out.flags.assign(n, kCellHidden);
  std::vector<Vertex> vertex_of(n, Vertex());
  for (auto v = rt.finite_vertices_begin(); v != rt.finite_vertices_end(); ++v)
    if (v->info() < n) {
      vertex_of[v->info()] = v;
      out.flags[v->info()] = 0;
    }

  // The faces of every real grain i, one per neighbour site j: the ring of power centres around
  // the edge (i, j) starts at the cell of the lowest pair of other vertices and turns towards the
  // lower of its two neighbours, and the face is measured from the lower of i and j, so both
  // grains of a face see the same area bits. i's volume sums its pyramids in the order of j.
  // Grains are visited in the triangulation's vertex order (neighbours' cells lie near each
  // other in memory), or in grain order when faces are recorded (the face list comes out in
  // grain order); no grain's result depends on the order.
  std::vector<uint32_t> visit;
  visit.reserve(n);
  if (record_faces) {
    for (uint32_t i = 0; i < n; ++i) visit.push_back(i);
  } else {
    for (auto v = rt.finite_vertices_begin(); v != rt.finite_vertices_end(); ++v)
      if (v->info() < n) visit.push_back(v->info());
  }
  const size_t first_wall = n + sites.n_periodic;
  auto end_of = [&](uint32_t k) -> power_face::End {
    return {sites.centre[k], sites.weight[k], k < n ? int64_t(k) : -1, k >= first_wall};
  };
  const auto weighted_circumcentre = rt.geom_traits().construct_weighted_circumcenter_3_object();
  const size_t chunks = (visit.size() + kChunk - 1) / kChunk;
  std::vector<PowerCells> recorded(record_faces ? chunks : 0);
  for_chunks(visit.size(), [&](size_t begin, size_t end) {
    std::vector<Cell> cells;
    CellIndex index;
    std::vector<Vec3> centre;                           // of cells[k]
    std::vector<std::pair<uint32_t, size_t>> neighbours;  // (site j, a cell holding i and j)
    std::vector<std::pair<uint64_t, size_t>> keyed;
    std::vector<Vec3> ring;
    for (size_t k_visit = begin; k_visit < end; ++k_visit) {
      const uint32_t i = visit[k_visit];
      const Vertex v = vertex_of[i];
      if (v == Vertex()) continue;  // hidden
      incident_cells(v, cells, index);
      centre.assign(cells.size(), Vec3{0, 0, 0});
      uint8_t bad = 0;
      neighbours.clear();
      for (size_t m = 0; m < cells.size(); ++m) {
        const Cell c = cells[m];
        if (rt.is_infinite(c)) {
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
        bad |= vertex_flags(centre[m], power_face::power(centre[m], {p0.x(), p0.y(), p0.z()}, p0.weight()));
        for (const Vertex u : w) {
          if (u == v) continue;
          const uint32_t j = u->info();
          if (std::none_of(neighbours.begin(), neighbours.end(), [&](const auto& e) { return e.first == j; }))
            neighbours.emplace_back(j, m);
        }
      }
      out.flags[i] |= bad;
      if (bad & kCellUnbounded) continue;  // no volume: NaN below
      std::sort(neighbours.begin(), neighbours.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
      PowerCells* rec = record_faces ? &recorded[begin / kChunk] : nullptr;
      for (const auto& [j, m0] : neighbours) {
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
          keyed.emplace_back(uint64_t(lo) << 32 | hi, size_t(index.find(&*h)));
        } while (++cc != done);
        const size_t m = keyed.size();
        size_t first = 0;
        for (size_t k = 1; k < m; ++k)
          if (keyed[k].first < keyed[first].first) first = k;
        const bool forward = keyed[(first + 1) % m].first < keyed[(first + m - 1) % m].first;
        ring.clear();
        for (size_t k = 0; k < m; ++k) ring.push_back(centre[keyed[forward ? (first + k) % m : (first + m - k) % m].second]);
        const uint32_t lo = std::min<uint32_t>(uint32_t(i), j), hi = std::max<uint32_t>(uint32_t(i), j);
        const power_face::Measure f = power_face::measure(end_of(lo), end_of(hi), ring);
        // only grain i's entries: each grain is written by the one task that visits it
        power_face::add_to_cell(out, end_of(uint32_t(i)), end_of(j), f);
        if (rec && (j >= n || i < j)) record_face(*rec, sites, uint32_t(i), j, ring, f.area);
      }
    }
  });
  if (record_faces)
    for (PowerCells& r : recorded) {
      const uint32_t offset = static_cast<uint32_t>(out.face_vertices.size());
      for (CellFace& f : r.face_list) f.first_vertex += offset;
      out.face_list.insert(out.face_list.end(), r.face_list.begin(), r.face_list.end());
      out.face_vertices.insert(out.face_vertices.end(), r.face_vertices.begin(), r.face_vertices.end());
    }
  for (size_t i = 0; i < n; ++i)
    if (out.flags[i] & (kCellUnbounded | kCellHidden))
      out.volume[i] = std::numeric_limits<double>::quiet_NaN();
  return out;
}

}  // namespace gk
