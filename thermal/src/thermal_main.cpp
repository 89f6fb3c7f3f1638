// thermal: steady heat conduction through a packing by the modified BOB network.
#include <CLI/CLI.hpp>
#include <fmt/core.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "gk/atomic_file.hpp"
#include "gk/cli_main.hpp"
#include "gk/cli_parse.hpp"
#include "gk/chi_table.hpp"
#include "gk/elapsed.hpp"
#include "gk/error.hpp"
#include "gk/fem_unit.hpp"
#include "gk/path_guard.hpp"
#include "gk/thermal_output.hpp"
#include "gk/thermal_solve.hpp"
#include "gk/thermal_tensor.hpp"
#include "gk/xdmf.hpp"

namespace fs = std::filesystem;

int main(int argc, char** argv) {
  return gk::guarded_main([&]() -> int {
    CLI::App app{"thermal: effective conductivity of a packing (modified Batchelor & O'Brien network)"};
    app.require_subcommand(1);
    auto* solve = app.add_subcommand("solve", "solve the steady network of one packing snapshot");
    auto* tensor = app.add_subcommand(
        "tensor",
        "effective conductivity tensor K of a fully periodic cell or a laterally periodic bed between plates "
        "(homogenisation)");
    std::string packing, config, out, snapshot, solver, json_path, database = gk::default_database_dir();
    std::vector<std::string> sets;
    std::vector<double> pressures;
    bool units = false, quiet = false, progress = false, allow_overlap = false;
    // Options both network commands read the same way.
    for (CLI::App* c : {solve, tensor}) {
      c->add_option("packing", packing, "packing HDF5 file")->required();
      c->add_option("--config", config, "thermal config TOML (default: built-in defaults)");
      c->add_option("--set", sets, "override, e.g. --set gas.pressure=1e3 (repeatable)");
      c->add_option("--snapshot", snapshot, "snapshot index or label (default: last)");
      c->add_option("--solver", solver, "cholmod | amg | pcg | auto")->check(CLI::IsMember({"cholmod", "amg", "pcg", "auto"}));
      c->add_option("--database", database, "directory with materials.toml and gases.toml");
      c->add_option("--json", json_path, "also write the one-line JSON summary here");
      c->add_flag("--allow-overlap", allow_overlap,
                  "accept overlaps beyond packing.max_overlap (artificial media); recorded in the provenance");
      c->add_flag("--quiet", quiet, "print only the JSON summary");
      c->add_option("--pressures", pressures, "sweep: gas pressures in Pa, comma separated")->delimiter(',');
    }
    solve->add_option("--out", out, "result HDF5 file (an XDMF and a JSON file go next to it)")->required();
    tensor->add_option("--out", out, "result HDF5 file (a JSON file goes next to it)")->required();
    solve->add_flag("--units", units, "store every unit (endpoints, kind, conductance, heat flow)");
    solve->add_flag("--progress", progress, "stage lines on stderr (default: on above 1e5 grains)");
    tensor->add_flag("--progress", progress, "one line per pressure on stderr (default: on for a sweep)");

    auto* unit = app.add_subcommand("unit", "FEM contact unit of sec. 2.2: H_FEM, H_BOB and chi (eq. 2-4)");
    gk::fem::UnitGeometry ug;
    double tolerance = 1e-3;
    int max_refinements = 4;
    std::string unit_json_path;
    unit->add_option("--alpha", ug.alpha, "k_s / k_g")->required();
    auto* opt_rc = unit->add_option("--contact-radius", ug.contact_radius, "r_cont / r_c (contacting unit)");
    auto* opt_h = unit->add_option("--gap", ug.gap, "h / r_c (separated unit)");
    opt_rc->excludes(opt_h);
    unit->add_option("--tolerance", tolerance, "refine until H_FEM changes by less than this (relative)");
    unit->add_option("--max-refinements", max_refinements, "uniform refinements of the base mesh at most");
    unit->add_option("--json", unit_json_path, "also write the JSON line here");
    gk::fem::MeshOptions mesh_opt;
    unit->add_option("--neck-size", mesh_opt.neck_size_factor, "element size at the neck / neck scale");
    unit->add_option("--growth", mesh_opt.growth, "element size growth per unit distance from the neck");

    auto* table = app.add_subcommand("chi-table", "FEM units over the paper's grid; fit chi = a alpha^b (Fig. 3)");
    gk::fem::ChiGrid grid;
    std::string table_out;
    table->add_option("--out", table_out, "table HDF5 file (OUT.units.tsv and OUT.fit.tsv go next to it)")->required();
    table->add_option("--alphas", grid.alphas, "alphas, comma separated")->delimiter(',');
    table->add_option("--contact-radii", grid.contact_radii, "r_cont / r_c, comma separated")->delimiter(',');
    table->add_option("--gaps", grid.gaps, "h / r_c, comma separated")->delimiter(',');
    table->add_option("--tolerance", grid.tolerance, "refine until H_FEM changes by less than this");
    if (auto code = gk::parse_command_line(app, argc, argv)) return *code;

    if (*table) {
      if (!(grid.tolerance > 0 && grid.tolerance < 1))
        throw gk::InputError("thermal chi-table", "--tolerance", "must be in (0, 1)", "e.g. 1e-3");
      gk::require_parent_dir(table_out, "--out");
      gk::check_output_paths({}, {{"--out", table_out}, {"units table beside --out", gk::sibling_path(table_out, ".units.tsv")},
                                  {"fit table beside --out", gk::sibling_path(table_out, ".fit.tsv")}});
      const auto t0 = std::chrono::steady_clock::now();
      const auto units = gk::fem::compute_chi_table(
          grid, [](size_t done, size_t total, const gk::fem::ConvergedUnit& u, double elapsed) {
            const double eta = elapsed / done * (total - done);
            fmt::print(stderr, "[chi-table] {:3d}/{} {:28s} H_FEM {:.5e} chi {:8.4f} {}{:.1f} s, ETA {:.0f} s\n", done,
                       total, u.geometry.describe(), u.h_fem, std::isfinite(u.chi) ? u.chi : 0.0,
                       u.converged ? "" : "NOT CONVERGED ", u.seconds, eta);
          });
      const std::vector<gk::fem::PowerFit> fits = gk::fem::standard_fits(units);
      const double seconds = gk::seconds_since(t0);
      gk::fem::write_chi_table(table_out, grid, units, fits, gk::command_line(argc, argv), seconds);
      gk::write_text_atomic(gk::sibling_path(table_out, ".units.tsv"), gk::fem::chi_units_tsv(units));
      gk::write_text_atomic(gk::sibling_path(table_out, ".fit.tsv"), gk::fem::chi_fit_tsv(fits));
      for (const auto& f : fits)
        fmt::print("fit ({:17s}): chi = ({:.4f} +- {:.4f}) alpha^({:.4f} +- {:.4f}); chi(10) = {:.3f}, chi(120) = {:.3f}\n",
                   f.rule, f.a, f.a_err, f.b, f.b_err, f.at(10), f.at(120));
      fmt::print("paper (eq. 2-5): chi = 1.3121 alpha^-0.19; chi(10) = 0.847, chi(120) = 0.528\n");
      fmt::print("{} units in {:.1f} s -> {}\n", units.size(), seconds, table_out);
      return 0;
    }

    if (*unit) {
      gk::fem::validate(ug, "thermal unit");
      if (!unit_json_path.empty()) gk::require_parent_dir(unit_json_path, "--json");
      gk::check_output_paths({}, {{"--json", unit_json_path}});
      if (!(tolerance > 0 && tolerance < 1))
        throw gk::InputError("thermal unit", "--tolerance", "must be in (0, 1)", "e.g. 1e-3");
      if (max_refinements < 1 || max_refinements > 6)
        throw gk::InputError("thermal unit", "--max-refinements", "must be 1 ... 6");
      const gk::fem::ConvergedUnit c = gk::fem::solve_unit_converged(ug, tolerance, max_refinements, mesh_opt);
      const std::string json = gk::fem::unit_json(c, tolerance);
      if (!unit_json_path.empty()) gk::write_text_atomic(unit_json_path, json + "\n");
      fmt::print("{}{}\n", gk::fem::unit_text(c, tolerance), json);
      return 0;
    }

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
    gk::check_output_paths({{"model.chi_table", cfg.chi_table}}, outputs);  // named by the config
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
    auto results = problem.solve(ps, progress_lines("thermal", progress || snap.size() > 100000));

    gk::write_thermal_result(out, problem, results, prov);
    return finish(gk::summary_json(problem, results), gk::summary_table(problem, results));
  });
}
