// Times periodic radical cells (CGAL periodic triangulation and explicit images) against the
// walled radical_cells on the same grains: jittered FCC, then as many uniformly random centres.
// Not a test: run `build/bench/structure/periodic_cells_bench [cells per side]` (default 29:
// 97 556 grains).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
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
  s.container = gk::Container::box(0, n * a, 0, n * a, 0, n * a);
  return s;
}

// As many centres as `s` has, uniformly random in its box (overlapping grains: a Poisson set).
gk::Snapshot uniform(gk::Snapshot s) {
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> u(0, s.container.x_max);
  for (auto& p : s.position) p = {u(rng), u(rng), u(rng)};
  return s;
}

template <class F>
void time(const char* what, F f) {
  const auto t0 = std::chrono::steady_clock::now();
  const gk::PowerCells c = f();
  double total = 0;
  for (double v : c.volume) total += std::isfinite(v) ? v : 0;
  std::printf("%-34s %8.2f s   sum of volumes %.12g m^3\n", what, gk::seconds_since(t0), total);
  std::fflush(stdout);
}

}  // namespace

void run(const gk::Snapshot& s) {
  const gk::Container& c = s.container;
  std::printf("%zu grains, box volume %.12g m^3\n", s.size(), c.volume());
  gk::PeriodicBox box;
  box.hi = {c.x_max, c.y_max, c.z_top};
  time("radical_cells (walls)", [&] { return gk::radical_cells(s); });
  time("periodic, CGAL P3RT3", [&] {
    return gk::periodic_radical_cells(s.position, s.radius, box, 3.0, gk::PeriodicRoute::Periodic);
  });
  time("periodic, explicit images", [&] {
    return gk::periodic_radical_cells(s.position, s.radius, box, 3.0, gk::PeriodicRoute::Images);
  });
  box.periodic = {true, true, false};
  time("lateral periodic + plates, images", [&] {
    return gk::periodic_radical_cells(s.position, s.radius, box, 3.0, gk::PeriodicRoute::Auto);
  });
}

int main(int argc, char** argv) {
  const gk::Snapshot s = periodic_fcc(argc > 1 ? std::atoi(argv[1]) : 29);
  run(s);
  run(uniform(s));
  return 0;
}
