// structure: radical-cell volumes, S6 and q6 of a packing; maps; grain tensor correlations.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <cmath>
#include <iostream>
#include <nlohmann/json.hpp>

#include "gk/atomic_file.hpp"
#include "gk/cli_main.hpp"
#include "gk/cli_parse.hpp"
#include "gk/error.hpp"
#include "gk/grain_tensor.hpp"
#include "gk/grid_map.hpp"
#include "gk/h5.hpp"
#include "gk/number_text.hpp"
#include "gk/packing.hpp"
#include "gk/path_guard.hpp"
#include "gk/provenance.hpp"
#include "gk/structure.hpp"
#include "gk/structure_io.hpp"
#include "gk/xdmf.hpp"

namespace {

// The one-line JSON summary goes to stdout (last line) and, if asked, to a file.
void emit_json(const std::string& line, const std::string& json_path) {
  std::cout << line << "\n";
  if (!json_path.empty()) gk::write_text_atomic(json_path, line + "\n");
}

nlohmann::json finite_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

// "last" or an index into the result's solves.
const gk::ThermalSolve& pick_solve(const gk::ThermalResult& r, int index) {
  if (index < 0 || size_t(index) >= r.solves.size())
    throw gk::InputError(r.path, "/solves", fmt::format("has {} solve(s); --solve {} does not exist",
                                                        r.solves.size(), index));
  return r.solves[size_t(index)];
}

// k* of eq. 4-2 divides by the fitted gradient: a bed too thin for the eq. 2-14 fit has none.
gk::GrainTensor tensor_of(const gk::ThermalResult& r, const gk::ThermalSolve& s, const std::vector<double>& volume) {
  if (!std::isfinite(s.gradient))
    throw gk::InputError(r.path, s.group + "/gradient",
                         "has no fitted temperature gradient (the bed is too thin for eq. 2-14), so the grain "
                         "tensor k* of eq. 4-2 is undefined",
                         "use a packing at least four grain diameters tall");
  return gk::grain_tensor(s, volume);
}

struct AnalyseArgs {
  std::string packing, out, snapshot, json;
  gk::StructureOptions opt;
};

int run_analyse(const AnalyseArgs& a, const std::string& cmdline) {
  gk::check_structure_options(a.opt);
  gk::check_output_paths({{"packing", a.packing}},
                         {{"--out", a.out}, {"XDMF beside --out", gk::xdmf_path_for(a.out)}, {"--json", a.json}});
  gk::PackingFile pf = gk::read_packing(a.packing);
  // Resolve the selector to an index so the structure file names its snapshot exactly.
  const gk::Snapshot chosen = gk::read_snapshot(a.packing, a.snapshot);
  size_t index = pf.snapshots.size() - 1;
  for (size_t i = 0; i < pf.snapshots.size(); ++i)
    if (pf.snapshots[i].label == chosen.label && pf.snapshots[i].id == chosen.id) index = i;
  const gk::StructureResult r = gk::analyse_structure(chosen, a.opt, a.packing);
  gk::check_interior_left(r, a.packing);
  gk::write_structure(a.out, chosen, r, gk::make_provenance("structure analyse", cmdline),
                      a.packing, std::to_string(index));
  std::cout << fmt::format("structure of {} (snapshot {} '{}') -> {}\n", a.packing, index,
                           chosen.label, a.out)
            << gk::structure_summary_text(r);
  emit_json(gk::structure_summary_json(r, a.out), a.json);
  return 0;
}

struct MapArgs {
  std::string structure, packing, result, out, csv;
  std::vector<std::string> fields{"phi_V", "S6"};
  int solve = 0;
  double bin = 0;       // used only when bin_given
  bool bin_given = false;  // else one mean grain diameter
  bool interior_only = false;
};

int run_map(const MapArgs& a, const std::string& cmdline) {
  // A given --bin must be a cell size: 0 is not "the default" (omitting --bin is).
  if (a.bin_given && !(a.bin > 0 && std::isfinite(a.bin)))
    throw gk::InputError("", "--bin", fmt::format("must be a positive, finite cell size in m (got {:g})", a.bin),
                         "give a size such as 2e-3, or omit --bin for one mean grain diameter");
  const gk::StructureFile sf = gk::read_structure(a.structure);
  gk::check_output_paths({{"structure", a.structure}, {"--result", a.result},
                          {"packing", a.packing.empty() ? sf.source_packing : a.packing}},
                         {{"--out", a.out}, {"--csv", a.csv}});
  const gk::Snapshot s = gk::structure_snapshot(sf, a.packing);
  gk::ThermalResult tr;
  const gk::ThermalSolve* solve = nullptr;
  gk::GrainTensor tensor;
  if (!a.result.empty()) {
    tr = gk::read_thermal_result(a.result);
    gk::check_same_grains(tr, sf.id, a.structure);
    solve = &pick_solve(tr, a.solve);
    tensor = tensor_of(tr, *solve, sf.result.grains.volume);
  }
  const double bin = a.bin_given ? a.bin : gk::mean_diameter(s.radius);
  const gk::MapGrid grid = gk::make_map_grid(s.container, bin);
  const std::vector<uint8_t> mask = a.interior_only ? sf.result.grains.interior : std::vector<uint8_t>{};
  std::vector<gk::FieldMap> maps;
  for (const auto& name : a.fields) {
    std::vector<double> v = gk::structure_field(sf, name);
    if (v.empty() && solve) v = gk::thermal_field(*solve, tensor, name);
    if (v.empty()) {
      std::string known;
      for (const auto& n : gk::structure_field_names()) known += " " + n;
      for (const auto& n : gk::thermal_field_names()) known += " " + n;
      throw gk::InputError(a.result.empty() ? a.structure : a.result, "--field " + name,
                           "unknown field" + std::string(solve ? "" : " (thermal fields need --result)"),
                           "use one of:" + known);
    }
    maps.push_back(gk::bin_field(grid, s.container, s.position, v, mask, name));
  }
  gk::write_maps_h5(a.out, grid, maps, gk::make_provenance("structure map", cmdline));
  if (!a.csv.empty()) gk::write_text_atomic(a.csv, gk::maps_csv(grid, maps));
  std::cout << fmt::format("map of {} field(s) on a {} x {} grid ({} x z, bin {:.4g} m) -> {}{}\n",
                           maps.size(), grid.n0, grid.nz, grid.radial ? "radial distance" : "x",
                           bin, a.out, a.csv.empty() ? "" : " and " + a.csv);
  nlohmann::json j{{"stage", "structure map"}, {"output", a.out}, {"csv", a.csv},
                   {"n0", grid.n0}, {"nz", grid.nz}, {"bin", bin}, {"fields", a.fields}};
  emit_json(j.dump(), "");
  return 0;
}

struct CorrelateArgs {
  std::string structure, result, out, json;
};

int run_correlate(const CorrelateArgs& a, const std::string& cmdline) {
  gk::check_output_paths({{"structure", a.structure}, {"result", a.result}},
                         {{"--out", a.out}, {"XDMF beside --out", gk::xdmf_path_for(a.out)}, {"--json", a.json}});
  const gk::StructureFile sf = gk::read_structure(a.structure);
  const gk::ThermalResult tr = gk::read_thermal_result(a.result);
  gk::check_same_grains(tr, sf.id, a.structure);
  const gk::GrainStructure& g = sf.result.grains;
  nlohmann::json summary{{"stage", "structure correlate"}, {"output", a.out}, {"solves", nlohmann::json::array()}};
  std::vector<gk::XdmfGrid> grids;
  gk::AtomicOutput out(a.out);
  {
    gk::h5::Handle file = gk::h5::create_file(out.temp_path());
    const auto prov = gk::make_provenance("structure correlate", cmdline);
    gk::h5::set_attr(file.id(), "format", "granular-keff/grain-tensor");
    gk::h5::set_attr(file.id(), "structure", a.structure);
    gk::h5::set_attr(file.id(), "result", a.result);
    gk::h5::set_attr(file.id(), "git_revision", prov.git_revision);
    gk::h5::set_attr(file.id(), "created", prov.created);
    gk::h5::set_attr(file.id(), "config_text", prov.config_text);
    gk::h5::Handle gr = gk::h5::create_group(file.id(), "grains");
    std::vector<double> pos;
    for (const auto& p : sf.position) pos.insert(pos.end(), p.begin(), p.end());
    gk::h5::write(gr.id(), "id", sf.id);
    gk::h5::write(gr.id(), "position", pos, 3);
    gk::h5::Handle solves = gk::h5::create_group(file.id(), "solves");
    std::cout << fmt::format("grain tensor of {} with {} -> {}\n", a.result, a.structure, a.out);
    std::cout << "  solve  P_gas[Pa]   k_eff_flux  <k_zz>_V    <k_zz>_V,int  r(S6,kzz) r(S6,thz) r(phiV,kzz)  interior\n";
    for (const auto& s : tr.solves) {
      const gk::GrainTensor t = tensor_of(tr, s, g.volume);
      const gk::GrainCorrelation c = gk::correlate(g, s, t);
      const std::string name = s.group.substr(s.group.rfind('/') + 1);
      gk::h5::Handle sg = gk::h5::create_group(solves.id(), name);
      std::vector<double> kz;
      for (size_t i = 0; i < t.k_zz.size(); ++i) kz.insert(kz.end(), {t.k_zx[i], t.k_zy[i], t.k_zz[i]});
      gk::h5::write(sg.id(), "k_z", kz, 3);
      gk::h5::write_unit(sg.id(), "k_z", "W/mK");
      gk::h5::write(sg.id(), "theta_z", t.theta_z);
      gk::h5::write_unit(sg.id(), "theta_z", "rad");
      std::vector<std::pair<std::string, double>> attrs{
          {"gas_pressure", s.gas_pressure}, {"k_eff_flux", s.k_eff_flux}, {"k_eff_gradient", s.k_eff_gradient}};
      for (auto& f : gk::correlation_fields(c)) attrs.push_back(std::move(f));
      nlohmann::json js{{"solve", name}, {"interior_grains", c.grains},
                        {"bootstrap", {{"resamples", gk::BootstrapOptions{}.resamples},
                                       {"seed", gk::BootstrapOptions{}.seed}, {"level", gk::BootstrapOptions{}.level}}}};
      for (const auto& [k, v] : attrs) {  // a coefficient that is not defined is left out, never NaN
        if (std::isfinite(v)) gk::h5::set_attr(sg.id(), k, v);
        js[k] = finite_or_null(v);
      }
      gk::h5::set_attr(sg.id(), "interior_grains", int64_t(c.grains));
      summary["solves"].push_back(js);
      // Pearson r is undefined for a constant field (a perfect lattice's S6): "-", never nan.
      std::cout << fmt::format("  {:>5}  {:<10.4g}  {:<10.5g}  {:<10}  {:<12}  {:>8}  {:>8}  {:>10}  {}\n",
                               name, s.gas_pressure, s.k_eff_flux, gk::number_or_dash(c.kzz_volume_mean, "{:.5g}"),
                               gk::number_or_dash(c.kzz_volume_mean_interior, "{:.5g}"),
                               gk::number_or_dash(c.pearson_s6_kzz, "{:.4f}"),
                               gk::number_or_dash(c.pearson_s6_theta, "{:.4f}"),
                               gk::number_or_dash(c.pearson_phi_kzz, "{:.4f}"), c.grains);
      gk::XdmfGrid xg{"solve_" + name, sf.id.size(), "/grains/position", s.gas_pressure, {}};
      xg.fields.push_back({"k_z", "/solves/" + name + "/k_z", 3});
      xg.fields.push_back({"theta_z", "/solves/" + name + "/theta_z"});
      grids.push_back(xg);
    }
  }
  out.commit();  // the data first: an XDMF never points at a missing file
  gk::write_xdmf(gk::xdmf_path_for(a.out), gk::file_name_of(a.out), grids);
  emit_json(summary.dump(), a.json);
  return 0;
}

}  // namespace



int main(int argc, char** argv) {
  return gk::guarded_main([&] {
    CLI::App app{"structure: radical Voronoi cells, bond order S6/q6, maps and grain-tensor correlations"};
    app.require_subcommand(1);
    const std::string cmdline = gk::command_line(argc, argv);

    AnalyseArgs an;
    auto* sa = app.add_subcommand("analyse", "phi_V, S6, q6, contacts per grain and global means");
    sa->add_option("packing", an.packing, "PACKING.h5")->required()->check(CLI::ExistingFile);
    sa->add_option("--out", an.out, "STRUCTURE.h5 (an XDMF file is written next to it)")->required();
    sa->add_option("--snapshot", an.snapshot, "snapshot index or label (default: last)");
    sa->add_option("--threshold", an.opt.s6_threshold, "d6 threshold of an ordered bond")->capture_default_str();
    sa->add_option("--ordered-s6", an.opt.ordered_s6, "a grain with S6 >= this counts in ordered_fraction")
        ->check(CLI::Range(1, 64))->capture_default_str();
    sa->add_option("--gap-epsilon", an.opt.gap_epsilon, "gap neighbours: h <= eps r_ij")->capture_default_str();
    sa->add_option("--wall-exclusion", an.opt.wall_exclusion_diameters,
                   "grains within this many diameters of a wall are not interior")->capture_default_str();
    sa->add_option("--json", an.json, "also write the one-line JSON summary here");
    sa->add_option("--max-overlap", an.opt.overlap.max_share,
                   "largest pair or plate overlap, as a share of the smaller diameter")->capture_default_str();
    sa->add_flag("--allow-overlap", an.opt.overlap.allowed,
                 "accept larger overlaps (artificial media with scaled radii); recorded in the provenance");

    MapArgs mp;
    auto* sm = app.add_subcommand("map", "bin per-grain fields on a (radial|x, z) grid");
    sm->add_option("structure", mp.structure, "STRUCTURE.h5")->required()->check(CLI::ExistingFile);
    sm->add_option("--out", mp.out, "MAP.h5")->required();
    sm->add_option("--csv", mp.csv, "also write the cells as CSV");
    sm->add_option("--field", mp.fields, "fields to map (repeat); structure fields or, with --result, "
                                        "temperature, H_flow, k_zx, k_zy, k_zz, theta_z")->capture_default_str();
    sm->add_option("--result", mp.result, "RESULT.h5 of the thermal stage")->check(CLI::ExistingFile);
    sm->add_option("--solve", mp.solve, "solve index in RESULT.h5")->capture_default_str();
    auto* o_bin = sm->add_option("--bin", mp.bin, "cell size in m, > 0 (default: mean grain diameter)");
    sm->add_option("--packing", mp.packing, "packing file, if moved since `analyse`");
    sm->add_flag("--interior-only", mp.interior_only, "map interior grains only");

    CorrelateArgs co;
    auto* sc = app.add_subcommand("correlate", "grain tensor k_z, theta_z and Pearson coefficients");
    sc->add_option("structure", co.structure, "STRUCTURE.h5")->required()->check(CLI::ExistingFile);
    sc->add_option("result", co.result, "RESULT.h5")->required()->check(CLI::ExistingFile);
    sc->add_option("--out", co.out, "GRAIN_TENSOR.h5 (an XDMF file is written next to it)")->required();
    sc->add_option("--json", co.json, "also write the one-line JSON summary here");

    if (auto code = gk::parse_command_line(app, argc, argv)) return *code;
    if (*sa) return run_analyse(an, cmdline);
    if (*sm) {
      mp.bin_given = o_bin->count() > 0;
      return run_map(mp, cmdline);
    }
    return run_correlate(co, cmdline);
  });
}
