// Geometry and mesh of a periodic cell of spheres with gmsh's OpenCASCADE kernel.
//
// Every sphere image that reaches into the box is added, the spheres are fused (overlapping
// spheres meet in their exact lens neck, no internal surface), the union is fragmented with
// the box (solid and gas share conforming interfaces) and the parts outside the box removed.
// Each face of the box is meshed as a translated copy of its opposite face.
//
// Element size h(x) = scale * min(max_size, min over pairs of size_pair(x)). In the frame of a
// pair (axis u through the neck centre or gap midpoint p, axial offset z, radial distance rho)
// the gas between the two spheres is a film of thickness
//   t(rho) = h + rho^2 / r_ij (gap h)   or   (rho^2 - a^2) / r_ij (neck of radius a, rho > a)
// (each surface departs by rho^2 / (2 r) from its tangent plane, the two by rho^2 / r_ij). The
// film is meshed by its own thickness (t / thickness_elements, not below a / neck_elements), the
// neck ring by a / neck_elements; away from them the size grows by `growth` per unit distance:
//   film:  max(t / n_t, a / n_a) + growth * max(0, |z| - t / 2)
//   ring:  a / n_a + growth * distance to the neck circle
#include <gmsh.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <mutex>
#include <set>
#include <stdexcept>

#include <fmt/core.h>

#include "gk/bob_formulas.hpp"
#include "gk/error.hpp"
#include "fem_common.hpp"
#include "gk/fem_cell.hpp"
#include "gk/packing.hpp"

namespace gk::fem {

double CellGeometry::volume() const {
  const Vec3 l = lengths();
  return l[0] * l[1] * l[2];
}

std::vector<CellPair> cell_pairs(const CellGeometry& g, double gap_range) {
  std::vector<CellPair> out;
  const Vec3 len = g.lengths();
  const size_t n = g.grains.size();
  for (size_t i = 0; i < n; ++i)
    for (size_t j = i; j < n; ++j)
      for (int sx = -2; sx <= 2; ++sx)
        for (int sy = -2; sy <= 2; ++sy)
          for (int sz = -2; sz <= 2; ++sz) {
            if (i == j) {  // a grain and its own image: each shift and its opposite once
              const int first = sx != 0 ? sx : (sy != 0 ? sy : sz);
              if (first <= 0) continue;
            }
            const CellGrain& a = g.grains[i];
            const CellGrain& b = g.grains[j];
            const Vec3 shift{sx * len[0], sy * len[1], sz * len[2]};
            Vec3 u;
            double dist2 = 0;
            for (int k = 0; k < 3; ++k) {
              u[k] = b.centre[k] + shift[k] - a.centre[k];
              dist2 += u[k] * u[k];
            }
            const double dist = std::sqrt(dist2);
            const double r_ij = effective_radius(a.radius, b.radius);
            const double overlap = a.radius + b.radius - dist;
            if (-overlap >= gap_range * r_ij) continue;
            CellPair p;
            p.i = i;
            p.j = j;
            p.shift = shift;
            p.distance = dist;
            p.r_ij = r_ij;
            p.overlap = overlap;
            p.neck_radius = overlap > 0 ? lens_contact_radius(a.radius, b.radius, overlap) : 0.0;
            // Neck: the lens plane, (D^2 + r_i^2 - r_j^2) / (2 D) from i; gap: its midpoint.
            const double along = overlap > 0 ? (dist2 + a.radius * a.radius - b.radius * b.radius) / (2 * dist)
                                             : a.radius - overlap / 2;
            for (int k = 0; k < 3; ++k) p.point[k] = a.centre[k] + u[k] / dist * along;
            out.push_back(p);
          }
  return out;
}

double geometric_solid_fraction(const CellGeometry& g) {
  double solid = 0;
  for (const CellGrain& c : g.grains) solid += sphere_volume(c.radius);
  for (const CellPair& p : cell_pairs(g, 0.0))
    solid -= lens_volume(g.grains[p.i].radius, g.grains[p.j].radius, p.overlap);
  const Vec3 len = g.lengths();
  return solid / (len[0] * len[1] * len[2]);
}

void validate(const CellGeometry& g, const std::string& source) {
  const Vec3 len = g.lengths();
  for (int k = 0; k < 3; ++k)
    if (!(len[k] > 0) || !std::isfinite(len[k]))
      throw InputError(source, "container", "the periodic box has a non-positive or non-finite edge",
                       "write the cell with packer lattice --periodic or a periodic-box DEM");
  if (g.grains.empty() || g.grains.size() > kMaxCellGrains)
    throw InputError(source, "grains",
                     fmt::format("{} grains; the cell FEM takes 1 to {}", g.grains.size(), kMaxCellGrains),
                     "use a smaller periodic cell (e.g. packer lattice --periodic --n 1,1,1)");
  for (size_t i = 0; i < g.grains.size(); ++i) {
    const CellGrain& c = g.grains[i];
    if (!(c.radius > 0) || !std::isfinite(c.radius) ||
        !std::all_of(c.centre.begin(), c.centre.end(), [](double x) { return std::isfinite(x); }))
      throw InputError(source, fmt::format("grain {}", i), "non-finite centre or non-positive radius",
                       "fix the packing");
  }
  for (const CellPair& p : cell_pairs(g, 0.0)) {  // every overlapping or touching pair
    if (p.i != p.j && p.shift == Vec3{0, 0, 0} && p.distance < 1e-12 * p.r_ij)
      throw InputError(source, fmt::format("grains {} and {}", p.i, p.j), "coincident centres",
                       "remove the duplicate grain");
    const double ratio = p.neck_radius / p.r_ij;
    if (ratio < kMinNeckRatio)
      throw InputError(source, fmt::format("grains {} and {}", p.i, p.j),
                       fmt::format("tangent spheres without a neck (a/r_ij = {:.3g} < {:g})", ratio, kMinNeckRatio),
                       "give the pair a neck (overlap) or a gap of at least 5e-4 r_ij");
    if (ratio > kMaxNeckRatio)
      throw InputError(source, fmt::format("grains {} and {}", p.i, p.j),
                       fmt::format("neck a/r_ij = {:.3g} above {:g}: the spheres merge", ratio, kMaxNeckRatio),
                       "use smaller overlaps");
  }
  for (const CellPair& p : cell_pairs(g, kMinGapRatio))
    if (p.overlap <= 0)
      throw InputError(source, fmt::format("grains {} and {}", p.i, p.j),
                       fmt::format("tangent spheres: gap h/r_ij = {:.3g} below {:g}", -p.overlap / p.r_ij, kMinGapRatio),
                       "open the gap or give the pair a neck of at least 0.01 r_ij");
}

namespace {

bool same_site(const CellGrain& a, const Vec3& p, double radius, const Vec3& len, double tol) {
  if (std::abs(a.radius - radius) > 1e-12 * radius) return false;
  for (int k = 0; k < 3; ++k)
    if (std::abs(minimum_image(a.centre[k] - p[k], len[k])) > tol) return false;
  return true;
}

bool invariant_under(const CellGeometry& g, int axis, double shift, double tol) {
  const Vec3 len = g.lengths();
  for (const CellGrain& s : g.grains) {
    Vec3 p = s.centre;
    p[axis] += shift;
    if (!std::any_of(g.grains.begin(), g.grains.end(),
                     [&](const CellGrain& o) { return same_site(o, p, s.radius, len, tol); }))
      return false;
  }
  return true;
}

}  // namespace

CellGeometry primitive_cell(const CellGeometry& g) {
  const Vec3 len = g.lengths();
  const double tol = 1e-9 * std::max({len[0], len[1], len[2]});
  CellGeometry out = g;
  for (int k = 0; k < 3; ++k) {
    const size_t n = out.grains.size();
    for (size_t m = n; m >= 2; --m) {
      if (n % m != 0 || !invariant_under(out, k, out.lengths()[k] / m, tol)) continue;
      const double new_len = out.lengths()[k] / m;
      CellGeometry reduced;
      reduced.lower = out.lower;
      reduced.upper = out.upper;
      reduced.length_unit = out.length_unit;
      reduced.upper[k] = out.lower[k] + new_len;
      for (const CellGrain& c : out.grains) {
        CellGrain w = c;
        w.centre[k] = wrap_coordinate(c.centre[k], out.lower[k], new_len);
        const bool seen = std::any_of(reduced.grains.begin(), reduced.grains.end(), [&](const CellGrain& o) {
          return same_site(o, w.centre, w.radius, reduced.lengths(), tol);
        });
        if (!seen) reduced.grains.push_back(w);
      }
      out = reduced;
      break;
    }
  }
  return out;
}

CellGeometry cell_from_snapshot(const Snapshot& s, const std::string& source) {
  const Domain& d = s.container;
  if (d.is_cylinder() || !(d.periodic(0) && d.periodic(1) && d.periodic(2)))
    throw InputError(source, "container", "the cell FEM needs a fully periodic box, not " + d.describe(),
                     "write the cell with packer lattice --periodic or a periodic-box DEM");
  CellGeometry g;
  if (s.size() > kMaxSnapshotGrains)
    throw InputError(source, "grains", fmt::format("{} grains; the cell FEM reads at most {}", s.size(), kMaxSnapshotGrains),
                     "write one lattice cell or a small periodic DEM box");
  // Lengths in units of the mean radius: OpenCASCADE's tolerances are absolute (1e-7), and K is
  // scale-free.
  double unit = 0;
  for (double r : s.radius) unit += r / s.size();
  const Vec3 lo = d.lower();
  auto scaled = [&](const Vec3& p) { return Vec3{(p[0] - lo[0]) / unit, (p[1] - lo[1]) / unit, (p[2] - lo[2]) / unit}; };
  g.lower = {0, 0, 0};
  g.upper = scaled(d.upper());
  g.length_unit = unit;
  for (size_t i = 0; i < s.size(); ++i) g.grains.push_back({scaled(d.wrap(s.position[i])), s.radius[i] / unit});
  const CellGeometry cell = primitive_cell(g);
  validate(cell, source);
  return cell;
}

namespace {

double mean_radius(const CellGeometry& g) {
  double sum = 0;
  for (const auto& c : g.grains) sum += c.radius;
  return sum / g.grains.size();
}

// Distance from coordinate x to the nearest face plane of a periodic axis [lo, lo + L).
double face_distance(double x, double lo, double len) {
  const double w = wrap_coordinate(x, lo, len) - lo;
  return std::min(w, len - w);
}

// The smallest distance of any feature along `axis` to the box faces after moving the cell by
// `t`: sphere extremes (a sphere tangent to a face makes a degenerate cut), and each neck or gap
// disc, radius a or sqrt(h r_ij), projected on the axis.
double axis_clearance(const CellGeometry& g, const std::vector<CellPair>& pairs, int axis, double t) {
  const double lo = g.lower[axis], len = g.lengths()[axis];
  double c = INFINITY;
  for (const auto& s : g.grains)
    for (double x : {s.centre[axis] - s.radius, s.centre[axis] + s.radius})
      c = std::min(c, face_distance(x + t, lo, len));
  for (const auto& p : pairs) {
    const double disc = p.overlap > 0 ? p.neck_radius : std::sqrt(-p.overlap * p.r_ij);
    const double n_axis = (g.grains[p.j].centre[axis] + p.shift[axis] - g.grains[p.i].centre[axis]) / p.distance;
    const double half_extent = disc * std::sqrt(std::max(0.0, 1 - n_axis * n_axis));
    c = std::min(c, face_distance(p.point[axis] + t, lo, len) - half_extent);
  }
  return c;
}

// Smallest gap, over grains, between a sphere and the box edges (the lines through the box
// corner along x, y and z, and their periodic copies) after moving the cell by t; < 0 where a
// sphere crosses an edge. gmsh's periodic meshes of a box whose edges are cut by spheres lose
// the periodic copies of nodes on those edges (random cells), so the periodic route looks for
// a translation that keeps every edge in the gas.
double edge_clearance(const CellGeometry& g, const Vec3& t) {
  const Vec3 len = g.lengths();
  double c = INFINITY;
  for (const auto& s : g.grains) {
    double d[3];
    for (int k = 0; k < 3; ++k) d[k] = minimum_image(s.centre[k] + t[k] - g.lower[k], len[k]);
    for (int k = 0; k < 3; ++k) c = std::min(c, std::hypot(d[(k + 1) % 3], d[(k + 2) % 3]) - s.radius);
  }
  return c;
}

constexpr int kTranslationCandidates = 64;
constexpr int kEdgeCandidates = 32;    // per axis, for the edge search (32^3 translations)
constexpr double kEdgeMargin = 0.05;  // edge clearance sought, / mean radius
// Largest element / mean radius at any scale: coarser curved tetrahedra on a sphere fold.
constexpr double kCurvatureSize = 0.45;  // per axis, evenly over one period
// ... with straight-sided elements: their facets cut the spheres (0.45 r loses 4 % of the solid
// of a random cell; 0.2 r about 0.8 %, reported as the mesh's solid fraction).
constexpr double kStraightSurfaceSize = 0.2;

struct SizeFeature {
  Vec3 point, axis;
  double r_ij, neck_radius, gap;
};

// Every surface on the upper face of an axis copies the surface on the lower face whose
// bounding box it is translated from.
template <class OnFace>
void set_periodic_faces(const OnFace& on_face, const Vec3& lo, const Vec3& len, double eps) {
  for (int k = 0; k < 3; ++k) {
    const gmsh::vectorpair masters = on_face(k, lo[k]), slaves = on_face(k, lo[k] + len[k]);
    std::vector<double> affine = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
    affine[4 * k + 3] = len[k];
    std::set<int> used;
    for (const auto& s : slaves) {
      double s0[3], s1[3];
      gmsh::model::getBoundingBox(2, s.second, s0[0], s0[1], s0[2], s1[0], s1[1], s1[2]);
      s0[k] -= len[k];
      s1[k] -= len[k];
      int match = -1;
      for (const auto& m : masters) {
        double m0[3], m1[3];
        gmsh::model::getBoundingBox(2, m.second, m0[0], m0[1], m0[2], m1[0], m1[1], m1[2]);
        bool same = true;
        for (int q = 0; q < 3; ++q) same = same && std::abs(m0[q] - s0[q]) < 10 * eps && std::abs(m1[q] - s1[q]) < 10 * eps;
        if (same && !used.count(m.second)) {
          match = m.second;
          break;
        }
      }
      if (match < 0)
        throw std::runtime_error(fmt::format("face surface {} on the upper {} face has no periodic partner",
                                             s.second, "xyz"[k]));
      used.insert(match);
      gmsh::model::mesh::setPeriodic(2, {s.second}, {match}, affine);
    }
    if (used.size() != masters.size())
      throw std::runtime_error(fmt::format("the {} faces are split differently ({} and {} surfaces)", "xyz"[k],
                                           masters.size(), slaves.size()));
  }

}

// The box to mesh: the whole period (periodic faces) or, for a mirror cell, the octant between
// three pairs of mirror planes (faces free for Dirichlet and adiabatic conditions).
struct MeshBox {
  Vec3 lower{}, lengths{};
  bool mirror = false;
};

CellMesh build_and_mesh(const CellGeometry& cell, const std::vector<CellPair>& pairs, const CellMeshOptions& opt,
                        const Vec3& translation, const MeshBox& mb, const std::string& path) {
  namespace occ = gmsh::model::occ;
  gmsh::clear();
  gmsh::model::add("cell");
  const Vec3 period_lo = cell.lower, period = cell.lengths();
  const Vec3 lo = mb.lower, len = mb.lengths;
  const int box = occ::addBox(lo[0], lo[1], lo[2], len[0], len[1], len[2]);
  // OpenCASCADE bounding boxes are loose by the shape tolerance (1e-7 and more).
  const double eps = 1e-5 * std::max({len[0], len[1], len[2]});

  // Periodic box: every image reaching into it. Mirror cell: only the spheres centred in the
  // closed box; the part of a sphere beyond a mirror plane that reaches into the box lies
  // inside its mirror image (a point on the image's side is nearer the image's centre), so the
  // solid is the same and no neck ridge lies in a face.
  gmsh::vectorpair spheres;
  for (const CellGrain& s : cell.grains) {
    Vec3 c;
    for (int k = 0; k < 3; ++k) c[k] = wrap_coordinate(s.centre[k] + translation[k], period_lo[k], period[k]);
    for (int sx = -2; sx <= 2; ++sx)
      for (int sy = -2; sy <= 2; ++sy)
        for (int sz = -2; sz <= 2; ++sz) {
          const Vec3 p{c[0] + sx * period[0], c[1] + sy * period[1], c[2] + sz * period[2]};
          double d2 = 0;  // squared distance from the centre to the box
          for (int k = 0; k < 3; ++k) {
            const double e = std::max({lo[k] - p[k], 0.0, p[k] - (lo[k] + len[k])});
            d2 += e * e;
          }
          const bool take = mb.mirror ? d2 < 1e-18 * len[0] * len[0] : d2 < s.radius * s.radius;
          if (take) spheres.emplace_back(3, occ::addSphere(p[0], p[1], p[2], s.radius));
        }
  }
  if (spheres.empty()) throw std::runtime_error("no grain reaches into the box");
  gmsh::vectorpair solid_union = {spheres.front()}, out;
  std::vector<gmsh::vectorpair> map;
  if (spheres.size() > 1) {
    occ::fuse({spheres.front()}, gmsh::vectorpair(spheres.begin() + 1, spheres.end()), out, map);
    solid_union = out;
  }
  occ::fragment({{3, box}}, solid_union, out, map);
  std::set<int> in_box, in_solid;
  for (const auto& dt : map[0]) in_box.insert(dt.second);
  for (size_t k = 1; k < map.size(); ++k)
    for (const auto& dt : map[k]) in_solid.insert(dt.second);
  std::vector<int> solid, gas;
  gmsh::vectorpair outside;
  for (int v : in_box) (in_solid.count(v) ? solid : gas).push_back(v);
  for (int v : in_solid)
    if (!in_box.count(v)) outside.emplace_back(3, v);
  if (!outside.empty()) occ::remove(outside, true);
  occ::synchronize();
  if (solid.empty()) throw std::runtime_error("no solid volume inside the box");

  auto on_face = [&](int k, double at) {
    Vec3 a{lo[0] - eps, lo[1] - eps, lo[2] - eps}, b{lo[0] + len[0] + eps, lo[1] + len[1] + eps, lo[2] + len[2] + eps};
    a[k] = at - eps;
    b[k] = at + eps;
    gmsh::vectorpair found;
    gmsh::model::getEntitiesInBoundingBox(a[0], a[1], a[2], b[0], b[1], b[2], found, 2);
    return found;
  };
  if (mb.mirror) {
    for (int k = 0; k < 3; ++k)
      for (int side = 0; side < 2; ++side) {
        std::vector<int> tags;
        for (const auto& dt : on_face(k, lo[k] + side * len[k])) tags.push_back(dt.second);
        const int group = CellMesh::face_group(k, side == 1);
        gmsh::model::addPhysicalGroup(2, tags, group);
        gmsh::model::setPhysicalName(2, group, fmt::format("{}{}", "xyz"[k], side ? "_high" : "_low"));
      }
  } else {
    set_periodic_faces(on_face, lo, len, eps);
  }

  std::vector<SizeFeature> features;
  for (const CellPair& p : pairs) {
    SizeFeature f;
    for (int k = 0; k < 3; ++k) {
      f.point[k] = p.point[k] + translation[k];
      f.axis[k] = (cell.grains[p.j].centre[k] + p.shift[k] - cell.grains[p.i].centre[k]) / p.distance;
    }
    f.r_ij = p.r_ij;
    f.neck_radius = p.neck_radius;
    f.gap = p.overlap > 0 ? 0.0 : -p.overlap;
    features.push_back(f);
  }
  const double h_max = opt.max_size * mean_radius(cell), mean_r = mean_radius(cell);
  gmsh::model::mesh::setSizeCallback([features, opt, h_max, mean_r, period](int, int, double x, double y, double z) {
    double h = h_max;
    const Vec3 at{x, y, z};
    for (const SizeFeature& f : features) {
      Vec3 d;
      double d2 = 0;
      for (int k = 0; k < 3; ++k) {
        d[k] = minimum_image(at[k] - f.point[k], period[k]);
        d2 += d[k] * d[k];
      }
      if (d2 > f.r_ij * f.r_ij) continue;  // every size of this pair exceeds growth * r_ij there
      const double axial = d[0] * f.axis[0] + d[1] * f.axis[1] + d[2] * f.axis[2];
      const double rho = std::sqrt(std::max(0.0, d2 - axial * axial));
      const double a = f.neck_radius;
      const double floor = a > 0 ? a / opt.neck_elements : 0.0;
      const double t = a > 0 ? std::max(0.0, rho * rho - a * a) / f.r_ij : f.gap + rho * rho / f.r_ij;
      double s = std::max(t / opt.thickness_elements, floor) + opt.growth * std::max(0.0, std::abs(axial) - t / 2);
      if (a > 0) s = std::min(s, floor + opt.growth * std::hypot(rho - a, axial));
      h = std::min(h, s);
    }
    return std::min(opt.scale * h, (opt.straight_edges ? kStraightSurfaceSize : kCurvatureSize) * mean_r);
  });
  gmsh::option::setNumber("Mesh.MeshSizeExtendFromBoundary", 0);
  gmsh::option::setNumber("Mesh.MeshSizeFromPoints", 0);
  gmsh::option::setNumber("Mesh.MeshSizeFromCurvature", 0);
  gmsh::option::setNumber("Mesh.Algorithm", 6);
  gmsh::option::setNumber("Mesh.Algorithm3D", opt.algorithm3d);
  gmsh::option::setNumber("Mesh.Optimize", 1);
  gmsh::option::setNumber("Mesh.ElementOrder", 1);
  gmsh::option::setNumber("Mesh.HighOrderPeriodic", 1);
  gmsh::option::setNumber("Mesh.MshFileVersion", 2.2);
  gmsh::option::setNumber("Mesh.Binary", 0);
  gmsh::option::setNumber("Mesh.SaveAll", 0);
  gmsh::model::addPhysicalGroup(3, solid, CellMesh::kSolid);
  gmsh::model::setPhysicalName(3, CellMesh::kSolid, "solid");
  if (!gas.empty()) {
    gmsh::model::addPhysicalGroup(3, gas, CellMesh::kGas);
    gmsh::model::setPhysicalName(3, CellMesh::kGas, "gas");
  }
  gmsh::model::mesh::generate(3);
  // Straight-sided P2 (quadratic field, planar faces): no element can fold, so no optimiser.
  gmsh::option::setNumber("Mesh.SecondOrderLinear", opt.straight_edges ? 1 : 0);
  gmsh::model::mesh::setOrder(2);
  gmsh::option::setNumber("Mesh.SecondOrderLinear", 0);  // options are global: the units' meshes are curved
  if (!opt.straight_edges) {
    // Curved elements whose scaled Jacobian falls below the threshold (tangled where a coarse
    // element spans a thin wedge) are untangled by gmsh's high-order optimiser; the rest stay.
    // On periodic meshes the copies follow their masters (Mesh.HighOrderPeriodic).
    gmsh::option::setNumber("Mesh.HighOrderThresholdMin", 0.1);
    gmsh::model::mesh::optimize("HighOrder");
  }

  gmsh::model::mesh::removeSizeCallback();

  CellMesh mesh;
  mesh.path = path;
  mesh.translation = translation;
  const GeneratedMesh counts = write_and_clear(3, path);
  mesh.nodes = counts.nodes;
  mesh.tetrahedra = counts.elements;
  return mesh;
}

}  // namespace

bool find_mirror_planes(const CellGeometry& g, Vec3& planes) {
  const Vec3 len = g.lengths();
  const double tol = 1e-9 * std::max({len[0], len[1], len[2]});
  auto symmetric_about = [&](int axis, double c) {
    for (const CellGrain& s : g.grains) {
      Vec3 p = s.centre;
      p[axis] = 2 * c - p[axis];
      if (!std::any_of(g.grains.begin(), g.grains.end(),
                       [&](const CellGrain& o) { return same_site(o, p, s.radius, len, tol); }))
        return false;
    }
    return true;
  };
  for (int k = 0; k < 3; ++k) {
    std::vector<double> candidates;
    for (const CellGrain& s : g.grains) candidates.push_back(s.centre[k]);
    if (g.grains.size() <= 24)  // planes between sites too (small cells only: N^2 candidates)
      for (const CellGrain& a : g.grains)
        for (const CellGrain& b : g.grains) candidates.push_back((a.centre[k] + b.centre[k]) / 2);
    bool found = false;
    for (double c : candidates)
      if (symmetric_about(k, c)) {
        planes[k] = c;
        found = true;
        break;
      }
    if (!found) return false;
  }
  return true;
}

CellMesh mesh_cell(const CellGeometry& cell, const CellMeshOptions& opt, const std::string& path) {
  validate(cell, "mesh_cell");
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<CellPair> pairs = cell_pairs(cell, opt.gap_range);
  MeshBox mb;
  Vec3 translation{};
  double clearance = INFINITY;
  Vec3 planes{};
  const bool symmetric = find_mirror_planes(cell, planes);
  const bool mirror = opt.method != CellMethod::Periodic && symmetric;
  if (opt.method == CellMethod::Mirror && !mirror)
    throw InputError("mesh_cell", "method", "the packing has no mirror planes normal to x, y and z",
                     "use the periodic method");
  if (mirror) {
    mb.mirror = true;
    for (int k = 0; k < 3; ++k) {
      mb.lower[k] = planes[k];
      mb.lengths[k] = cell.lengths()[k] / 2;
    }
  } else {
    mb.lower = cell.lower;
    mb.lengths = cell.lengths();
    for (int k = 0; k < 3; ++k) {
      double best = -INFINITY;
      for (int c = 0; c < kTranslationCandidates; ++c) {
        const double t = cell.lengths()[k] * c / kTranslationCandidates;
        const double v = axis_clearance(cell, pairs, k, t);
        if (v > best) {
          best = v;
          translation[k] = t;
        }
      }
      clearance = std::min(clearance, best);
    }
    const double margin = kEdgeMargin * mean_radius(cell);
    // Lattices keep the per-axis choice they were validated with (an SC cell moved to clear its
    // edges lost the periodic copy of an edge node); cells without mirror planes (random cells,
    // which lost them where spheres cut the edges) search for clear edges. Why gmsh drops
    // those copies is not understood.
    if (!symmetric && edge_clearance(cell, translation) < margin) {
      // Spheres cross the box edges: of the translations that keep the edges in the gas, the one
      // with the largest face clearance (none found: the per-axis choice stays).
      std::array<std::vector<double>, 3> face_clear;
      for (int k = 0; k < 3; ++k)
        for (int c = 0; c < kEdgeCandidates; ++c)
          face_clear[k].push_back(axis_clearance(cell, pairs, k, cell.lengths()[k] * c / kEdgeCandidates));
      double best = -INFINITY;
      Vec3 best_t = translation;
      for (int cx = 0; cx < kEdgeCandidates; ++cx)
        for (int cy = 0; cy < kEdgeCandidates; ++cy)
          for (int cz = 0; cz < kEdgeCandidates; ++cz) {
            const double v = std::min({face_clear[0][cx], face_clear[1][cy], face_clear[2][cz]});
            if (v <= best) continue;
            const Vec3 t{cell.lengths()[0] * cx / kEdgeCandidates, cell.lengths()[1] * cy / kEdgeCandidates,
                         cell.lengths()[2] * cz / kEdgeCandidates};
            if (edge_clearance(cell, t) < margin) continue;
            best = v;
            best_t = t;
          }
      if (best > -INFINITY) {
        translation = best_t;
        clearance = best;
      }
    }
  }
  const auto session = gmsh_session();
  try {
    CellMesh m = build_and_mesh(cell, pairs, opt, translation, mb, path);
    m.mirror = mb.mirror;
    m.box_lower = mb.lower;
    m.box_lengths = mb.lengths;
    m.clearance = clearance / mean_radius(cell);
    m.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return m;
  } catch (const std::string& e) {  // gmsh's API throws its messages as strings
    gmsh::clear();
    throw std::runtime_error("gmsh could not mesh the cell: " + e);
  } catch (const std::exception& e) {
    gmsh::clear();
    throw std::runtime_error(std::string("gmsh could not mesh the cell: ") + e.what());
  }
}

}  // namespace gk::fem
