// packer cell: a random, fully periodic cell jammed by isotropic DEM compression (LIGGGHTS), for
// the continuum FEM and `thermal tensor`; --meshable adds a snapshot an FEM mesh can resolve.
#include <fmt/core.h>
#include <mpi.h>

#include <memory>

#include "gk/atomic_file.hpp"
#include "gk/cli_main.hpp"
#include "gk/meshable_cell.hpp"
#include "gk/path_guard.hpp"
#include "gk/periodic_cell.hpp"
#include "gk/provenance.hpp"
#include "gk/run_output.hpp"
#include "gk/xdmf.hpp"
#include "packer_cli.hpp"

namespace gk::packer {

CommandRun add_cell(CLI::App& cell) {
  struct Options {
    PeriodicCellSpec spec;
    std::vector<double> meshable;
    std::string out;
  };
  auto o = std::make_shared<Options>();
  PeriodicCellSpec& s = o->spec;
  cell.add_option("--count", s.count, "grains in the cell")->capture_default_str();
  cell.add_option("--radius", s.radius, "middle grain radius, m")->capture_default_str();
  cell.add_option("--spread", s.spread, "radii r(1-s), r, r(1+s) in equal numbers (0: one size)")->capture_default_str();
  cell.add_option("--friction", s.friction, "friction coefficient while compressing (sets the jamming fraction)")
      ->capture_default_str();
  cell.add_option("--restitution", s.restitution, "coefficient of restitution")->capture_default_str();
  cell.add_option("--youngs-modulus", s.youngs_modulus, "DEM Young's modulus, Pa (sets the time step only)")
      ->capture_default_str();
  cell.add_option("--poisson", s.poisson, "Poisson ratio")->capture_default_str();
  cell.add_option("--density", s.density, "grain density, kg/m^3")->capture_default_str();
  cell.add_option("--material", s.material, "material name recorded with the packing")->capture_default_str();
  cell.add_option("--overlap", s.target_overlap, "mean pair overlap / smaller diameter at which compression stops")
      ->capture_default_str();
  cell.add_option("--start-fraction", s.start_fraction, "solid fraction at insertion")->capture_default_str();
  cell.add_option("--strain-rate", s.strain_rate, "shrink rate of each box edge, 1/s")->capture_default_str();
  cell.add_option("--max-time", s.max_time, "simulated seconds allowed for compression and rest")->capture_default_str();
  cell.add_option("--seed", s.seed, "random seed (whole number in [0, 1e9])")
      ->check(CLI::Range(long{0}, long{1000000000}))->capture_default_str();
  cell.add_option("--meshable", o->meshable,
                  "NECK,GAP: add a snapshot whose radii are moved so every pair has a neck >= NECK r_ij or a gap >= "
                  "GAP r_ij (for thermal-fem cell), e.g. 0.03,0.01")
      ->expected(2)->delimiter(',');
  cell.add_option("--out", o->out, "output packing (.h5); X.in and X.liggghts/ are written beside it")->required();

  return [o](int argc, char** argv) {
    const RunOutputPaths paths = run_output_paths(o->out);
    check_output_paths({}, {{"--out", paths.packing},
                            {"XDMF beside --out", xdmf_path_for(paths.packing)},
                            {"LIGGGHTS script beside --out", paths.script}});
    MeshableLimits limits;
    if (!o->meshable.empty()) {
      limits = {o->meshable[0], o->meshable[1]};
      if (!limits.valid())
        throw InputError("packer cell", "--meshable", "NECK must be in (0, 0.4) and GAP in (0, 0.5)", "e.g. 0.03,0.01");
    }
    validate_cell_spec(o->spec);
    const auto [rank, ranks] = start_mpi(paths.work_dir);
    PeriodicCellResult r = run_periodic_cell(o->spec, paths.work_dir, MPI_COMM_WORLD);
    if (rank == 0) {
      const std::string script = "# LIGGGHTS 3.8.0 commands issued by `packer cell`; replay from the directory packer "
                                 "ran in:\n#   liggghts -in " + paths.script + "\n" + r.script;
      PackingFile f;
      f.provenance = make_provenance("packer cell", command_line(argc, argv) + "\n# ---- LIGGGHTS script ----\n" + script,
                                     o->spec.seed);
      f.provenance.mpi_ranks = ranks;
      f.snapshots.push_back(r.snapshot);
      fmt::print("jammed: {} grains, phi {:.4f}, {:.2f} contacts per grain, mean overlap {:.3g} d, largest {:.3g} d, "
                 "{:.3f} s simulated in {} compression(s), {:.1f} s wall\n",
                 o->spec.count, r.packing_fraction, r.coordination, r.mean_overlap, r.max_overlap, r.sim_seconds,
                 r.compressions, r.wall_seconds);
      if (!o->meshable.empty()) {
        Snapshot m = r.snapshot;
        m.label = "meshable";
        const MeshableReport rep = make_meshable(m, limits);
        const OverlapStats st = overlap_stats(m);
        m.dem.max_overlap = st.max_pair;
        m.dem.mean_overlap = st.mean_pair;
        fmt::print("meshable (necks >= {} r_ij, gaps >= {} r_ij): {} pair moves in {} sweep(s), {} grains changed, "
                   "largest radius change {:.3g} %, phi {:.4f}, {:.2f} contacts per grain\n",
                   limits.neck_ratio, limits.gap_ratio, rep.pairs_moved, rep.sweeps, rep.grains_changed,
                   100 * rep.max_radius_change, container_packing_fraction(m), 2.0 * st.contacts / m.size());
        f.snapshots.push_back(std::move(m));
      }
      write_text_atomic(paths.script, script);
      write_packing(paths.packing, f);
      print_summary(paths.packing, f);
    }
    MPI_Finalize();
    return 0;
  };
}

}  // namespace gk::packer
