// Conjugate gradients preconditioned by one BoomerAMG V-cycle (hypre, ParCSR). Runs on one
// rank here; the IJ interface is the one that spreads rows across MPI ranks. Built as the
// module libgk_amg.so, which alone links hypre and Open MPI; make_amg_solver (linear_solver.cpp)
// loads it on first use and calls gk_amg_solver_create.
#include <HYPRE.h>
#include <HYPRE_parcsr_ls.h>
#include <mpi.h>

#include <algorithm>
#include <cstdlib>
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
  explicit AmgSolver(double tol) : tol_(tol) { ensure_mpi(); }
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
    n_ = static_cast<HYPRE_BigInt>(a.rows());
    rows_.resize(n_);
    for (HYPRE_BigInt r = 0; r < n_; ++r) rows_[r] = r;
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
    if (ij_ != hierarchy_ij_) HYPRE_IJMatrixDestroy(ij_);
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
      HYPRE_IJMatrix current = ij_;
      ij_ = nullptr;
      release();
      ij_ = current;
      HYPRE_IJMatrixGetObject(ij_, reinterpret_cast<void**>(&parcsr_));
      set_up_hierarchy();
      count_factorization();
    }
    return *pcg_solve(rhs, true);
  }

 private:
  // PCG iterations on an old hierarchy before setting up a new one.
  static constexpr HYPRE_Int kStaleHierarchyIterations = 60;
  static HYPRE_Int keep_hierarchy(HYPRE_Solver, HYPRE_ParCSRMatrix, HYPRE_ParVector, HYPRE_ParVector) { return 0; }

  void load(const SymmetricLower& a) {
    const auto full = full_by_rows<HYPRE_BigInt>(a);
    std::vector<HYPRE_Int> ncols(n_);
    for (HYPRE_BigInt r = 0; r < n_; ++r) ncols[r] = static_cast<HYPRE_Int>(full.outerIndexPtr()[r + 1] - full.outerIndexPtr()[r]);
    HYPRE_IJMatrixCreate(MPI_COMM_SELF, 0, n_ - 1, 0, n_ - 1, &ij_);
    HYPRE_IJMatrixSetObjectType(ij_, HYPRE_PARCSR);
    HYPRE_IJMatrixSetRowSizes(ij_, ncols.data());
    HYPRE_IJMatrixInitialize(ij_);
    HYPRE_IJMatrixSetValues(ij_, static_cast<HYPRE_Int>(n_), ncols.data(), rows_.data(), full.innerIndexPtr(),
                            full.valuePtr());
    HYPRE_IJMatrixAssemble(ij_);
    HYPRE_IJMatrixGetObject(ij_, reinterpret_cast<void**>(&parcsr_));
  }

  void set_up_hierarchy() {
    hierarchy_ij_ = ij_;
    stale_ = false;
    HYPRE_BoomerAMGCreate(&amg_);
    HYPRE_BoomerAMGSetCoarsenType(amg_, 10);   // HMIS: cheap, good in 3-D
    HYPRE_BoomerAMGSetInterpType(amg_, 6);     // extended+i, pairs with HMIS
    HYPRE_BoomerAMGSetPMaxElmts(amg_, 4);
    HYPRE_BoomerAMGSetAggNumLevels(amg_, 1);
    HYPRE_BoomerAMGSetStrongThreshold(amg_, 0.5);
    HYPRE_BoomerAMGSetRelaxType(amg_, 6);      // symmetric hybrid Gauss-Seidel: keeps CG valid
    HYPRE_BoomerAMGSetNumSweeps(amg_, 1);
    HYPRE_BoomerAMGSetMaxIter(amg_, 1);
    HYPRE_BoomerAMGSetTol(amg_, 0.0);
    HYPRE_BoomerAMGSetPrintLevel(amg_, 0);
    make_pcg(reinterpret_cast<HYPRE_PtrToSolverFcn>(HYPRE_BoomerAMGSetup));
  }

  // A fresh PCG on parcsr_ with the hierarchy as its preconditioner, set up by `setup` on first solve.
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
    HYPRE_IJVector b, x;
    make_vector(b, rhs);
    // the caller's start (a nonlinear loop's last iterate), else zero
    if (initial_guess_.size() == static_cast<size_t>(rhs.size()))
      make_vector(x, Eigen::Map<const Eigen::VectorXd>(initial_guess_.data(), rhs.size()));
    else
      make_vector(x, Eigen::VectorXd::Zero(rhs.size()));
    HYPRE_ParVector pb, px;
    HYPRE_IJVectorGetObject(b, reinterpret_cast<void**>(&pb));
    HYPRE_IJVectorGetObject(x, reinterpret_cast<void**>(&px));
    if (!setup_done_) {
      HYPRE_ParCSRPCGSetup(pcg_, parcsr_, pb, px);
      setup_done_ = true;
    }
    HYPRE_ParCSRPCGSolve(pcg_, parcsr_, pb, px);
    HYPRE_Int iters = 0;
    HYPRE_PCGGetNumIterations(pcg_, &iters);
    double res = 0;
    HYPRE_PCGGetFinalRelativeResidualNorm(pcg_, &res);
    Eigen::VectorXd out(rhs.size());
    HYPRE_IJVectorGetValues(x, static_cast<HYPRE_Int>(n_), rows_.data(), out.data());
    HYPRE_IJVectorDestroy(b);
    HYPRE_IJVectorDestroy(x);
    timings_.iterations = std::max(timings_.iterations, static_cast<int>(iters));
    if (!(res <= tol_ * 10)) {
      if (!throw_if_unconverged) return std::nullopt;
      throw std::runtime_error("AMG-PCG did not converge: relative residual " + std::to_string(res) +
                               " after " + std::to_string(iters) + " iterations");
    }
    initial_guess_.clear();
    return out;
  }

  void make_vector(HYPRE_IJVector& v, const Eigen::VectorXd& data) {
    HYPRE_IJVectorCreate(MPI_COMM_SELF, 0, n_ - 1, &v);
    HYPRE_IJVectorSetObjectType(v, HYPRE_PARCSR);
    HYPRE_IJVectorInitialize(v);
    HYPRE_IJVectorSetValues(v, static_cast<HYPRE_Int>(n_), rows_.data(), data.data());
    HYPRE_IJVectorAssemble(v);
  }
  void release() {
    if (pcg_) HYPRE_ParCSRPCGDestroy(pcg_);
    if (amg_) HYPRE_BoomerAMGDestroy(amg_);
    if (hierarchy_ij_ && hierarchy_ij_ != ij_) HYPRE_IJMatrixDestroy(hierarchy_ij_);
    if (ij_) HYPRE_IJMatrixDestroy(ij_);
    pcg_ = amg_ = nullptr;
    ij_ = hierarchy_ij_ = nullptr;
  }

  double tol_;
  HYPRE_BigInt n_ = 0;
  std::vector<HYPRE_BigInt> rows_;
  HYPRE_IJMatrix ij_ = nullptr, hierarchy_ij_ = nullptr;  // the matrix solved; the one the hierarchy was built on
  HYPRE_ParCSRMatrix parcsr_ = nullptr;
  HYPRE_Solver amg_ = nullptr, pcg_ = nullptr;
  bool setup_done_ = false, stale_ = false;
};

}  // namespace

}  // namespace gk

// The module's one exported symbol (everything else is hidden).
extern "C" __attribute__((visibility("default"))) gk::LinearSolver* gk_amg_solver_create(double tolerance) {
  return new gk::AmgSolver(tolerance);
}
