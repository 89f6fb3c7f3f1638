#pragma once
// The order of a network's unknowns, for the AMG module (which renumbers for hypre) and its
// tests: header-only, since that module is loaded at run time and links nothing of ours.
// Grains come in the order of their file, which may be a DEM code's insertion order, random in
// space (our packer's files are in LIGGGHTS id order). At 10^6 grains such an order made one
// rank's AMG set-up and solve 2.5x as slow, and left two ranks' row blocks sharing nearly
// every row's columns.
#include <algorithm>
#include <cstdint>
#include <vector>

#include "gk/network.hpp"

namespace gk {

// Whether the order is scattered: more than 5 % of the couplings (off-diagonal entries of the
// lower triangle `a`) join unknowns over min(65 536, n / 16) apart. Measured: the 10^6-grain
// tiled bench bed, tile after tile, 1.2 %; the same bed shuffled, 88 %; a 5000-grain bed of our
// packer, 88 %; the D40 LIGGGHTS dump in its file order (spatially sorted per process), 7 %.
inline bool order_is_scattered(const SymmetricLower& a) {
  const int64_t near = std::min<int64_t>(65536, a.cols() / 16);
  const int64_t* outer = a.outerIndexPtr();
  const int64_t* inner = a.innerIndexPtr();
  int64_t far = 0;
  for (int64_t c = 0; c < a.cols(); ++c)
    for (int64_t k = outer[c] + 1; k < outer[c + 1]; ++k) far += inner[k] - c > near;
  return far > (a.nonZeros() - a.cols()) / 20;
}

// A breadth-first numbering: new_index[u] for each unknown u, a permutation of 0..n-1. Each
// connected part gets consecutive numbers, from a far end of it (the last unknown a first
// search from its lowest unknown reaches), so that neighbours get near numbers, a block of
// consecutive numbers is a compact region, and its cut to the next block is one front.
inline std::vector<int64_t> breadth_first_numbering(const SymmetricLower& a) {
  const int64_t n = a.rows();
  const int64_t* outer = a.outerIndexPtr();
  const int64_t* inner = a.innerIndexPtr();
  // the full pattern without the diagonal, by rows
  std::vector<int64_t> start(n + 1, 0);
  for (int64_t c = 0; c < n; ++c)
    for (int64_t k = outer[c]; k < outer[c + 1]; ++k)
      if (inner[k] != c) ++start[c + 1], ++start[inner[k] + 1];
  for (int64_t r = 0; r < n; ++r) start[r + 1] += start[r];
  std::vector<int32_t> adjacent(start[n]);
  {
    std::vector<int64_t> next(start.begin(), start.end() - 1);
    for (int64_t c = 0; c < n; ++c)
      for (int64_t k = outer[c]; k < outer[c + 1]; ++k)
        if (inner[k] != c) {
          adjacent[next[c]++] = static_cast<int32_t>(inner[k]);
          adjacent[next[inner[k]]++] = static_cast<int32_t>(c);
        }
  }
  std::vector<int64_t> new_index(n, -1);
  std::vector<int32_t> queue(n);
  std::vector<uint8_t> mark(n, 0);
  // From `root`, fills queue[first ...] in search order, marking with `stamp`; returns the end.
  const auto search = [&](int32_t root, int64_t first, uint8_t stamp) {
    int64_t head = first, tail = first;
    queue[tail++] = root;
    mark[root] = stamp;
    while (head < tail) {
      const int32_t u = queue[head++];
      for (int64_t k = start[u]; k < start[u + 1]; ++k)
        if (mark[adjacent[k]] != stamp) {
          mark[adjacent[k]] = stamp;
          queue[tail++] = adjacent[k];
        }
    }
    return tail;
  };
  int64_t numbered = 0;
  for (int64_t u = 0; u < n; ++u) {
    if (mark[u]) continue;  // in a part already numbered
    const int64_t end = search(static_cast<int32_t>(u), numbered, 1);
    search(queue[end - 1], numbered, 2);  // again from the far end: the same part, in its order
    for (int64_t k = numbered; k < end; ++k) new_index[queue[k]] = k;
    numbered = end;
  }
  return new_index;
}

}  // namespace gk
