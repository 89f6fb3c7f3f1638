#include "thermal_cli.hpp"

#include <fmt/core.h>

#include <filesystem>

#include "gk/atomic_file.hpp"
#include "gk/cli_main.hpp"
#include "gk/error.hpp"
#include "gk/provenance.hpp"
#include "gk/thermal_options.hpp"
#include "gk/xdmf.hpp"

namespace fs = std::filesystem;

namespace gk::thermal_cli {

std::shared_ptr<NetworkArgs> add_network_options(CLI::App& c, const char* out_help) {
  auto shared = std::make_shared<NetworkArgs>();
  NetworkArgs& a = *shared;
  c.add_option("packing", a.packing, "packing HDF5 file")->required();
  c.add_option("--config", a.config, "thermal config TOML (default: built-in defaults)");
  c.add_option("--set", a.sets, "override, e.g. --set gas.pressure=1e3 (repeatable)");
  c.add_option("--snapshot", a.snapshot, "snapshot index or label (default: last)");
  c.add_option("--solver", a.solver, solver_choices().family().help())
      ->check(CLI::IsMember(solver_choices().family().names));
  c.add_option("--database", a.database, "directory with materials.toml and gases.toml");
  c.add_option("--json", a.json_path, "also write the one-line JSON summary here");
  c.add_flag("--allow-overlap", a.allow_overlap,
             "accept overlaps beyond packing.max_overlap (artificial media); recorded in the provenance");
  c.add_flag("--quiet", a.quiet, "print only the JSON summary");
  c.add_option("--pressures", a.pressures, "sweep: gas pressures in Pa, comma separated")->delimiter(',');
  c.add_option("--temperatures", a.temperatures,
               "sweep: mean temperatures in K, comma separated (1 K plate difference about each)")
      ->delimiter(',');
  c.add_option("--out", a.out, out_help)->required();
  return shared;
}

NetworkInput read_network_input(NetworkArgs& a, bool xdmf_output, int argc, char** argv) {
  if (a.json_path.empty()) a.json_path = sibling_path(a.out, ".json");
  std::vector<NamedPath> outputs = {{"--out", a.out}};
  if (xdmf_output) outputs.push_back({"XDMF beside --out", xdmf_path_for(a.out)});
  outputs.push_back({"--json", a.json_path});
  check_output_paths({{"packing", a.packing}, {"--config", a.config},
                      {"materials database", (fs::path(a.database) / "materials.toml").string()},
                      {"gases database", (fs::path(a.database) / "gases.toml").string()}},
                     outputs);
  if (!fs::exists(a.packing)) throw InputError(a.packing, "", "packing file does not exist", "check the path");
  std::vector<std::string> sets = a.sets;
  if (!a.solver.empty()) sets.push_back("solver.name=" + a.solver);
  if (!a.snapshot.empty()) sets.push_back("packing.snapshot=\"" + a.snapshot + "\"");
  if (a.units) sets.push_back("output.units=true");
  if (a.allow_overlap) sets.push_back("packing.allow_overlap=true");
  NetworkInput in;
  in.cfg = load_thermal_config(a.config, sets, a.database);
  check_output_paths({{"model.chi_table", in.cfg.chi_table}, {"model.unit_table", in.cfg.unit_table}},
                     outputs);  // named by the config
  const Provenance packing_prov = read_provenance(a.packing);
  in.snap = read_snapshot(a.packing, in.cfg.snapshot);
  in.prov = {a.packing, in.cfg.snapshot + " (" + in.snap.label + ")", packing_prov.generator, packing_prov.git_revision,
             packing_prov.created, packing_prov.config_text, command_line(argc, argv)};
  in.pressures = run_pressures(in.cfg, a.pressures, "--pressures");
  in.temperatures = run_temperatures(in.cfg, a.temperatures, "--temperatures");
  return in;
}

int finish(const NetworkArgs& a, const std::string& json, const std::string& table) {
  write_text_atomic(a.json_path, json + "\n");
  if (!a.quiet) fmt::print("{}", table);
  fmt::print("{}\n", json);
  return 0;
}

std::function<void(const std::string&)> progress_lines(const char* tag, bool on) {
  if (!on) return nullptr;
  return [tag](const std::string& l) { fmt::print(stderr, "[{}] {}\n", tag, l); };
}

}  // namespace gk::thermal_cli
