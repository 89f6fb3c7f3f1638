// Geometry and mesh of the FEM contact unit (sec. 2.2), with gmsh's OpenCASCADE kernel.
//
// Upper quadrant: quarter disc centred on the axis at z = zc, its flat face is the top of the
// cell; the lower one is its mirror image. zc = 1 + h/2 (separated) or sqrt(1 - r_cont^2)
// (truncated so that the quadrants meet in a flat disc of radius r_cont at z = 0).
//
// Blocks (x = radius, y = axial):
//   strip  gas between the two arcs from the neck (the tip of the contact wedge, or the
//          axis segment of the gap) to x = kStripEnd: transfinite, columns joining
//          mirror-identical nodes of the two arcs, `gap_layers` elements across; the wedge
//          at a contact edge opens at ~2 r_cont rad, so its elements are long and thin but
//          have no obtuse angle.
//   cusps  gas between each arc and the side wall within kCuspDepth of the top/bottom face,
//          where the arc meets the wall tangentially (trimmed by a chord, see kCuspTrim):
//          transfinite triangles, rows horizontal.
//   bulk   the rest of the gas and the solid: unstructured (Frontal-Delaunay), element size
//          min(max_size, s0 + growth * distance to the neck).
// Second-order elements; their mid-edge nodes lie on the arcs.
#include <gmsh.h>

#include <algorithm>
#include <cmath>
#include <mutex>
#include <stdexcept>

#include <fmt/core.h>

#include "gk/error.hpp"
#include "fem_common.hpp"
#include "gk/fem_unit.hpp"

namespace gk::fem {

namespace {

constexpr double kStripEnd = 0.5;   // radius where the structured gap strip ends
constexpr double kCuspDepth = 0.3;  // depth of the structured wall cusps below the faces
// The arcs meet the side wall tangentially: a gas cusp of zero angle, where a curved element
// has det J = 0 at its vertex and folds next to it. The last kCuspTrim of each arc is replaced
// by its chord (angle kCuspTrim / 2 with the wall, straight elements): a solid sliver of area
// ~kCuspTrim^3 / 12 = 7e-7 r_c^2 beside the isothermal face becomes gas.
constexpr double kCuspTrim = 0.02;
constexpr double kCuspRowStep = 0.25;  // row height / depth in the cusps
// OpenCASCADE merges points closer than 1e-7: the gap and the smallest element stay well above.
constexpr double kMinElement = 2e-6;
constexpr double kMinGap = 1e-6, kMaxGap = 0.5;  // 0.5: the network's gap cutoff (eps r_ij)
constexpr double kMinContactRadius = 5e-4, kMaxContactRadius = 0.2;

// Number of elements on a curve of length `len` whose sizes grow geometrically by `ratio` from
// `first`.
int graded_elements(double len, double first, double ratio) {
  const double n = std::log1p(len * (ratio - 1) / first) / std::log(ratio);
  return std::max(2, static_cast<int>(std::ceil(n)));
}

}  // namespace

std::string UnitGeometry::describe() const {
  return contacting() ? fmt::format("alpha={:g} r_cont/r_c={:g}", alpha, contact_radius)
                      : fmt::format("alpha={:g} h/r_c={:g}", alpha, gap);
}

void validate(const UnitGeometry& g, const std::string& source) {
  if (!(g.alpha >= 1) || !std::isfinite(g.alpha))
    throw InputError(source, "--alpha", fmt::format("alpha = {:g} must be >= 1", g.alpha),
                     "give k_s / k_g, e.g. --alpha 100");
  const bool c = g.contact_radius > 0, s = g.gap > 0;
  if (c == s)
    throw InputError(source, "--contact-radius/--gap", "give exactly one positive value",
                     "a contacting unit takes --contact-radius X, a separated one --gap H");
  if (c && !(g.contact_radius >= kMinContactRadius && g.contact_radius <= kMaxContactRadius))
    throw InputError(source, "--contact-radius",
                     fmt::format("r_cont/r_c = {:g} is outside [{:g}, {:g}]", g.contact_radius,
                                 kMinContactRadius, kMaxContactRadius),
                     "the paper's range is 0.002 ... 0.0477");
  if (s && !(g.gap >= kMinGap && g.gap <= kMaxGap))
    throw InputError(source, "--gap",
                     fmt::format("h/r_c = {:g} is outside [{:g}, {:g}]", g.gap, kMinGap, kMaxGap),
                     "the paper's range is 2e-6 ... 0.2; the network counts gaps up to 0.5 r_ij");
}

double neck_scale(const UnitGeometry& g) {
  if (g.contacting()) return g.contact_radius;
  return std::min(0.16, std::sqrt(g.gap));
}

namespace {

UnitMeshFile build_and_mesh(const UnitGeometry& g, const MeshOptions& opt, const std::string& path) {
  gmsh::clear();
  gmsh::model::add("unit");
  namespace occ = gmsh::model::occ;

  const bool contact = g.contacting();
  const double zc = contact ? std::sqrt(1 - g.contact_radius * g.contact_radius) : 1 + g.gap / 2;
  // Height of the upper arc above the mid-plane at radius x (the lower arc is its mirror).
  auto arc_y = [&](double x) { return zc - std::sqrt(1 - x * x); };
  // Radius of the arc at height y.
  auto arc_x = [&](double y) { return std::sqrt(1 - (zc - y) * (zc - y)); };

  const int c_up = occ::addPoint(0, zc, 0), c_lo = occ::addPoint(0, -zc, 0);  // centres = axis corners
  const int w_up = occ::addPoint(1, zc, 0), w_lo = occ::addPoint(1, -zc, 0);  // arc meets wall
  int tip_up, tip_lo;
  if (contact) {
    tip_up = tip_lo = occ::addPoint(g.contact_radius, 0, 0);
  } else {
    tip_up = occ::addPoint(0, g.gap / 2, 0);
    tip_lo = occ::addPoint(0, -g.gap / 2, 0);
  }
  const double ys = arc_y(kStripEnd);
  const int s_up = occ::addPoint(kStripEnd, ys, 0), s_lo = occ::addPoint(kStripEnd, -ys, 0);
  const double yw = zc - kCuspDepth, xw = arc_x(yw);
  const int a_up = occ::addPoint(xw, yw, 0), a_lo = occ::addPoint(xw, -yw, 0);     // on arcs
  const int b_up = occ::addPoint(1, yw, 0), b_lo = occ::addPoint(1, -yw, 0);       // on wall
  const double yt = zc - kCuspTrim, xt = arc_x(yt);
  const int t_up = occ::addPoint(xt, yt, 0), t_lo = occ::addPoint(xt, -yt, 0);     // chord ends
  const int v_up = occ::addPoint(1, yt, 0), v_lo = occ::addPoint(1, -yt, 0);       // beside them

  // Arcs, each oriented away from the neck so that mirror curves carry mirror nodes.
  const int u1 = occ::addCircleArc(tip_up, c_up, s_up), l1 = occ::addCircleArc(tip_lo, c_lo, s_lo);
  const int u2 = occ::addCircleArc(s_up, c_up, a_up), l2 = occ::addCircleArc(s_lo, c_lo, a_lo);
  const int u3 = occ::addCircleArc(a_up, c_up, t_up), l3 = occ::addCircleArc(a_lo, c_lo, t_lo);
  const int chord_up = occ::addLine(t_up, w_up), chord_lo = occ::addLine(t_lo, w_lo);
  const int top = occ::addLine(c_up, w_up), bottom = occ::addLine(c_lo, w_lo);
  const int strip_end = occ::addLine(s_lo, s_up);
  const int cusp_up = occ::addLine(a_up, b_up), cusp_lo = occ::addLine(a_lo, b_lo);
  const int wall_up = occ::addLine(b_up, v_up), wall_lo = occ::addLine(b_lo, v_lo);
  const int tip_wall_up = occ::addLine(v_up, w_up), tip_wall_lo = occ::addLine(v_lo, w_lo);
  const int wall_mid = occ::addLine(b_lo, b_up);

  std::vector<int> solids;
  int gap_axis = -1;
  if (contact) {
    const int axis = occ::addLine(c_lo, c_up);
    solids.push_back(occ::addPlaneSurface(
        {occ::addCurveLoop({axis, top, chord_up, u3, u2, u1, l1, l2, l3, chord_lo, bottom})}));
  } else {
    const int axis_up = occ::addLine(tip_up, c_up), axis_lo = occ::addLine(c_lo, tip_lo);
    gap_axis = occ::addLine(tip_lo, tip_up);
    solids.push_back(occ::addPlaneSurface({occ::addCurveLoop({axis_up, top, chord_up, u3, u2, u1})}));
    solids.push_back(occ::addPlaneSurface({occ::addCurveLoop({axis_lo, l1, l2, l3, chord_lo, bottom})}));
  }
  const int strip = contact ? occ::addPlaneSurface({occ::addCurveLoop({l1, strip_end, u1})})
                            : occ::addPlaneSurface({occ::addCurveLoop({l1, strip_end, u1, gap_axis})});
  const int bulk_gas = occ::addPlaneSurface(
      {occ::addCurveLoop({u2, cusp_up, wall_mid, cusp_lo, l2, strip_end})});
  const int cusp_s_up = occ::addPlaneSurface({occ::addCurveLoop({u3, chord_up, tip_wall_up, wall_up, cusp_up})});
  const int cusp_s_lo = occ::addPlaneSurface({occ::addCurveLoop({l3, chord_lo, tip_wall_lo, wall_lo, cusp_lo})});
  occ::synchronize();

  // Structured strip: graded from the neck outwards on both arcs.
  const double s0 = std::max(kMinElement, opt.neck_size_factor * neck_scale(g));
  const double ratio = 1 + opt.growth;  // neighbour size ratio matching the bulk size field
  const double strip_len = std::asin(kStripEnd) - (contact ? std::asin(g.contact_radius) : 0.0);
  const int n_strip = graded_elements(strip_len, s0, ratio);
  gmsh::model::mesh::setTransfiniteCurve(u1, n_strip + 1, "Progression", ratio);
  gmsh::model::mesh::setTransfiniteCurve(l1, n_strip + 1, "Progression", ratio);
  gmsh::model::mesh::setTransfiniteCurve(strip_end, opt.gap_layers + 1);
  if (!contact) {
    gmsh::model::mesh::setTransfiniteCurve(gap_axis, opt.gap_layers + 1);
    gmsh::model::mesh::setTransfiniteSurface(strip, "Left", {tip_lo, s_lo, s_up, tip_up});
  } else {
    gmsh::model::mesh::setTransfiniteSurface(strip, "Left", {tip_up, s_lo, s_up});
  }
  // Wall cusps: rows of the arc and the wall at equal heights, two elements across, row
  // spacing shrinking with the depth s below the face: the gas there is only s^2 / 2 wide, and
  // a curved arc edge of length L bulges by L^2 / 8 into it, so L must stay well below s.
  const double cusp_ratio = 1 - kCuspRowStep;
  const int n_cusp = std::max(3, static_cast<int>(std::ceil(std::log(kCuspDepth / kCuspTrim) / -std::log(cusp_ratio))));
  for (int c : {u3, l3, wall_up, wall_lo}) gmsh::model::mesh::setTransfiniteCurve(c, n_cusp + 1, "Progression", cusp_ratio);
  for (int c : {chord_up, chord_lo, tip_wall_up, tip_wall_lo}) gmsh::model::mesh::setTransfiniteCurve(c, 2);
  for (int c : {cusp_up, cusp_lo}) gmsh::model::mesh::setTransfiniteCurve(c, 3);
  gmsh::model::mesh::setTransfiniteSurface(cusp_s_up, "Left", {w_up, a_up, b_up});
  gmsh::model::mesh::setTransfiniteSurface(cusp_s_lo, "Left", {w_lo, a_lo, b_lo});

  // Size field for the unstructured blocks.
  namespace field = gmsh::model::mesh::field;
  const int dist = field::add("Distance");
  field::setNumbers(dist, "PointsList",
                    contact ? std::vector<double>{double(tip_up)}
                            : std::vector<double>{double(tip_up), double(tip_lo)});
  const int size = field::add("MathEval");
  field::setString(size, "F", fmt::format("min({:.17g}, {:.17g} + {:.17g} * F{})", opt.max_size, s0,
                                          opt.growth, dist));
  field::setAsBackgroundMesh(size);
  gmsh::option::setNumber("Mesh.MeshSizeExtendFromBoundary", 0);
  gmsh::option::setNumber("Mesh.MeshSizeFromPoints", 0);
  gmsh::option::setNumber("Mesh.MeshSizeFromCurvature", 0);
  gmsh::option::setNumber("Mesh.Algorithm", 6);  // Frontal-Delaunay
  gmsh::option::setNumber("Mesh.ElementOrder", 1);
  gmsh::option::setNumber("Mesh.MshFileVersion", 2.2);
  gmsh::option::setNumber("Mesh.Binary", 0);
  gmsh::option::setNumber("Mesh.SaveAll", 0);

  std::vector<int> gas = {strip, bulk_gas, cusp_s_up, cusp_s_lo};
  gmsh::model::addPhysicalGroup(2, solids, UnitMeshFile::kSolid);
  gmsh::model::setPhysicalName(2, UnitMeshFile::kSolid, "solid");
  gmsh::model::addPhysicalGroup(2, gas, UnitMeshFile::kGas);
  gmsh::model::setPhysicalName(2, UnitMeshFile::kGas, "gas");
  gmsh::model::addPhysicalGroup(1, {top}, UnitMeshFile::kTop);
  gmsh::model::setPhysicalName(1, UnitMeshFile::kTop, "top");
  gmsh::model::addPhysicalGroup(1, {bottom}, UnitMeshFile::kBottom);
  gmsh::model::setPhysicalName(1, UnitMeshFile::kBottom, "bottom");

  try {
    gmsh::model::mesh::generate(2);
    for (int k = 0; k < opt.refinements; ++k) gmsh::model::mesh::refine();
    gmsh::model::mesh::setOrder(2);
  } catch (const std::exception& e) {
    throw std::runtime_error("gmsh could not mesh the unit " + g.describe() + ": " + e.what());
  }

  UnitMeshFile out;
  out.path = path;
  const GeneratedMesh counts = write_and_clear(2, path);
  out.nodes = counts.nodes;
  out.elements = counts.elements;
  return out;
}

}  // namespace

UnitMeshFile mesh_unit(const UnitGeometry& g, const MeshOptions& opt, const std::string& path) {
  validate(g, "mesh_unit");
  const auto session = gmsh_session();
  try {
    return build_and_mesh(g, opt, path);
  } catch (const std::string& e) {  // gmsh's API throws its error messages as strings
    gmsh::clear();
    throw std::runtime_error("gmsh could not mesh the unit " + g.describe() + ": " + e);
  }
}

}  // namespace gk::fem
