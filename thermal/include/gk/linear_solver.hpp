#pragma once
// Solving, part 2: SPD solvers for the reduced Laplacian. Analyse the pattern once, then
// factorise (or set up) again whenever only the values change, e.g. over a pressure sweep.
// One factorisation serves any number of right-hand sides.
#include <Eigen/Core>

#include <memory>
#include <string>
#include <vector>

#include "gk/network.hpp"
#include "gk/thermal_options.hpp"

namespace gk {

struct SolverTimings {
  // analyse_s of a solver's first analyse includes making it (make_linear_solver: loading the
  // AMG module; MPI starts in that analyse), so that no solver's start-up counts as network build.
  double analyse_s = 0, factorize_s = 0, solve_s = 0;
  int iterations = 0;  // 0 for a direct solve; the most any right-hand side of the last solve took
};

// The relative residual a direct solve reaches (round-off on these networks); a direct
// solver's iterations on an earlier factor (update_values) go this far when asked to be exact.
constexpr double kRoundOffResidual = 1e-15;

class LinearSolver {
 public:
  virtual ~LinearSolver() = default;
  virtual std::string name() const = 0;
  // A direct solver: its solves are exact to round-off (kRoundOffResidual), not to a tolerance.
  virtual bool direct() const { return false; }
  // Reads only the pattern of `a`.
  void analyse(const SymmetricLower& a);
  // `a` has the pattern analysed.
  void factorize(const SymmetricLower& a);
  // One column per right-hand side, all with the last factorisation.
  Eigen::MatrixXd solve(const Eigen::MatrixXd& b);
  std::vector<double> solve(const std::vector<double>& b);
  const SolverTimings& timings() const { return timings_; }
  int factorizations() const { return factorizations_; }  // since construction
  // For a nonlinear loop (an inexact Picard iteration): an iterative solver starts its next
  // one-column solve from `x0`, the last iterate, and stops at `tolerance` (relative residual)
  // until told otherwise. A direct solver ignores both.
  void set_initial_guess(std::vector<double> x0) { initial_guess_ = std::move(x0); }
  virtual void set_tolerance(double) {}
  // The values of `a` (the analysed pattern) changed a little since the last factorize, as in a
  // nonlinear loop: the next solves run conjugate gradients on `a`, preconditioned by that
  // factorisation (cholmod) or AMG hierarchy (amg), to set_tolerance's tolerance, and set up
  // afresh from `a` only when that does not converge quickly. Far cheaper than factorize when it
  // works. Returns false for a solver that cannot reuse (then call factorize).
  bool update_values(const SymmetricLower& a);
  int reuses() const { return reuses_; }  // update_values calls that kept the preconditioner, since construction
  // Seconds make_linear_solver took to make this solver: added to the first analyse.
  void add_start_time(double seconds) { start_s_ += seconds; }

 protected:
  virtual void do_analyse(const SymmetricLower& a) = 0;
  virtual void do_factorize(const SymmetricLower& a) = 0;
  virtual Eigen::MatrixXd do_solve(const Eigen::MatrixXd& b) = 0;
  virtual bool do_update_values(const SymmetricLower&) { return false; }
  void count_factorization() { ++factorizations_; }  // a fresh set-up made inside a solve
  SolverTimings timings_;
  std::vector<double> initial_guess_;  // used (and cleared) by the next one-column iterative solve

 private:
  int factorizations_ = 0, reuses_ = 0;
  double start_s_ = 0;
};

// An iterative solver: one run per right-hand side, on one set-up. Defined here in full: the
// amg solver lives in a module of its own (make_amg_solver) and needs nothing else from here.
class IterativeSolver : public LinearSolver {
 protected:
  Eigen::MatrixXd do_solve(const Eigen::MatrixXd& b) final {
    Eigen::MatrixXd x(b.rows(), b.cols());
    for (Eigen::Index k = 0; k < b.cols(); ++k) x.col(k) = solve_one(b.col(k));
    return x;
  }
  virtual Eigen::VectorXd solve_one(const Eigen::VectorXd& b) = 0;
};

// CHOLMOD supernodal Cholesky, 64-bit interface; METIS ordering above `metis_above` unknowns.
std::unique_ptr<LinearSolver> make_cholmod_solver(size_t metis_above = 20000);
// Conjugate gradients preconditioned by hypre BoomerAMG, to a relative residual `tolerance`.
// It is the module libgk_amg.so, loaded on first use, so that a cholmod or pcg run never loads
// hypre and Open MPI (issue 21: start-up); looked for beside the executable, then where the
// build put it. Throws std::runtime_error when it cannot be loaded.
std::unique_ptr<LinearSolver> make_amg_solver(double tolerance);
// Ranks (`mpirun -np P --bind-to none thermal ...`): rank 0 runs the program, ranks 1..P-1 only
// take part in its AMG solves, which spread the matrix's rows over all P. Call first in main:
// returns -1 on rank 0 and outside mpirun (then it loads nothing), or, on a solver rank, the
// exit status once rank 0 is done. Rank 0 finalises MPI at exit and so releases the others.
int join_solver_ranks();
// P: the ranks of the mpirun job, from its environment (1 outside mpirun; MPI not started).
int job_ranks();
// True on ranks 1..P-1 of an mpirun job, read from its environment (MPI not started).
bool extra_rank();
// The solver ranks' summed peak resident memory in MB (0 on one rank); rank 0's is its own.
double solver_ranks_peak_mb();
// Conjugate gradients preconditioned by a diagonal incomplete Cholesky factor (DIC, Eisenstat's
// trick), to a true relative residual `tolerance`; throws when it cannot get there.
std::unique_ptr<LinearSolver> make_pcg_solver(double tolerance);
// A solver of solver_choices() (gk/thermal_options.hpp); auto is amg when the network has more
// than `amg_above` unknowns, else cholmod.
std::unique_ptr<LinearSolver> make_linear_solver(SolverKind kind, size_t unknowns, size_t amg_above, double tolerance);

}  // namespace gk
