#include "gk/lattice.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <tuple>
#include <vector>

#include "gk/error.hpp"

namespace gk {

const Choices<LatticeKind>& lattice_kind_choices() {
  static const Choices<LatticeKind> c("lattice.kind", {{"sc", LatticeKind::SC, "simple cubic"},
                                                      {"bcc", LatticeKind::BCC, "body-centred cubic"},
                                                      {"fcc", LatticeKind::FCC, "face-centred cubic"},
                                                      {"hcp", LatticeKind::HCP, "hexagonal close-packed"}});
  return c;
}

LatticeKind parse_lattice_kind(const std::string& name) { return lattice_kind_choices().parse(name, ""); }

namespace {

// The sites and the box lengths that repeat them: n conventional cells (SC/BCC/FCC), or for HCP
// nx sites of a_nn, ny rows of a_nn sqrt(3)/2 and nz layers of a_nn sqrt(2/3).
struct LatticeSites {
  std::vector<Vec3> sites;
  Vec3 period{};
};

LatticeSites lattice_sites(const LatticeSpec& s, double a_nn) {
  LatticeSites out;
  std::vector<Vec3>& sites = out.sites;
  std::vector<Vec3> basis;
  double a = a_nn;
  switch (s.kind) {
    case LatticeKind::SC: basis = {{0, 0, 0}}; break;
    case LatticeKind::BCC:
      a = 2 * a_nn / std::sqrt(3.0);
      basis = {{0, 0, 0}, {0.5, 0.5, 0.5}};
      break;
    case LatticeKind::FCC:
      a = a_nn * std::sqrt(2.0);
      basis = {{0, 0, 0}, {0.5, 0.5, 0}, {0.5, 0, 0.5}, {0, 0.5, 0.5}};
      break;
    case LatticeKind::HCP: {
      // Triangular layers (spacing a_nn) stacked ABAB with layer distance a_nn*sqrt(2/3).
      const double dy = a_nn * std::sqrt(3.0) / 2, dz = a_nn * std::sqrt(2.0 / 3.0);
      for (int k = 0; k < s.nz; ++k)
        for (int j = 0; j < s.ny; ++j)
          for (int i = 0; i < s.nx; ++i) {
            double x = (i + 0.5 * (j % 2)) * a_nn, y = j * dy;
            if (k % 2 == 1) {  // B layer over the centroids of A triangles
              x += 0.5 * a_nn;
              y += dy / 3.0;
            }
            sites.push_back({x, y, k * dz});
          }
      out.period = {s.nx * a_nn, s.ny * dy, s.nz * dz};
      return out;
    }
  }
  for (int k = 0; k < s.nz; ++k)
    for (int j = 0; j < s.ny; ++j)
      for (int i = 0; i < s.nx; ++i)
        for (const auto& b : basis) sites.push_back({(i + b[0]) * a, (j + b[1]) * a, (k + b[2]) * a});
  out.period = {s.nx * a, s.ny * a, s.nz * a};
  return out;
}

// Ids 1 ... n in site order.
void number_grains(Snapshot& s) {
  s.id.resize(s.position.size());
  for (size_t i = 0; i < s.id.size(); ++i) s.id[i] = static_cast<int64_t>(i + 1);
}

// The fully periodic cell: sites shifted by half a neighbour distance (an SC cell then matches
// the walled box) and wrapped into the period.
Snapshot periodic_lattice(const LatticeSpec& spec, double a_nn) {
  if (spec.kind == LatticeKind::HCP && (spec.ny % 2 || spec.nz % 2))
    throw InputError("", "lattice.n", "a periodic HCP cell needs an even number of rows (y) and layers (z)",
                     "use even ny and nz, e.g. --n 4,4,4");
  if (spec.cylinder) throw InputError("", "lattice.cylinder", "a periodic cell has no cylinder wall", "drop --cylinder");
  const LatticeSites ls = lattice_sites(spec, a_nn);
  for (int k = 0; k < 3; ++k)
    if (!(ls.period[k] > 2 * a_nn))  // else a grain meets two images of one neighbour
      throw InputError("", "lattice.n",
                       std::string("the periodic length along ") + "xyz"[k] + " is not more than two neighbour "
                           "distances: a grain would touch two images of one neighbour",
                       "use more cells along that axis (SC: at least 3)");
  Snapshot s;
  s.label = "lattice";
  s.container = Domain::periodic_box(0, ls.period[0], 0, ls.period[1], 0, ls.period[2]);
  const double shift = 0.5 * a_nn;
  for (const Vec3& p : ls.sites) s.position.push_back(s.container.wrap({p[0] + shift, p[1] + shift, p[2] + shift}));
  return s;
}

}  // namespace

Snapshot make_lattice(const LatticeSpec& spec) {
  if (!(spec.radius > 0) || !std::isfinite(spec.radius))
    throw InputError("", "lattice.radius", "must be positive");
  // NaN would pass every comparison below unseen ("--gap nan" read as an overlap beyond a
  // diameter, "--cylinder nan" as no cylinder): name it.
  for (const auto& [field, option, v] : {std::tuple{"lattice.gap", "--gap", spec.gap},
                                         std::tuple{"lattice.plate_gap", "--plate-gap", spec.plate_gap}})
    if (!std::isfinite(v))
      throw InputError("", field, fmt::format("must be a finite number of metres (got {})", v),
                       fmt::format("give {} in m, e.g. 0 (touching) or -2e-6 (overlapping)", option));
  if (spec.cylinder && !(spec.cylinder_radius > 0 && std::isfinite(spec.cylinder_radius)))
    throw InputError("", "lattice.cylinder_radius",
                     fmt::format("must be a positive, finite radius in m (got {})", spec.cylinder_radius),
                     "give --cylinder R with R > 0, or omit it for a box");
  if (spec.nx < 1 || spec.ny < 1 || spec.nz < 1)
    throw InputError("", "lattice.n", "cell counts must be at least 1");
  // Counted in doubles: the product of three ints overflows long before memory runs out.
  const double per_cell = spec.kind == LatticeKind::BCC ? 2 : spec.kind == LatticeKind::FCC ? 4 : 1;
  const double grains = double(spec.nx) * spec.ny * spec.nz * per_cell;
  if (grains > kMaxLatticeGrains)
    throw InputError("", "lattice.n",
                     fmt::format("{} x {} x {} {} makes {:.3g} grains, more than the {:g} a lattice may have "
                                 "(about 1 GB to build and write; the later stages need more)",
                                 spec.nx, spec.ny, spec.nz,
                                 spec.kind == LatticeKind::HCP ? "sites" : "cells", grains, kMaxLatticeGrains),
                     "use fewer cells along x, y, z (--n)");
  const double a_nn = 2 * spec.radius + spec.gap;
  if (!(a_nn > 0)) throw InputError("", "lattice.gap", "overlap larger than a diameter");
  if (-spec.plate_gap >= spec.radius)
    throw InputError("", "lattice.plate_gap", "plate overlap must be smaller than the radius");
  if (spec.periodic) {
    Snapshot s = periodic_lattice(spec, a_nn);
    s.radius.assign(s.position.size(), spec.radius);
    s.dem.overlaps = "geometric";
    number_grains(s);
    return s;
  }

  const std::vector<Vec3> sites = lattice_sites(spec, a_nn).sites;
  Vec3 lo{std::numeric_limits<double>::max(), std::numeric_limits<double>::max(),
          std::numeric_limits<double>::max()};
  Vec3 hi{-lo[0], -lo[1], -lo[2]};
  for (const auto& p : sites)
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], p[k]);
      hi[k] = std::max(hi[k], p[k]);
    }
  const double r = spec.radius;
  Snapshot s;
  s.label = "lattice";
  // Shift: bottom plate at z = 0, lateral box from 0 or centred cylinder at the origin.
  const double z0 = lo[2] - r - spec.plate_gap;
  const double cx = 0.5 * (lo[0] + hi[0]), cy = 0.5 * (lo[1] + hi[1]);
  for (const auto& p : sites) {
    Vec3 q{p[0], p[1], p[2] - z0};
    if (spec.cylinder) {
      q[0] -= cx;
      q[1] -= cy;
      if (std::hypot(q[0], q[1]) > spec.cylinder_radius - r + 1e-12 * r) continue;
    } else {
      q[0] -= lo[0] - (r + 0.5 * spec.gap);
      q[1] -= lo[1] - (r + 0.5 * spec.gap);
    }
    s.position.push_back(q);
  }
  if (s.position.empty())
    throw InputError("", "lattice.cylinder_radius", "no grain fits inside the cylinder");
  const double z_top = hi[2] - z0 + r + spec.plate_gap;
  // Half the neighbour gap beyond the outer grains: an SC box is then exactly n cells wide.
  const double margin = r + 0.5 * spec.gap;
  if (spec.cylinder)
    s.container = Domain::cylinder(0, 0, spec.cylinder_radius, 0, z_top);
  else
    s.container = Domain::box(0, hi[0] - lo[0] + 2 * margin, 0, hi[1] - lo[1] + 2 * margin, 0, z_top);
  s.radius.assign(s.position.size(), r);
  s.dem.overlaps = "geometric";  // set by --gap / --plate-gap, not by a DEM
  number_grains(s);
  return s;
}

}  // namespace gk
