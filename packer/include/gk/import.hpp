#pragma once
// Readers for packings made elsewhere. They fill grains only; the caller sets the container
// (given by the user) and validates.
#include <array>
#include <string>
#include <vector>

#include "gk/packing.hpp"

namespace gk {

// A dump frame's simulation box (ITEM: BOX BOUNDS): bounds, scaled like the coordinates, and
// which axes are periodic (boundary flag "pp").
struct DumpBox {
  bool present = false;
  Vec3 lower{0, 0, 0}, upper{0, 0, 0};
  std::array<bool, 3> periodic{false, false, false};
};

// LIGGGHTS/LAMMPS `dump custom` text: one snapshot per frame. Columns are found by the
// ITEM: ATOMS header (id, x, y, z, radius required; type -> material index type-1).
// Coordinates and radii are multiplied by `scale` (e.g. 1e-3 for a dump in mm). `boxes`, when
// given, receives each frame's box.
std::vector<Snapshot> read_liggghts_dump(const std::string& path, double scale = 1.0,
                                         std::vector<DumpBox>* boxes = nullptr);

// The domain of a dump frame whose box is periodic along x and y (LIGGGHTS `boundary p p f`:
// plates at z_bottom/z_top) or along all three axes (a periodic cell; the plates are then
// ignored). Refuses periodicity along one lateral axis only and triclinic boxes.
Domain periodic_domain_of_dump(const DumpBox& box, double z_bottom, double z_top, const std::string& path);

// Plain table x y z r, separated by commas or white space; '#' comments and one optional
// header line allowed. Ids are 1..N in file order.
Snapshot read_xyzr(const std::string& path, double scale = 1.0);

}  // namespace gk
