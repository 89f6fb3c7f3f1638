// thermal_bench: the thermal stage on a real 5000-grain packing and on synthetic packings of
// 1e5 and 1e6 grains (the 20000-grain box packing tiled), for each solver and for explicit
// time stepping. Each case runs in a child process so its peak memory is its own.
#include <fmt/core.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "gk/import.hpp"
#include "gk/network.hpp"
#include "gk/packing.hpp"
#include "gk/thermal_solve.hpp"

namespace {

using clk = std::chrono::steady_clock;
double since(clk::time_point t) { return std::chrono::duration<double>(clk::now() - t).count(); }

struct Row {
  double build = 0, analyse = 0, factor = 0, solve = 0, total = 0, keff = 0, balance = 0;
  long steps = 0;
  double peak_mb = 0;
  int iterations = 0;
  bool capped = false;
};

gk::Snapshot d40() {
  auto s = gk::read_liggghts_dump("data/external/D40_glass_E5MPa_10kPa.dump").front();
  s.container = gk::Container::cylinder(0, 0, 0.020, 0, 0.0410900972);
  s.dem = {"glass", 5e6, 0.24};
  return s;
}

// The 20000-grain box packing repeated tx x ty x tz times (seams touch, as its grains touch
// the box walls and plates).
gk::Snapshot tiled(int tx, int ty, int tz) {
  auto base = gk::read_xyzr("data/external/box_1mm_pebbles_FFSN1_05.dat");
  const double w = 0.025, h = 0.0272882;
  gk::Snapshot s;
  for (int k = 0; k < tz; ++k)
    for (int j = 0; j < ty; ++j)
      for (int i = 0; i < tx; ++i)
        for (size_t g = 0; g < base.size(); ++g) {
          const auto& p = base.position[g];
          s.position.push_back({p[0] + i * w, p[1] + j * w, p[2] + k * h});
          s.radius.push_back(base.radius[g]);
          s.id.push_back(static_cast<int64_t>(s.id.size() + 1));
        }
  s.container = gk::Container::box(-0.0125, -0.0125 + tx * w, -0.0125, -0.0125 + ty * w, 0, tz * h);
  s.dem = {"Li4SiO4", 90e9, 0.24};  // stored at the real modulus: contact radii as dumped
  return s;
}

double peak_mb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss / 1024.0;
}

// Explicit Euler with equal heat capacities and the largest stable step dt = C / max_i A_ii,
// from a cold start, until |H_in - H_out| / H_in < 1e-6 (or `budget_s` runs out).
Row explicit_stepping(const gk::ThermalProblem& p, double budget_s) {
  Row row;
  auto t0 = clk::now();
  gk::ModelStats st;
  auto model = gk::make_conductance_model(p.config(), p.snapshot(), "bench");
  auto g = model->conductances(p.units(), 1e5, st);
  auto net = gk::build_reduced_network(p.snapshot().size(), p.units(), g);
  std::vector<double> vals, rhs;
  gk::assemble(net, p.units(), g, {0, 1}, vals, rhs);
  row.build = since(t0);
  const size_t n = net.unknowns();
  double dmax = 0;
  for (size_t c = 0; c < n; ++c) dmax = std::max(dmax, vals[net.col_ptr[c]]);
  const double step = 1.0 / dmax;
  std::vector<double> t(n, 0.0), r(n);
  // heat balance from the wall units
  std::vector<std::pair<int64_t, double>> top, bottom;
  for (size_t u = 0; u < p.units().size(); ++u) {
    if (!net.active[u] || !p.units()[u].is_wall()) continue;
    (p.units()[u].j == gk::kTopPlate ? top : bottom).push_back({net.unknown_of_grain[p.units()[u].i], g[u]});
  }
  auto t1 = clk::now();
  for (long it = 1;; ++it) {
    for (size_t k = 0; k < n; ++k) r[k] = rhs[k];
    for (size_t c = 0; c < n; ++c)
      for (int64_t e = net.col_ptr[c]; e < net.col_ptr[c + 1]; ++e) {
        const int64_t row_i = net.row_idx[e];
        r[row_i] -= vals[e] * t[c];
        if (row_i != static_cast<int64_t>(c)) r[c] -= vals[e] * t[row_i];
      }
    for (size_t k = 0; k < n; ++k) t[k] += step * r[k];
    if (it % 200 == 0) {
      double hin = 0, hout = 0;
      for (auto [k, gk_] : top) hin += gk_ * (1 - t[k]);
      for (auto [k, gk_] : bottom) hout += gk_ * t[k];
      row.balance = std::abs(hin - hout) / hin;
      row.steps = it;
      if (row.balance < 1e-6) {
        row.keff = hin * p.snapshot().container.height() / p.snapshot().container.cross_section();
        break;
      }
      if (since(t1) > budget_s) {
        row.capped = true;
        break;
      }
    }
  }
  row.solve = since(t1);
  row.total = row.build + row.solve;
  return row;
}

Row direct(const gk::Snapshot& s, const std::string& solver) {
  Row row;
  auto t0 = clk::now();
  auto cfg = gk::load_thermal_config("", {"solver.name=" + solver, "material.name=SiO2"}, gk::default_database_dir());
  gk::ThermalProblem p(s, cfg, "bench");
  auto r = p.solve({1e5}).front();
  row.total = since(t0);
  row.build = r.build_s;
  row.analyse = r.timings.analyse_s;
  row.factor = r.timings.factorize_s;
  row.solve = r.timings.solve_s;
  row.keff = r.k_eff_flux;
  row.balance = r.heat_balance;
  row.iterations = r.timings.iterations;
  return row;
}

// Runs `f` in a child; the child's Row (with its own peak memory) comes back through a pipe.
template <class F>
Row in_child(F f) {
  int fd[2];
  if (pipe(fd) != 0) return {};
  pid_t pid = fork();
  if (pid == 0) {
    close(fd[0]);
    Row r = f();
    r.peak_mb = peak_mb();
    (void)!write(fd[1], &r, sizeof r);
    _exit(0);
  }
  close(fd[1]);
  Row r{};
  if (read(fd[0], &r, sizeof r) != sizeof r) r.total = NAN;
  close(fd[0]);
  waitpid(pid, nullptr, 0);
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  bool quick = argc > 1 && std::strcmp(argv[1], "--quick") == 0;
  struct Case { std::string name; gk::Snapshot s; double explicit_budget; };
  std::vector<Case> cases;
  cases.push_back({"D40 dump, 5000", d40(), 120});
  cases.push_back({"tiled box, 1e5", tiled(5, 1, 1), 120});
  if (!quick) cases.push_back({"tiled box, 1e6", tiled(5, 5, 2), 60});
  fmt::print("thermal_bench: SiO2 in helium at 1e5 Pa, modified-bob, hertz radii as stored\n");
  fmt::print("{:<18} {:>8} {:>9} {:>9} {:>9} {:>9} {:>9} {:>9} {:>8} {:>10} {:>9} {:>8}\n", "packing", "solver",
             "build/s", "analyse/s", "factor/s", "solve/s", "total/s", "peak/MB", "iters", "k_eff", "balance", "vs exp.");
  for (auto& c : cases) {
    Row rows[3];
    const char* names[3] = {"cholmod", "amg", "explicit"};
    rows[0] = in_child([&] { return direct(c.s, "cholmod"); });
    rows[1] = in_child([&] { return direct(c.s, "amg"); });
    rows[2] = in_child([&] {
      auto cfg = gk::load_thermal_config("", {"material.name=SiO2"}, gk::default_database_dir());
      gk::ThermalProblem p(c.s, cfg, "bench");
      return explicit_stepping(p, c.explicit_budget);
    });
    for (int k = 0; k < 3; ++k) {
      const Row& r = rows[k];
      std::string ratio = k < 2 ? fmt::format("{:.0f}x", rows[2].total / r.total) : "1x";
      if (rows[2].capped && k < 2) ratio = ">" + ratio;
      std::string iters = k == 2 ? fmt::format("{}{}", r.steps, r.capped ? "+" : "") : std::to_string(r.iterations);
      fmt::print("{:<18} {:>8} {:>9.3f} {:>9.3f} {:>9.3f} {:>9.3f} {:>9.3f} {:>9.0f} {:>8} {:>10.6f} {:>9.1e} {:>8}\n",
                 c.name, names[k], r.build, r.analyse, r.factor, r.solve, r.total, r.peak_mb, iters, r.keff,
                 r.balance, ratio);
    }
  }
  fmt::print("explicit: steps at the largest stable step (dt = C / max A_ii), '+' = stopped at the time budget\n");
  return 0;
}
