// thermal_bench: the thermal stage on a real 5000-grain packing and on synthetic packings of
// 1e5 and 1e6 grains (the 20000-grain box packing tiled), for each solver and for explicit
// time stepping. Each case runs in a child process so its peak memory is its own. Case "cli":
// whole-process timings of the `thermal` command against the goals of issue 21. Case
// "radiation": Monte Carlo view factors of the D40 packing (issue 20); "nonlinear": the
// operating-point solve (k(T) + radiation) against one linear solve. A case that cannot run
// is named on stderr and makes the bench exit 1.
#include <fcntl.h>
#include <fmt/core.h>
#include <omp.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "gk/elapsed.hpp"
#include "gk/import.hpp"
#include "gk/lattice.hpp"
#include "gk/linear_solver.hpp"
#include "gk/network.hpp"
#include "gk/radiation_network.hpp"
#include "gk/packing.hpp"
#include "gk/thermal_solve.hpp"
#include "gk/thermal_tensor.hpp"
#include "gk/view_factors.hpp"

namespace {

using clk = std::chrono::steady_clock;

struct Row {
  double geometry = 0, conductance = 0, pattern = 0;
  double build = 0, analyse = 0, factor = 0, solve = 0, total = 0, keff = 0, balance = 0;
  long steps = 0;
  double peak_mb = 0;
  int iterations = 0;
  bool capped = false;
  bool ok = false;  // the child ran the case to its end
};

gk::Snapshot d40() {
  auto s = gk::read_liggghts_dump("data/external/D40_glass_E5MPa_10kPa.dump").front();
  s.container = gk::Domain::cylinder(0, 0, 0.020, 0, 0.0410900972);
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
  s.container = gk::Domain::box(-0.0125, -0.0125 + tx * w, -0.0125, -0.0125 + ty * w, 0, tz * h);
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
  std::vector<double> rhs_values;
  gk::assemble(net, p.units(), g, {0, 1}, rhs_values);
  row.build = gk::seconds_since(t0);
  const Eigen::Map<const Eigen::VectorXd> rhs(rhs_values.data(), static_cast<Eigen::Index>(rhs_values.size()));
  const double step = 1.0 / net.matrix.diagonal().maxCoeff();
  Eigen::VectorXd t = Eigen::VectorXd::Zero(rhs.size());
  // heat balance from the wall units
  std::vector<std::pair<int64_t, double>> top, bottom;
  for (size_t u = 0; u < p.units().size(); ++u) {
    if (!net.active[u] || !p.units()[u].is_wall()) continue;
    (p.units()[u].j == gk::kTopPlate ? top : bottom).push_back({net.unknown_of_grain[p.units()[u].i], g[u]});
  }
  auto t1 = clk::now();
  for (long it = 1;; ++it) {
    t += step * (rhs - net.matrix.selfadjointView<Eigen::Lower>() * t);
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
      if (gk::seconds_since(t1) > budget_s) {
        row.capped = true;
        break;
      }
    }
  }
  row.solve = gk::seconds_since(t1);
  row.total = row.build + row.solve;
  return row;
}

Row direct(const gk::Snapshot& s, const std::string& solver) {
  Row row;
  auto t0 = clk::now();
  // packing.max_overlap: the soft D40 dump's overlaps reach 8 % of a diameter.
  auto cfg = gk::load_thermal_config("", {"solver.name=" + solver, "material.name=SiO2", "packing.max_overlap=0.1"},
                                     gk::default_database_dir());
  gk::ThermalProblem p(s, cfg, "bench");
  auto r = p.solve({1e5}).front();
  row.total = gk::seconds_since(t0);
  row.build = r.build_s;
  row.geometry = r.geometry_s;
  row.conductance = r.conductance_s;
  row.pattern = r.pattern_s;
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
    Row r;
    try {
      r = f();
    } catch (const std::exception& e) {
      fmt::print(stderr, "error: {}\n", e.what());
      _exit(1);
    }
    r.peak_mb = peak_mb();
    r.ok = true;
    (void)!write(fd[1], &r, sizeof r);
    _exit(0);
  }
  close(fd[1]);
  Row r{};
  if (read(fd[0], &r, sizeof r) != sizeof r) r.ok = false;  // the child threw or died: its message is on stderr
  close(fd[0]);
  waitpid(pid, nullptr, 0);
  return r;
}

// The row's fields as one line on stdout, for the process that started this one under mpirun.
void print_row_line(const Row& r) {
  fmt::print("gk_bench_row {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g} {}\n",
             r.geometry, r.conductance, r.pattern, r.build, r.analyse, r.factor, r.solve, r.total, r.keff, r.balance,
             r.peak_mb, r.iterations);
  std::fflush(stdout);
}

// Runs case `size` `solver` on `ranks` MPI ranks: `mpirun -np ranks --bind-to none` of this
// bench with --row, whose rank 0 prints the row (its peak memory: all ranks' summed).
Row in_mpirun(const std::string& size, const std::string& solver, int ranks) {
  std::error_code ec;
  const std::string self = std::filesystem::read_symlink("/proc/self/exe", ec).string();
  int fd[2];
  if (ec || pipe(fd) != 0) return {};
  const pid_t pid = fork();
  if (pid == 0) {
    close(fd[0]);
    dup2(fd[1], 1);
    if (geteuid() == 0) {  // Open MPI refuses root without these (the bench starts mpirun itself)
      setenv("OMPI_ALLOW_RUN_AS_ROOT", "1", 0);
      setenv("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1", 0);
    }
    const std::string np = std::to_string(ranks);
    execlp("mpirun", "mpirun", "-np", np.c_str(), "--bind-to", "none", self.c_str(), "--row", size.c_str(),
           solver.c_str(), static_cast<char*>(nullptr));
    fmt::print(stderr, "error: cannot run mpirun: {}\n", std::strerror(errno));
    _exit(127);
  }
  close(fd[1]);
  std::string out;
  char buf[4096];
  for (ssize_t got; (got = read(fd[0], buf, sizeof buf)) > 0;) out.append(buf, static_cast<size_t>(got));
  close(fd[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  Row r{};
  const size_t at = out.find("gk_bench_row ");
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0 || at == std::string::npos) return r;
  std::istringstream line(out.substr(at + 13));
  line >> r.geometry >> r.conductance >> r.pattern >> r.build >> r.analyse >> r.factor >> r.solve >> r.total >> r.keff >>
      r.balance >> r.peak_mb >> r.iterations;
  r.ok = static_cast<bool>(line);
  return r;
}

// Wall time of one whole command, started by fork + execv (no shell in the timing), stdout to
// /dev/null; nothing when it fails (its message is on stderr).
std::optional<double> run_s(const std::vector<std::string>& argv) {
  const auto t0 = clk::now();
  const pid_t pid = fork();
  if (pid == 0) {
    const int null = open("/dev/null", O_WRONLY);
    dup2(null, 1);
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    execv(args[0], args.data());
    fmt::print(stderr, "error: cannot run {}: {}\n", argv[0], std::strerror(errno));
    _exit(127);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) return std::nullopt;
  return gk::seconds_since(t0);
}

// Median of `repeats` runs after one untimed run (page cache, ccache-like first-run effects).
std::optional<double> median_run_s(const std::vector<std::string>& argv, int repeats) {
  std::vector<double> t;
  for (int k = 0; k <= repeats; ++k) {
    const std::optional<double> one = run_s(argv);
    if (!one) return std::nullopt;
    if (k > 0) t.push_back(*one);
  }
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

double load_average() {
  double load = NAN;
  std::ifstream("/proc/loadavg") >> load;
  return load;
}

// Issue 21's goals for whole `thermal` processes, median of 9 on 2 cores: `thermal --help` and
// `thermal solve` of the D40 packing (5000 grains, cholmod; read, solve, write HDF5/XDMF/JSON),
// made by `packer import` as in README.md. Prints each goal and whether it is met; returns the
// names of the cases that could not run.
std::vector<std::string> whole_process_cases(const std::string& thermal, const std::string& packer) {
  constexpr int kRepeats = 9;
  const std::string d40 = "/tmp/gk_bench_d40.h5";
  std::vector<std::string> failed;
  fmt::print("whole `thermal` processes (median of {}; load average {:.2f} on {} cores at the start):\n", kRepeats,
             load_average(), sysconf(_SC_NPROCESSORS_ONLN));
  struct Case {
    std::string name;
    std::vector<std::string> argv;
    double goal_s;
  };
  std::vector<Case> cases = {{"thermal --help", {thermal, "--help"}, 0.030}};
  // The D40 packing: its overlaps reach 8 % of a diameter, hence --max-overlap / max_overlap 0.1.
  const std::vector<std::string> import = {packer, "import", "data/external/D40_glass_E5MPa_10kPa.dump", "--cylinder",
                                           "0.020", "--z-bottom", "0", "--z-top", "0.0410900972", "--material", "glass",
                                           "--youngs-modulus", "5e6", "--poisson", "0.24", "--max-overlap", "0.1",
                                           "--out", d40};
  std::remove(d40.c_str());
  if (!run_s(import)) {
    fmt::print(stderr, "thermal_bench: case \"thermal solve D40\" cannot run: `{} import ... --out {}` failed\n", packer,
               d40);
    failed.push_back("thermal solve D40 (packer import)");
  } else {
    cases.push_back({"thermal solve D40 (5000 grains, cholmod; read, solve, write HDF5/XDMF/JSON)",
                     {thermal, "solve", d40, "--set", "packing.max_overlap=0.1", "--solver", "cholmod", "--out",
                      "/tmp/gk_bench_d40_result.h5", "--quiet"},
                     0.100});
  }
  for (const Case& c : cases) {
    const std::optional<double> t = median_run_s(c.argv, kRepeats);
    if (!t) {
      fmt::print(stderr, "thermal_bench: case \"{}\" cannot run: {} exited with an error (message above)\n", c.name,
                 c.argv[0]);
      failed.push_back(c.name);
      continue;
    }
    fmt::print("  {:<78} {:.3f} s; goal <= {:.3f} s: {}\n", c.name, *t, c.goal_s, *t <= c.goal_s ? "met" : "NOT met");
  }
  // Issue 19's cost goal: partitioned-bob at most twice the paper model's time, for a pressure
  // sweep and for one pressure, in the same run (ratios, not times, survive these shared machines).
  if (failed.empty() || failed.back() != "thermal solve D40 (packer import)") {
    const std::vector<std::string> single = {thermal,   "solve",   d40,     "--set", "packing.max_overlap=0.1",
                                             "--solver", "cholmod", "--out", "/tmp/gk_bench_d40_sweep.h5", "--quiet"};
    std::vector<std::string> sweep = single;  // the same with five pressures
    sweep.insert(sweep.end(), {"--pressures", "10,100,1000,10000,100000"});
    for (const auto& [name, argv] : {std::pair{"D40 5-pressure sweep", sweep}, std::pair{"D40 one pressure", single}}) {
      std::vector<std::string> partitioned = argv;
      partitioned.insert(partitioned.end(), {"--set", "model.name=partitioned-bob"});
      const std::optional<double> paper = median_run_s(argv, 3), part = median_run_s(partitioned, 3);
      if (!paper || !part) {
        fmt::print(stderr, "thermal_bench: case \"{}, partitioned-bob against modified-bob\" cannot run\n", name);
        failed.push_back(std::string(name) + " partitioned-bob");
        continue;
      }
      fmt::print("  {:<78} {:.3f} s against {:.3f} s: {:.1f}x; goal <= 2x: {}\n",
                 fmt::format("{}, partitioned-bob against modified-bob (median of 3)", name), *part, *paper,
                 *part / *paper, *part <= 2 * *paper ? "met" : "NOT met");
    }
  }
  return failed;
}

// A laterally periodic bed of 4800 grains: 10 x 10 x 12 FCC cells (24 layers) of r = 1 mm,
// centres moved by up to 10 um, radii varied by up to 2 %; the plates lie one radius beyond the
// outer layers' planes and each outer grain is moved 2 um into its plate.
gk::Snapshot lateral_bed() {
  gk::LatticeSpec spec;
  spec.kind = gk::LatticeKind::FCC;
  spec.gap = -2e-6;
  spec.nx = spec.ny = 10;
  spec.nz = 12;
  spec.periodic = true;
  gk::Snapshot s = gk::make_lattice(spec);
  const double r = spec.radius, a_nn = 2 * r + spec.gap, layer = a_nn / std::sqrt(2.0);  // (001) layers
  const double z_first = 0.5 * a_nn, z_last = z_first + (2 * spec.nz - 1) * layer;  // lattice shift a_nn / 2
  const gk::Vec3 l = s.container.lengths();
  s.container = gk::Domain::laterally_periodic_box(0, l[0], 0, l[1], z_first - r, z_last + r);
  std::mt19937_64 rng(4800);
  std::uniform_real_distribution<double> u(-1, 1);
  for (size_t i = 0; i < s.size(); ++i) {
    gk::Vec3& p = s.position[i];
    const int side = p[2] < z_first + 0.1 * r ? -1 : p[2] > z_last - 0.1 * r ? 1 : 0;
    s.radius[i] *= 1 + 0.02 * u(rng);
    p = s.container.wrap({p[0] + 1e-5 * u(rng), p[1] + 1e-5 * u(rng), p[2] + 1e-5 * u(rng)});
    if (side < 0) p[2] = s.container.z_bottom + s.radius[i] - 2e-6;
    if (side > 0) p[2] = s.container.z_top - s.radius[i] + 2e-6;
  }
  return s;
}

// The x + y jump problems (one factorisation, two right-hand sides) against the z plate problem
// on one bed, median of `repeats`: the goal is x + y < 2 z.
void lateral_tensor_case(int repeats) {
  const gk::Snapshot s = lateral_bed();
  gk::PackingFile f;  // for trying `thermal tensor` on it (no command writes such a bed yet)
  f.snapshots.push_back(s);
  gk::write_packing("/tmp/gk_bench_lateral.h5", f);
  auto cfg = gk::load_thermal_config("", {"solver.name=cholmod", "material.name=SiO2", "model.contact_radius=overlap"},
                                     gk::default_database_dir());
  const gk::ThermalProblem p(s, cfg, "bench");
  std::vector<double> jump, plate;
  gk::TensorResult r;
  for (int k = 0; k < repeats; ++k) {
    r = gk::solve_tensor(p, 1e5, "bench");
    jump.push_back(r.jump_s);
    plate.push_back(r.plate_s);
  }
  std::sort(jump.begin(), jump.end());
  std::sort(plate.begin(), plate.end());
  const double x_y = jump[jump.size() / 2], z = plate[plate.size() / 2];
  fmt::print("thermal tensor, laterally periodic FCC bed of {} grains (/tmp/gk_bench_lateral.h5; cholmod, median of "
             "{}):\n", s.size(), repeats);
  fmt::print("  x + y jump problems (1 factorisation, 2 right-hand sides): {:.4f} s (last run: factor {:.4f}, solve {:.4f})\n",
             x_y, r.timings.factorize_s, r.timings.solve_s);
  fmt::print("  z plate problem (thermal solve):                          {:.4f} s (last run: factor {:.4f}, solve {:.4f})\n", z,
             r.plate.timings.factorize_s, r.plate.timings.solve_s);
  fmt::print("  ratio (x + y) / z = {:.2f}; goal: below 2 ({}); K_xx {:.6g} K_yy {:.6g} K_zz {:.6g} W/mK, "
             "asymmetry {:.2e}\n",
             x_y / z, x_y / z < 2 ? "met" : "NOT met", r.k(0, 0), r.k(1, 1), r.k(2, 2), r.asymmetry);
  if (r.bulk.valid)
    fmt::print("  bulk (interior slab): K_xx {:.6g} K_yy {:.6g} K_zz {:.6g} W/mK (= k_eff(2-14) {:.6g}), asymmetry {:.2e}\n",
               r.bulk.k(0, 0), r.bulk.k(1, 1), r.bulk.k(2, 2), r.plate.k_eff_gradient, r.bulk.asymmetry);
}

// Issue 20's goal: view factors of the 5000-grain D40 packing at the default ray count in at
// most 2 s on 2 cores (median of `repeats`), with the statistical errors of the exchange.
void radiation_case(int repeats) {
  const gk::Snapshot s = d40();
  const gk::ViewFactorOptions options;
  std::vector<double> t, cpu;
  gk::ViewFactors vf;
  for (int k = 0; k < repeats; ++k) {
    const std::clock_t c0 = std::clock();  // CPU time of all threads: the share the load left us
    vf = gk::compute_view_factors(s, options);
    cpu.push_back(static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC);
    t.push_back(vf.seconds);
  }
  std::sort(t.begin(), t.end());
  std::sort(cpu.begin(), cpu.end());
  double plate[2] = {0, 0}, plate_var[2] = {0, 0}, link_error = 0, link_sum = 0, worst_sum = 0, returned = 0,
         exposed = 0;
  size_t pairs = 0, images = 0;
  for (const auto& l : vf.links) {
    if (l.j < 0) {
      const int p = l.j == gk::kTopPlate;
      plate[p] += l.area_factor;
      plate_var[p] += l.area_factor_error * l.area_factor_error;  // plate links of different grains: independent
    } else {
      ++(l.i == l.j ? images : pairs);
    }
    link_error += l.area_factor_error;
    link_sum += l.area_factor;
  }
  for (size_t i = 0; i < s.size(); ++i) {
    worst_sum = std::max(worst_sum, std::abs(vf.sum[i] - 1));
    returned += vf.returned[i] / s.size();
    exposed += vf.exposed_area[i] / vf.area[i] / s.size();
  }
  const double median = t[t.size() / 2];
  fmt::print("view factors, D40 dump ({} grains, cylinder, {} rays per grain, {} threads, load average {:.2f}; median "
             "of {}):\n", s.size(), vf.rays_per_grain, omp_get_max_threads(), load_average(), repeats);
  fmt::print("  time {:.3f} s (CPU {:.3f} s); goal <= 2 s: {}\n", median, cpu[cpu.size() / 2],
             median <= 2 ? "met" : "NOT met");
  fmt::print("  summed exchange sum A_i F_ij {:.6e} m^2 +- {:.6e} ({:.3f} %); per-link error, area-weighted mean "
             "{:.1f} %\n", vf.exchange, vf.exchange_error, 100 * vf.exchange_error / vf.exchange,
             100 * link_error / link_sum);
  for (int p = 0; p < 2; ++p)
    fmt::print("  {} plate exchange {:.6e} m^2 +- {:.3f} %\n", p ? "top   " : "bottom", plate[p],
               100 * std::sqrt(plate_var[p]) / plate[p]);
  fmt::print("  links: {} grain pairs, {} self-image, {} plate; escaped {:.2e}; max |sum_j F_ij - 1| {:.2e}; "
             "F_ii through the wall {:.4f}; exposed area share {:.4f}\n",
             pairs, images, vf.links.size() - pairs - images, vf.escaped, worst_sum, returned, exposed);
}

// Issue 20's second goal: the operating-point solve against one linear solve of the same network
// (goal <= 5x, median of `repeats`, each after its geometry and view factors), in two cases:
// k(T) alone (cholmod, the same network as the linear conduction solve), and k(T) with
// radiation through the radiosity network (amg: the linear reference is one solve of the full
// conduction + radiosity network at 850 K, from zero to the solver tolerance).
void nonlinear_case(int repeats) {
  const gk::Snapshot s = d40();
  const std::vector<std::string> base = {"material.name=SiO2", "packing.max_overlap=0.1"};
  auto with = [&](std::initializer_list<const char*> keys) {
    std::vector<std::string> v = base;
    for (const char* k : keys) v.push_back(k);
    return gk::load_thermal_config("", v, gk::default_database_dir());
  };
  const auto lin_cfg = with({});
  const auto kt_cfg = with({"model.properties=temperature", "boundary.hot_temperature=1000",
                            "boundary.cold_temperature=300"});
  const auto hot_cfg = with({"model.properties=temperature", "radiation.model=view-factor", "radiation.emissivity=0.9",
                             "boundary.hot_temperature=1000", "boundary.cold_temperature=700"});
  const gk::ThermalProblem lin(s, lin_cfg, "bench"), kt(s, kt_cfg, "bench"), nl(s, hot_cfg, "bench");
  auto median_of = [&](auto&& run) {
    std::vector<double> t;
    for (int k = 0; k < repeats; ++k) {
      const auto t0 = std::chrono::steady_clock::now();
      run();
      t.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    }
    std::sort(t.begin(), t.end());
    return t[t.size() / 2];
  };
  gk::SolveResult a, b, c;
  const double t_lin = median_of([&] { a = lin.solve({1e5}).front(); });
  const double t_kt = median_of([&] { c = kt.solve({1e5}).front(); });
  const double t_nl = median_of([&] { b = nl.solve({1e5}).front(); });
  double t_same = 0;
  if (const gk::RadiationNetwork* rad = nl.radiation())
    t_same = median_of([&] {
      gk::ModelStats st;
      std::vector<gk::ContactUnit> units = nl.units();
      units.insert(units.end(), rad->units.begin(), rad->units.end());
      std::vector<double> g = nl.conductances(1e5, st), g_rad;
      gk::radiation_conductances(*rad, std::vector<double>(rad->nodes, 850.0), gk::PlateTemperatures{700, 1000}, g_rad);
      g.insert(g.end(), g_rad.begin(), g_rad.end());
      gk::ReducedNetwork net = gk::build_reduced_network(rad->nodes, units, g);
      std::vector<double> rhs;
      gk::assemble(net, units, g, gk::PlateTemperatures{700, 1000}, rhs);
      auto solver = gk::make_linear_solver(gk::SolverKind::Amg, net.unknowns(), 0, hot_cfg.amg_tolerance);
      solver->analyse(net.matrix);
      solver->factorize(net.matrix);
      (void)solver->solve(rhs);
    });
  auto parts = [](const gk::SolveResult& r) {
    fmt::print("    its parts: conductances {:.3f} s, pattern {:.3f} s, assembly {:.3f} s, factorisations / set-ups {:.3f} s, "
               "solves {:.3f} s (most inner iterations {})\n",
               r.conductance_s, r.pattern_s, r.assemble_s, r.timings.factorize_s, r.timings.solve_s, r.timings.iterations);
  };
  auto verdict = [](double ratio) { return ratio <= 5 ? "met" : "NOT met"; };
  fmt::print("operating point, D40 dump ({} grains, SiO2 in helium at 1e5 Pa, load average {:.2f}; median of {}):\n",
             s.size(), load_average(), repeats);
  fmt::print("  linear conduction solve ({}) {:.3f} s (k_eff {:.6g} W/mK at 293.15 K)\n", a.solver, t_lin, a.k_eff_flux);
  fmt::print("  k(T) alone ({}, plates 300 / 1000 K): {:.3f} s, {} Picard iterations, k_eff {:.6g} W/mK; ratio to the "
             "linear solve {:.2f} (goal <= 5: {})\n",
             c.solver, t_kt, c.iterations, c.k_eff_flux, t_kt / t_lin, verdict(t_kt / t_lin));
  parts(c);
  fmt::print("  k(T) + radiation ({}, e 0.9, plates 700 / 1000 K, {} radiation units, view factors {:.2f} s apart): "
             "{:.3f} s, {} Picard iterations, k_eff {:.6g} W/mK, radiative share {:.3f}\n",
             b.solver, nl.radiation() ? nl.radiation()->units.size() : 0, b.radiation_s, t_nl, b.iterations,
             b.k_eff_flux, b.radiative_share);
  parts(b);
  fmt::print("    one linear solve of the same network {:.3f} s; ratio to it {:.2f} (goal <= 5: {}); to the linear "
             "conduction solve {:.1f}\n",
             t_same, t_nl / t_same, verdict(t_nl / t_same), t_nl / t_lin);
}

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  size_t pos = 0;
  while (pos <= s.size()) {
    size_t comma = s.find(',', pos);
    out.push_back(s.substr(pos, comma == std::string::npos ? std::string::npos : comma - pos));
    if (comma == std::string::npos) break;
    pos = comma + 1;
  }
  return out;
}

// Issue 21's goals at 10^6 grains (AMG, 10^5 Pa): total <= 5 s, build <= 1 s, peak <= 1.3 GiB
// (all ranks), as medians of the row just printed and two more runs by `again`, each in its own
// process(es).
template <class Again>
void amg_goal_line(const Row& first, int ranks, Again again, std::vector<std::string>& failed) {
  const double load = load_average();
  std::vector<Row> runs = {first};
  for (int k = 0; k < 2; ++k) {
    runs.push_back(again());
    if (!runs.back().ok) {
      failed.push_back(fmt::format("tiled box 1e6 amg on {} rank(s) (goal runs)", ranks));
      return;
    }
  }
  auto median = [&](double Row::*field) {
    std::vector<double> v;
    for (const Row& r : runs) v.push_back(r.*field);
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
  };
  const double total = median(&Row::total), build = median(&Row::build), peak = median(&Row::peak_mb);
  const auto verdict = [](bool met) { return met ? "met" : "NOT met"; };
  fmt::print("  goal (issue 21; {} rank(s), median of 3, load average {:.2f} at the start): total {:.2f} s <= 5 s: {}; "
             "build {:.2f} s <= 1 s: {}; peak {:.0f} MB <= 1331 MB: {}\n",
             ranks, load, total, verdict(total <= 5), build, verdict(build <= 1), peak, verdict(peak <= 1331));
}

// The packing of a size case ("5000", "1e5", "1e6", "1e6-shuffled"), its table name and
// explicit-stepping budget. "1e6-shuffled" is the 1e6 bed with its grains in a random order,
// as in a DEM code's insertion order (our packer's files have it): amg rows only.
std::optional<gk::Snapshot> size_case(const std::string& size, std::string& name, double& budget) {
  budget = 120;
  if (size == "5000") {
    name = "D40 dump 5000";
    return d40();
  }
  if (size == "1e5") {
    name = "tiled box 1e5";
    return tiled(5, 1, 1);
  }
  if (size == "1e6") {
    name = "tiled box 1e6";
    budget = 60;
    return tiled(5, 5, 2);
  }
  if (size == "1e6-shuffled") {
    name = "1e6, shuffled";
    budget = 60;
    gk::Snapshot s = tiled(5, 5, 2), out = s;
    std::vector<size_t> order(s.size());
    std::iota(order.begin(), order.end(), size_t{0});
    std::shuffle(order.begin(), order.end(), std::mt19937_64(1));
    for (size_t k = 0; k < order.size(); ++k) {
      out.position[k] = s.position[order[k]];
      out.radius[k] = s.radius[order[k]];
    }
    return out;
  }
  return std::nullopt;
}

}  // namespace

int main(int argc, char** argv) {
  // under mpirun (--row): ranks 1.. serve rank 0's AMG solves and stop here
  const auto start = clk::now();
  if (const int solver_rank_status = gk::join_solver_ranks(); solver_rank_status >= 0) return solver_rank_status;
  const double mpi_start_s = gk::seconds_since(start);  // counted as the solver's, as on one rank
  if (argc == 4 && std::strcmp(argv[1], "--row") == 0) {  // one case in this process, its row on stdout
    std::string name;
    double budget = 0;
    const std::optional<gk::Snapshot> s = size_case(argv[2], name, budget);
    if (!s) return 2;
    try {
      Row r = direct(*s, argv[3]);
      r.analyse += mpi_start_s;
      r.total += mpi_start_s;
      r.peak_mb = peak_mb() + gk::solver_ranks_peak_mb();
      print_row_line(r);
    } catch (const std::exception& e) {
      fmt::print(stderr, "error: {}\n", e.what());
      return 1;
    }
    return 0;
  }
  std::vector<std::string> sizes = {"cli", "5000", "1e5", "1e6", "1e6-shuffled", "tensor", "radiation", "nonlinear"}, solvers = {"cholmod", "amg", "explicit"};
  std::vector<int> amg_ranks = {1, 2};
  std::string thermal = "build/thermal/thermal", packer = "build/packer/packer";
  bool usage = argc % 2 == 0;
  for (int a = 1; a + 1 < argc; a += 2) {
    const std::string k = argv[a];
    if (k == "--sizes") sizes = split(argv[a + 1]);
    else if (k == "--solvers") solvers = split(argv[a + 1]);
    else if (k == "--thermal") thermal = argv[a + 1];
    else if (k == "--packer") packer = argv[a + 1];
    else if (k == "--amg-ranks") {
      amg_ranks.clear();
      for (const std::string& r : split(argv[a + 1])) amg_ranks.push_back(std::atoi(r.c_str()));
    } else {
      usage = true;
    }
  }
  if (usage || amg_ranks.empty() || std::any_of(amg_ranks.begin(), amg_ranks.end(), [](int r) { return r < 1; })) {
    fmt::print(stderr, "usage: thermal_bench [--sizes cli,5000,1e5,1e6,1e6-shuffled,tensor,radiation,nonlinear] [--solvers cholmod,amg,explicit] "
                       "[--amg-ranks 1,2] [--thermal BIN] [--packer BIN]\n");
    return 2;
  }
  std::vector<std::string> failed;
  bool header = false;
  for (const auto& size : sizes) {
    if (size == "cli") {
      const auto f = whole_process_cases(thermal, packer);
      failed.insert(failed.end(), f.begin(), f.end());
      continue;
    }
    // A case printing its own table: a failure is named and the bench goes on.
    const auto own_table = [&](auto&& run) {
      try {
        run();
      } catch (const std::exception& e) {
        fmt::print(stderr, "thermal_bench: case \"{}\" cannot run: {}\n", size, e.what());
        failed.push_back(size);
      }
    };
    if (size == "radiation" || size == "tensor" || size == "nonlinear") {
      own_table([&] {
        if (size == "tensor") lateral_tensor_case(5);
        else if (size == "radiation") radiation_case(3);
        else nonlinear_case(3);
      });
      continue;
    }
    if (!header) {
      fmt::print("thermal_bench: SiO2 in helium at 1e5 Pa, modified-bob; times in s, peak resident memory per case\n");
      fmt::print("{:<16} {:>8} {:>8} {:>8} {:>8} {:>8} {:>8} {:>8} {:>8} {:>8} {:>8} {:>7} {:>10} {:>8} {:>8}\n",
                 "packing", "solver", "geometry", "conduct.", "pattern", "build", "analyse", "factor", "solve", "total",
                 "peak/MB", "iters", "k_eff", "balance", "speedup");
      header = true;
    }
    std::string name;
    double budget = 0;
    const std::optional<gk::Snapshot> case_packing = size_case(size, name, budget);
    if (!case_packing) {
      fmt::print(stderr, "unknown size {} (cli, 5000, 1e5, 1e6, 1e6-shuffled, tensor, radiation, nonlinear)\n", size);
      return 2;
    }
    const gk::Snapshot& s = *case_packing;
    // amg on one rank in a child, on more through mpirun
    const auto amg_on = [&](int ranks) {
      return ranks == 1 ? in_child([&] { return direct(s, "amg"); }) : in_mpirun(size, "amg", ranks);
    };
    struct Case {
      std::string solver;  // the table's label: amg/Nr on N > 1 ranks
      int ranks;
      Row row;
    };
    std::vector<Case> rows;
    for (const auto& solver : solvers) {
      if (size == "1e6-shuffled" && solver != "amg") continue;
      if (solver == "amg")
        for (const int ranks : amg_ranks) rows.push_back({ranks == 1 ? solver : fmt::format("amg/{}r", ranks), ranks, amg_on(ranks)});
      else if (solver == "explicit")
        rows.push_back({solver, 1, in_child([&] {
                          auto cfg = gk::load_thermal_config("", {"material.name=SiO2", "packing.max_overlap=0.1"},
                                                             gk::default_database_dir());
                          gk::ThermalProblem p(s, cfg, "bench");
                          return explicit_stepping(p, budget);
                        })});
      else
        rows.push_back({solver, 1, in_child([&] { return direct(s, solver); })});
    }
    const Row* exp = nullptr;
    for (const Case& c : rows)
      if (c.solver == "explicit" && c.row.ok) exp = &c.row;
    for (const auto& [solver, ranks, r] : rows) {
      if (!r.ok) {
        fmt::print("{:<16} {:>8} FAILED (message on stderr)\n", name, solver);
        fmt::print(stderr, "thermal_bench: case \"{} {}\" cannot run\n", name, solver);
        failed.push_back(name + " " + solver);
        continue;
      }
      std::string ratio = "-";
      if (exp && solver != "explicit") ratio = fmt::format("{}{:.0f}x", exp->capped ? ">" : "", exp->total / r.total);
      std::string iters = solver == "explicit" ? fmt::format("{}{}", r.steps, r.capped ? "+" : "") : std::to_string(r.iterations);
      fmt::print("{:<16} {:>8} {:>8.3f} {:>8.3f} {:>8.3f} {:>8.3f} {:>8.3f} {:>8.3f} {:>8.3f} {:>8.3f} {:>8.0f} {:>7} {:>10.6f} {:>8.1e} {:>8}\n",
                 name, solver, r.geometry, r.conductance, r.pattern, r.build, r.analyse, r.factor, r.solve, r.total,
                 r.peak_mb, iters, r.keff, r.balance, ratio);
      if (size == "1e6" && solver.rfind("amg", 0) == 0) amg_goal_line(r, ranks, [&, ranks = ranks] { return amg_on(ranks); }, failed);
    }
  }
  if (header)
    fmt::print("build = geometry + conductances + pattern + assembly; explicit: Euler steps at the largest stable\n"
               "step dt = C / max A_ii to |H_in - H_out| / H_in < 1e-6 ('+': stopped at the time budget, balance shown);\n"
               "speedup = explicit total / solver total; amg/Nr: the amg solves on N MPI ranks (mpirun -np N\n"
               "--bind-to none; rank 0 builds the network on every core), peak summed over the ranks\n");
  if (!failed.empty()) {
    std::string names;
    for (const auto& f : failed) names += (names.empty() ? "" : ", ") + f;
    fmt::print(stderr, "thermal_bench: FAILED: {} case(s) could not run: {}\n", failed.size(), names);
    return 1;
  }
  return 0;
}
