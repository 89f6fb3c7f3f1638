// packer run: a DEM packing through LIGGGHTS (insert, settle, compress, vibrate). Every rank
// reads and checks the config (so a bad one fails before LIGGGHTS starts), all ranks drive
// LIGGGHTS, rank 0 writes.
#include <fmt/core.h>
#include <mpi.h>

#include <memory>
#include <vector>

#include "gk/path_guard.hpp"
#include "gk/run_config.hpp"
#include "gk/run_output.hpp"
#include "gk/run_protocol.hpp"
#include "gk/xdmf.hpp"
#include "packer_cli.hpp"

namespace gk::packer {

CommandRun add_run(CLI::App& run) {
  struct Options {
    std::string config, out;
    std::vector<std::string> sets;
    int64_t seed = -1;
  };
  auto o = std::make_shared<Options>();
  run.add_option("config", o->config, "protocol config (TOML), e.g. configs/packer/small.toml")->required();
  run.add_option("--seed", o->seed, "random seed, replacing [run] seed of the config (whole number in [0, 1e9])")
      ->check(CLI::Range(int64_t{0}, int64_t{1000000000}));
  run.add_option("--set", o->sets, "override, e.g. --set compress.target_pressure=1e5 (repeatable)");
  run.add_option("--out", o->out, "output packing (.h5); X.in, X.run.json and X.liggghts/ are written beside it")
      ->required();

  return [o](int, char**) {
    const RunOutputPaths paths = run_output_paths(o->out);
    check_output_paths({{"config", o->config}}, {{"--out", paths.packing},
                                                 {"XDMF beside --out", xdmf_path_for(paths.packing)},
                                                 {"LIGGGHTS script beside --out", paths.script},
                                                 {"run sidecar beside --out", paths.sidecar}});
    RunConfig cfg = load_run_config(o->config, o->sets);
    // --seed replaces [run] seed (the studies run one config with several seeds); the override
    // is appended to the recorded config text, so the provenance says which seed made the file.
    if (o->seed >= 0) {
      cfg.seed = o->seed;
      cfg.text += fmt::format("\n# packer run --seed {} (replaces [run] seed)\n", o->seed);
    }
    const auto [rank, ranks] = start_mpi(paths.work_dir);
    RunResult result = run_protocol(cfg, paths.work_dir, MPI_COMM_WORLD);
    if (rank == 0) {
      write_run_outputs(paths, cfg, result, ranks);
      fmt::print("{}", run_summary(result));
      fmt::print("wrote {} ({} snapshots, {} rank(s)), {}, {}\n", paths.packing, result.packing.snapshots.size(), ranks,
                 paths.script, paths.sidecar);
    }
    MPI_Finalize();
    return 0;
  };
}

}  // namespace gk::packer
