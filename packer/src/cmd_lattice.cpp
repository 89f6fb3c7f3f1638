// packer lattice: an SC, BCC, FCC or HCP lattice between plates, or a periodic cell.
#include <memory>

#include "gk/cli_main.hpp"
#include "gk/lattice.hpp"
#include "gk/path_guard.hpp"
#include "gk/provenance.hpp"
#include "gk/xdmf.hpp"
#include "packer_cli.hpp"

namespace gk::packer {

CommandRun add_lattice(CLI::App& lat) {
  struct Options {
    std::string kind = "sc", out;
    double radius = 1e-3, gap = 0, plate_gap = 0, cyl = 0;
    bool periodic = false;
    std::vector<int> n{4, 4, 4};
    DemOptions dem;
    CLI::Option* cylinder = nullptr;
  };
  auto o = std::make_shared<Options>();
  lat.add_option("--kind", o->kind, lattice_kind_choices().family().help())
      ->check(CLI::IsMember(lattice_kind_choices().family().names));
  lat.add_option("--radius", o->radius, "grain radius, m")->check(number_at_least(0, true, "m"));
  lat.add_option("--n", o->n, "cells (or HCP sites/layers) along x y z")->expected(3)->delimiter(',');
  lat.add_option("--gap", o->gap, "surface gap between nearest neighbours, m (negative = overlap)")
      ->check(finite_number("m"));
  auto* o_plate_gap =
      lat.add_option("--plate-gap", o->plate_gap, "gap between outer grains and plates, m (negative = overlap)")
          ->check(finite_number("m"));
  o->cylinder = lat.add_option("--cylinder", o->cyl, "cut a cylinder of this radius (m); default: tight box")
                    ->check(number_at_least(0, true, "m"));
  lat.add_flag("--periodic", o->periodic,
               "x, y and z periodic, no plates: the box is the lattice period (the cell tiles space, --gap "
               "holds across its faces)")
      ->excludes(o_plate_gap)
      ->excludes(o->cylinder);
  lat.add_option("--out", o->out, "output HDF5 file")->required();
  add_dem_options(lat, o->dem);

  return [o](int argc, char** argv) {
    LatticeSpec spec;
    spec.kind = parse_lattice_kind(o->kind);
    spec.radius = o->radius;
    spec.gap = o->gap;
    spec.plate_gap = o->plate_gap;
    spec.nx = o->n[0];
    spec.ny = o->n[1];
    spec.nz = o->n[2];
    spec.cylinder = o->cylinder->count() > 0;  // a given --cylinder must be a radius: 0 is not "no cylinder"
    spec.cylinder_radius = o->cyl;
    spec.periodic = o->periodic;
    check_output_paths({}, {{"--out", o->out}, {"XDMF beside --out", xdmf_path_for(o->out)}});
    PackingFile f;
    f.provenance = make_provenance("packer lattice", command_line(argc, argv));
    f.snapshots.push_back(make_lattice(spec));
    f.snapshots.back().label = o->kind;
    f.snapshots.back().dem = o->dem.info();
    f.snapshots.back().dem.overlaps = "geometric";  // --youngs-modulus, if given, is still the one used
    check_overlaps(f.snapshots.back(), o->dem.overlap, o->out);
    write_packing(o->out, f);
    print_summary(o->out, f);
    return 0;
  };
}

}  // namespace gk::packer
