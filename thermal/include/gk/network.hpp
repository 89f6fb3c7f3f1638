#pragma once
// Solving, part 1: the reduced Laplacian of the unit network. Plates and held grain layers are
// Dirichlet values; grains in clusters with no path to either are excluded (their block would
// be singular).
#include <Eigen/SparseCore>

#include <cstdint>
#include <vector>

#include "gk/contact_units.hpp"

namespace gk {

// A symmetric matrix stored as its lower triangle (diagonal included), compressed columns with
// sorted rows. Lower only: it is what CHOLMOD factorises (stype -1), it halves the memory and
// the assembly writes, and selfadjointView<Eigen::Lower>() gives the full matrix where a solver
// needs it. 64-bit indices: CHOLMOD's cholmod_l interface, whose factor outgrows 32 bits first.
using SymmetricLower = Eigen::SparseMatrix<double, Eigen::ColMajor, int64_t>;

// The full matrix (both triangles) by rows, columns increasing, with `Index` indices: what
// the iterative solvers and hypre read. Eigen mirrors a triangle only within one index type.
template <class Index>
Eigen::SparseMatrix<double, Eigen::RowMajor, Index> full_by_rows(const SymmetricLower& a) {
  const Eigen::SparseMatrix<double, Eigen::ColMajor, Index> lower = a;
  return lower.template selfadjointView<Eigen::Lower>();
}

struct ReducedNetwork {
  size_t n_grains = 0;
  std::vector<int64_t> unknown_of_grain;  // -1: excluded or held
  std::vector<HeldAt> held;               // per grain: Free, or held at a boundary temperature
  std::vector<int32_t> grain_of_unknown;
  size_t excluded_grains = 0, excluded_clusters = 0;
  bool boundaries_joined = false;  // some cluster reaches both the bottom and the top boundary
  // Kept grains by the plates their cluster reaches: a network with no spanning cluster carries
  // no heat from one plate to the other.
  size_t grains_bottom_only = 0, grains_top_only = 0, grains_spanning = 0;
  // The reduced Laplacian; its pattern is fixed here, assemble() rewrites only its values.
  SymmetricLower matrix;
  // Slot of each unit's off-diagonal entry in matrix.valuePtr() (-1 where none). A diagonal
  // entry is the first of its column: matrix.outerIndexPtr()[unknown].
  std::vector<int64_t> slot_off;
  std::vector<uint8_t> active;  // unit linked in the network (conductance > 0, grains kept)
  // The pattern was laid out in one pass (units in find_contact_units' order), not by triplets.
  bool one_pass_layout = false;
  size_t unknowns() const { return grain_of_unknown.size(); }
  // Grain with a temperature: an unknown or a held grain (not excluded).
  bool kept(int32_t grain) const { return unknown_of_grain[grain] >= 0 || held[grain] != HeldAt::Free; }
  // Excluded nodes among the first `n` (the grains, when radiosity nodes follow them).
  size_t excluded_among_first(size_t n) const {
    size_t out = 0;
    for (size_t i = 0; i < n; ++i) out += kept(static_cast<int32_t>(i)) ? 0 : 1;
    return out;
  }
  size_t nonzeros() const { return static_cast<size_t>(matrix.nonZeros()); }
  // `*this = std::move(fresh)` without copying the matrix: Eigen 3.4's SparseMatrix has no move
  // assignment, and its copy of a named value costs ~0.1 s at 10^6 grains.
  void replace_with(ReducedNetwork&& fresh) {
    SymmetricLower m;
    m.swap(fresh.matrix);
    *this = std::move(fresh);  // copies an empty matrix
    matrix.swap(m);
  }
};

// Pattern from the units whose conductance is positive; `held` (empty: none) marks the grains
// held at the bottom or top temperature.
ReducedNetwork build_reduced_network(size_t n_grains, const std::vector<ContactUnit>& units,
                                     const std::vector<double>& conductance,
                                     const std::vector<HeldAt>& held = {});
// True when the same pattern serves these conductances (same set of positive ones).
bool same_active_set(const ReducedNetwork& net, const std::vector<ContactUnit>& units,
                     const std::vector<double>& conductance);

// Temperatures of the bottom and top boundaries: the plates, or the held grain layers.
struct PlateTemperatures {
  double bottom = 0, top = 1;
  double of(HeldAt side) const { return side == HeldAt::Top ? top : bottom; }
  // The temperature at unit c's far end: its plate, or node c.j of `t`.
  double far_end(const ContactUnit& c, const std::vector<double>& t) const {
    return c.j == kBottomPlate ? bottom : c.j == kTopPlate ? top : t[static_cast<size_t>(c.j)];
  }
};

// The values of net.matrix and the right-hand side for these conductances.
void assemble(ReducedNetwork& net, const std::vector<ContactUnit>& units,
              const std::vector<double>& conductance, const PlateTemperatures& plates,
              std::vector<double>& rhs);

// || A x - b ||_2 / || b ||_2 (|| r ||_2 when b = 0).
double relative_residual(const SymmetricLower& a, const std::vector<double>& x, const std::vector<double>& b);
// The same for every column of a multi-RHS solve.
Eigen::VectorXd relative_residuals(const SymmetricLower& a, const Eigen::MatrixXd& x, const Eigen::MatrixXd& b);

}  // namespace gk
