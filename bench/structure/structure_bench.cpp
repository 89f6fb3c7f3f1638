// The structure stage on jittered FCC packings, phase by phase: analyse_structure (the one
// neighbour query, the checks, the radical cells, the bond order S6, the per-grain fields),
// then STRUCTURE.h5 written and phi_V / S6 mapped as `structure analyse` and `structure map`
// do. Each size runs in a child process, so its peak resident memory and CPU time are its own.
// Up to 2e5 grains it computes the radical cells twice in one process and fails unless the
// volumes are the same bits. At 10^6 grains it runs three times and prints whether issue 21's
// goal is met by the median: analyse_structure (the one neighbour query, the cells, S6) at most
// 10 s wall on 2 cores (issue 13's was 20 s) and the children's largest peak below 1.5 GiB. Wall
// times depend on the machine's load (printed).
#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "gk/elapsed.hpp"
#include "gk/grid_map.hpp"
#include "gk/lattice.hpp"
#include "gk/provenance.hpp"
#include "gk/statistics.hpp"
#include "gk/structure.hpp"
#include "gk/structure_io.hpp"
#include "gk/voronoi.hpp"

namespace {

using Clock = std::chrono::steady_clock;

constexpr double kGoalSeconds = 10, kGoalMiB = 1.5 * 1024;  // issue 21
constexpr size_t kGoalGrains = 1000000;
constexpr int kGoalRuns = 3;  // the verdict takes the median: one run says more about the machine's hour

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

// CPU seconds of all threads of this process so far: on a loaded machine the wall times of a
// niced bench say more about the load than about the code.
double process_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}

// The columns a child prints (the parent adds CPU, memory and the verdict).
const char* kHeader = "%10s %6s %6s %7s %6s %6s %8s %6s %6s %8s %8s %9s  %s\n";

// Child: one size. Prints one row of phase times (s), and its analyse and stage wall times on
// fd 3 for the parent.
int run_case(size_t n, const std::string& dir) {
  const gk::Snapshot s = jittered_fcc(n);
  gk::StructurePhases ph;
  const double cpu0 = process_cpu_seconds();
  const gk::StructureResult r = gk::analyse_structure(s, {}, "bench", &ph);
  const double analyse_cpu = process_cpu_seconds() - cpu0;

  auto t0 = Clock::now();
  const std::string out = dir + "/structure.h5";
  gk::write_structure(out, s, r, gk::make_provenance("structure_bench", ""), "bench", "0");
  const double t_write = gk::seconds_since(t0);

  t0 = Clock::now();
  const gk::MapGrid grid = gk::make_map_grid(s.container, gk::mean_diameter(s.radius));
  std::vector<gk::FieldMap> maps;
  maps.push_back(gk::bin_field(grid, s.container, s.position, r.grains.phi_v, {}, "phi_V"));
  maps.push_back(gk::bin_field(grid, s.container, s.position, gk::as_doubles(r.grains.s6), {}, "S6"));
  gk::write_maps_h5(dir + "/map.h5", grid, maps, gk::make_provenance("structure_bench", ""));
  const double t_maps = gk::seconds_since(t0);

  const double stage = ph.total + t_write + t_maps;
  // Up to 2e5 grains the radical cells are computed a second time in this process: the volumes
  // must be the same bits (1: identical, 0: not, -1: not checked at this size).
  int same_bits = -1;
  if (s.size() <= 200000) {
    const gk::PowerCells again = gk::radical_cells(s, gk::StructureOptions{}.image_depth_diameters);
    same_bits = again.volume.size() == r.grains.volume.size() &&
                std::memcmp(again.volume.data(), r.grains.volume.data(), again.volume.size() * sizeof(double)) == 0;
  }
  std::printf("%10zu %6.2f %6.2f %7.2f %6.2f %6.2f %8.2f %6.2f %6.2f %8.2f", s.size(), ph.neighbours,
              ph.checks, ph.cells, ph.bond_order, ph.per_grain, ph.total, t_write, t_maps, stage);
  std::fflush(stdout);
  const std::string report = fmt::format("{} {:.6f} {:.6f} {:.6f} {}\n", s.size(), ph.total, stage, analyse_cpu, same_bits);
  return write(3, report.data(), report.size()) == ssize_t(report.size()) ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"structure stage (analyse, write, map) on jittered FCC packings: phase times and peak memory"};
  std::vector<size_t> sizes{100000, 1000000};
  app.add_option("sizes", sizes, "grain counts (default 100000 1000000)")->check(CLI::PositiveNumber);
  CLI11_PARSE(app, argc, argv);

  double load[1] = {0};
  getloadavg(load, 1);
  std::printf("load average %.2f on %u cores at the start (wall times grow with it; CPU does not)\n", load[0],
              std::thread::hardware_concurrency());
  std::printf("phases in s; stage = analyse + write "
              "+ maps; CPU (user + sys) and peak of the whole child, packing generation included\n");
  std::printf(kHeader, "grains", "nbrs", "checks", "cells", "S6", "grain", "analyse", "write", "maps", "stage",
              "CPU", "peak/MiB", "goal (10^6 grains: analyse <= 10 s, peak < 1.5 GiB)");
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / fmt::format("structure_bench.{}", getpid());
  std::filesystem::create_directories(dir);
  int rc = 0;
  std::string bits;  // the bit-identity lines of the sizes that check it
  std::string goal = "goal: at most 10 s and below 1.5 GiB at 10^6 grains: not measured (no size >= 10^6)";
  for (size_t n : sizes) {
    std::vector<double> analyse_runs, cpu_runs, stage_runs;
    double peak_max = 0;
    size_t grains = 0;
    for (int run = 0; run < (n >= kGoalGrains ? kGoalRuns : 1); ++run) {
      std::fflush(stdout);
      int fd[2];
      if (pipe(fd) != 0) return 1;
      const pid_t pid = fork();
      if (pid == 0) {
        close(fd[0]);
        dup2(fd[1], 3);
        _exit(run_case(n, dir.string()));
      }
      close(fd[1]);
      char buf[256] = {};
      const ssize_t got = read(fd[0], buf, sizeof buf - 1);
      close(fd[0]);
      int status = 0;
      rusage ru{};
      wait4(pid, &status, 0, &ru);
      if (!WIFEXITED(status) || WEXITSTATUS(status) != 0 || got <= 0) {
        std::printf("\nsize %zu failed\n", n);
        rc = 1;
        break;
      }
      double analyse = 0, stage = 0, analyse_cpu = 0;
      int same_bits = -1;
      std::sscanf(buf, "%zu %lf %lf %lf %d", &grains, &analyse, &stage, &analyse_cpu, &same_bits);
      if (same_bits >= 0) {
        bits = fmt::format("{}two calls of the radical cells in one process ({} grains): volumes {}\n", bits, grains,
                           same_bits ? "bit-identical" : "NOT bit-identical");
        if (!same_bits) rc = 1;
      }
      const double cpu = ru.ru_utime.tv_sec + 1e-6 * ru.ru_utime.tv_usec + ru.ru_stime.tv_sec + 1e-6 * ru.ru_stime.tv_usec;
      const double peak = ru.ru_maxrss / 1024.0;
      analyse_runs.push_back(analyse);
      cpu_runs.push_back(analyse_cpu);
      stage_runs.push_back(stage);
      peak_max = std::max(peak_max, peak);
      std::printf(" %8.2f %9.0f  %s\n", cpu, peak, grains >= kGoalGrains ? fmt::format("run {} of {}", run + 1, kGoalRuns).c_str() : "-");
    }
    if (rc != 0) break;
    if (grains >= kGoalGrains) {
      const auto median = [](std::vector<double> v) {
        std::sort(v.begin(), v.end());
        return v[v.size() / 2];
      };
      const double analyse = median(analyse_runs), analyse_cpu = median(cpu_runs), stage = median(stage_runs);
      const bool time_ok = analyse <= kGoalSeconds, memory_ok = peak_max < kGoalMiB;
      goal = fmt::format(
          "goal: at most 10 s ({}: analyse {:.2f} s wall, median of {} ({}); {:.2f} s CPU of all threads; stage {:.2f} s), "
          "below 1.5 GiB ({}: largest peak {:.3f} GiB)",
          time_ok ? "met" : "NOT met", analyse, analyse_runs.size(), fmt::format("{:.2f}", fmt::join(analyse_runs, ", ")),
          analyse_cpu, stage, memory_ok ? "met" : "NOT met", peak_max / 1024);
    }
  }
  double load_end[1] = {0};
  getloadavg(load_end, 1);
  std::printf("load average %.2f at the end\n%s%s\n", load_end[0], bits.c_str(), goal.c_str());
  std::filesystem::remove_all(dir);
  return rc;
}
