// thermal: steady heat conduction through a packing by the modified BOB network.
#include <CLI/CLI.hpp>
#include <fmt/core.h>

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <vector>

#include "gk/atomic_file.hpp"
#include "gk/cli_main.hpp"
#include "gk/cli_parse.hpp"
#include "gk/error.hpp"
#include "gk/fem_commands.hpp"
#include "gk/path_guard.hpp"
#include "gk/thermal_options.hpp"
#include "gk/thermal_output.hpp"
#include "gk/thermal_solve.hpp"
#include "gk/thermal_tensor.hpp"
#include "gk/xdmf.hpp"

namespace fs = std::filesystem;

namespace {

// `thermal unit ...` and `thermal chi-table ...` run in thermal-fem, the executable beside this
// one (the FEM stack loads only there): execv with the arguments unchanged, so the output, the
// messages and the provenance are those of thermal. Returns only when thermal-fem is missing.
int forward_to_fem(int argc, char** argv) {
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  const fs::path fem = (ec ? fs::path(argv[0]) : self).parent_path() / gk::fem::kExecutable;
  std::vector<char*> args(argv, argv + argc);
  args.push_back(nullptr);
  execv(fem.c_str(), args.data());
  const std::string why = std::strerror(errno);
  fmt::print(stderr, "error: thermal {} runs in {}, expected beside thermal at {}: {} (fix: build it with make build, or "
                     "install it next to thermal)\n",
             argv[1], gk::fem::kExecutable, fem.string(), why);
  return 2;
}

// The config keys whose values are names, from their tables (gk/thermal_options.hpp).
std::string named_values_help() {
  std::string s = "Config keys with named values (--set KEY=VALUE):\n";
  for (const gk::ChoiceFamily& f : gk::thermal_choice_families()) s += fmt::format("  {:<22} {}\n", f.key, f.help());
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc > 1)
    for (const gk::fem::CommandInfo& c : gk::fem::kCommands)
      if (std::strcmp(argv[1], c.name) == 0) return forward_to_fem(argc, argv);
  return gk::guarded_main([&]() -> int {
    CLI::App app{"thermal: effective conductivity of a packing (modified Batchelor & O'Brien network)"};
    app.require_subcommand(1);
    app.footer(named_values_help());
    auto* solve = app.add_subcommand("solve", "solve the steady network of one packing snapshot");
    auto* tensor = app.add_subcommand(
        "tensor",
        "effective conductivity tensor K of a fully periodic cell or a laterally periodic bed between plates "
        "(homogenisation)");
    std::string packing, config, out, snapshot, solver, json_path, database = gk::default_database_dir();
    std::vector<std::string> sets;
    std::vector<double> pressures, temperatures;
    bool units = false, quiet = false, progress = false, allow_overlap = false;
    // Options both network commands read the same way.
    for (CLI::App* c : {solve, tensor}) {
      c->add_option("packing", packing, "packing HDF5 file")->required();
      c->add_option("--config", config, "thermal config TOML (default: built-in defaults)");
      c->add_option("--set", sets, "override, e.g. --set gas.pressure=1e3 (repeatable)");
      c->add_option("--snapshot", snapshot, "snapshot index or label (default: last)");
      c->add_option("--solver", solver, gk::solver_choices().family().help())
          ->check(CLI::IsMember(gk::solver_choices().family().names));
      c->add_option("--database", database, "directory with materials.toml and gases.toml");
      c->add_option("--json", json_path, "also write the one-line JSON summary here");
      c->add_flag("--allow-overlap", allow_overlap,
                  "accept overlaps beyond packing.max_overlap (artificial media); recorded in the provenance");
      c->add_flag("--quiet", quiet, "print only the JSON summary");
      c->add_option("--pressures", pressures, "sweep: gas pressures in Pa, comma separated")->delimiter(',');
      c->add_option("--temperatures", temperatures,
                    "sweep: mean temperatures in K, comma separated (1 K plate difference about each)")
          ->delimiter(',');
    }
    solve->add_option("--out", out, "result HDF5 file (an XDMF and a JSON file go next to it)")->required();
    tensor->add_option("--out", out, "result HDF5 file (a JSON file goes next to it)")->required();
    solve->add_flag("--units", units, "store every unit (endpoints, kind, conductance, heat flow)");
    solve->add_flag("--progress", progress, "stage lines on stderr (default: on above 1e5 grains)");
    tensor->add_flag("--progress", progress, "one line per pressure on stderr (default: on for a sweep)");

    // The FEM commands run in thermal-fem (forwarded above); listed here for --help.
    for (const gk::fem::CommandInfo& c : gk::fem::kCommands) app.add_subcommand(c.name, c.description);
    if (auto code = gk::parse_command_line(app, argc, argv)) return *code;

    if (json_path.empty()) json_path = gk::sibling_path(out, ".json");
    std::vector<gk::NamedPath> outputs = {{"--out", out}};
    if (*solve) outputs.push_back({"XDMF beside --out", gk::xdmf_path_for(out)});
    outputs.push_back({"--json", json_path});
    gk::check_output_paths({{"packing", packing}, {"--config", config},
                            {"materials database", (fs::path(database) / "materials.toml").string()},
                            {"gases database", (fs::path(database) / "gases.toml").string()}},
                           outputs);
    if (!fs::exists(packing))
      throw gk::InputError(packing, "", "packing file does not exist", "check the path");
    if (!solver.empty()) sets.push_back("solver.name=" + solver);
    if (!snapshot.empty()) sets.push_back("packing.snapshot=\"" + snapshot + "\"");
    if (units) sets.push_back("output.units=true");
    if (allow_overlap) sets.push_back("packing.allow_overlap=true");
    gk::ThermalConfig cfg = gk::load_thermal_config(config, sets, database);
    gk::check_output_paths({{"model.chi_table", cfg.chi_table}, {"model.unit_table", cfg.unit_table}},
                           outputs);  // named by the config
    const gk::Provenance packing_prov = gk::read_provenance(packing);
    gk::Snapshot snap = gk::read_snapshot(packing, cfg.snapshot);
    const gk::ResultProvenance prov{packing, cfg.snapshot + " (" + snap.label + ")", packing_prov.generator,
                                    packing_prov.git_revision, packing_prov.created, packing_prov.config_text,
                                    gk::command_line(argc, argv)};
    // The JSON line to its file and stdout, the table unless --quiet.
    auto finish = [&](const std::string& json, const std::string& table) {
      gk::write_text_atomic(json_path, json + "\n");
      if (!quiet) fmt::print("{}", table);
      fmt::print("{}\n", json);
      return 0;
    };

    const std::vector<double> ps = gk::run_pressures(cfg, pressures, "--pressures");
    const std::vector<double> ts = gk::run_temperatures(cfg, temperatures, "--temperatures");
    // Stage lines on stderr, for long runs.
    const auto progress_lines = [&](const char* tag, bool on) {
      return on ? std::function<void(const std::string&)>(
                      [tag](const std::string& l) { fmt::print(stderr, "[{}] {}\n", tag, l); })
                : nullptr;
    };

    if (*tensor) {
      const gk::TensorCell cell = gk::check_tensor_domain(snap.container, packing);  // before any geometry
      gk::check_tensor_config(cell, cfg);
      const gk::ThermalProblem problem(snap, cfg, packing);
      const std::vector<gk::TensorResult> r =
          gk::solve_tensor_sweep(problem, ps, packing, progress_lines("tensor", progress || (ps.size() > 1 && !quiet)));
      gk::write_tensor_result(out, problem, r, prov);
      return finish(gk::tensor_json(problem, r), gk::tensor_table(problem, r));
    }

    gk::check_solve_domain(snap.container, packing);
    const gk::ThermalProblem problem(snap, cfg, packing);
    auto results = problem.solve(ps, ts, progress_lines("thermal", progress || snap.size() > 100000 || ps.size() * ts.size() > 1 && cfg.nonlinear() && !quiet));

    gk::write_thermal_result(out, problem, results, prov);
    return finish(gk::summary_json(problem, results), gk::summary_table(problem, results));
  });
}
