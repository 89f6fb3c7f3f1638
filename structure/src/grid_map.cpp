#include "gk/grid_map.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "gk/atomic_file.hpp"
#include "gk/error.hpp"
#include "gk/h5.hpp"

namespace gk {

size_t MapGrid::cell_of(const Vec3& p, const Domain& c) const {
  const double a = radial ? std::hypot(p[0] - c.center_x, p[1] - c.center_y) : p[0];
  // Grains pressed slightly through a wall still belong to the outermost cell.
  auto index = [&](double v, double origin, size_t n) {
    const double k = std::floor((v - origin) / bin);
    return size_t(std::clamp(k, 0.0, double(n - 1)));
  };
  return index(p[2], origin_z, nz) * n0 + index(a, origin0, n0);
}

MapGrid make_map_grid(const Domain& c, double bin) {
  MapGrid g;
  g.radial = c.is_cylinder();
  g.bin = bin;
  g.origin0 = g.radial ? 0.0 : c.x_min;
  const double extent0 = g.radial ? c.radius : c.x_max - c.x_min;
  g.origin_z = c.z_bottom;
  // Cell counts as doubles first: a tiny bin must give an error, not an overflow or bad_alloc.
  const double n0 = std::max(1.0, std::ceil(extent0 / bin - 1e-9)), nz = std::max(1.0, std::ceil(c.height() / bin - 1e-9));
  if (!(n0 * nz <= kMaxMapCells))
    throw InputError("", "--bin",
                     fmt::format("a bin of {:g} m makes {:.3g} x {:.3g} cells, more than the {:g} allowed", bin, n0, nz,
                                 kMaxMapCells),
                     "use a larger --bin (the default is one mean grain diameter)");
  g.n0 = size_t(n0);
  g.nz = size_t(nz);
  return g;
}

double mean_diameter(const std::vector<double>& radius) {
  return 2 * std::accumulate(radius.begin(), radius.end(), 0.0) / radius.size();
}

FieldMap bin_field(const MapGrid& g, const Domain& c, const std::vector<Vec3>& position,
                   const std::vector<double>& value, const std::vector<uint8_t>& mask,
                   const std::string& name) {
  FieldMap m{name, std::vector<double>(g.n0 * g.nz, 0.0), std::vector<int64_t>(g.n0 * g.nz, 0)};
  for (size_t i = 0; i < position.size(); ++i) {
    if ((!mask.empty() && !mask[i]) || !std::isfinite(value[i])) continue;
    const size_t k = g.cell_of(position[i], c);
    m.mean[k] += value[i];
    ++m.count[k];
  }
  for (size_t k = 0; k < m.mean.size(); ++k)
    m.mean[k] = m.count[k] ? m.mean[k] / m.count[k] : std::numeric_limits<double>::quiet_NaN();
  return m;
}

std::string maps_csv(const MapGrid& g, const std::vector<FieldMap>& maps) {
  const char* a = g.radial ? "r" : "x";
  std::string s = fmt::format("{0}_lo,{0}_hi,z_lo,z_hi", a);
  for (const auto& m : maps) s += fmt::format(",{0}_mean,{0}_count", m.name);
  s += "\n";
  for (size_t iz = 0; iz < g.nz; ++iz)
    for (size_t i0 = 0; i0 < g.n0; ++i0) {
      s += fmt::format("{:.9g},{:.9g},{:.9g},{:.9g}", g.edge0(i0), g.edge0(i0 + 1), g.edge_z(iz),
                       g.edge_z(iz + 1));
      const size_t k = iz * g.n0 + i0;
      for (const auto& m : maps)
        s += m.count[k] ? fmt::format(",{:.9g},{}", m.mean[k], m.count[k]) : fmt::format(",,0");
      s += "\n";
    }
  return s;
}

void write_maps_h5(const std::string& path, const MapGrid& g, const std::vector<FieldMap>& maps,
                   const Provenance& prov) {
  AtomicOutput out(path);
  {
    h5::Handle file = h5::create_file(out.temp_path());
    h5::set_attr(file.id(), "format", "granular-keff/structure-map");
    h5::set_attr(file.id(), "generator", prov.generator);
    h5::set_attr(file.id(), "config_text", prov.config_text);
    h5::set_attr(file.id(), "git_revision", prov.git_revision);
    h5::set_attr(file.id(), "created", prov.created);
    h5::Handle grid = h5::create_group(file.id(), "grid");
    h5::set_attr(grid.id(), "axis0", g.radial ? "radial_distance" : "x");
    h5::set_attr(grid.id(), "bin", g.bin);
    std::vector<double> e0(g.n0 + 1), ez(g.nz + 1);
    for (size_t i = 0; i <= g.n0; ++i) e0[i] = g.edge0(i);
    for (size_t i = 0; i <= g.nz; ++i) ez[i] = g.edge_z(i);
    h5::write(grid.id(), "edges0", e0);
    h5::write(grid.id(), "edges_z", ez);
    h5::Handle all = h5::create_group(file.id(), "maps");
    for (const auto& m : maps) {
      h5::Handle mg = h5::create_group(all.id(), m.name);
      h5::write(mg.id(), "mean", m.mean, g.n0);
      h5::write(mg.id(), "count", m.count, g.n0);
    }
  }
  out.commit();
}

}  // namespace gk
