// fem_unit_bench: wall time of FEM contact units (thermal unit) and of the whole chi table
// (thermal chi-table over the paper's grid, 121 units), single process.
// `fem_unit_bench --units-only` skips the table.
#include <fmt/core.h>

#include <algorithm>
#include <chrono>
#include <cstring>

#include "gk/chi_table.hpp"
#include "gk/elapsed.hpp"
#include "gk/fem_unit.hpp"

int main(int argc, char** argv) {
  const bool units_only = argc > 1 && std::strcmp(argv[1], "--units-only") == 0;
  fmt::print("FEM contact units (converged to 0.1 %):\n");
  fmt::print("  {:32s} {:>6s} {:>9s} {:>9s} {:>10s} {:>8s} {:>8s}\n", "unit", "levels", "elements", "dofs",
             "mesh+asm s", "solve s", "total s");
  const gk::fem::UnitGeometry cases[] = {{4, 0.0477, 0}, {100, 0.01, 0}, {1e6, 0.002, 0}, {100, 0, 2e-3}, {1e6, 0, 2e-6}};
  for (const auto& g : cases) {
    const auto c = gk::fem::solve_unit_converged(g);
    double mesh = 0, solve = 0;
    for (const auto& l : c.levels) mesh += l.mesh_s, solve += l.solve_s;
    fmt::print("  {:32s} {:6d} {:9d} {:9d} {:10.2f} {:8.2f} {:8.2f}\n", g.describe(), c.levels.size(),
               c.levels.back().elements, c.levels.back().dofs, mesh, solve, c.seconds);
  }
  if (units_only) return 0;
  const auto t0 = std::chrono::steady_clock::now();
  const auto units = gk::fem::compute_chi_table(gk::fem::ChiGrid{});
  const double s = gk::seconds_since(t0);
  double slowest = 0;
  for (const auto& u : units) slowest = std::max(slowest, u.seconds);
  fmt::print("chi table: {} units in {:.1f} s ({:.2f} s per unit on average, slowest {:.2f} s; goal <= 600 s)\n",
             units.size(), s, s / units.size(), slowest);
  return 0;
}
