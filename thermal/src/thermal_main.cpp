// thermal: steady heat conduction through a packing by the modified BOB network.
#include <CLI/CLI.hpp>
#include <fmt/core.h>

#include <filesystem>
#include <sstream>

#include "gk/atomic_file.hpp"
#include "gk/cli_main.hpp"
#include "gk/cli_parse.hpp"
#include "gk/error.hpp"
#include "gk/path_guard.hpp"
#include "gk/xdmf.hpp"
#include "gk/thermal_output.hpp"
#include "gk/thermal_solve.hpp"

namespace fs = std::filesystem;

int main(int argc, char** argv) {
  return gk::guarded_main([&]() -> int {
    CLI::App app{"thermal: effective conductivity of a packing (modified Batchelor & O'Brien network)"};
    app.require_subcommand(1);
    auto* solve = app.add_subcommand("solve", "solve the steady network of one packing snapshot");
    std::string packing, config, out, snapshot, solver, json_path, database = gk::default_database_dir();
    std::vector<std::string> sets;
    std::vector<double> pressures;
    bool units = false, quiet = false, progress = false;
    solve->add_option("packing", packing, "packing HDF5 file")->required();
    solve->add_option("--config", config, "thermal config TOML (default: built-in defaults)");
    solve->add_option("--out", out, "result HDF5 file (an XDMF and a JSON file go next to it)")->required();
    solve->add_option("--set", sets, "override, e.g. --set gas.pressure=1e3 (repeatable)");
    solve->add_option("--pressures", pressures, "sweep: gas pressures in Pa, comma separated")->delimiter(',');
    solve->add_option("--snapshot", snapshot, "snapshot index or label (default: last)");
    solve->add_option("--solver", solver, "cholmod | amg | pcg | auto")->check(CLI::IsMember({"cholmod", "amg", "pcg", "auto"}));
    solve->add_option("--database", database, "directory with materials.toml and gases.toml");
    solve->add_option("--json", json_path, "also write the one-line JSON summary here");
    solve->add_flag("--units", units, "store every unit (endpoints, kind, conductance, heat flow)");
    solve->add_flag("--quiet", quiet, "print only the JSON summary");
    solve->add_flag("--progress", progress, "stage lines on stderr (default: on above 1e5 grains)");
    if (auto code = gk::parse_command_line(app, argc, argv)) return *code;

    if (json_path.empty()) json_path = gk::sibling_path(out, ".json");
    gk::check_output_paths({{"packing", packing}, {"--config", config},
                            {"materials database", (fs::path(database) / "materials.toml").string()},
                            {"gases database", (fs::path(database) / "gases.toml").string()}},
                           {{"--out", out}, {"XDMF beside --out", gk::xdmf_path_for(out)}, {"--json", json_path}});
    if (!fs::exists(packing))
      throw gk::InputError(packing, "", "packing file does not exist", "check the path");
    if (!config.empty() && !fs::exists(config))
      throw gk::InputError(config, "", "config file does not exist", "check the path");
    if (!solver.empty()) sets.push_back("solver.name=" + solver);
    if (!snapshot.empty()) sets.push_back("packing.snapshot=\"" + snapshot + "\"");
    if (units) sets.push_back("output.units=true");
    gk::ThermalConfig cfg = gk::load_thermal_config(config, sets, database);
    if (!pressures.empty()) cfg.sweep_pressures = pressures;
    for (double p : cfg.sweep_pressures)
      if (!(p > 0)) throw gk::InputError("--pressures", "", "pressures must be positive (Pa)");
    if (!pressures.empty() && cfg.gas.is_vacuum())
      throw gk::InputError("--pressures", "", "a vacuum has no gas pressure to sweep", "drop --pressures or choose a gas");

    const gk::Provenance packing_prov = gk::read_provenance(packing);
    gk::Snapshot snap = gk::read_snapshot(packing, cfg.snapshot);
    gk::ThermalProblem problem(snap, cfg, packing);
    const std::vector<double> ps = cfg.sweep_pressures.empty() ? std::vector<double>{cfg.pressure} : cfg.sweep_pressures;
    auto results = problem.solve(ps, progress || snap.size() > 100000
                                         ? std::function<void(const std::string&)>(
                                               [](const std::string& l) { fmt::print(stderr, "[thermal] {}\n", l); })
                                         : nullptr);

    gk::ResultProvenance prov{packing, cfg.snapshot + " (" + snap.label + ")", packing_prov.generator,
                              packing_prov.git_revision, packing_prov.created, packing_prov.config_text,
                              gk::command_line(argc, argv)};
    gk::write_thermal_result(out, problem, results, prov);
    const std::string json = gk::summary_json(problem, results);
    gk::write_text_atomic(json_path, json + "\n");
    if (!quiet) fmt::print("{}", gk::summary_table(problem, results));
    fmt::print("{}\n", json);
    return 0;
  });
}
