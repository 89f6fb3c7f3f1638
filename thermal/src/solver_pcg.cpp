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
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "gk/elapsed.hpp"
#include "gk/linear_solver.hpp"

namespace gk {

namespace {

double dot(const std::vector<double>& a, const std::vector<double>& b) {
  double s = 0;
  for (size_t i = 0; i < a.size(); ++i) s += a[i] * b[i];
  return s;
}

class PcgSolver : public LinearSolver {
 public:
  explicit PcgSolver(double tol) : tol_(tol) {}
  std::string name() const override { return "pcg"; }

  // The full symmetric pattern by rows (both triangles, columns increasing) and where each stored
  // lower-triangle value of the network goes in it.
  void analyse(const ReducedNetwork& net) override {
    auto t0 = std::chrono::steady_clock::now();
    n_ = static_cast<int>(net.unknowns());
    ptr_.assign(n_ + 1, 0);
    for (int c = 0; c < n_; ++c)
      for (int64_t e = net.col_ptr[c]; e < net.col_ptr[c + 1]; ++e) {
        ++ptr_[net.row_idx[e] + 1];
        if (net.row_idx[e] != c) ++ptr_[c + 1];
      }
    for (int i = 0; i < n_; ++i) ptr_[i + 1] += ptr_[i];
    col_.resize(ptr_[n_]);
    diag_.resize(n_);
    // Column c of the lower triangle holds rows r >= c (increasing): entry (r, c) goes to row r,
    // visited in increasing c; then the mirrored (c, r), r > c, go to row c after its diagonal.
    std::vector<int> fill(ptr_.begin(), ptr_.end() - 1);
    lower_slot_.resize(net.nonzeros());
    upper_slot_.resize(net.nonzeros());
    for (int c = 0; c < n_; ++c)
      for (int64_t e = net.col_ptr[c]; e < net.col_ptr[c + 1]; ++e) {
        const int r = static_cast<int>(net.row_idx[e]);
        if (r == c) diag_[c] = fill[r];
        lower_slot_[e] = fill[r];
        col_[fill[r]++] = c;
      }
    for (int c = 0; c < n_; ++c)
      for (int64_t e = net.col_ptr[c]; e < net.col_ptr[c + 1]; ++e) {
        const int r = static_cast<int>(net.row_idx[e]);
        upper_slot_[e] = r == c ? -1 : fill[c];
        if (r != c) col_[fill[c]++] = r;
      }
    timings_.analyse_s = seconds_since(t0);
  }

  void factorize(const std::vector<double>& values) override {
    auto t0 = std::chrono::steady_clock::now();
    a_.resize(col_.size());
    for (size_t e = 0; e < values.size(); ++e) {
      a_[lower_slot_[e]] = values[e];
      if (upper_slot_[e] >= 0) a_[upper_slot_[e]] = values[e];
    }
    // DIC pivots. Dropped fill could leave a non-positive pivot on a matrix that is not an
    // M-matrix; such a row falls back to its own diagonal, which keeps M positive definite.
    std::vector<double> inv_d(n_);
    scale_.resize(n_);
    for (int i = 0; i < n_; ++i) {
      const double a_ii = a_[diag_[i]];
      if (!(a_ii > 0)) throw std::runtime_error("PCG: row " + std::to_string(i) + " has no positive diagonal");
      double d = a_ii;
      for (int e = ptr_[i]; e < diag_[i]; ++e) d -= a_[e] * a_[e] * inv_d[col_[e]];
      if (!(d > 1e-12 * a_ii)) d = a_ii;
      inv_d[i] = 1.0 / d;
      scale_[i] = std::sqrt(inv_d[i]);
    }
    // Scaled values: off-diagonals of S A S, and K on the diagonal.
    s_.resize(col_.size());
    for (int i = 0; i < n_; ++i)
      for (int e = ptr_[i]; e < ptr_[i + 1]; ++e)
        s_[e] = e == diag_[i] ? 2.0 - a_[e] * inv_d[i] : a_[e] * scale_[i] * scale_[col_[e]];
    timings_.factorize_s = seconds_since(t0);
  }

  std::vector<double> solve(const std::vector<double>& b) override {
    auto t0 = std::chrono::steady_clock::now();
    const double b_norm = std::sqrt(dot(b, b));
    std::vector<double> x(n_, 0.0);
    timings_.iterations = 0;
    if (b_norm == 0) {
      timings_.solve_s = seconds_since(t0);
      return x;
    }
    // Transformed system P^-1 S A S P^-T y = P^-1 S b; x = S P^-T y. Its residual is
    // P^-1 S (b - A x), so the stop test on it is confirmed on the true residual.
    std::vector<double> y(n_, 0.0), r(n_), p(n_), q(n_), t(n_);
    for (int i = 0; i < n_; ++i) r[i] = scale_[i] * b[i];
    forward(r);
    p = r;
    double rho = dot(r, r), target = tol_ * tol_ * rho;
    const int max_iterations = std::max(1000, n_);
    double true_residual = std::numeric_limits<double>::infinity();  // until the proxy first passes
    for (int k = 0; k < max_iterations; ++k) {
      // q = t + P^-1 (p - K t), t = P^-T p
      t = p;
      backward(t);
      for (int i = 0; i < n_; ++i) q[i] = p[i] - s_[diag_[i]] * t[i];
      forward(q);
      double pq = 0;
      for (int i = 0; i < n_; ++i) pq += p[i] * (q[i] += t[i]);
      const double alpha = rho / pq;
      double rho_next = 0;
      for (int i = 0; i < n_; ++i) {
        y[i] += alpha * p[i];
        r[i] -= alpha * q[i];
        rho_next += r[i] * r[i];
      }
      ++timings_.iterations;
      if (rho_next <= target) {
        to_original(y, x);
        true_residual = residual_norm(x, b) / b_norm;
        if (true_residual <= tol_) break;
        target *= 0.25 * (tol_ / true_residual) * (tol_ / true_residual);  // the proxy was loose
      }
      const double beta = rho_next / rho;
      rho = rho_next;
      for (int i = 0; i < n_; ++i) p[i] = r[i] + beta * p[i];
    }
    timings_.solve_s = seconds_since(t0);
    if (!(true_residual <= tol_)) {  // ran out of iterations
      to_original(y, x);
      true_residual = residual_norm(x, b) / b_norm;
      if (!(true_residual <= tol_))
        throw std::runtime_error("PCG did not converge: relative residual " + std::to_string(true_residual) +
                                 " after " + std::to_string(timings_.iterations) + " iterations");
    }
    return x;
  }

 private:
  // v <- P^-1 v (unit lower triangle of the scaled matrix)
  void forward(std::vector<double>& v) const {
    for (int i = 0; i < n_; ++i) {
      double s = v[i];
      for (int e = ptr_[i]; e < diag_[i]; ++e) s -= s_[e] * v[col_[e]];
      v[i] = s;
    }
  }
  // v <- P^-T v
  void backward(std::vector<double>& v) const {
    for (int i = n_ - 1; i >= 0; --i) {
      double s = v[i];
      for (int e = diag_[i] + 1; e < ptr_[i + 1]; ++e) s -= s_[e] * v[col_[e]];
      v[i] = s;
    }
  }
  void to_original(const std::vector<double>& y, std::vector<double>& x) const {
    x = y;
    backward(x);
    for (int i = 0; i < n_; ++i) x[i] *= scale_[i];
  }
  double residual_norm(const std::vector<double>& x, const std::vector<double>& b) const {
    double s = 0;
    for (int i = 0; i < n_; ++i) {
      double ri = b[i];
      for (int e = ptr_[i]; e < ptr_[i + 1]; ++e) ri -= a_[e] * x[col_[e]];
      s += ri * ri;
    }
    return std::sqrt(s);
  }

  double tol_;
  int n_ = 0;
  std::vector<int> ptr_, col_, diag_;              // full symmetric pattern by rows
  std::vector<int> lower_slot_, upper_slot_;       // network's lower-triangle slot -> (r, c), (c, r)
  std::vector<double> a_, s_, scale_;              // A; scaled values with K on the diagonal; D^-1/2
};

}  // namespace

std::unique_ptr<LinearSolver> make_pcg_solver(double tolerance) { return std::make_unique<PcgSolver>(tolerance); }

}  // namespace gk
