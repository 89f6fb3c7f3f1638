#pragma once
// Maps of per-grain fields on a 2-D section grid: (radial distance, height) for cylinders,
// (x, height) for boxes, one grain diameter per cell by default (paper Figs. 6 and 8).
#include <cstdint>
#include <string>
#include <vector>

#include "gk/packing.hpp"

namespace gk {

struct MapGrid {
  bool radial = true;        // axis 0 = radial distance from the axis; else x
  double bin = 0;            // cell size, m
  double origin0 = 0, origin_z = 0;
  size_t n0 = 0, nz = 0;
  size_t cell_of(const Vec3& p, const Domain& c) const;  // row-major [iz * n0 + i0]
  double edge0(size_t i) const { return origin0 + i * bin; }
  double edge_z(size_t i) const { return origin_z + i * bin; }
};

// Grid covering the container with cells of `bin` metres.
// Cells of one map at most (16 bytes per cell and field): a clear error instead of bad_alloc.
inline constexpr double kMaxMapCells = 1e7;
// Throws gk::InputError (field --bin) when `bin` would make more than kMaxMapCells cells.
MapGrid make_map_grid(const Domain& c, double bin);
// Default bin: the mean grain diameter.
double mean_diameter(const std::vector<double>& radius);

struct FieldMap {
  std::string name;
  std::vector<double> mean;    // [nz * n0], NaN in empty cells
  std::vector<int64_t> count;  // grains with a finite value per cell
};

// Cell means of `value` over the grains with mask != 0 (empty mask = all); NaN values skipped.
FieldMap bin_field(const MapGrid& g, const Domain& c, const std::vector<Vec3>& position,
                   const std::vector<double>& value, const std::vector<uint8_t>& mask,
                   const std::string& name);

// One row per cell: axis-0 and z edges, then mean and count of every field.
std::string maps_csv(const MapGrid& g, const std::vector<FieldMap>& maps);
// HDF5: /grid (edges, attrs) and /maps/<name>/{mean,count} as [nz, n0]; atomic.
void write_maps_h5(const std::string& path, const MapGrid& g, const std::vector<FieldMap>& maps,
                   const Provenance& prov);

}  // namespace gk
