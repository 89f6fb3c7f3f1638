#include "gk/linear_solver.hpp"

#include <chrono>

#include "gk/elapsed.hpp"

namespace gk {

void LinearSolver::analyse(const SymmetricLower& a) {
  const auto t0 = std::chrono::steady_clock::now();
  do_analyse(a);
  timings_.analyse_s = seconds_since(t0);
}

void LinearSolver::factorize(const SymmetricLower& a) {
  const auto t0 = std::chrono::steady_clock::now();
  do_factorize(a);
  ++factorizations_;
  timings_.factorize_s = seconds_since(t0);
}

Eigen::MatrixXd LinearSolver::solve(const Eigen::MatrixXd& b) {
  const auto t0 = std::chrono::steady_clock::now();
  timings_.iterations = 0;
  Eigen::MatrixXd x = do_solve(b);
  timings_.solve_s = seconds_since(t0);
  return x;
}

std::vector<double> LinearSolver::solve(const std::vector<double>& b) {
  const Eigen::MatrixXd x = solve(Eigen::MatrixXd(Eigen::Map<const Eigen::VectorXd>(b.data(), static_cast<Eigen::Index>(b.size()))));
  return {x.data(), x.data() + x.size()};
}

Eigen::MatrixXd IterativeSolver::do_solve(const Eigen::MatrixXd& b) {
  Eigen::MatrixXd x(b.rows(), b.cols());
  for (Eigen::Index k = 0; k < b.cols(); ++k) x.col(k) = solve_one(b.col(k));
  return x;
}

std::unique_ptr<LinearSolver> make_linear_solver(const std::string& name, size_t unknowns,
                                                 size_t amg_above, double tolerance) {
  if (name == "pcg") return make_pcg_solver(tolerance);
  if (name == "cholmod" || (name == "auto" && unknowns <= amg_above)) return make_cholmod_solver();
  return make_amg_solver(tolerance);
}

}  // namespace gk
