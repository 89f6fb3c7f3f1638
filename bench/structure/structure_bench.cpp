// Times radical cells (phi_V) and 12-neighbour S6 on jittered FCC packings; each size runs in
// a child process so its peak resident memory is its own.
#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include "gk/bond_order.hpp"
#include "gk/elapsed.hpp"
#include "gk/lattice.hpp"
#include "gk/neighbours.hpp"
#include "gk/voronoi.hpp"

namespace {

using Clock = std::chrono::steady_clock;

// FCC with about n grains, every centre displaced by up to 5 % of the radius.
gk::Snapshot jittered_fcc(size_t n) {
  gk::LatticeSpec spec;
  spec.kind = gk::LatticeKind::FCC;
  spec.radius = 1e-3;
  spec.gap = 0.1e-3;  // room for the jitter without overlaps
  spec.nx = spec.ny = spec.nz = int(std::lround(std::cbrt(n / 4.0)));
  gk::Snapshot s = gk::make_lattice(spec);
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(-0.05e-3, 0.05e-3);
  for (auto& p : s.position)
    for (auto& x : p) x += u(rng);
  return s;
}

// Child: one size; prints a table row (memory is added by the parent).
int run_case(size_t n) {
  const gk::Snapshot s = jittered_fcc(n);
  auto t0 = Clock::now();
  const gk::PowerCells cells = gk::radical_cells(s);
  const double t_cells = gk::seconds_since(t0);
  t0 = Clock::now();
  const gk::NeighbourTable table = gk::build_neighbours(s.container, s.position, s.radius, 0.5);
  const double t_nb = gk::seconds_since(t0);
  t0 = Clock::now();
  const gk::BondOrder bo = gk::bond_order(s.position, table, 0.7);
  const double t_s6 = t_nb + gk::seconds_since(t0);
  double phi = 0, s6 = 0;
  for (size_t i = 0; i < s.size(); ++i) {
    if (std::isfinite(cells.volume[i])) phi += 4.0 / 3.0 * M_PI * 1e-9 / cells.volume[i];
    s6 += bo.s6[i];
  }
  std::printf("%10zu %12.2f %12.2f %12.2f %12.2f %10.4f %8.3f", s.size(), t_cells, t_nb, t_s6, t_cells + t_s6,
              phi / s.size(), s6 / s.size());
  std::fflush(stdout);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"phi_V (radical cells) + S6 on jittered FCC packings: time and peak memory per size"};
  std::vector<size_t> sizes{100000, 1000000};
  app.add_option("sizes", sizes, "grain counts (default 100000 1000000)")->check(CLI::PositiveNumber);
  CLI11_PARSE(app, argc, argv);
  std::printf("%10s %12s %12s %12s %12s %10s %8s %12s %8s\n", "grains", "cells/s", "neighbours/s",
              "nb+S6/s", "total/s",
              "<phi_V>", "<S6>", "peak/MiB", "N^p");
  double prev_n = 0, prev_t = 0;
  for (size_t n : sizes) {
    std::fflush(stdout);
    const pid_t pid = fork();
    if (pid == 0) _exit(run_case(n));
    int status = 0;
    rusage ru{};
    const auto t0 = Clock::now();
    wait4(pid, &status, 0, &ru);
    const double wall = gk::seconds_since(t0);
    // Cost exponent between successive sizes (whole child, lattice generation included).
    const std::string slope = prev_n > 0 ? fmt::format("{:.2f}", std::log(wall / prev_t) / std::log(n / prev_n)) : "-";
    std::printf(" %12.0f %8s\n", ru.ru_maxrss / 1024.0, slope.c_str());
    prev_n = double(n), prev_t = wall;
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) return 1;
  }
  return 0;
}
