#pragma once
// Regular sphere lattices between two plates, or fully periodic cells: packings with known
// answers for validation.
#include <string>

#include "gk/choices.hpp"
#include "gk/packing.hpp"

namespace gk {

enum class LatticeKind { SC, BCC, FCC, HCP };
const Choices<LatticeKind>& lattice_kind_choices();  // packer lattice --kind
LatticeKind parse_lattice_kind(const std::string& name);

struct LatticeSpec {
  LatticeKind kind = LatticeKind::SC;
  double radius = 1e-3;       // m
  double gap = 0;             // surface gap between nearest neighbours, m (< 0: overlap)
  double plate_gap = 0;       // gap between the outermost grains and each plate, m (< 0: overlap)
  int nx = 4, ny = 4, nz = 4; // cells (SC/BCC/FCC) or sites per row/layers (HCP)
  bool cylinder = false;      // cut a cylinder of cylinder_radius out of the lattice
  double cylinder_radius = 0; // m (lateral wall); grains kept when fully inside
  // x, y and z periodic, no plates: the box is the lattice's period, so the cell tiles space and
  // `gap` holds across the faces too. HCP needs even ny and nz (AB rows and layers).
  bool periodic = false;
};

// The most grains a lattice may have, counted over the whole lattice before a cylinder cut:
// 10^7 grains take about 1 GB while packer builds and writes them (sites, snapshot, HDF5
// buffer, ~100 B each), and the later stages need more (structure analyse: 1.4 GiB per 10^6
// grains). Larger --n is refused by name before anything is allocated.
inline constexpr double kMaxLatticeGrains = 1e7;

// The snapshot records dem.overlaps = "geometric": its overlaps are the given gaps, not a DEM's.
// Box containers reach half the neighbour gap beyond the outer grains (touching lattices:
// the outer grains touch the lateral walls), so an SC box is exactly n cells wide. A periodic
// cell must be more than two neighbour distances long on every axis (one image per neighbour).
Snapshot make_lattice(const LatticeSpec& spec);

}  // namespace gk
