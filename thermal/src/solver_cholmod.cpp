#include <Eigen/CholmodSupport>

#include <dlfcn.h>
#include <omp.h>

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

class CholmodSolver : public LinearSolver {
 public:
  explicit CholmodSolver(size_t metis_above) : metis_above_(metis_above) { llt_.cholmod().print = 0; }
  std::string name() const override { return "cholmod"; }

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

  void do_factorize(const SymmetricLower& a) override {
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
    Eigen::MatrixXd x = llt_.solve(b);
    if (llt_.info() != Eigen::Success) throw std::runtime_error("CHOLMOD: solve failed");
    return x;
  }

 private:
  SupernodalLlt llt_;
  size_t metis_above_, unknowns_ = 0;
};

}  // namespace

std::unique_ptr<LinearSolver> make_cholmod_solver(size_t metis_above) {
  return std::make_unique<CholmodSolver>(metis_above);
}

}  // namespace gk
