// Times radical cells in a periodic cube, by explicit periodic copies (radical_cells) and by
// CGAL's periodic triangulation (P3RT3, the cross-check), against the same grains between walls:
// jittered FCC, then as many uniformly random centres, for every size asked. The ratio
// P3RT3 / images is why radical_cells takes explicit copies.
// Not a test: run `build/bench/structure/periodic_cells_bench [cells per side ...]` (default
// 14 19 24 29: 10 976 to 97 556 grains).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "gk/elapsed.hpp"
#include "gk/voronoi.hpp"
#include "gk/voronoi_periodic.hpp"

namespace {

// n^3 FCC cells of touching 1 mm grains spread by a 10 % gap, centres moved by up to 5 % of r.
gk::Snapshot periodic_fcc(int n) {
  const double r = 1e-3, a = std::sqrt(2.0) * 2.1 * r;
  const double basis[4][3] = {{0, 0, 0}, {.5, .5, 0}, {.5, 0, .5}, {0, .5, .5}};
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(-0.05 * r, 0.05 * r);
  gk::Snapshot s;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k)
        for (const auto& b : basis) {
          s.position.push_back({(i + b[0] + .25) * a + u(rng), (j + b[1] + .25) * a + u(rng),
                                (k + b[2] + .25) * a + u(rng)});
          s.radius.push_back(r);
        }
  s.container = gk::Domain::periodic_box(0, n * a, 0, n * a, 0, n * a);
  return s;
}

// As many centres as `s` has, uniformly random in its box (overlapping grains: a Poisson set).
gk::Snapshot uniform(gk::Snapshot s) {
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> u(0, s.container.x_max);
  for (auto& p : s.position) p = {u(rng), u(rng), u(rng)};
  return s;
}

// Seconds to compute the cells, and the summed volume of the finite ones.
template <class F>
std::pair<double, double> timed(F f) {
  const auto t0 = std::chrono::steady_clock::now();
  const gk::PowerCells c = f();
  const double seconds = gk::seconds_since(t0);
  double total = 0;
  for (double v : c.volume) total += std::isfinite(v) ? v : 0;
  return {seconds, total};
}

// One row: the three timings, the ratio, and how far each periodic route's cells are from
// tiling the box.
double run(const char* set, const gk::Snapshot& s) {
  const gk::Domain& c = s.container;
  const gk::Domain walled = gk::Domain::box(c.x_min, c.x_max, c.y_min, c.y_max, c.z_bottom, c.z_top);
  const auto walls = timed([&] { return gk::radical_cells(walled, s.position, s.radius); });
  const auto p3 = timed([&] { return gk::periodic_cube_radical_cells(c, s.position, s.radius); });
  const auto images = timed([&] { return gk::radical_cells(c, s.position, s.radius); });
  const double ratio = p3.first / images.first;
  std::printf("%8zu %-8s %8.2f %8.2f %8.2f %8.2f %10.1e %10.1e\n", s.size(), set, walls.first, p3.first,
              images.first, ratio, p3.second / c.volume() - 1, images.second / c.volume() - 1);
  std::fflush(stdout);
  return ratio;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<int> sides;
  for (int a = 1; a < argc; ++a) sides.push_back(std::atoi(argv[a]));
  if (sides.empty()) sides = {14, 19, 24, 29};
  double load[1] = {0};
  getloadavg(load, 1);
  std::printf("load average %.2f at the start; times in s, ratio = P3RT3 / images\n", load[0]);
  std::printf("%8s %-8s %8s %8s %8s %8s %10s %10s\n", "grains", "set", "walls", "P3RT3", "images", "ratio",
              "tiling P3", "tiling img");
  double ratio_min = 1e300, ratio_max = 0;
  for (int n : sides) {
    const gk::Snapshot s = periodic_fcc(n);
    for (double r : {run("fcc", s), run("uniform", uniform(s))})
      ratio_min = std::min(ratio_min, r), ratio_max = std::max(ratio_max, r);
  }
  double load_end[1] = {0};
  getloadavg(load_end, 1);
  std::printf("load average %.2f at the end\n", load_end[0]);
  std::printf("P3RT3 / images between %.2f and %.2f: %s\n", ratio_min, ratio_max,
              ratio_min > 1 ? "images faster for every size (radical_cells takes them)"
                            : "P3RT3 faster for some size: revisit radical_cells");
  return 0;
}
