// Conjugate gradients preconditioned by one BoomerAMG V-cycle (hypre, ParCSR). Runs on one
// rank: the matrix is written straight into a ParCSR's diagonal block. Built as the
// module libgk_amg.so, which alone links hypre and Open MPI; make_amg_solver (linear_solver.cpp)
// loads it on first use and calls gk_amg_solver_create.
#include <HYPRE.h>
#include <HYPRE_parcsr_ls.h>
#include <_hypre_parcsr_mv.h>
#include <mpi.h>

#include <algorithm>
#include <cstdlib>
#include <limits>
#include <optional>
#include <stdexcept>

#include "gk/linear_solver.hpp"

namespace gk {

namespace {

// MPI (and hypre) are started once, on first use, and finalised at exit. A process not
// started by mpirun is an isolated singleton here: telling Open MPI so (no daemon, self
// transport only) cuts MPI_Init from ~0.7 s to ~0.14 s on this machine kind. Settings the
// user made win (setenv does not overwrite).
void ensure_mpi() {
  int up = 0;
  MPI_Initialized(&up);
  if (up) return;
  if (!std::getenv("OMPI_COMM_WORLD_SIZE") && !std::getenv("PMIX_RANK")) {
    setenv("OMPI_MCA_ess_singleton_isolated", "1", 0);
    setenv("OMPI_MCA_btl", "self", 0);
    setenv("OMPI_MCA_pml", "ob1", 0);
  }
  MPI_Init(nullptr, nullptr);
  HYPRE_Init();
  std::atexit([] {
    int down = 0;
    MPI_Finalized(&down);
    if (!down) {
      HYPRE_Finalize();
      MPI_Finalize();
    }
  });
}

class AmgSolver : public IterativeSolver {
 public:
  // MPI starts on the first analyse, so that its cost is the solver's, not the network's.
  explicit AmgSolver(double tol) : tol_(tol) {}
  ~AmgSolver() override { release(); }
  // a literal: this module is loaded at run time and cannot call back into the executable
  // (the name is checked against solver_choices() by Solvers.NamesAreTheRegistryNames)
  std::string name() const override { return "amg"; }
  void set_tolerance(double tol) override {
    tol_ = tol;
    if (pcg_) HYPRE_PCGSetTol(pcg_, tol_);
  }

 protected:
  // The pattern says nothing hypre keeps: it copies each matrix afresh.
  void do_analyse(const SymmetricLower& a) override {
    ensure_mpi();
    n_ = static_cast<HYPRE_BigInt>(a.rows());
  }

  void do_factorize(const SymmetricLower& a) override {
    release();
    load(a);
    set_up_hierarchy();
  }

  // The hierarchy stays (its coarse levels are those of the last factorize); a V-cycle smooths
  // on the finest level of whatever matrix PCG passes it, so only PCG sees the new values. The
  // matrix the hierarchy was built on stays alive with it.
  bool do_update_values(const SymmetricLower& a) override {
    if (!amg_) return false;
    if (matrix_ != hierarchy_matrix_) hypre_ParCSRMatrixDestroy(matrix_);
    load(a);
    make_pcg(reinterpret_cast<HYPRE_PtrToSolverFcn>(keep_hierarchy));
    stale_ = true;
    return true;
  }

  Eigen::VectorXd solve_one(const Eigen::VectorXd& rhs) override {
    if (stale_) {
      HYPRE_PCGSetMaxIter(pcg_, kStaleHierarchyIterations);
      std::optional<Eigen::VectorXd> x = pcg_solve(rhs, /*throw_if_unconverged=*/false);
      if (x) return *x;
      // the values moved too far for the old hierarchy: set one up on the matrix they are now
      hypre_ParCSRMatrix* current = matrix_;
      matrix_ = nullptr;
      release();
      matrix_ = current;
      set_up_hierarchy();
      count_factorization();
    }
    return *pcg_solve(rhs, true);
  }

 private:
  // PCG iterations on an old hierarchy before setting up a new one.
  static constexpr HYPRE_Int kStaleHierarchyIterations = 60;
  static HYPRE_Int keep_hierarchy(HYPRE_Solver, HYPRE_ParCSRMatrix, HYPRE_ParVector, HYPRE_ParVector) { return 0; }

  // The full matrix written straight into a one-rank ParCSR's diagonal block: each row's
  // diagonal first (hypre's smoothers read it there), then its columns in increasing order,
  // the order hypre's IJ assembly gave, without its per-row copies. One pass over the lower
  // triangle: when column c is reached, every entry of row c left of the diagonal is in place.
  void load(const SymmetricLower& a) {  // after do_analyse, which started MPI
    const int64_t* outer = a.outerIndexPtr();
    const int64_t* inner = a.innerIndexPtr();
    const double* value = a.valuePtr();
    if (static_cast<int64_t>(2 * a.nonZeros() - n_) > std::numeric_limits<HYPRE_Int>::max())
      throw std::runtime_error("the network has more nonzeros than hypre's 32-bit indices hold");
    std::vector<HYPRE_Int> row_ptr(n_ + 1, 0);
    for (HYPRE_BigInt c = 0; c < n_; ++c) {
      row_ptr[c + 1] += static_cast<HYPRE_Int>(outer[c + 1] - outer[c]);  // diagonal and right of it
      for (int64_t k = outer[c] + 1; k < outer[c + 1]; ++k) ++row_ptr[inner[k] + 1];  // left of it
    }
    for (HYPRE_BigInt r = 0; r < n_; ++r) row_ptr[r + 1] += row_ptr[r];
    HYPRE_BigInt starts[2] = {0, n_};
    hypre_ParCSRMatrix* m = hypre_ParCSRMatrixCreate(MPI_COMM_SELF, n_, n_, starts, starts, 0, row_ptr[n_], 0);
    hypre_ParCSRMatrixInitialize(m);
    hypre_CSRMatrix* diag = hypre_ParCSRMatrixDiag(m);
    HYPRE_Int* ri = hypre_CSRMatrixI(diag);
    HYPRE_Int* cj = hypre_CSRMatrixJ(diag);
    double* v = hypre_CSRMatrixData(diag);
    std::copy(row_ptr.begin(), row_ptr.end(), ri);
    std::vector<HYPRE_Int> next(n_);  // each row's next free slot, behind its diagonal
    for (HYPRE_BigInt r = 0; r < n_; ++r) next[r] = row_ptr[r] + 1;
    for (HYPRE_BigInt c = 0; c < n_; ++c) {
      if (outer[c] == outer[c + 1] || inner[outer[c]] != c)
        throw std::logic_error("the network matrix lacks a diagonal entry");
      cj[row_ptr[c]] = static_cast<HYPRE_Int>(c);
      v[row_ptr[c]] = value[outer[c]];
      for (int64_t k = outer[c] + 1; k < outer[c + 1]; ++k) {
        const auto r = static_cast<HYPRE_Int>(inner[k]);
        cj[next[c]] = r;  // row c, right of its diagonal
        v[next[c]++] = value[k];
        cj[next[r]] = static_cast<HYPRE_Int>(c);  // row r, left of its diagonal
        v[next[r]++] = value[k];
      }
    }
    hypre_ParCSRMatrixSetNumNonzeros(m);
    hypre_MatvecCommPkgCreate(m);
    matrix_ = m;
  }

  void set_up_hierarchy() {
    hierarchy_matrix_ = matrix_;
    stale_ = false;
    HYPRE_BoomerAMGCreate(&amg_);
    // Measured at 10^6 grains against HMIS, symmetric Gauss-Seidel each way and no kept
    // transpose (README, issue 21): set-up 2.1-2.5 -> 1.5 s, 19 -> 23 iterations at half
    // the cost each.
    HYPRE_BoomerAMGSetCoarsenType(amg_, 8);    // PMIS: on one rank HMIS is a serial Ruge-Stueben pass
    HYPRE_BoomerAMGSetInterpType(amg_, 6);     // extended+i, the partner of PMIS
    HYPRE_BoomerAMGSetPMaxElmts(amg_, 4);
    HYPRE_BoomerAMGSetAggNumLevels(amg_, 1);
    HYPRE_BoomerAMGSetStrongThreshold(amg_, 0.5);
    // Gauss-Seidel forward going down and backward coming up: the V-cycle stays symmetric, as
    // CG needs, with one sweep per visit instead of a symmetric pair.
    HYPRE_BoomerAMGSetRelaxType(amg_, 3);
    HYPRE_BoomerAMGSetCycleRelaxType(amg_, 4, 2);
    HYPRE_BoomerAMGSetNumSweeps(amg_, 1);
    HYPRE_BoomerAMGSetKeepTranspose(amg_, 1);  // restriction as a stored P^T, read by rows
    HYPRE_BoomerAMGSetMaxIter(amg_, 1);
    HYPRE_BoomerAMGSetTol(amg_, 0.0);
    HYPRE_BoomerAMGSetPrintLevel(amg_, 0);
    make_pcg(reinterpret_cast<HYPRE_PtrToSolverFcn>(HYPRE_BoomerAMGSetup));
  }

  // A fresh PCG on matrix_ with the hierarchy as its preconditioner, set up by `setup` on first solve.
  void make_pcg(HYPRE_PtrToSolverFcn setup) {
    if (pcg_) HYPRE_ParCSRPCGDestroy(pcg_);
    HYPRE_ParCSRPCGCreate(MPI_COMM_SELF, &pcg_);
    HYPRE_PCGSetTol(pcg_, tol_);
    HYPRE_PCGSetTwoNorm(pcg_, 1);
    HYPRE_PCGSetMaxIter(pcg_, 1000);
    HYPRE_PCGSetPrintLevel(pcg_, 0);
    HYPRE_PCGSetPrecond(pcg_, reinterpret_cast<HYPRE_PtrToSolverFcn>(HYPRE_BoomerAMGSolve), setup, amg_);
    setup_done_ = false;
  }

  // nullopt when PCG stops short of the tolerance and `throw_if_unconverged` is false.
  std::optional<Eigen::VectorXd> pcg_solve(const Eigen::VectorXd& rhs, bool throw_if_unconverged) {
    const auto a = reinterpret_cast<HYPRE_ParCSRMatrix>(matrix_);
    // the caller's start (a nonlinear loop's last iterate), else zero
    const bool started = initial_guess_.size() == static_cast<size_t>(rhs.size());
    const Vector b(rhs.data(), n_);
    const Vector x(started ? initial_guess_.data() : nullptr, n_);
    if (!setup_done_) {
      HYPRE_ParCSRPCGSetup(pcg_, a, b.handle(), x.handle());
      setup_done_ = true;
    }
    HYPRE_ParCSRPCGSolve(pcg_, a, b.handle(), x.handle());
    HYPRE_Int iters = 0;
    HYPRE_PCGGetNumIterations(pcg_, &iters);
    double res = 0;
    HYPRE_PCGGetFinalRelativeResidualNorm(pcg_, &res);
    timings_.iterations = std::max(timings_.iterations, static_cast<int>(iters));
    if (!(res <= tol_ * 10)) {
      if (!throw_if_unconverged) return std::nullopt;
      throw std::runtime_error("AMG-PCG did not converge: relative residual " + std::to_string(res) +
                               " after " + std::to_string(iters) + " iterations");
    }
    initial_guess_.clear();
    return Eigen::Map<const Eigen::VectorXd>(x.data(), rhs.size());
  }

  // A one-rank ParVector holding a copy of `data` (zeros when null).
  class Vector {
   public:
    Vector(const double* data, HYPRE_BigInt n) {
      HYPRE_BigInt starts[2] = {0, n};
      v_ = hypre_ParVectorCreate(MPI_COMM_SELF, n, starts);
      hypre_ParVectorInitialize(v_);
      double* out = hypre_VectorData(hypre_ParVectorLocalVector(v_));
      if (data) std::copy(data, data + n, out);
      else std::fill(out, out + n, 0.0);
    }
    ~Vector() { hypre_ParVectorDestroy(v_); }
    Vector(const Vector&) = delete;
    Vector& operator=(const Vector&) = delete;
    HYPRE_ParVector handle() const { return reinterpret_cast<HYPRE_ParVector>(v_); }
    const double* data() const { return hypre_VectorData(hypre_ParVectorLocalVector(v_)); }

   private:
    hypre_ParVector* v_;
  };

  void release() {
    if (pcg_) HYPRE_ParCSRPCGDestroy(pcg_);
    if (amg_) HYPRE_BoomerAMGDestroy(amg_);
    if (hierarchy_matrix_ && hierarchy_matrix_ != matrix_) hypre_ParCSRMatrixDestroy(hierarchy_matrix_);
    if (matrix_) hypre_ParCSRMatrixDestroy(matrix_);
    pcg_ = amg_ = nullptr;
    matrix_ = hierarchy_matrix_ = nullptr;
  }

  double tol_;
  HYPRE_BigInt n_ = 0;
  // the matrix solved; the one the hierarchy was built on
  hypre_ParCSRMatrix *matrix_ = nullptr, *hierarchy_matrix_ = nullptr;
  HYPRE_Solver amg_ = nullptr, pcg_ = nullptr;
  bool setup_done_ = false, stale_ = false;
};

}  // namespace

}  // namespace gk

// The module's one exported symbol (everything else is hidden).
extern "C" __attribute__((visibility("default"))) gk::LinearSolver* gk_amg_solver_create(double tolerance) {
  return new gk::AmgSolver(tolerance);
}
