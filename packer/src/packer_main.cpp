// packer: makes packings (DEM run through LIGGGHTS, lattices), imports them into the project's
// HDF5 format and describes them. One file per subcommand, cmd_<id>.cpp (packer_cli.hpp);
// a new one is that file and its line here.
#include "gk/cli_main.hpp"
#include "packer_cli.hpp"

int main(int argc, char** argv) {
  using namespace gk::packer;
  return gk::guarded_main([&]() -> int {
    CLI::App app{"packer: make or import sphere packings in the granular-keff HDF5 format"};
    return gk::run_subcommands(
        app,
        {{"lattice", "write an SC, BCC, FCC or HCP lattice between plates, or a periodic cell", add_lattice},
         {"import", "convert a LIGGGHTS dump or an x y z r table", add_import},
         {"info", "describe a packing file", add_info},
         {"run", "DEM packing through LIGGGHTS: insert, settle, compress, vibrate", add_run},
         {"cell", "random fully periodic cell jammed by isotropic DEM compression (for thermal-fem cell)", add_cell},
         {"tile", "repeat a fully periodic packing nx x ny x nz times", add_tile},
         {"heat-reference", "LIGGGHTS fix heat/gran/conduction on a frozen snapshot, stepped to a steady heat balance",
          add_heat_reference}},
        argc, argv);
  });
}
