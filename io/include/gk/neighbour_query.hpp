#pragma once
// The one neighbour search of every stage (thermal contact units, structure neighbours and
// bond order, overlap checks): a uniform cell list over the Domain. Along periodic axes the
// cells wrap around and every displacement is the minimum image, so a pair across a periodic
// face is found like any other.
#include <algorithm>
#include <cstdint>
#include <vector>

#include "gk/domain.hpp"

namespace gk {

struct Neighbour {
  uint32_t j = 0;
  Vec3 delta{};   // p_j - p_i, minimum image
  double d2 = 0;  // |delta|^2
};

class NeighbourQuery {
 public:
  // `cell`: the search radius the grid is made for (searches up to it visit the 27 cells
  // around a grain). Positions are kept by reference: they must outlive the query.
  NeighbourQuery(const Domain& domain, const std::vector<Vec3>& position, double cell);

  size_t size() const { return p_.size(); }
  const Domain& domain() const { return domain_; }
  // Calls f(j, delta, d2) for every grain j != i with d2 <= radius^2, in cell order.
  // Throws gk::InputError when radius exceeds half a periodic length (images would be missed).
  template <class F>
  void for_each_within(size_t i, double radius, F&& f) const;
  // Grains j > i within radius, ordered by j: each pair once, in a fixed order.
  void later_within(size_t i, double radius, std::vector<Neighbour>& out) const;
  // The k nearest grains j != i, closest first, ties by smaller j (fewer if there are not k).
  // `likely_radius`: a radius that usually holds k grains (the first block covers it, so that a
  // query on cells finer than it rarely scans twice); 0: start from the 27 cells around i.
  void nearest(size_t i, size_t k, std::vector<Neighbour>& out, double likely_radius = 0) const;

 private:
  // Up to two inclusive runs of cell coordinates along one axis (a periodic run may wrap).
  struct Runs {
    int64_t lo[2], hi[2];
    int count = 0;
  };
  Runs runs(int64_t centre, int64_t reach, int axis) const;
  // f(j, delta, d2) for every grain j in the block of `reach` cells around grain i (i too),
  // delta = p_j - p_i by the minimum image: a plain difference on a walled domain, decided once
  // per block rather than per grain (the test dominated the 10^6-grain searches).
  template <class F>
  void for_each_offset(size_t i, int64_t reach, F&& f) const;
  // Every candidate of the block around grain i written to slots[0, count) by make(j, delta, d2)
  // and kept by advancing the count by keep(j, d2): no branch on the test, which no predictor
  // guesses (as a branch it dominated the 10^6-grain thermal search: 0.42 s on one thread, 0.33
  // s so). `slots` grows as needed and is never shrunk; returns the count kept.
  template <class T, class Make, class Keep>
  size_t gather(size_t i, int64_t reach, std::vector<T>& slots, Make&& make, Keep&& keep) const;
  // Cells around grain i, `reach` cells each way: f(member, its position) for every grain in them.
  template <class F>
  void for_each_in_block(size_t i, int64_t reach, F&& f) const;
  // Radius around grain i that a block of `reach` cells surely contains (infinite once the
  // block spans every axis).
  double covered_radius(size_t i, int64_t reach) const;
  int64_t coord(double x, int axis) const;
  int64_t block_reach(double radius) const;  // cells each way that hold every grain within radius
  void check_radius(double radius) const;

  const std::vector<Vec3>& p_;
  const Domain domain_;           // periodicity and minimum images: the query asks it
  Vec3 len_;                      // domain_.lengths(), once
  double cell_;                   // smallest cell width
  double lo_[3], width_[3], inv_width_[3];  // grid origin and cell widths
  int64_t n_[3];
  std::vector<int64_t> start_;     // cells in x-fastest order: members_[start_[c] .. start_[c+1])
  std::vector<uint32_t> members_;
  // members' positions in members_' order: a search reads its block's positions in a few runs,
  // however the grains are numbered (a DEM code's insertion order scatters them in memory:
  // 10^6 shuffled grains took 2.0-3.0 s to search instead of 0.6-0.7 s)
  std::vector<Vec3> member_position_;
};

// f(i, j, delta, d2) for every pair i < j within radius, in increasing (i, j).
template <class F>
void for_each_pair_within(const NeighbourQuery& q, double radius, F&& f) {
  std::vector<Neighbour> near;
  for (size_t i = 0; i < q.size(); ++i) {
    q.later_within(i, radius, near);
    for (const Neighbour& nb : near) f(i, size_t(nb.j), nb.delta, nb.d2);
  }
}

// ---- implementation of the templates ------------------------------------------------------

template <class F>
void NeighbourQuery::for_each_in_block(size_t i, int64_t reach, F&& f) const {
  const int64_t c[3] = {coord(p_[i][0], 0), coord(p_[i][1], 1), coord(p_[i][2], 2)};
  const Runs rz = runs(c[2], reach, 2), ry = runs(c[1], reach, 1), rx = runs(c[0], reach, 0);
  // Locals: f's stores could alias the members, which would reload them on every grain.
  const int64_t* start = start_.data();
  const uint32_t* members = members_.data();
  const Vec3* positions = member_position_.data();
  const int64_t nx = n_[0], ny = n_[1];
  for (int a = 0; a < rz.count; ++a)
    for (int64_t z = rz.lo[a]; z <= rz.hi[a]; ++z)
      for (int b = 0; b < ry.count; ++b)
        for (int64_t y = ry.lo[b]; y <= ry.hi[b]; ++y) {
          const int64_t row = (z * ny + y) * nx;
          for (int e = 0; e < rx.count; ++e)
            for (int64_t m = start[row + rx.lo[e]], end = start[row + rx.hi[e] + 1]; m < end; ++m)
              f(members[m], positions[m]);
        }
}

template <class F>
void NeighbourQuery::for_each_offset(size_t i, int64_t reach, F&& f) const {
  const Vec3 p = p_[i];
  const auto offset = [&f](uint32_t j, const Vec3& d) { f(j, d, d[0] * d[0] + d[1] * d[1] + d[2] * d[2]); };
  if (!domain_.any_periodic())  // the same bits as displacement() gives there
    for_each_in_block(i, reach, [&offset, p](uint32_t j, const Vec3& p_j) {
      offset(j, Vec3{p_j[0] - p[0], p_j[1] - p[1], p_j[2] - p[2]});
    });
  else
    for_each_in_block(i, reach, [&](uint32_t j, const Vec3& p_j) { offset(j, domain_.displacement(p, p_j)); });
}

template <class T, class Make, class Keep>
size_t NeighbourQuery::gather(size_t i, int64_t reach, std::vector<T>& slots, Make&& make, Keep&& keep) const {
  if (slots.empty()) slots.resize(256);
  size_t kept = 0, room = slots.size();  // locals: the loop keeps them in registers
  T* slot = slots.data();
  for_each_offset(i, reach, [&](uint32_t j, const Vec3& d, double d2) {
    if (kept == room) {
      slots.resize(room *= 2);
      slot = slots.data();
    }
    slot[kept] = make(j, d, d2);
    kept += keep(j, d2);
  });
  return kept;
}

template <class F>
void NeighbourQuery::for_each_within(size_t i, double radius, F&& f) const {
  check_radius(radius);
  const double r2 = radius * radius;
  const uint32_t self = static_cast<uint32_t>(i);
  for_each_offset(i, block_reach(radius), [&f, r2, self](uint32_t j, const Vec3& d, double d2) {
    if (d2 <= r2 && j != self) f(j, d, d2);  // the distance first: most candidates leave on it
  });
}

}  // namespace gk
