// liggghts_heat_bench: the paper's route against ours on one packing (issue 4). LIGGGHTS
// `fix heat/gran/conduction` is stepped explicitly to a 1e-6 heat balance on the frozen grains;
// the thermal stage solves the same network (`liggghts-contact` model) directly. Prints heat
// flows, the largest grain temperature difference and the ratio of wall times; exits 1 when
// the heat flows differ by more than 1e-5 (relative) or a temperature by more than 1e-3 K.
//
//   liggghts_heat_bench                       the 5000-grain D40 glass packing (data/external)
//   liggghts_heat_bench PACKING.h5 [SNAPSHOT] any packing (material from the snapshot)
// Run from the repository root; mpirun -np N works (the thermal solve runs on rank 0).
#include <fmt/core.h>
#include <mpi.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <filesystem>
#include <string>
#include <vector>

#include "gk/elapsed.hpp"
#include "gk/error.hpp"
#include "gk/heat_reference.hpp"
#include "gk/import.hpp"
#include "gk/packing.hpp"
#include "gk/run_config.hpp"
#include "gk/thermal_solve.hpp"

namespace {

constexpr double kFlowTolerance = 1e-5;         // relative
constexpr double kTemperatureTolerance = 1e-3;  // K, plates 1 K apart

// The D40 dump as `packer import ... --cylinder 0.020 --z-bottom 0 --z-top 0.0410900972
// --material glass --youngs-modulus 5e6 --poisson 0.24` reads it.
gk::Snapshot d40_glass() {
  auto s = gk::read_liggghts_dump("data/external/D40_glass_E5MPa_10kPa.dump").back();
  s.container = gk::Domain::cylinder(0, 0, 0.020, 0, 0.0410900972);
  s.dem = {"glass", 5e6, 0.24};
  return s;
}

int run(int argc, char** argv) {
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  const bool d40 = argc < 2;
  const gk::Snapshot s = d40 ? d40_glass() : gk::read_snapshot(argv[1], argc > 2 ? argv[2] : "-1");
  const std::string label = d40 ? "D40 glass (data/external/D40_glass_E5MPa_10kPa.dump)" : std::string(argv[1]);
  const gk::MaterialProps m = gk::read_material("configs/materials.toml", s.dem.material, label);

  gk::HeatReferenceOptions o;
  o.conductivity = m.thermal_conductivity;
  o.density = m.density;
  o.progress = false;
  const std::string work = "build/bench/packer/heat_reference.liggghts";
  if (rank == 0) std::filesystem::create_directories(work);
  MPI_Barrier(MPI_COMM_WORLD);
  // CPU seconds too: on a shared machine the wall times depend on the neighbours' load.
  const std::clock_t c0 = std::clock();
  const gk::HeatReference ref = gk::run_heat_reference(s, o, work, MPI_COMM_WORLD);
  const double ref_cpu = double(std::clock() - c0) / CLOCKS_PER_SEC;
  if (rank != 0) return 0;

  // Ours: everything from the snapshot in memory to temperatures (geometry, conductances, solve),
  // with each solver; median of 5 (the first run also pays page faults and thread start-up).
  struct Ours {
    std::string solver;
    double wall = 0, cpu = 0;
    gk::SolveResult r;
  };
  std::vector<Ours> ours;
  for (const std::string solver : {"cholmod", "amg", "pcg"}) {
    std::vector<std::pair<double, double>> t;
    Ours run;
    run.solver = solver;
    for (int k = 0; k < 5; ++k) {
      const auto t0 = std::chrono::steady_clock::now();
      const std::clock_t c1 = std::clock();
      auto cfg = gk::load_thermal_config(
          "", {"model.name=liggghts-contact", "material.name=" + s.dem.material, "solver.name=" + solver,
               "packing.max_overlap=0.1"},  // the soft D40 dump's overlaps reach 8 % of a diameter
          gk::default_database_dir());
      gk::ThermalProblem problem(s, cfg, label);
      run.r = problem.solve({cfg.pressure}).front();
      t.push_back({gk::seconds_since(t0), double(std::clock() - c1) / CLOCKS_PER_SEC});
    }
    std::sort(t.begin(), t.end());
    run.wall = t[2].first;
    run.cpu = t[2].second;
    ours.push_back(std::move(run));
  }
  std::vector<gk::HeatComparison> cmp;
  bool ok = ref.converged;
  for (const auto& x : ours) {
    cmp.push_back(gk::compare_heat(ref, s.id, x.r.temperature, x.r.heat_in, x.r.heat_out));
    ok = ok && cmp.back().within(kFlowTolerance, kTemperatureTolerance);
  }
  const gk::HeatComparison& c = cmp[0];
  fmt::print("LIGGGHTS fix heat/gran/conduction vs thermal solve (liggghts-contact) on {}: {} grains, k = {} W/mK\n", label,
             s.size(), o.conductivity);
  fmt::print("  {:<34} {:>16} {:>16} {:>10}\n", "", "LIGGGHTS", "thermal", "rel. diff");
  fmt::print("  {:<34} {:>16.10e} {:>16.10e} {:>10.2e}\n", "H_in (top plate) / W", ref.heat_in, ours[0].r.heat_in, c.heat_in_error);
  fmt::print("  {:<34} {:>16.10e} {:>16.10e} {:>10.2e}\n", "H_out (bottom plate) / W", ref.heat_out, ours[0].r.heat_out,
             c.heat_out_error);
  fmt::print("  {:<34} {:>16.3e} {:>16.3e}\n", "heat balance |H_in-H_out|/H_in", ref.balance, ours[0].r.heat_balance);
  fmt::print("  {:<34} {:>16} {:>16}\n", "plate contacts (bottom + top)", ref.bottom_contacts + ref.top_contacts,
             ours[0].r.units.wall_contact);
  for (size_t k = 0; k < ours.size(); ++k)
    fmt::print("  {:<7}: max |T_LIGGGHTS - T_thermal| = {:.3e} K (grain id {}), H_in {:.2e}, H_out {:.2e}; {} grains compared, "
               "{} excluded\n",
               ours[k].solver, cmp[k].max_temperature_error, cmp[k].worst_id, cmp[k].heat_in_error, cmp[k].heat_out_error,
               cmp[k].compared, cmp[k].excluded);
  fmt::print("  LIGGGHTS: {} explicit steps from a {} start (c_p scaled to {:.4g} J/(kg K), {:.0f} % of the stability "
             "limit; stop: balance < {:g} and grain temperatures moving < {:g} K per {} steps), {:.3f} s wall ({:.3f} s "
             "inside LIGGGHTS, {} rank(s))\n",
             ref.steps, o.start, ref.heat_capacity, 100 * o.stability, o.balance_tolerance, o.temperature_tolerance,
             o.check_every, ref.wall_seconds, ref.engine_seconds, ref.ranks);
  for (const auto& x : ours) {
    fmt::print("  thermal {:<7}: {:.4f} s wall, median of 5 (build {:.4f} s, analyse {:.4f} s, factorize/setup {:.4f} s, "
               "solve {:.4f} s, {} iterations); wall-time ratio LIGGGHTS / thermal = {:.0f}x (target >= 1000x); CPU {:.3f} s / {:.4f} s = "
               "{:.0f}x\n",
               x.solver, x.wall, x.r.build_s, x.r.timings.analyse_s, x.r.timings.factorize_s, x.r.timings.solve_s,
               x.r.timings.iterations, ref.wall_seconds / x.wall, ref_cpu, x.cpu, ref_cpu / x.cpu);
  }
  fmt::print("  agreement (heat flow <= {:g}, temperature <= {:g} K): {}\n", kFlowTolerance, kTemperatureTolerance,
             ok ? "PASS" : "FAIL");
  return ok ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  MPI_Init(&argc, &argv);
  int rc = 2;
  try {
    rc = run(argc, argv);
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: {}\n", e.what());
  }
  MPI_Finalize();
  return rc;
}
