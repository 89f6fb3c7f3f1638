#pragma once
// Solving, part 2: SPD solvers for the reduced Laplacian. Analyse the pattern once, then
// factorise (or set up) again whenever only the values change, e.g. over a pressure sweep.
#include <memory>
#include <string>
#include <vector>

#include "gk/network.hpp"

namespace gk {

struct SolverTimings {
  double analyse_s = 0, factorize_s = 0, solve_s = 0;
  int iterations = 0;  // 0 for a direct solve
};

class LinearSolver {
 public:
  virtual ~LinearSolver() = default;
  virtual std::string name() const = 0;
  virtual void analyse(const ReducedNetwork& net) = 0;
  virtual void factorize(const std::vector<double>& values) = 0;
  virtual std::vector<double> solve(const std::vector<double>& rhs) = 0;
  const SolverTimings& timings() const { return timings_; }

 protected:
  SolverTimings timings_;
};

// CHOLMOD supernodal Cholesky, 64-bit interface; METIS ordering above `metis_above` unknowns.
std::unique_ptr<LinearSolver> make_cholmod_solver(size_t metis_above = 20000);
// Conjugate gradients preconditioned by hypre BoomerAMG, to a relative residual `tolerance`.
std::unique_ptr<LinearSolver> make_amg_solver(double tolerance);
// Conjugate gradients preconditioned by a diagonal incomplete Cholesky factor (DIC, Eisenstat's
// trick), to a true relative residual `tolerance`; throws when it cannot get there.
std::unique_ptr<LinearSolver> make_pcg_solver(double tolerance);
// "cholmod" | "amg" | "pcg" | "auto" (amg when the network has more than `amg_above` unknowns).
std::unique_ptr<LinearSolver> make_linear_solver(const std::string& name, size_t unknowns,
                                                 size_t amg_above, double tolerance);

}  // namespace gk
