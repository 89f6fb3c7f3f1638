// packer: makes packings (DEM run through LIGGGHTS, lattices), imports them into the project's
// HDF5 format and describes them.
#include <algorithm>
#include <CLI/CLI.hpp>
#include <fmt/core.h>
#include <mpi.h>

#include <filesystem>
#include <sstream>

#include "gk/cli_main.hpp"
#include "gk/cli_parse.hpp"
#include "gk/error.hpp"
#include "gk/heat_reference.hpp"
#include "gk/import.hpp"
#include "gk/lattice.hpp"
#include "gk/overlap.hpp"
#include "gk/path_guard.hpp"
#include "gk/xdmf.hpp"
#include "gk/atomic_file.hpp"
#include "gk/provenance.hpp"
#include "gk/run_config.hpp"
#include "gk/run_output.hpp"
#include "gk/run_protocol.hpp"

namespace {

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// One row per snapshot; the DEM columns are shown when the file records them (packer run).
void print_summary(const std::string& path, const gk::PackingFile& f) {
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
               s.container.height() * 1e3, gk::container_packing_fraction(s), c);
    const auto& d = s.dem;
    if (dem_facts)
      fmt::print(" {:>10.4g} {:>10.4g} {:>9.4g} {:>9.2e} {:>9.2e} {:>9.3g} {:>9.3g}", d.plate_pressure, d.target_pressure,
                 d.plate_force, d.max_overlap, d.mean_overlap, d.youngs_modulus, d.soft_youngs_modulus);
    fmt::print("\n");
  }
}

// `packer run`: every rank reads and checks the config (so a bad one fails before LIGGGHTS
// starts), all ranks drive LIGGGHTS, rank 0 writes.
int run_dem(const std::string& config_path, const std::string& out, int64_t seed_override) {
  const gk::RunOutputPaths paths = gk::run_output_paths(out);
  gk::check_output_paths({{"config", config_path}}, {{"--out", paths.packing},
                                                     {"XDMF beside --out", gk::xdmf_path_for(paths.packing)},
                                                     {"LIGGGHTS script beside --out", paths.script},
                                                     {"run sidecar beside --out", paths.sidecar}});
  gk::RunConfig cfg = gk::load_run_config(config_path);
  // --seed replaces [run] seed (the studies run one config with several seeds); the override
  // is appended to the recorded config text, so the provenance says which seed made the file.
  if (seed_override >= 0) {
    cfg.seed = seed_override;
    cfg.text += fmt::format("\n# packer run --seed {} (replaces [run] seed)\n", seed_override);
  }
  int provided = 0;
  MPI_Init_thread(nullptr, nullptr, MPI_THREAD_SINGLE, &provided);
  int rank = 0, ranks = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &ranks);
  if (rank == 0) std::filesystem::create_directories(paths.work_dir);
  MPI_Barrier(MPI_COMM_WORLD);
  gk::RunResult result = gk::run_protocol(cfg, paths.work_dir, MPI_COMM_WORLD);
  if (rank == 0) {
    gk::write_run_outputs(paths, cfg, result, ranks);
    fmt::print("{}", gk::run_summary(result));
    fmt::print("wrote {} ({} snapshots, {} rank(s)), {}, {}\n", paths.packing, result.packing.snapshots.size(), ranks,
               paths.script, paths.sidecar);
  }
  MPI_Finalize();
  return 0;
}

struct HeatReferenceArgs {
  std::string packing, snapshot = "-1", out, material, materials = "configs/materials.toml";
  gk::HeatReferenceOptions options;
};

// `packer heat-reference`: LIGGGHTS' explicit heat conduction on a frozen snapshot. The
// conductivity comes from --conductivity or from the material's k_s in the materials file.
int heat_reference(HeatReferenceArgs a) {
  const gk::RunOutputPaths paths = gk::run_output_paths(a.out);
  gk::check_output_paths({{"packing", a.packing}, {"--materials", a.materials}},
                         {{"--out", paths.packing}, {"LIGGGHTS script beside --out", paths.script}});
  const gk::Snapshot snap = gk::read_snapshot(a.packing, a.snapshot);
  if (!(a.options.conductivity > 0)) {
    const std::string name = a.material.empty() ? snap.dem.material : a.material;
    if (name.empty() || name == "unknown")
      throw gk::InputError(a.packing, "dem/material", "the snapshot names no material",
                           "pass --conductivity K or --material NAME");
    const gk::MaterialProps m = gk::read_material(a.materials, name, a.packing);
    a.options.conductivity = m.thermal_conductivity;
    a.options.density = m.density;
  }
  int provided = 0;
  MPI_Init_thread(nullptr, nullptr, MPI_THREAD_SINGLE, &provided);
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  if (rank == 0) std::filesystem::create_directories(paths.work_dir);
  MPI_Barrier(MPI_COMM_WORLD);
  const gk::HeatReference r = gk::run_heat_reference(snap, a.options, paths.work_dir, MPI_COMM_WORLD);
  if (rank == 0) {
    gk::write_text_atomic(paths.script, "# LIGGGHTS 3.8.0 commands issued by `packer heat-reference`; replay with\n"
                                        "#   liggghts -in " + paths.script + "\n" + r.script);
    gk::write_heat_reference(a.out, r, a.packing, snap.label, a.options);
    fmt::print("H_in {:.12e} W  H_out {:.12e} W  balance {:.3e}  {} steps  {:.2f} s ({:.2f} s in LIGGGHTS, {} rank(s))  "
               "c_p {:.4g} J/(kg K){}\nwrote {}, {}\n",
               r.heat_in, r.heat_out, r.balance, r.steps, r.wall_seconds, r.engine_seconds, r.ranks, r.heat_capacity,
               r.converged ? "" : "  NOT CONVERGED (raise --max-steps)", a.out, paths.script);
  }
  MPI_Finalize();
  return r.converged ? 0 : 3;
}

}  // namespace

int main(int argc, char** argv) {
  return gk::guarded_main([&]() -> int {
    CLI::App app{"packer: make or import sphere packings in the granular-keff HDF5 format"};
    app.require_subcommand(1);

    // --- shared DEM facts
    std::string material = "unknown";
    double youngs = 0, poisson = 0;
    gk::OverlapLimit overlap;
    auto add_overlap = [&](CLI::App* c) {
      c->add_option("--max-overlap", overlap.max_share,
                    "largest pair or plate overlap, as a share of the smaller diameter")
          ->check(CLI::Range(0.0, 0.999))->capture_default_str();
      c->add_flag("--allow-overlap", overlap.allowed, "accept larger overlaps; recorded in the provenance");
    };
    auto add_dem = [&](CLI::App* c) {
      c->add_option("--material", material, "material name recorded with the packing");
      c->add_option("--youngs-modulus", youngs, "Young's modulus used in the DEM, Pa")->check(gk::number_at_least(0, false, "Pa"));
      c->add_option("--poisson", poisson, "Poisson ratio used in the DEM")->check(CLI::Range(0.0, 0.5));
    };

    // --- lattice
    auto* lat = app.add_subcommand("lattice", "write an SC, BCC, FCC or HCP lattice between plates, or a periodic cell");
    std::string kind = "sc", out_lat;
    double radius = 1e-3, gap = 0, plate_gap = 0, cyl = 0;
    bool lat_periodic = false;
    std::vector<int> n{4, 4, 4};
    lat->add_option("--kind", kind, "sc | bcc | fcc | hcp")->check(CLI::IsMember({"sc", "bcc", "fcc", "hcp"}));
    lat->add_option("--radius", radius, "grain radius, m")->check(gk::number_at_least(0, true, "m"));
    lat->add_option("--n", n, "cells (or HCP sites/layers) along x y z")->expected(3)->delimiter(',');
    lat->add_option("--gap", gap, "surface gap between nearest neighbours, m (negative = overlap)")
        ->check(gk::finite_number("m"));
    auto* o_plate_gap =
        lat->add_option("--plate-gap", plate_gap, "gap between outer grains and plates, m (negative = overlap)")
            ->check(gk::finite_number("m"));
    auto* o_lat_cyl = lat->add_option("--cylinder", cyl, "cut a cylinder of this radius (m); default: tight box")
                          ->check(gk::number_at_least(0, true, "m"));
    lat->add_flag("--periodic", lat_periodic,
                  "x, y and z periodic, no plates: the box is the lattice period (the cell tiles space, --gap "
                  "holds across its faces)")
        ->excludes(o_plate_gap)
        ->excludes(o_lat_cyl);
    lat->add_option("--out", out_lat, "output HDF5 file")->required();
    add_dem(lat);
    add_overlap(lat);

    // --- import
    auto* imp = app.add_subcommand("import", "convert a LIGGGHTS dump or an x y z r table");
    std::string in_file, format = "auto", out_imp, frames = "all";
    double scale = 1.0, cyl_r = 0, zb = NAN, zt = NAN;
    std::vector<double> center{0, 0}, box;
    imp->add_option("input", in_file, "dump or table file")->required()->check(CLI::ExistingFile);
    imp->add_option("--format", format, "dump | xyzr | auto (by extension: .dump/.liggghts = dump)")
        ->check(CLI::IsMember({"auto", "dump", "xyzr"}));
    imp->add_option("--scale", scale, "multiply coordinates and radii (1e-3 for mm)")->check(gk::number_at_least(0, true, "(a factor)"));
    auto* o_cyl = imp->add_option("--cylinder", cyl_r, "cylinder container of this radius, m")
                      ->check(gk::number_at_least(0, true, "m"));
    imp->add_option("--center", center, "cylinder axis position x,y (m)")->expected(2)->delimiter(',')
        ->check(gk::finite_number("m"));
    auto* o_box = imp->add_option("--box", box, "box container xmin,xmax,ymin,ymax (m)")->expected(4)->delimiter(',')
                      ->check(gk::finite_number("m"));
    o_cyl->excludes(o_box);
    // NaN marks "not given" below: a given value must be finite
    imp->add_option("--z-bottom", zb, "bottom plate height, m (default: lowest grain surface)")
        ->check(gk::finite_number("m"));
    imp->add_option("--z-top", zt, "top plate height, m (default: highest grain surface)")->check(gk::finite_number("m"));
    imp->add_option("--frames", frames, "all | last");
    imp->add_option("--out", out_imp, "output HDF5 file")->required();
    add_dem(imp);
    add_overlap(imp);

    // --- info
    auto* info = app.add_subcommand("info", "describe a packing file");
    std::string info_file;
    info->add_option("file", info_file)->required();

    // --- run
    auto* run = app.add_subcommand("run", "DEM packing through LIGGGHTS: insert, settle, compress, vibrate");
    std::string run_config, run_out;
    int64_t run_seed = -1;
    run->add_option("config", run_config, "protocol config (TOML), e.g. configs/packer/small.toml")->required();
    run->add_option("--seed", run_seed, "random seed, replacing [run] seed of the config (whole number in [0, 1e9])")
        ->check(CLI::Range(int64_t{0}, int64_t{1000000000}));
    run->add_option("--out", run_out, "output packing (.h5); X.in, X.run.json and X.liggghts/ are written beside it")
        ->required();

    // --- heat-reference
    auto* heat = app.add_subcommand("heat-reference",
                                    "LIGGGHTS fix heat/gran/conduction on a frozen snapshot, stepped to a steady heat balance");
    HeatReferenceArgs ha;
    heat->add_option("packing", ha.packing, "packing file (.h5)")->required()->check(CLI::ExistingFile);
    heat->add_option("--snapshot", ha.snapshot, "snapshot index (-1 = last) or label");
    heat->add_option("--out", ha.out, "reference output (.h5); X.in and X.liggghts/ are written beside it")->required();
    heat->add_option("--conductivity", ha.options.conductivity, "k of grains and plates, W/mK (default: k_s of the material)")
        ->check(gk::number_at_least(0, true, "W/mK"));
    heat->add_option("--material", ha.material, "material table for k_s and density (default: the snapshot's)");
    heat->add_option("--materials", ha.materials, "materials file")->check(CLI::ExistingFile);
    heat->add_option("--tolerance", ha.options.balance_tolerance, "stop at |H_in - H_out| / H_in below this");
    heat->add_option("--temperature-tolerance", ha.options.temperature_tolerance,
                     "... and no grain temperature changed by more than this x (T_hot - T_cold) over a check");
    heat->add_option("--start", ha.options.start,
                     "initial grain temperatures: uniform (cold plate, heated from the top as in the paper) or linear");
    heat->add_option("--max-steps", ha.options.max_steps, "give up after this many steps");

    if (auto code = gk::parse_command_line(app, argc, argv)) return *code;
    if (*run) return run_dem(run_config, run_out, run_seed);
    if (*heat) return heat_reference(ha);
    const std::string cmd = gk::command_line(argc, argv);
    const gk::DemInfo dem{material, youngs, poisson};

    if (*lat) {
      gk::LatticeSpec spec;
      spec.kind = gk::parse_lattice_kind(kind);
      spec.radius = radius;
      spec.gap = gap;
      spec.plate_gap = plate_gap;
      spec.nx = n[0];
      spec.ny = n[1];
      spec.nz = n[2];
      spec.cylinder = o_lat_cyl->count() > 0;  // a given --cylinder must be a radius: 0 is not "no cylinder"
      spec.cylinder_radius = cyl;
      spec.periodic = lat_periodic;
      gk::check_output_paths({}, {{"--out", out_lat}, {"XDMF beside --out", gk::xdmf_path_for(out_lat)}});
      gk::PackingFile f;
      f.provenance = gk::make_provenance("packer lattice", cmd);
      f.snapshots.push_back(gk::make_lattice(spec));
      f.snapshots.back().label = kind;
      f.snapshots.back().dem = dem;
      f.snapshots.back().dem.overlaps = "geometric";  // --youngs-modulus, if given, is still the one used
      gk::check_overlaps(f.snapshots.back(), overlap, out_lat);
      gk::write_packing(out_lat, f);
      print_summary(out_lat, f);
      return 0;
    }
    if (*imp) {
      gk::check_output_paths({{"input", in_file}},
                             {{"--out", out_imp}, {"XDMF beside --out", gk::xdmf_path_for(out_imp)}});
      if (format == "auto") format = (ends_with(in_file, ".dump") || ends_with(in_file, ".liggghts")) ? "dump" : "xyzr";
      std::vector<gk::Snapshot> snaps;
      std::vector<gk::DumpBox> boxes;
      if (format == "dump") snaps = gk::read_liggghts_dump(in_file, scale, &boxes);
      else snaps.push_back(gk::read_xyzr(in_file, scale));
      boxes.resize(snaps.size());
      if (frames == "last" && snaps.size() > 1) {
        snaps.erase(snaps.begin(), snaps.end() - 1);
        boxes.erase(boxes.begin(), boxes.end() - 1);
      }
      // A periodic dump box is the domain: the lateral container comes from the dump.
      const auto periodic = [](const gk::DumpBox& b) { return b.periodic[0] || b.periodic[1] || b.periodic[2]; };
      const bool dump_periodic = std::any_of(boxes.begin(), boxes.end(), periodic);
      if (dump_periodic && (*o_cyl || *o_box))
        throw gk::InputError(in_file, "ITEM: BOX BOUNDS",
                             "the dump's box is periodic, so it is the container; --cylinder/--box would put walls "
                             "where the simulation had none",
                             "drop --cylinder/--box");
      if (!dump_periodic && !*o_cyl && !*o_box)
        throw gk::InputError(in_file, "--cylinder/--box", "container not given",
                             "pass --cylinder R [--center x,y] or --box xmin,xmax,ymin,ymax (or import a dump with "
                             "a periodic box)");
      gk::PackingFile f;
      f.provenance = gk::make_provenance("packer import", cmd);
      for (auto& s : snaps) {
        double lo = INFINITY, hi = -INFINITY;
        for (size_t i = 0; i < s.size(); ++i) {
          lo = std::min(lo, s.position[i][2] - s.radius[i]);
          hi = std::max(hi, s.position[i][2] + s.radius[i]);
        }
        const double b = std::isnan(zb) ? lo : zb, t = std::isnan(zt) ? hi : zt;
        const gk::DumpBox& dump_box = boxes[&s - snaps.data()];
        if (dump_periodic) {
          s.container = gk::periodic_domain_of_dump(dump_box, b, t, in_file);
          if (s.container.periodic(2) && (!std::isnan(zb) || !std::isnan(zt)))
            throw gk::InputError(in_file, "--z-bottom/--z-top", "the dump's box is periodic along z: it has no plates",
                                 "drop --z-bottom/--z-top");
          for (gk::Vec3& p : s.position) p = s.container.wrap(p);  // dumps may hold atoms just outside the box
        } else {
          s.container = *o_cyl ? gk::Domain::cylinder(center[0], center[1], cyl_r, b, t)
                               : gk::Domain::box(box[0], box[1], box[2], box[3], b, t);
        }
        s.dem = dem;
        gk::check_overlaps(s, overlap, in_file);
      }
      f.snapshots = std::move(snaps);
      gk::write_packing(out_imp, f);
      print_summary(out_imp, f);
      return 0;
    }
    if (*info) {
      print_summary(info_file, gk::read_packing(info_file));
      return 0;
    }
    return 1;
  });
}
