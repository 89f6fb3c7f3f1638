// packer tile: a fully periodic packing repeated nx x ny x nz times (the same periodic medium in
// a box large enough for a network's neighbour search; thermal-fem cell reduces it back).
#include <fmt/core.h>

#include <memory>

#include "gk/cli_main.hpp"
#include "gk/error.hpp"
#include "gk/path_guard.hpp"
#include "gk/provenance.hpp"
#include "gk/xdmf.hpp"
#include "packer_cli.hpp"

namespace gk::packer {

namespace {

Snapshot tiled(const Snapshot& s, const std::vector<int>& n, const std::string& file) {
  const Domain& d = s.container;
  if (d.is_cylinder() || !(d.periodic(0) && d.periodic(1) && d.periodic(2)))
    throw InputError(file, "container", "only a fully periodic box tiles space, not " + d.describe(),
                     "write the cell with packer cell or packer lattice --periodic");
  const size_t copies = size_t(n[0]) * n[1] * n[2];
  if (s.size() * copies > 10000000)
    throw InputError(file, "--n", fmt::format("{} x {} grains is more than 10^7", copies, s.size()), "use fewer copies");
  const Vec3 lo = d.lower(), len = d.lengths();
  Snapshot out = s;
  out.position.clear();
  out.radius.clear();
  out.id.clear();
  out.container = Domain::periodic_box(lo[0], lo[0] + n[0] * len[0], lo[1], lo[1] + n[1] * len[1], lo[2],
                                       lo[2] + n[2] * len[2]);
  for (int cz = 0; cz < n[2]; ++cz)
    for (int cy = 0; cy < n[1]; ++cy)
      for (int cx = 0; cx < n[0]; ++cx)
        for (size_t i = 0; i < s.size(); ++i) {
          const Vec3& p = s.position[i];
          out.position.push_back({p[0] + cx * len[0], p[1] + cy * len[1], p[2] + cz * len[2]});
          out.radius.push_back(s.radius[i]);
          out.id.push_back(int64_t(out.id.size() + 1));
        }
  return out;
}

}  // namespace

CommandRun add_tile(CLI::App& tile) {
  struct Options {
    std::string in, snapshot, out;
    std::vector<int> n{2, 2, 2};
  };
  auto o = std::make_shared<Options>();
  tile.add_option("packing", o->in, "fully periodic packing")->required()->check(CLI::ExistingFile);
  tile.add_option("--snapshot", o->snapshot, "snapshot index or label (default: last)");
  tile.add_option("--n", o->n, "copies along x y z")->expected(3)->delimiter(',')->check(CLI::Range(1, 1000));
  tile.add_option("--out", o->out, "output HDF5 file (one snapshot)")->required();
  return [o](int argc, char** argv) {
    check_output_paths({{"packing", o->in}}, {{"--out", o->out}, {"XDMF beside --out", xdmf_path_for(o->out)}});
    PackingFile f;
    f.provenance = make_provenance("packer tile", command_line(argc, argv) + "\n# ---- source provenance ----\n" +
                                                      read_provenance(o->in).config_text);
    f.snapshots.push_back(tiled(read_snapshot(o->in, o->snapshot), o->n, o->in));
    write_packing(o->out, f);
    print_summary(o->out, f);
    return 0;
  };
}

}  // namespace gk::packer
