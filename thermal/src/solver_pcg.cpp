// Conjugate gradients preconditioned by a diagonal incomplete Cholesky factor (DIC). Up to ~1e6
// unknowns it beats a CHOLMOD factorisation (whose fill grows like a 3-D mesh's) and AMG-PCG
// (whose set-up and V-cycles cost more than its fewer iterations save): one solve of a
// 5000-grain bed in about 2 ms (thermal_bench, README).
//
// DIC (OpenFOAM's default CG preconditioner): M = (D + L) D^-1 (D + L)^T with L the strict lower
// triangle of A; only D is computed, d_i = a_ii - sum_{j<i} a_ij^2 / d_j. With S = D^-1/2 and
// P = I + S L S (unit diagonal), CG runs on P^-1 (S A S) P^-T, whose product with a vector costs
// two triangular sweeps and no multiplication by A (Eisenstat, SIAM J. Sci. Stat. Comput. 2, 1981):
//   S A S = P + P^T - K,  K = 2 I - S diag(A) S,  so  P^-1 (S A S) P^-T v = t + P^-1 (v - K t), t = P^-T v.
// On the 5000-grain D40 contact network: 51 iterations to 1e-12, against 65 and 11 ms for Eigen's
// IncompleteCholesky (AMD ordering, threshold factorisation) with Eigen's CG.
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "gk/linear_solver.hpp"

namespace gk {

namespace {

class PcgSolver : public IterativeSolver {
 public:
  explicit PcgSolver(double tol) : tol_(tol) {}
  std::string name() const override { return solver_choices().name(SolverKind::Pcg); }

 protected:
  // A new pattern: where each row's diagonal sits in the full matrix is found when the first
  // factorize makes that matrix (making it here too cost a second conversion: 0.2-0.3 s at 10^6).
  void do_analyse(const SymmetricLower& lower) override {
    n_ = static_cast<int>(lower.rows());
    diag_.clear();
  }

  void do_factorize(const SymmetricLower& lower) override {
    take_full(lower);
    if (diag_.empty()) {  // the first since analyse
      diag_.resize(n_);
      const int *ptr = a_.outerIndexPtr(), *col = a_.innerIndexPtr();
      for (int i = 0; i < n_; ++i) diag_[i] = static_cast<int>(std::lower_bound(col + ptr[i], col + ptr[i + 1], i) - col);
    }
    const int *ptr = a_.outerIndexPtr(), *col = a_.innerIndexPtr();
    const double* a = a_.valuePtr();
    // DIC pivots. Dropped fill could leave a non-positive pivot on a matrix that is not an
    // M-matrix; such a row falls back to its own diagonal, which keeps M positive definite.
    Eigen::VectorXd inv_d(n_);
    for (int i = 0; i < n_; ++i) {
      const double a_ii = a[diag_[i]];
      if (!(a_ii > 0)) throw std::runtime_error("PCG: row " + std::to_string(i) + " has no positive diagonal");
      double d = a_ii;
      for (int e = ptr[i]; e < diag_[i]; ++e) d -= a[e] * a[e] * inv_d[col[e]];
      if (!(d > 1e-12 * a_ii)) d = a_ii;
      inv_d[i] = 1.0 / d;
    }
    scale_ = inv_d.cwiseSqrt();
    // Scaled values: off-diagonals of S A S, and K on the diagonal.
    s_.resize(a_.nonZeros());
    k_.resize(n_);
    for (int i = 0; i < n_; ++i)
      for (int e = ptr[i]; e < ptr[i + 1]; ++e)
        s_[e] = e == diag_[i] ? 2.0 - a[e] * inv_d[i] : a[e] * scale_[i] * scale_[col[e]];
    for (int i = 0; i < n_; ++i) k_[i] = s_[diag_[i]];
  }

  Eigen::VectorXd solve_one(const Eigen::VectorXd& b) override {
    const double b_norm = b.norm();
    Eigen::VectorXd x = Eigen::VectorXd::Zero(n_);
    // A caller's start x0 (the last pressure's temperatures): the correction A e = b - A x0 is
    // solved, to the same tolerance relative to b.
    Eigen::VectorXd x0 = Eigen::VectorXd::Zero(n_);
    const bool start = initial_guess_.size() == static_cast<size_t>(n_);
    if (start) x0 = Eigen::Map<const Eigen::VectorXd>(initial_guess_.data(), n_);
    initial_guess_.clear();
    if (b_norm == 0) return x;
    // Transformed system P^-1 S A S P^-T y = P^-1 S (b - A x0); x = x0 + S P^-T y. Its residual
    // is P^-1 S (b - A x), so the stop test on it is confirmed on the true residual.
    Eigen::VectorXd y = Eigen::VectorXd::Zero(n_), r = scale_.cwiseProduct(b), q(n_), t(n_);
    forward(r);
    double target = tol_ * tol_ * r.squaredNorm();
    double start_residual = std::numeric_limits<double>::infinity();  // of x0, relative to b
    if (start) {
      const Eigen::VectorXd r0 = b - a_ * x0;
      start_residual = r0.norm() / b_norm;
      r = scale_.cwiseProduct(r0);
      forward(r);
    }
    Eigen::VectorXd p = r;
    double rho = r.squaredNorm();
    if (rho <= target && start_residual <= tol_) return x0;  // the start is the solution already
    const int max_iterations = std::max(1000, n_);
    double true_residual = std::numeric_limits<double>::infinity();  // until the proxy first passes
    int iterations = 0;
    for (int k = 0; k < max_iterations; ++k) {
      // q = t + P^-1 (p - K t), t = P^-T p
      t = p;
      backward(t);
      q = p - k_.cwiseProduct(t);
      forward(q);
      q += t;
      const double alpha = rho / p.dot(q);
      y += alpha * p;
      r -= alpha * q;
      const double rho_next = r.squaredNorm();
      ++iterations;
      if (rho_next <= target) {
        to_original(y, x);
        x += x0;
        true_residual = (b - a_ * x).norm() / b_norm;
        if (true_residual <= tol_) break;
        target *= 0.25 * (tol_ / true_residual) * (tol_ / true_residual);  // the proxy was loose
      }
      p = r + (rho_next / rho) * p;
      rho = rho_next;
    }
    timings_.iterations = std::max(timings_.iterations, iterations);
    if (!(true_residual <= tol_)) {  // ran out of iterations
      to_original(y, x);
      x += x0;
      true_residual = (b - a_ * x).norm() / b_norm;
      if (!(true_residual <= tol_))
        throw std::runtime_error("PCG did not converge: relative residual " + std::to_string(true_residual) +
                                 " after " + std::to_string(iterations) + " iterations");
    }
    return x;
  }

 private:
  // v <- P^-1 v (unit lower triangle of the scaled matrix)
  void forward(Eigen::VectorXd& v) const {
    const int *ptr = a_.outerIndexPtr(), *col = a_.innerIndexPtr();
    for (int i = 0; i < n_; ++i) {
      double s = v[i];
      for (int e = ptr[i]; e < diag_[i]; ++e) s -= s_[e] * v[col[e]];
      v[i] = s;
    }
  }
  // v <- P^-T v
  void backward(Eigen::VectorXd& v) const {
    const int *ptr = a_.outerIndexPtr(), *col = a_.innerIndexPtr();
    for (int i = n_ - 1; i >= 0; --i) {
      double s = v[i];
      for (int e = diag_[i] + 1; e < ptr[i + 1]; ++e) s -= s_[e] * v[col[e]];
      v[i] = s;
    }
  }
  void to_original(const Eigen::VectorXd& y, Eigen::VectorXd& x) const {
    x = y;
    backward(x);
    x = x.cwiseProduct(scale_);
  }

  double tol_;
  int n_ = 0;
  // a_ = full_by_rows(lower), swapped in: Eigen 3.4's SparseMatrix assignment would copy it.
  void take_full(const SymmetricLower& lower) {
    Eigen::SparseMatrix<double, Eigen::RowMajor, int> full = full_by_rows<int>(lower);
    a_.swap(full);
  }
  Eigen::SparseMatrix<double, Eigen::RowMajor, int> a_;  // A, both triangles
  std::vector<int> diag_;                                // position of a_ii in row i
  std::vector<double> s_;                                // scaled values (pattern of a_), K on the diagonal
  Eigen::VectorXd k_, scale_;                            // K's diagonal; D^-1/2
};

}  // namespace

std::unique_ptr<LinearSolver> make_pcg_solver(double tolerance) { return std::make_unique<PcgSolver>(tolerance); }

}  // namespace gk
