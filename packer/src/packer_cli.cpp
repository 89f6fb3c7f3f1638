#include "packer_cli.hpp"

#include <fmt/core.h>
#include <mpi.h>

#include <filesystem>

namespace gk::packer {

void add_dem_options(CLI::App& c, DemOptions& o) {
  c.add_option("--material", o.material, "material name recorded with the packing");
  c.add_option("--youngs-modulus", o.youngs, "Young's modulus used in the DEM, Pa")->check(number_at_least(0, false, "Pa"));
  c.add_option("--poisson", o.poisson, "Poisson ratio used in the DEM")->check(CLI::Range(0.0, 0.5));
  c.add_option("--max-overlap", o.overlap.max_share, "largest pair or plate overlap, as a share of the smaller diameter")
      ->check(CLI::Range(0.0, 0.999))->capture_default_str();
  c.add_flag("--allow-overlap", o.overlap.allowed, "accept larger overlaps; recorded in the provenance");
}

MpiRanks start_mpi(const std::string& work_dir) {
  int provided = 0;
  MPI_Init_thread(nullptr, nullptr, MPI_THREAD_SINGLE, &provided);
  MpiRanks r;
  MPI_Comm_rank(MPI_COMM_WORLD, &r.rank);
  MPI_Comm_size(MPI_COMM_WORLD, &r.ranks);
  if (r.rank == 0) std::filesystem::create_directories(work_dir);
  MPI_Barrier(MPI_COMM_WORLD);
  return r;
}

void print_summary(const std::string& path, const PackingFile& f) {
  fmt::print("{}: {} snapshot(s), generator '{}'\n", path, f.snapshots.size(), f.provenance.generator);
  bool dem_facts = false;
  for (const auto& s : f.snapshots) dem_facts = dem_facts || s.dem.soft_youngs_modulus > 0;
  fmt::print("  {:>3}  {:<24} {:>8} {:>10} {:>10} {:>8}  {:<22}", "#", "label", "grains", "r_mean/mm", "height/mm", "phi",
             "container");
  if (dem_facts) fmt::print(" {:>10} {:>10} {:>9} {:>9} {:>9} {:>9} {:>9}", "P/Pa", "target/Pa", "F/N", "max ov/d",
                            "mean ov/d", "E/Pa", "E_soft/Pa");
  fmt::print("\n");
  for (size_t i = 0; i < f.snapshots.size(); ++i) {
    const auto& s = f.snapshots[i];
    double rm = 0;
    for (double r : s.radius) rm += r;
    rm /= s.size();
    const std::string c = s.container.describe();
    fmt::print("  {:>3}  {:<24} {:>8} {:>10.4f} {:>10.4f} {:>8.4f}  {:<22}", i, s.label, s.size(), rm * 1e3,
               s.container.height() * 1e3, container_packing_fraction(s), c);
    const auto& d = s.dem;
    if (dem_facts)
      fmt::print(" {:>10.4g} {:>10.4g} {:>9.4g} {:>9.2e} {:>9.2e} {:>9.3g} {:>9.3g}", d.plate_pressure, d.target_pressure,
                 d.plate_force, d.max_overlap, d.mean_overlap, d.youngs_modulus, d.soft_youngs_modulus);
    fmt::print("\n");
  }
}

}  // namespace gk::packer
