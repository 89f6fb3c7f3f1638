// The AMG module's renumbering of a scattered unknown order (gk/unknown_order.hpp), on graphs
// whose best order is known: a path, a 3-D grid, and parts that do not touch.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <numeric>
#include <random>
#include <vector>

#include "gk/unknown_order.hpp"

namespace {

// The lower triangle (diagonal included) of a graph Laplacian on n nodes with these edges.
gk::SymmetricLower laplacian(int64_t n, const std::vector<std::pair<int64_t, int64_t>>& edges) {
  std::vector<Eigen::Triplet<double, int64_t>> t;
  for (int64_t k = 0; k < n; ++k) t.emplace_back(k, k, 1.0);
  for (const auto& [a, b] : edges) t.emplace_back(std::max(a, b), std::min(a, b), -1.0);
  gk::SymmetricLower m(n, n);
  m.setFromTriplets(t.begin(), t.end());
  return m;
}

// Node u of the shuffled graph is node order[u] of the original.
std::vector<std::pair<int64_t, int64_t>> relabelled(const std::vector<std::pair<int64_t, int64_t>>& edges,
                                                    const std::vector<int64_t>& label) {
  std::vector<std::pair<int64_t, int64_t>> out;
  for (const auto& [a, b] : edges) out.push_back({label[a], label[b]});
  return out;
}

std::vector<int64_t> shuffled_labels(int64_t n, uint64_t seed) {
  std::vector<int64_t> label(n);
  std::iota(label.begin(), label.end(), 0);
  std::shuffle(label.begin(), label.end(), std::mt19937_64(seed));
  return label;
}

bool is_permutation_of_all(std::vector<int64_t> p) {
  std::sort(p.begin(), p.end());
  for (size_t k = 0; k < p.size(); ++k)
    if (p[k] != static_cast<int64_t>(k)) return false;
  return true;
}

std::vector<std::pair<int64_t, int64_t>> grid_edges(int nx, int ny, int nz) {
  std::vector<std::pair<int64_t, int64_t>> e;
  const auto id = [&](int x, int y, int z) { return (static_cast<int64_t>(z) * ny + y) * nx + x; };
  for (int z = 0; z < nz; ++z)
    for (int y = 0; y < ny; ++y)
      for (int x = 0; x < nx; ++x) {
        if (x + 1 < nx) e.push_back({id(x, y, z), id(x + 1, y, z)});
        if (y + 1 < ny) e.push_back({id(x, y, z), id(x, y + 1, z)});
        if (z + 1 < nz) e.push_back({id(x, y, z), id(x, y, z + 1)});
      }
  return e;
}

TEST(UnknownOrder, AShuffledPathComesOutAsAPath) {
  constexpr int64_t n = 5000;
  std::vector<std::pair<int64_t, int64_t>> path;
  for (int64_t k = 0; k + 1 < n; ++k) path.push_back({k, k + 1});
  EXPECT_FALSE(gk::order_is_scattered(laplacian(n, path)));  // every coupling joins neighbours
  const auto edges = relabelled(path, shuffled_labels(n, 7));
  const gk::SymmetricLower a = laplacian(n, edges);
  EXPECT_TRUE(gk::order_is_scattered(a));
  const std::vector<int64_t> p = gk::breadth_first_numbering(a);
  ASSERT_EQ(p.size(), static_cast<size_t>(n));
  EXPECT_TRUE(is_permutation_of_all(p));
  // searched from one end, a path is numbered along itself: every edge joins consecutive numbers
  for (const auto& [u, v] : edges) EXPECT_EQ(std::abs(p[u] - p[v]), 1) << u << " " << v;
}

// A path whose every `every`-th coupling leaps 4000 nodes (over n / 16 = 1250): scattered once
// those leaps pass 5 % of the couplings.
TEST(UnknownOrder, ScatteredMeansOverFivePerCentOfCouplingsFarApart) {
  constexpr int64_t n = 20000;
  const auto leaping = [&](int every) {
    std::vector<std::pair<int64_t, int64_t>> e;
    for (int64_t k = 0; k + 1 < n; ++k) e.push_back({k, k % every == 0 ? (k + 4000) % n : k + 1});
    return laplacian(n, e);
  };
  EXPECT_FALSE(gk::order_is_scattered(leaping(50)));  // 2 %
  EXPECT_FALSE(gk::order_is_scattered(leaping(25)));  // 4 %
  EXPECT_TRUE(gk::order_is_scattered(leaping(16)));   // 6.25 %
  EXPECT_TRUE(gk::order_is_scattered(leaping(10)));   // 10 %
}

TEST(UnknownOrder, AShuffledGridGetsBackItsLocality) {
  const int nx = 20, ny = 20, nz = 40;
  const int64_t n = int64_t{nx} * ny * nz;
  const auto grid = grid_edges(nx, ny, nz);
  EXPECT_FALSE(gk::order_is_scattered(laplacian(n, grid)));  // x-fastest: couplings <= 400 apart, n/16 = 1000
  const auto edges = relabelled(grid, shuffled_labels(n, 11));
  const gk::SymmetricLower a = laplacian(n, edges);
  EXPECT_TRUE(gk::order_is_scattered(a));
  const std::vector<int64_t> p = gk::breadth_first_numbering(a);
  EXPECT_TRUE(is_permutation_of_all(p));
  // Breadth-first from a corner: fronts are diagonal planes of at most ~ 20 * 20 * 2 nodes, so
  // no edge spans more than two fronts. Two blocks (two ranks) cut few edges.
  int64_t widest = 0, cut = 0;
  for (const auto& [u, v] : edges) {
    widest = std::max(widest, std::abs(p[u] - p[v]));
    cut += (p[u] < n / 2) != (p[v] < n / 2);
  }
  EXPECT_LT(widest, 2 * 2 * nx * ny);
  EXPECT_LT(cut, 3 * nx * ny);  // a plane of the grid cuts nx * ny; the shuffled order cut half of all
  EXPECT_FALSE(gk::order_is_scattered(laplacian(n, relabelled(edges, p))));
}

TEST(UnknownOrder, EachConnectedPartGetsConsecutiveNumbers) {
  // three paths of 100 nodes, interleaved (node k belongs to path k % 3), and one lone node
  constexpr int64_t n = 301;
  std::vector<std::pair<int64_t, int64_t>> edges;
  for (int64_t k = 0; k + 3 < n - 1; ++k) edges.push_back({k, k + 3});
  const std::vector<int64_t> p = gk::breadth_first_numbering(laplacian(n, edges));
  EXPECT_TRUE(is_permutation_of_all(p));
  for (int part = 0; part < 3; ++part) {
    int64_t lo = n, hi = -1;
    for (int64_t k = part; k < n - 1; k += 3) lo = std::min(lo, p[k]), hi = std::max(hi, p[k]);
    EXPECT_EQ(hi - lo, 99) << "part " << part;  // 100 consecutive numbers
  }
  EXPECT_EQ(p[n - 1], n - 1);  // the lone node, last reached by the outer loop, last numbered
}

}  // namespace
