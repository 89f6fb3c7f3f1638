#pragma once
// Readers for packings made elsewhere. They fill grains only; the caller sets the container
// (given by the user) and validates.
#include <string>
#include <vector>

#include "gk/packing.hpp"

namespace gk {

// LIGGGHTS/LAMMPS `dump custom` text: one snapshot per frame. Columns are found by the
// ITEM: ATOMS header (id, x, y, z, radius required; type -> material index type-1).
// Coordinates and radii are multiplied by `scale` (e.g. 1e-3 for a dump in mm).
std::vector<Snapshot> read_liggghts_dump(const std::string& path, double scale = 1.0);

// Plain table x y z r, separated by commas or white space; '#' comments and one optional
// header line allowed. Ids are 1..N in file order.
Snapshot read_xyzr(const std::string& path, double scale = 1.0);

}  // namespace gk
