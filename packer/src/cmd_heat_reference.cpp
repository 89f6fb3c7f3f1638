// packer heat-reference: LIGGGHTS' explicit heat conduction on a frozen snapshot. The
// conductivity comes from --conductivity or from the material's k_s in the materials file.
#include <fmt/core.h>
#include <mpi.h>

#include <memory>

#include "gk/atomic_file.hpp"
#include "gk/error.hpp"
#include "gk/heat_reference.hpp"
#include "gk/run_config.hpp"
#include "gk/path_guard.hpp"
#include "gk/run_output.hpp"
#include "packer_cli.hpp"

namespace gk::packer {

CommandRun add_heat_reference(CLI::App& heat) {
  struct Options {
    std::string packing, snapshot = "-1", out, material, materials = "configs/materials.toml";
    HeatReferenceOptions options;
  };
  auto a = std::make_shared<Options>();
  heat.add_option("packing", a->packing, "packing file (.h5)")->required()->check(CLI::ExistingFile);
  heat.add_option("--snapshot", a->snapshot, "snapshot index (-1 = last) or label");
  heat.add_option("--out", a->out, "reference output (.h5); X.in and X.liggghts/ are written beside it")->required();
  heat.add_option("--conductivity", a->options.conductivity, "k of grains and plates, W/mK (default: k_s of the material)")
      ->check(number_at_least(0, true, "W/mK"));
  heat.add_option("--material", a->material, "material table for k_s and density (default: the snapshot's)");
  heat.add_option("--materials", a->materials, "materials file")->check(CLI::ExistingFile);
  heat.add_option("--tolerance", a->options.balance_tolerance, "stop at |H_in - H_out| / H_in below this");
  heat.add_option("--temperature-tolerance", a->options.temperature_tolerance,
                  "... and no grain temperature changed by more than this x (T_hot - T_cold) over a check");
  heat.add_option("--start", a->options.start,
                  "initial grain temperatures: uniform (cold plate, heated from the top as in the paper) or linear");
  heat.add_option("--max-steps", a->options.max_steps, "give up after this many steps");

  return [a](int, char**) {
    HeatReferenceOptions options = a->options;
    const RunOutputPaths paths = run_output_paths(a->out);
    check_output_paths({{"packing", a->packing}, {"--materials", a->materials}},
                       {{"--out", paths.packing}, {"LIGGGHTS script beside --out", paths.script}});
    const Snapshot snap = read_snapshot(a->packing, a->snapshot);
    if (!(options.conductivity > 0)) {
      const std::string name = a->material.empty() ? snap.dem.material : a->material;
      if (name.empty() || name == "unknown")
        throw InputError(a->packing, "dem/material", "the snapshot names no material",
                         "pass --conductivity K or --material NAME");
      const MaterialProps m = read_material(a->materials, name, a->packing);
      options.conductivity = m.thermal_conductivity;
      options.density = m.density;
    }
    const int rank = start_mpi(paths.work_dir).rank;
    const HeatReference r = run_heat_reference(snap, options, paths.work_dir, MPI_COMM_WORLD);
    if (rank == 0) {
      write_text_atomic(paths.script, "# LIGGGHTS 3.8.0 commands issued by `packer heat-reference`; replay with\n"
                                      "#   liggghts -in " + paths.script + "\n" + r.script);
      write_heat_reference(a->out, r, a->packing, snap.label, options);
      fmt::print("H_in {:.12e} W  H_out {:.12e} W  balance {:.3e}  {} steps  {:.2f} s ({:.2f} s in LIGGGHTS, {} rank(s))  "
                 "c_p {:.4g} J/(kg K){}\nwrote {}, {}\n",
                 r.heat_in, r.heat_out, r.balance, r.steps, r.wall_seconds, r.engine_seconds, r.ranks, r.heat_capacity,
                 r.converged ? "" : "  NOT CONVERGED (raise --max-steps)", a->out, paths.script);
    }
    MPI_Finalize();
    return r.converged ? 0 : 3;
  };
}

}  // namespace gk::packer
