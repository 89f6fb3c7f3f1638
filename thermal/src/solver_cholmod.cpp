#include <Eigen/CholmodSupport>
#include <Eigen/IterativeLinearSolvers>

#include <dlfcn.h>
#include <omp.h>

#include <algorithm>
#include <optional>
#include <stdexcept>
#include <type_traits>

#include "gk/linear_solver.hpp"

namespace gk {

namespace {

// Small factorisations have small supernodes: threads then cost more than they give. Debian's
// CHOLMOD opens an OpenMP team of a fixed 4 threads per supernode (thousands of futex
// round trips on 2 cores), and OpenBLAS threads spin against each other on a busy machine.
// While this guard lives, OpenMP regions run on the calling thread and OpenBLAS uses one
// thread (found by name: the BLAS behind libblas.so.3 need not be OpenBLAS).
class SingleThreaded {
 public:
  SingleThreaded() : omp_levels_(omp_get_max_active_levels()) {
    omp_set_max_active_levels(0);
    using Get = int (*)();
    set_ = reinterpret_cast<Set>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads"));
    auto get = reinterpret_cast<Get>(dlsym(RTLD_DEFAULT, "openblas_get_num_threads"));
    if (set_ && get) {
      previous_ = get();
      set_(1);
    }
  }
  ~SingleThreaded() {
    omp_set_max_active_levels(omp_levels_);
    if (set_ && previous_ > 0) set_(previous_);
  }

 private:
  using Set = void (*)(int);
  int omp_levels_;
  Set set_ = nullptr;
  int previous_ = 0;
};

constexpr size_t kSingleThreadBelow = 50000;  // unknowns

static_assert(std::is_same_v<SymmetricLower::StorageIndex, SuiteSparse_long>,
              "Eigen calls CHOLMOD's 64-bit cholmod_l interface for SuiteSparse_long indices");

// Eigen's wrapper keeps CHOLMOD's factor to itself; the column where a matrix that is not
// positive definite failed is in it.
class SupernodalLlt : public Eigen::CholmodSupernodalLLT<SymmetricLower, Eigen::Lower> {
 public:
  int64_t failed_column() const { return static_cast<int64_t>(m_cholmodFactor->minor); }
};

// An earlier factorisation as the preconditioner of Eigen's conjugate gradients: compute()
// keeps it (the matrix it is given has moved on), solve() applies it.
class FactorPreconditioner {
 public:
  FactorPreconditioner() = default;
  void use(const SupernodalLlt* factor) { factor_ = factor; }
  template <typename Matrix>
  FactorPreconditioner& analyzePattern(const Matrix&) { return *this; }
  template <typename Matrix>
  FactorPreconditioner& factorize(const Matrix&) { return *this; }
  template <typename Matrix>
  FactorPreconditioner& compute(const Matrix&) { return *this; }
  template <typename Rhs>
  Eigen::VectorXd solve(const Rhs& b) const { return factor_->solve(b); }
  Eigen::ComputationInfo info() const { return Eigen::Success; }

 private:
  const SupernodalLlt* factor_ = nullptr;
};

// Iterations on an earlier factor before factorising afresh: a factor of a matrix close to this
// one converges in a few; more means the values moved too far for it to pay.
constexpr int kStaleFactorIterations = 40;

class CholmodSolver : public LinearSolver {
 public:
  explicit CholmodSolver(size_t metis_above) : metis_above_(metis_above) { llt_.cholmod().print = 0; }
  std::string name() const override { return solver_choices().name(SolverKind::Cholmod); }
  bool direct() const override { return true; }
  void set_tolerance(double tol) override { tolerance_ = tol; }

 protected:
  void do_analyse(const SymmetricLower& a) override {
    cholmod_common& c = llt_.cholmod();
    c.nmethods = 1;
    c.method[0].ordering = static_cast<size_t>(a.rows()) > metis_above_ ? CHOLMOD_METIS : CHOLMOD_AMD;
    c.postorder = 1;
    llt_.analyzePattern(a);
    if (c.status < CHOLMOD_OK) throw std::runtime_error("CHOLMOD: analysis failed");
    unknowns_ = static_cast<size_t>(a.rows());
  }

  bool do_update_values(const SymmetricLower& a) override {
    if (!factorized_) return false;
    current_ = a;
    stale_ = true;
    return true;
  }

  void do_factorize(const SymmetricLower& a) override {
    stale_ = false;
    factorized_ = true;
    std::optional<SingleThreaded> single;
    if (unknowns_ < kSingleThreadBelow) single.emplace();
    llt_.factorize(a);
    const int status = llt_.cholmod().status;
    if (status == CHOLMOD_NOT_POSDEF)
      throw std::runtime_error("CHOLMOD: matrix not positive definite (column " +
                               std::to_string(llt_.failed_column()) + ")");
    if (status < CHOLMOD_OK) throw std::runtime_error("CHOLMOD: factorisation failed");
  }

  Eigen::MatrixXd do_solve(const Eigen::MatrixXd& b) override {
    std::optional<SingleThreaded> single;
    if (unknowns_ < kSingleThreadBelow) single.emplace();
    if (stale_) {
      std::optional<Eigen::MatrixXd> x = solve_on_stale_factor(b);
      if (x) return *x;
      single.reset();
      do_factorize(current_);  // the values moved too far: factorise the matrix they are now
      count_factorization();
      if (unknowns_ < kSingleThreadBelow) single.emplace();
    }
    Eigen::MatrixXd x = llt_.solve(b);
    if (llt_.info() != Eigen::Success) throw std::runtime_error("CHOLMOD: solve failed");
    return x;
  }

 private:
  std::optional<Eigen::MatrixXd> solve_on_stale_factor(const Eigen::MatrixXd& b) {
    Eigen::ConjugateGradient<SymmetricLower, Eigen::Lower, FactorPreconditioner> cg;
    cg.preconditioner().use(&llt_);
    cg.setTolerance(tolerance_);
    cg.setMaxIterations(kStaleFactorIterations);
    cg.compute(current_);
    Eigen::MatrixXd x(b.rows(), b.cols());
    for (Eigen::Index k = 0; k < b.cols(); ++k) {
      const bool guess = b.cols() == 1 && initial_guess_.size() == static_cast<size_t>(b.rows());
      x.col(k) = guess ? Eigen::VectorXd(cg.solveWithGuess(b.col(k), Eigen::Map<const Eigen::VectorXd>(
                                                                      initial_guess_.data(), b.rows())))
                       : Eigen::VectorXd(cg.solve(b.col(k)));
      timings_.iterations = std::max(timings_.iterations, static_cast<int>(cg.iterations()));
      if (cg.info() != Eigen::Success) return std::nullopt;
    }
    initial_guess_.clear();
    return x;
  }

  SupernodalLlt llt_;
  size_t metis_above_, unknowns_ = 0;
  double tolerance_ = kRoundOffResidual;  // relative residual of a solve on an earlier factor
  SymmetricLower current_;    // the matrix since update_values
  bool stale_ = false, factorized_ = false;
};

}  // namespace

std::unique_ptr<LinearSolver> make_cholmod_solver(size_t metis_above) {
  return std::make_unique<CholmodSolver>(metis_above);
}

}  // namespace gk
