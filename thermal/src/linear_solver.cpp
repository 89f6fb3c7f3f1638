#include "gk/linear_solver.hpp"

#include <dlfcn.h>
#include <sched.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <string>

#include "gk/elapsed.hpp"

namespace gk {

void LinearSolver::analyse(const SymmetricLower& a) {
  const auto t0 = std::chrono::steady_clock::now();
  do_analyse(a);
  timings_.analyse_s = seconds_since(t0) + start_s_;
  start_s_ = 0;
}

void LinearSolver::factorize(const SymmetricLower& a) {
  const auto t0 = std::chrono::steady_clock::now();
  do_factorize(a);
  ++factorizations_;
  timings_.factorize_s = seconds_since(t0);
}

bool LinearSolver::update_values(const SymmetricLower& a) {
  const auto t0 = std::chrono::steady_clock::now();
  const bool kept = do_update_values(a);
  if (kept) ++reuses_;
  timings_.factorize_s = seconds_since(t0);
  return kept;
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

namespace {

constexpr const char* kAmgModuleName = "libgk_amg.so";

// The amg module (solver_amg.cpp), loaded once per process.
void* amg_module() {
  static void* const handle = [] {
    std::vector<std::string> tried;
    std::error_code ec;
    const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
    std::vector<std::string> candidates;
    if (!ec) candidates.push_back((exe.parent_path() / kAmgModuleName).string());
    if (candidates.empty() || candidates.front() != GK_AMG_MODULE) candidates.push_back(GK_AMG_MODULE);
    for (const std::string& path : candidates) {
      if (!std::filesystem::exists(path)) {
        tried.push_back(path + ": missing");
        continue;
      }
      // Never unloaded: MPI and hypre are finalised at exit by code in the module.
      void* h = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL | RTLD_NODELETE);
      if (h && dlsym(h, "gk_amg_solver_create")) return h;
      tried.push_back(path + ": " + dlerror());
    }
    std::string why;
    for (const std::string& t : tried) why += (why.empty() ? "" : "; ") + t;
    throw std::runtime_error("solver amg: cannot load its module " + std::string(kAmgModuleName) + " (" + why +
                             "); build it with make build, or use solver.name = cholmod or pcg");
  }();
  return handle;
}

template <class F>
F amg_symbol(const char* name) {
  void* f = dlsym(amg_module(), name);
  if (!f) throw std::runtime_error(std::string("solver amg: its module lacks ") + name + "; rebuild it with make build");
  return reinterpret_cast<F>(f);
}

}  // namespace

int job_ranks() {
  const char* size = std::getenv("OMPI_COMM_WORLD_SIZE");
  return size ? std::max(1, std::atoi(size)) : 1;
}

std::unique_ptr<LinearSolver> make_amg_solver(double tolerance) {
  static const auto create = amg_symbol<LinearSolver* (*)(double)>("gk_amg_solver_create");
  return std::unique_ptr<LinearSolver>(create(tolerance));
}

int join_solver_ranks() {
  if (job_ranks() == 1) return -1;
  const int status = amg_symbol<int (*)()>("gk_amg_join_ranks")();
  if (status < 0) {  // rank 0: say when mpirun's binding leaves the network build one core
    cpu_set_t mask;
    const long cores = sysconf(_SC_NPROCESSORS_ONLN);
    if (sched_getaffinity(0, sizeof mask, &mask) == 0 && CPU_COUNT(&mask) < cores)
      std::fprintf(stderr,
                   "note: rank 0 may use %d of this machine's %ld cores for the network build (mpirun binds each "
                   "rank to a core); run mpirun --bind-to none to give it all\n",
                   CPU_COUNT(&mask), cores);
  }
  return status;
}

bool extra_rank() {
  const char* rank = std::getenv("OMPI_COMM_WORLD_RANK");
  return job_ranks() > 1 && rank && std::atoi(rank) > 0;
}

double solver_ranks_peak_mb() {
  if (job_ranks() == 1) return 0;
  return static_cast<double>(amg_symbol<long (*)()>("gk_amg_solver_ranks_peak_kib")()) / 1024.0;
}

namespace {

struct SolverRow {
  Choice<SolverKind> choice;
  std::unique_ptr<LinearSolver> (*make)(double tolerance);  // null for auto
};

// The registry: a solver is one file and one row here.
const std::array<SolverRow, 4> kSolvers = {{
    {{"auto", SolverKind::Auto, "cholmod up to solver.auto_amg_above unknowns, amg above"}, nullptr},
    {{"cholmod", SolverKind::Cholmod, "CHOLMOD supernodal Cholesky (direct)"},
     [](double) { return make_cholmod_solver(); }},
    {{"amg", SolverKind::Amg, "CG preconditioned by hypre BoomerAMG, to solver.tolerance"}, make_amg_solver},
    {{"pcg", SolverKind::Pcg, "CG preconditioned by incomplete Cholesky (DIC), to solver.tolerance"}, make_pcg_solver},
}};

}  // namespace

const Choices<SolverKind>& solver_choices() {
  static const Choices<SolverKind> c = choices_of<SolverKind>("solver.name", kSolvers);
  return c;
}

std::unique_ptr<LinearSolver> make_linear_solver(SolverKind kind, size_t unknowns, size_t amg_above, double tolerance) {
  if (kind == SolverKind::Auto) kind = unknowns <= amg_above ? SolverKind::Cholmod : SolverKind::Amg;
  const auto t0 = std::chrono::steady_clock::now();
  for (const SolverRow& r : kSolvers)
    if (r.choice.value == kind) {
      std::unique_ptr<LinearSolver> solver = r.make(tolerance);
      solver->add_start_time(seconds_since(t0));
      return solver;
    }
  throw std::logic_error("make_linear_solver: a solver without a row");
}

}  // namespace gk
