#pragma once
// Continuum FEM of a fully periodic cell of spheres: the reference the network is measured
// against. Solid spheres (their union: overlapping spheres meet in the exact lens neck) in a
// gas, conforming interfaces, steady conduction, homogenised conductivity tensor K from the
// periodic-fluctuation problem T = G . x + theta, theta periodic, for G = e_x, e_y, e_z.
//
// Why periodic fluctuation and not mirror cells: it holds for any periodic packing (random
// cells have no mirror planes) and gives the whole tensor; for the cubic lattices it equals
// the mirror-cell answer, which the isotropy test checks.
//
// Meshing (gmsh OpenCASCADE, fem_cell_mesh.cpp): spheres and their periodic images fused,
// fragmented with the box, opposite faces meshed periodic; element size follows the local gas
// thickness near every neck and gap and the neck radius inside the solid. Solve (GetFEM P2 on
// curved tetrahedra + CHOLMOD, fem_cell_solve.cpp): one mesh and one pattern for every alpha.
#include <array>
#include <cmath>
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "gk/domain.hpp"

namespace gk {
struct Snapshot;
}

namespace gk::fem {

struct CellGrain {
  Vec3 centre{};
  double radius = 0;
};

struct CellGeometry {
  Vec3 lower{}, upper{};  // the periodic box (every axis periodic)
  std::vector<CellGrain> grains;
  double length_unit = 1;  // m per unit of the lengths above (cell_from_snapshot: the mean radius)
  Vec3 lengths() const { return {upper[0] - lower[0], upper[1] - lower[1], upper[2] - lower[2]}; }
  double volume() const;
};

// A pair within reach: grain j's image at centre_j + shift is the neighbour of grain i.
struct CellPair {
  size_t i = 0, j = 0;
  Vec3 shift{};
  double distance = 0, r_ij = 0;
  double overlap = 0;       // r_i + r_j - distance (> 0: neck, < 0: gap -overlap)
  double neck_radius = 0;   // lens radius (0 for a gap)
  Vec3 point{};             // neck centre (on the lens plane) or gap midpoint, image of i's frame
};

// Every pair whose gap is below gap_range * r_ij (necks included), each once.
std::vector<CellPair> cell_pairs(const CellGeometry& g, double gap_range);

// Geometry the mesher cannot represent, refused by name.
constexpr double kMinNeckRatio = 0.01;  // a / r_ij: smaller necks are tangent spheres
constexpr double kMaxNeckRatio = 0.4;   // a / r_ij: beyond it the lens is no longer a neck
constexpr double kMinGapRatio = 5e-4;   // h / r_ij: thinner gas films are tangent spheres
constexpr size_t kMaxCellGrains = 200;       // after reduction to the primitive cell
constexpr size_t kMaxSnapshotGrains = 20000;  // read (a lattice of many cells reduces to one)

// Throws gk::InputError naming `source` (e.g. the packing file).
void validate(const CellGeometry& g, const std::string& source);

// The smallest box with the same periodic packing: along each axis, the shortest period L / m
// under which the grains repeat (an n x n x n lattice becomes one lattice cell).
CellGeometry primitive_cell(const CellGeometry& g);

// A fully periodic snapshot as its primitive cell, lengths / mean radius, box from the origin;
// other domains are refused by name.
CellGeometry cell_from_snapshot(const Snapshot& s, const std::string& source);

// How the homogenised K is computed.
//   periodic  the periodic-fluctuation problem on the whole period (any packing, full tensor);
//   mirror    the octant between three pairs of mirror planes of the packing, T = 0 and 1 on
//             the two faces normal to the axis, the other faces adiabatic (exact there by
//             symmetry; 1/8 of the volume, so 1/8 of the elements; diagonal K only);
//   auto      mirror where the packing has the planes (SC, BCC, FCC along their cube axes).
enum class CellMethod { Auto, Periodic, Mirror };

// Positions of mirror planes, one per axis, when the packing is mirror-symmetric about a plane
// normal to each axis (and so, by periodicity, about the plane half a period further).
bool find_mirror_planes(const CellGeometry& g, Vec3& planes);

struct CellMeshOptions {
  CellMethod method = CellMethod::Auto;
  double scale = 1;               // multiplies every element size (refinement level L: 0.75^L)
  double max_size = 0.35;         // largest element / mean radius
  double neck_elements = 16;      // neck radius / element size at the neck ring
  double thickness_elements = 1;  // elements per local gas thickness near necks and gaps
  double growth = 0.5;            // size growth per unit distance from a film or neck ring
  double gap_range = 0.5;         // pairs with h < gap_range r_ij get a graded film
  // gmsh's Mesh.Algorithm3D: 1 Delaunay (the lattices' table), 10 HXT (parallel, far faster on
  // random cells, whose many graded films stall the Delaunay refinement).
  int algorithm3d = 1;
  // Straight-sided P2 tetrahedra (no high-order optimiser, no folded element; the spheres'
  // facets lose a little solid): random cells, whose curved meshes the optimiser cannot finish.
  bool straight_edges = false;
};

struct CellMesh {
  std::string path;   // gmsh 2.2 ASCII, curved 10-node tetrahedra
  bool mirror = false;        // a mirror cell (else the periodic box)
  Vec3 box_lower{}, box_lengths{};  // the meshed box
  Vec3 translation{}; // added to every centre before meshing (clearance from the box faces)
  double clearance = 0;  // distance of the nearest feature from a box face / mean radius
  size_t tetrahedra = 0, nodes = 0;
  double seconds = 0;
  static constexpr int kSolid = 1, kGas = 2;
  static int face_group(int axis, bool high) { return 11 + 2 * axis + (high ? 1 : 0); }  // mirror faces
};

// Chooses a translation of the cell that keeps spheres, necks and gaps clear of the box faces,
// builds and meshes it. Throws std::runtime_error when gmsh fails.
CellMesh mesh_cell(const CellGeometry& g, const CellMeshOptions& opt, const std::string& path);

constexpr double kVacuum = 0;  // alpha value meaning k_g = 0 (solid only)

struct CellConductivity {
  double alpha = 0;                          // k_s / k_g; kVacuum for k_g = 0
  std::array<std::array<double, 3>, 3> K{};  // / k_s
  std::vector<int> axes{0, 1, 2};            // diagonal entries solved
  double mean_diagonal() const;              // over `axes`
  double anisotropy() const;                 // max / min diagonal over `axes` - 1
};

struct CellSolve {
  double scale = 1;  // the mesh options' scale of this level
  bool mirror = false;
  std::vector<int> axes;                  // the diagonal entries solved (all three when periodic)
  std::vector<CellConductivity> results;  // one per alpha, in the order asked
  double solid_fraction = 0;              // solid volume of the mesh / box volume
  size_t tetrahedra = 0, dofs = 0, constrained = 0;  // constrained: periodic copies
  double min_jacobian_ratio = 0;
  double mesh_s = 0, solve_s = 0;             // gmsh + import + check + assembly; constraints + solves
  double import_s = 0, check_s = 0, assemble_s = 0;
};

// Assembles and solves on one mesh for every alpha (>= 1, or kVacuum). A mirror cell solves
// the axes in `axes` (0 = x, 1 = y, 2 = z; the others stay 0 in K); a periodic one all three.
CellSolve solve_cell_mesh(const CellMesh& mesh, const CellGeometry& g, const std::vector<double>& alphas,
                          const std::vector<int>& axes = {0, 1, 2});

// Solid fraction of the cell's spheres as geometry: their volumes less every pairwise lens (a
// triple overlap is counted twice; with necks below 0.4 r_ij it is absent), over the box. The
// mesh's own solid fraction (CellSolve) falls below it by the facets of straight-sided elements.
double geometric_solid_fraction(const CellGeometry& g);

struct ConvergedCell {
  std::vector<CellSolve> levels;
  double last_change = 0;  // largest relative change of a diagonal K over the alphas
  bool converged = false;
  double seconds = 0;
  const CellSolve& finest() const { return levels.back(); }
};

// Meshes at scale 0.75^L for L = 0, 1, ... until every diagonal K changes by less than
// `tolerance` between two levels, or `max_levels` meshes were solved.
// Called after each level with the level's solve, its index and the seconds since the start.
using CellProgress = std::function<void(const CellSolve&, int level, double elapsed)>;
ConvergedCell solve_cell_converged(const CellGeometry& g, const std::vector<double>& alphas,
                                   double tolerance, int max_levels, CellMeshOptions opt = {},
                                   const std::vector<int>& axes = {0, 1, 2}, const CellProgress& progress = {});

struct CellPairSummary {
  size_t necks = 0, gaps = 0;
  double neck_min = INFINITY, neck_max = 0, gap_min = INFINITY, gap_max = 0;  // a / r_ij, h / r_ij
};
CellPairSummary summarise_pairs(const CellGeometry& g, double gap_range);

// What a report says about where the cell came from.
struct CellReportContext {
  std::string packing, snapshot, command;
  double tolerance = 0, gap_range = 0.5;
};
// One JSON document (K / k_s per alpha with the Hashin-Shtrikman bounds, every level, the
// provenance) and a human-readable table for `thermal-fem cell`.
std::string cell_json(const ConvergedCell& c, const CellGeometry& g, const CellReportContext& ctx);
std::string cell_text(const ConvergedCell& c, const CellGeometry& g, const CellReportContext& ctx);

}  // namespace gk::fem
