#pragma once
// Finite-element contact unit of sec. 2.2 (Fig. 2): two solid quadrants of radius r_c = 1 in
// a cylinder of radius r_c, gas k_g = k_s / alpha elsewhere, axisymmetric, Delta T = 1 between
// the top and bottom faces, adiabatic side. Separated by a gap h or touching through a flat
// contact of radius r_cont (quadrants truncated). All lengths in units of r_c, conductances
// as H / (Delta T k_s r_c).
//
// Meshing (gmsh, fem_unit_mesh.cpp) and assembly/solve (GetFEM + CHOLMOD, fem_unit_solve.cpp)
// are separate; solve_unit_converged refines until H_FEM changes by less than a tolerance.
#include <cstddef>
#include <string>
#include <vector>

namespace gk::fem {

struct UnitGeometry {
  double alpha = 1;           // k_s / k_g
  double contact_radius = 0;  // r_cont / r_c (> 0: contacting unit)
  double gap = 0;             // h / r_c (> 0: separated unit)
  bool contacting() const { return contact_radius > 0; }
  std::string describe() const;
};

// Throws gk::InputError (naming `source`, e.g. "--gap") for a geometry the mesher cannot build.
void validate(const UnitGeometry& g, const std::string& source);

struct MeshOptions {
  double neck_size_factor = 0.002;  // element size at the neck / neck scale (r_cont or sqrt(h r_c))
  double growth = 0.3;              // element size grows by this per unit distance from the neck
  double max_size = 0.08;           // largest element (units of r_c)
  int gap_layers = 4;               // elements across the thin gas strip
  int refinements = 0;              // uniform splits of the base mesh (each: elements x4)
};

// The neck scale the mesh is graded into: r_cont, or sqrt(h r_c) (width of the gap region
// whose conductance dominates), capped so that wide gaps still get a fine neck.
double neck_scale(const UnitGeometry& g);

struct UnitMeshFile {
  std::string path;        // gmsh 2.2 ASCII, second-order curved triangles
  size_t elements = 0;     // triangles
  size_t nodes = 0;
  // physical groups: surfaces solid/gas, curves top/bottom (all numbers distinct, GetFEM needs it)
  static constexpr int kSolid = 1, kGas = 2, kTop = 3, kBottom = 4;
};

// Builds the geometry with OpenCASCADE and meshes it: the thin gas strip between the arcs
// near the axis and the gas cusp at the wall are structured (transfinite) strips, the rest is
// unstructured with a size field graded into the neck. Writes `path`.
UnitMeshFile mesh_unit(const UnitGeometry& g, const MeshOptions& opt, const std::string& path);

struct MeshQuality {
  double min_jacobian_ratio = 0;  // min over elements of (min det J / max det J) at sample points
  double max_angle_deg = 0;       // largest corner angle of any triangle
  size_t inverted = 0, flat = 0;  // elements failing the two checks
};
constexpr double kFlatAngleDeg = 170.0;  // larger corner angle: element rejected as flat

struct UnitSolve {
  double h_top = 0, h_bottom = 0;  // heat through the top / bottom face, / (Delta T k_s r_c)
  double midplane_temperature = 0; // mean T over the mid-plane nodes (0.5 by symmetry)
  size_t elements = 0, dofs = 0;
  MeshQuality quality;
  double mesh_s = 0, solve_s = 0;
};

// Imports the mesh, checks it (throws std::runtime_error on inverted or flat elements),
// assembles k r grad T . grad v with quadratic elements, solves with CHOLMOD.
UnitSolve solve_unit_mesh(const UnitGeometry& g, const UnitMeshFile& mesh);

// One mesh level: mesh + solve, temporary mesh file removed.
UnitSolve solve_unit(const UnitGeometry& g, const MeshOptions& opt);

struct ConvergedUnit {
  UnitGeometry geometry;
  std::vector<UnitSolve> levels;  // base mesh, then each uniform refinement
  double h_fem = 0;               // finest level, / (Delta T k_s r_c)
  double last_change = 0;         // |H_L - H_{L-1}| / H_L
  bool converged = false;         // last_change < tolerance
  double h_bob = 0;               // original BOB, eq. 2-1 / 2-2, same normalisation
  double chi = 0;                 // eq. 2-4 (signed, see chi_from_conductances)
  double chi_sensitivity = 0;     // |d chi / chi| per unit relative error of H_FEM
  double seconds = 0;
};

// Refines uniformly until H_FEM changes by less than `tolerance` (relative) or `max_refinements`
// is reached; `converged` says which.
ConvergedUnit solve_unit_converged(const UnitGeometry& g, double tolerance = 1e-3,
                                   int max_refinements = 4, MeshOptions opt = {});

// Original BOB conductance of the unit, eq. 2-1 (gap) or 2-2 (contact), r_ij = r_c = 1,
// divided by k_s r_c: pi f / alpha.
double unit_bob_conductance(const UnitGeometry& g);

}  // namespace gk::fem

namespace gk::fem {

// One-line JSON (H_FEM, H_BOB, chi, the mesh levels) and a human-readable block for `thermal unit`.
std::string unit_json(const ConvergedUnit& c, double tolerance);
std::string unit_text(const ConvergedUnit& c, double tolerance);

}  // namespace gk::fem
