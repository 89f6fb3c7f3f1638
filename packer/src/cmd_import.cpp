// packer import: a LIGGGHTS dump or an x y z r table into the project's HDF5 format.
#include <algorithm>
#include <cmath>
#include <memory>

#include "gk/cli_main.hpp"
#include "gk/error.hpp"
#include "gk/import.hpp"
#include "gk/path_guard.hpp"
#include "gk/provenance.hpp"
#include "gk/xdmf.hpp"
#include "packer_cli.hpp"

namespace gk::packer {
namespace {

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

}  // namespace

CommandRun add_import(CLI::App& imp) {
  struct Options {
    std::string in_file, format = "auto", out, frames = "all";
    double scale = 1.0, cyl_r = 0, zb = NAN, zt = NAN;
    std::vector<double> center{0, 0}, box;
    DemOptions dem;
    CLI::Option *cylinder = nullptr, *box_option = nullptr;
  };
  auto o = std::make_shared<Options>();
  imp.add_option("input", o->in_file, "dump or table file")->required()->check(CLI::ExistingFile);
  imp.add_option("--format", o->format, "dump | xyzr | auto (by extension: .dump/.liggghts = dump)")
      ->check(CLI::IsMember({"auto", "dump", "xyzr"}));
  imp.add_option("--scale", o->scale, "multiply coordinates and radii (1e-3 for mm)")->check(number_at_least(0, true, "(a factor)"));
  o->cylinder = imp.add_option("--cylinder", o->cyl_r, "cylinder container of this radius, m")
                    ->check(number_at_least(0, true, "m"));
  imp.add_option("--center", o->center, "cylinder axis position x,y (m)")->expected(2)->delimiter(',')
      ->check(finite_number("m"));
  o->box_option = imp.add_option("--box", o->box, "box container xmin,xmax,ymin,ymax (m)")->expected(4)->delimiter(',')
                      ->check(finite_number("m"));
  o->cylinder->excludes(o->box_option);
  // NaN marks "not given" below: a given value must be finite
  imp.add_option("--z-bottom", o->zb, "bottom plate height, m (default: lowest grain surface)")
      ->check(finite_number("m"));
  imp.add_option("--z-top", o->zt, "top plate height, m (default: highest grain surface)")->check(finite_number("m"));
  imp.add_option("--frames", o->frames, "all | last");
  imp.add_option("--out", o->out, "output HDF5 file")->required();
  add_dem_options(imp, o->dem);

  return [o](int argc, char** argv) {
    const bool cylinder = o->cylinder->count() > 0, box = o->box_option->count() > 0;
    check_output_paths({{"input", o->in_file}}, {{"--out", o->out}, {"XDMF beside --out", xdmf_path_for(o->out)}});
    std::string format = o->format;
    if (format == "auto") format = (ends_with(o->in_file, ".dump") || ends_with(o->in_file, ".liggghts")) ? "dump" : "xyzr";
    std::vector<Snapshot> snaps;
    std::vector<DumpBox> boxes;
    if (format == "dump") snaps = read_liggghts_dump(o->in_file, o->scale, &boxes);
    else snaps.push_back(read_xyzr(o->in_file, o->scale));
    boxes.resize(snaps.size());
    if (o->frames == "last" && snaps.size() > 1) {
      snaps.erase(snaps.begin(), snaps.end() - 1);
      boxes.erase(boxes.begin(), boxes.end() - 1);
    }
    // A periodic dump box is the domain: the lateral container comes from the dump.
    const auto periodic = [](const DumpBox& b) { return b.periodic[0] || b.periodic[1] || b.periodic[2]; };
    const bool dump_periodic = std::any_of(boxes.begin(), boxes.end(), periodic);
    if (dump_periodic && (cylinder || box))
      throw InputError(o->in_file, "ITEM: BOX BOUNDS",
                       "the dump's box is periodic, so it is the container; --cylinder/--box would put walls "
                       "where the simulation had none",
                       "drop --cylinder/--box");
    if (!dump_periodic && !cylinder && !box)
      throw InputError(o->in_file, "--cylinder/--box", "container not given",
                       "pass --cylinder R [--center x,y] or --box xmin,xmax,ymin,ymax (or import a dump with "
                       "a periodic box)");
    PackingFile f;
    f.provenance = make_provenance("packer import", command_line(argc, argv));
    for (auto& s : snaps) {
      double lo = INFINITY, hi = -INFINITY;
      for (size_t i = 0; i < s.size(); ++i) {
        lo = std::min(lo, s.position[i][2] - s.radius[i]);
        hi = std::max(hi, s.position[i][2] + s.radius[i]);
      }
      const double b = std::isnan(o->zb) ? lo : o->zb, t = std::isnan(o->zt) ? hi : o->zt;
      const DumpBox& dump_box = boxes[&s - snaps.data()];
      if (dump_periodic) {
        s.container = periodic_domain_of_dump(dump_box, b, t, o->in_file);
        if (s.container.periodic(2) && (!std::isnan(o->zb) || !std::isnan(o->zt)))
          throw InputError(o->in_file, "--z-bottom/--z-top", "the dump's box is periodic along z: it has no plates",
                           "drop --z-bottom/--z-top");
        for (Vec3& p : s.position) p = s.container.wrap(p);  // dumps may hold atoms just outside the box
      } else {
        s.container = cylinder ? Domain::cylinder(o->center[0], o->center[1], o->cyl_r, b, t)
                               : Domain::box(o->box[0], o->box[1], o->box[2], o->box[3], b, t);
      }
      s.dem = o->dem.info();
      check_overlaps(s, o->dem.overlap, o->in_file);
    }
    f.snapshots = std::move(snaps);
    write_packing(o->out, f);
    print_summary(o->out, f);
    return 0;
  };
}

}  // namespace gk::packer
