// Conjugate gradients preconditioned by one BoomerAMG V-cycle (hypre, ParCSR). Built as the
// module libgk_amg.so, which alone links hypre and Open MPI; make_amg_solver (linear_solver.cpp)
// loads it on first use and calls gk_amg_solver_create.
//
// Ranks: a process not started by mpirun solves on one rank. Under `mpirun -np P`, rank 0 runs
// the program and ranks 1..P-1 are solver ranks (gk_amg_join_ranks, called at the start of
// main): rank 0 builds the network as on one rank, and every AMG solve is spread over all P,
// each owning a contiguous block of rows. Rank 0 drives: each step (load, set-up, solve) is a
// command it sends to the solver ranks, which then take the same hypre calls on their rows.
#include <HYPRE.h>
#include <HYPRE_parcsr_ls.h>
#include <_hypre_parcsr_mv.h>
#include <mpi.h>
#include <sys/resource.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <ctime>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <type_traits>
#include <utility>

#include "gk/linear_solver.hpp"
#include "gk/unknown_order.hpp"

namespace gk {

namespace {

int g_rank = 0, g_ranks = 1;  // in MPI_COMM_WORLD, once MPI is up

enum class Op : int32_t { New, Factorize, Update, Rebuild, SetTolerance, SetMaxIter, Solve, Destroy, Peak, Quit };

// What rank 0 tells the solver ranks to do next; `id` names the solver (one per AmgSolver).
struct Command {
  Op op = Op::Quit;
  int32_t id = 0;
  int64_t n = 0;      // Solve: 1 when an initial guess follows
  double value = 0;   // New, SetTolerance: tolerance; SetMaxIter: iterations
};
constexpr int kCommandTag = 7101, kDataTag = 7102;

void send_command(const Command& c) {
  for (int r = 1; r < g_ranks; ++r) MPI_Send(&c, sizeof c, MPI_BYTE, r, kCommandTag, MPI_COMM_WORLD);
}

// A solver rank waits for rank 0 asleep, not spinning (MPI's blocking receive polls a core):
// rank 0 builds the network on every core meanwhile.
// Its naps grow from 20 us to 2 ms: prompt between a solve's steps, quiet through a build.
Command wait_command() {
  Command c;
  MPI_Request request;
  MPI_Irecv(&c, sizeof c, MPI_BYTE, 0, kCommandTag, MPI_COMM_WORLD, &request);
  for (long nap_ns = 20000;; nap_ns = std::min(2 * nap_ns, 2000000L)) {
    int done = 0;
    MPI_Test(&request, &done, MPI_STATUS_IGNORE);
    if (done) return c;
    const timespec pause{0, nap_ns};
    nanosleep(&pause, nullptr);
  }
}

// Rows [first_row(r), first_row(r + 1)) are rank r's.
HYPRE_BigInt first_row(int r, HYPRE_BigInt n) { return static_cast<HYPRE_BigInt>(static_cast<int64_t>(n) * r / g_ranks); }

// An array in hypre's host memory, so that a whole matrix's arrays can become its ParCSR's.
template <class T>
class HypreArray {
 public:
  HypreArray() = default;
  explicit HypreArray(size_t n) : p_(n ? hypre_TAlloc(T, n, HYPRE_MEMORY_HOST) : nullptr), n_(n) {}
  ~HypreArray() { hypre_TFree(p_, HYPRE_MEMORY_HOST); }
  HypreArray(HypreArray&& o) noexcept : p_(o.p_), n_(o.n_) { o.p_ = nullptr, o.n_ = 0; }
  HypreArray& operator=(HypreArray&& o) noexcept {
    std::swap(p_, o.p_);
    std::swap(n_, o.n_);
    return *this;
  }
  T* data() const { return p_; }
  size_t size() const { return n_; }
  T& operator[](size_t k) const { return p_[k]; }
  T* release() {
    n_ = 0;
    return std::exchange(p_, nullptr);
  }

 private:
  T* p_ = nullptr;
  size_t n_ = 0;
};

// One rank's rows of the full matrix: each row's diagonal first, then its other columns
// (global indices; in increasing order unless the unknowns were renumbered).
struct Rows {
  HYPRE_BigInt n = 0, lo = 0, hi = 0;
  HypreArray<HYPRE_Int> start;  // hi - lo + 1 row starts
  HypreArray<HYPRE_BigInt> col;
  HypreArray<double> value;
};

// Rows [lo, hi) of P A P^T, where A is the symmetric matrix whose lower triangle is `a` and
// P renumbers unknown u as new_index[u] (empty: unchanged). Each stored entry (r, c) of A gives
// row new(c) its column new(r) and row new(r) its column new(c); without renumbering only
// columns below `hi` matter, and each row's columns come out increasing.
// The caller has checked that the whole matrix fits hypre's 32-bit indices.
Rows rows_of(const SymmetricLower& a, HYPRE_BigInt lo, HYPRE_BigInt hi, const std::vector<int64_t>& new_index) {
  const int64_t* outer = a.outerIndexPtr();
  const int64_t* inner = a.innerIndexPtr();
  const double* value = a.valuePtr();
  const bool renumbered = !new_index.empty();
  const auto to_new = [&](int64_t u) { return static_cast<HYPRE_BigInt>(renumbered ? new_index[u] : u); };
  Rows out;
  out.n = static_cast<HYPRE_BigInt>(a.rows());
  out.lo = lo;
  out.hi = hi;
  const HYPRE_BigInt rows = hi - lo, scanned = renumbered ? out.n : hi;
  const auto mine = [&](HYPRE_BigInt r) { return r >= lo && r < hi; };
  std::vector<int64_t> count(rows + 1, 0);
  for (HYPRE_BigInt c = 0; c < scanned; ++c) {
    const HYPRE_BigInt nc = to_new(c);
    if (mine(nc)) count[nc - lo + 1] += outer[c + 1] - outer[c];
    for (int64_t k = outer[c] + 1; k < outer[c + 1]; ++k)
      if (const HYPRE_BigInt nr = to_new(inner[k]); mine(nr)) ++count[nr - lo + 1];
  }
  for (HYPRE_BigInt r = 0; r < rows; ++r) count[r + 1] += count[r];
  out.start = HypreArray<HYPRE_Int>(rows + 1);
  std::copy(count.begin(), count.end(), out.start.data());
  out.col = HypreArray<HYPRE_BigInt>(count[rows]);
  out.value = HypreArray<double>(count[rows]);
  std::vector<HYPRE_Int> next(rows);  // each row's next free slot, behind its diagonal
  for (HYPRE_BigInt r = 0; r < rows; ++r) next[r] = out.start[r] + 1;
  for (HYPRE_BigInt c = 0; c < scanned; ++c) {
    if (outer[c] == outer[c + 1] || inner[outer[c]] != c)
      throw std::logic_error("the network matrix lacks a diagonal entry");
    const HYPRE_BigInt nc = to_new(c);
    const bool own = mine(nc);
    if (own) {  // the diagonal first: hypre's smoothers read it there
      out.col[out.start[nc - lo]] = nc;
      out.value[out.start[nc - lo]] = value[outer[c]];
    }
    for (int64_t k = outer[c] + 1; k < outer[c + 1]; ++k) {
      const HYPRE_BigInt nr = to_new(inner[k]);
      if (own) {
        out.col[next[nc - lo]] = nr;
        out.value[next[nc - lo]++] = value[k];
      }
      if (mine(nr)) {
        out.col[next[nr - lo]] = nc;
        out.value[next[nr - lo]++] = value[k];
      }
    }
  }
  return out;
}

// Starts sending `rows` to rank `to`; `rows` must live until the requests complete.
std::vector<MPI_Request> send_rows(const Rows& rows, int to) {
  const HYPRE_BigInt head[3] = {rows.n, rows.lo, rows.hi};
  MPI_Send(head, 3, HYPRE_MPI_BIG_INT, to, kDataTag, MPI_COMM_WORLD);  // small: returns at once
  std::vector<MPI_Request> requests(3);
  MPI_Isend(rows.start.data(), static_cast<int>(rows.start.size()), HYPRE_MPI_INT, to, kDataTag, MPI_COMM_WORLD,
            &requests[0]);
  MPI_Isend(rows.col.data(), static_cast<int>(rows.col.size()), HYPRE_MPI_BIG_INT, to, kDataTag, MPI_COMM_WORLD,
            &requests[1]);
  MPI_Isend(rows.value.data(), static_cast<int>(rows.value.size()), MPI_DOUBLE, to, kDataTag, MPI_COMM_WORLD,
            &requests[2]);
  return requests;
}

Rows receive_rows() {
  Rows rows;
  HYPRE_BigInt head[3];
  MPI_Recv(head, 3, HYPRE_MPI_BIG_INT, 0, kDataTag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  rows.n = head[0];
  rows.lo = head[1];
  rows.hi = head[2];
  rows.start = HypreArray<HYPRE_Int>(rows.hi - rows.lo + 1);
  MPI_Recv(rows.start.data(), static_cast<int>(rows.start.size()), HYPRE_MPI_INT, 0, kDataTag, MPI_COMM_WORLD,
           MPI_STATUS_IGNORE);
  const auto nonzeros = static_cast<size_t>(rows.start[rows.start.size() - 1]);
  rows.col = HypreArray<HYPRE_BigInt>(nonzeros);
  rows.value = HypreArray<double>(nonzeros);
  MPI_Recv(rows.col.data(), static_cast<int>(nonzeros), HYPRE_MPI_BIG_INT, 0, kDataTag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  MPI_Recv(rows.value.data(), static_cast<int>(nonzeros), MPI_DOUBLE, 0, kDataTag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  return rows;
}

// This rank's rows as a ParCSR matrix (collective): columns it owns go to the diagonal block,
// the diagonal first in each row (hypre's smoothers read it there), the others to the
// off-diagonal block, numbered in the order of their sorted global indices. On one rank the
// arrays become the diagonal block's, uncopied.
hypre_ParCSRMatrix* make_parcsr(Rows&& rows) {
  const HYPRE_Int n_rows = static_cast<HYPRE_Int>(rows.hi - rows.lo);
  const size_t nonzeros = rows.col.size();
  const bool all_local = rows.lo == 0 && rows.hi == rows.n && std::is_same_v<HYPRE_BigInt, HYPRE_Int>;
  std::vector<HYPRE_BigInt> far;
  HYPRE_Int n_diag = static_cast<HYPRE_Int>(nonzeros);
  if (!all_local) {
    n_diag = 0;
    for (size_t k = 0; k < nonzeros; ++k) {
      const HYPRE_BigInt c = rows.col[k];
      if (c >= rows.lo && c < rows.hi) ++n_diag;
      else far.push_back(c);
    }
  }
  const auto n_offd = static_cast<HYPRE_Int>(far.size());
  std::sort(far.begin(), far.end());
  far.erase(std::unique(far.begin(), far.end()), far.end());
  HYPRE_BigInt starts[2] = {rows.lo, rows.hi};
  hypre_ParCSRMatrix* m = hypre_ParCSRMatrixCreate(MPI_COMM_WORLD, rows.n, rows.n, starts, starts,
                                                   static_cast<HYPRE_Int>(far.size()), n_diag, n_offd);
  hypre_CSRMatrix* diag = hypre_ParCSRMatrixDiag(m);
  hypre_CSRMatrix* offd = hypre_ParCSRMatrixOffd(m);
  if (all_local) {  // Initialize allocates only what is not set
    hypre_CSRMatrixI(diag) = rows.start.release();
    hypre_CSRMatrixJ(diag) = reinterpret_cast<HYPRE_Int*>(rows.col.release());
    hypre_CSRMatrixData(diag) = rows.value.release();
  }
  hypre_ParCSRMatrixInitialize(m);
  if (!all_local) {
    HYPRE_Int *di = hypre_CSRMatrixI(diag), *dj = hypre_CSRMatrixJ(diag);
    HYPRE_Int *oi = hypre_CSRMatrixI(offd), *oj = hypre_CSRMatrixJ(offd);
    double *dv = hypre_CSRMatrixData(diag), *ov = hypre_CSRMatrixData(offd);
    std::copy(far.begin(), far.end(), hypre_ParCSRMatrixColMapOffd(m));
    HYPRE_Int d = 0, o = 0;
    for (HYPRE_Int r = 0; r < n_rows; ++r) {
      di[r] = d;
      oi[r] = o;
      for (HYPRE_Int k = rows.start[r]; k < rows.start[r + 1]; ++k) {
        const HYPRE_BigInt c = rows.col[k];
        if (c >= rows.lo && c < rows.hi) {
          dj[d] = static_cast<HYPRE_Int>(c - rows.lo);
          dv[d++] = rows.value[k];
        } else {
          oj[o] = static_cast<HYPRE_Int>(std::lower_bound(far.begin(), far.end(), c) - far.begin());
          ov[o++] = rows.value[k];
        }
      }
    }
    di[n_rows] = d;
    oi[n_rows] = o;
  }
  hypre_ParCSRMatrixSetNumNonzeros(m);
  hypre_MatvecCommPkgCreate(m);
  return m;
}

// A ParVector of this rank's rows [lo, hi) of n, holding a copy of `data` (zeros when null).
class Vector {
 public:
  Vector(const double* data, HYPRE_BigInt n, HYPRE_BigInt lo, HYPRE_BigInt hi) {
    HYPRE_BigInt starts[2] = {lo, hi};
    v_ = hypre_ParVectorCreate(MPI_COMM_WORLD, n, starts);
    hypre_ParVectorInitialize(v_);
    double* out = hypre_VectorData(hypre_ParVectorLocalVector(v_));
    if (data) std::copy(data, data + (hi - lo), out);
    else std::fill(out, out + (hi - lo), 0.0);
  }
  ~Vector() { hypre_ParVectorDestroy(v_); }
  Vector(const Vector&) = delete;
  Vector& operator=(const Vector&) = delete;
  HYPRE_ParVector handle() const { return reinterpret_cast<HYPRE_ParVector>(v_); }
  const double* data() const { return hypre_VectorData(hypre_ParVectorLocalVector(v_)); }

 private:
  hypre_ParVector* v_;
};

struct SolveOutcome {
  std::vector<double> x;  // this rank's rows
  int iterations = 0;
  double residual = 0;    // relative, over all ranks
};

// One solver's hypre objects on one rank: rank 0 and each solver rank hold one per AmgSolver
// and take the same calls in the same order.
class RankSolver {
 public:
  explicit RankSolver(double tol) : tol_(tol) {}
  ~RankSolver() { release(); }
  RankSolver(const RankSolver&) = delete;
  RankSolver& operator=(const RankSolver&) = delete;

  bool has_hierarchy() const { return amg_ != nullptr; }

  void factorize(Rows&& rows) {
    release();
    load(std::move(rows));
    set_up_hierarchy();
  }

  // The hierarchy stays (its coarse levels are those of the last factorize); a V-cycle smooths
  // on the finest level of whatever matrix PCG passes it, so only PCG sees the new values. The
  // matrix the hierarchy was built on stays alive with it.
  void update(Rows&& rows) {
    if (matrix_ != hierarchy_matrix_) hypre_ParCSRMatrixDestroy(matrix_);
    load(std::move(rows));
    make_pcg(reinterpret_cast<HYPRE_PtrToSolverFcn>(keep_hierarchy));
  }

  // A new hierarchy on the matrix solved now (the values moved too far for the old one).
  void rebuild() {
    hypre_ParCSRMatrix* current = matrix_;
    matrix_ = nullptr;
    release();
    matrix_ = current;
    set_up_hierarchy();
  }

  void set_tolerance(double tol) {
    tol_ = tol;
    if (pcg_) HYPRE_PCGSetTol(pcg_, tol_);
  }
  void set_max_iterations(HYPRE_Int iterations) { HYPRE_PCGSetMaxIter(pcg_, iterations); }

  // b and x0 (null: zero) are this rank's rows.
  SolveOutcome solve(const double* b_rows, const double* x0_rows) {
    const auto a = reinterpret_cast<HYPRE_ParCSRMatrix>(matrix_);
    const Vector b(b_rows, n_, lo_, hi_);
    const Vector x(x0_rows, n_, lo_, hi_);
    if (!setup_done_) {
      HYPRE_ParCSRPCGSetup(pcg_, a, b.handle(), x.handle());
      setup_done_ = true;
    }
    HYPRE_ParCSRPCGSolve(pcg_, a, b.handle(), x.handle());
    SolveOutcome out;
    HYPRE_Int iters = 0;
    HYPRE_PCGGetNumIterations(pcg_, &iters);
    HYPRE_PCGGetFinalRelativeResidualNorm(pcg_, &out.residual);
    out.iterations = static_cast<int>(iters);
    out.x.assign(x.data(), x.data() + (hi_ - lo_));
    return out;
  }

 private:
  static HYPRE_Int keep_hierarchy(HYPRE_Solver, HYPRE_ParCSRMatrix, HYPRE_ParVector, HYPRE_ParVector) { return 0; }

  void load(Rows&& rows) {
    n_ = rows.n;
    lo_ = rows.lo;
    hi_ = rows.hi;
    matrix_ = make_parcsr(std::move(rows));
  }

  void set_up_hierarchy() {
    hierarchy_matrix_ = matrix_;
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
    // CG needs, with one sweep per visit instead of a symmetric pair. Across ranks it is
    // hybrid Gauss-Seidel (Jacobi between the ranks' blocks), still symmetric.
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
    HYPRE_ParCSRPCGCreate(MPI_COMM_WORLD, &pcg_);
    HYPRE_PCGSetTol(pcg_, tol_);
    HYPRE_PCGSetTwoNorm(pcg_, 1);
    HYPRE_PCGSetMaxIter(pcg_, 1000);
    HYPRE_PCGSetPrintLevel(pcg_, 0);
    HYPRE_PCGSetPrecond(pcg_, reinterpret_cast<HYPRE_PtrToSolverFcn>(HYPRE_BoomerAMGSolve), setup, amg_);
    setup_done_ = false;
  }

  void release() {
    if (pcg_) HYPRE_ParCSRPCGDestroy(pcg_);
    if (amg_) HYPRE_BoomerAMGDestroy(amg_);
    if (hierarchy_matrix_ && hierarchy_matrix_ != matrix_) hypre_ParCSRMatrixDestroy(hierarchy_matrix_);
    if (matrix_) hypre_ParCSRMatrixDestroy(matrix_);
    pcg_ = amg_ = nullptr;
    matrix_ = hierarchy_matrix_ = nullptr;
  }

  double tol_;
  HYPRE_BigInt n_ = 0, lo_ = 0, hi_ = 0;
  // the matrix solved; the one the hierarchy was built on
  hypre_ParCSRMatrix *matrix_ = nullptr, *hierarchy_matrix_ = nullptr;
  HYPRE_Solver amg_ = nullptr, pcg_ = nullptr;
  bool setup_done_ = false;
};

long peak_rss_kib() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss;
}

// MPI (and hypre) are started once, on first use, and finalised at exit; rank 0 first
// releases the solver ranks. A process not started by mpirun is an isolated singleton here:
// telling Open MPI so (no daemon, self transport only) cuts MPI_Init from ~0.7 s to ~0.14 s on
// this machine kind. Settings the user made win (setenv does not overwrite).
void ensure_mpi() {
  int up = 0;
  MPI_Initialized(&up);
  if (up) return;
  if (!std::getenv("OMPI_COMM_WORLD_SIZE") && !std::getenv("PMIX_RANK")) {
    setenv("OMPI_MCA_ess_singleton_isolated", "1", 0);
    setenv("OMPI_MCA_btl", "self", 0);
    setenv("OMPI_MCA_pml", "ob1", 0);
  }
  int provided = 0;
  MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);  // OpenMP threads never call MPI
  MPI_Comm_rank(MPI_COMM_WORLD, &g_rank);
  MPI_Comm_size(MPI_COMM_WORLD, &g_ranks);
  HYPRE_Init();
  std::atexit([] {
    int down = 0;
    MPI_Finalized(&down);
    if (down) return;
    if (g_rank == 0) send_command({Op::Quit});
    HYPRE_Finalize();
    MPI_Finalize();
  });
}

int g_next_id = 0;

class AmgSolver : public IterativeSolver {
 public:
  // MPI starts on the first analyse, so that its cost is the solver's, not the network's.
  explicit AmgSolver(double tol) : tol_(tol) {}
  ~AmgSolver() override {
    int down = 0;
    MPI_Finalized(&down);  // a solver outliving main: MPI is gone, and the solver ranks with it
    if (local_ && !down) send_command({Op::Destroy, id_});
  }
  // a literal: this module is loaded at run time and cannot call back into the executable
  // (the name is checked against solver_choices() by Solvers.NamesAreTheRegistryNames)
  std::string name() const override { return "amg"; }
  void set_tolerance(double tol) override {
    tol_ = tol;
    if (!local_) return;
    send_command({Op::SetTolerance, id_, 0, tol});
    local_->set_tolerance(tol);
  }

 protected:
  // The pattern says nothing hypre keeps: it copies each matrix afresh.
  void do_analyse(const SymmetricLower& a) override {
    ensure_mpi();
    if (!local_) {
      id_ = g_next_id++;
      send_command({Op::New, id_, 0, tol_});
      local_ = std::make_unique<RankSolver>(tol_);
    }
    n_ = static_cast<HYPRE_BigInt>(a.rows());
    new_index_.clear();
    if (order_is_scattered(a)) new_index_ = breadth_first_numbering(a);
    old_index_.resize(new_index_.size());
    for (size_t u = 0; u < new_index_.size(); ++u) old_index_[new_index_[u]] = static_cast<int64_t>(u);
  }

  void do_factorize(const SymmetricLower& a) override {
    local_->factorize(distribute(a, Op::Factorize));
    stale_ = false;
  }

  bool do_update_values(const SymmetricLower& a) override {
    if (!local_ || !local_->has_hierarchy()) return false;
    local_->update(distribute(a, Op::Update));
    stale_ = true;
    return true;
  }

  Eigen::VectorXd solve_one(const Eigen::VectorXd& rhs) override {
    if (stale_) {
      send_command({Op::SetMaxIter, id_, 0, static_cast<double>(kStaleHierarchyIterations)});
      local_->set_max_iterations(kStaleHierarchyIterations);
      std::optional<Eigen::VectorXd> x = pcg_solve(rhs, /*throw_if_unconverged=*/false);
      if (x) return *x;
      send_command({Op::Rebuild, id_});
      local_->rebuild();
      stale_ = false;
      count_factorization();
    }
    return *pcg_solve(rhs, true);
  }

 private:
  // PCG iterations on an old hierarchy before setting up a new one.
  static constexpr HYPRE_Int kStaleHierarchyIterations = 60;

  int64_t old_of(HYPRE_BigInt k) const { return old_index_.empty() ? k : old_index_[k]; }

  // Tells the solver ranks to `op` (Factorize or Update) and sends each its rows of `a` (they
  // load theirs while rank 0 makes its own); returns rank 0's. The checks come first, and the
  // solver ranks' blocks (the last one reads every column) are made before the command goes
  // out: a throw here leaves no rank waiting for rows.
  Rows distribute(const SymmetricLower& a, Op op) const {
    if (2 * a.nonZeros() - a.cols() > std::numeric_limits<HYPRE_Int>::max())
      throw std::runtime_error("the network has more nonzeros than hypre's 32-bit indices hold");
    std::vector<Rows> blocks;  // the buffers being sent: moving a Rows keeps them in place
    blocks.reserve(g_ranks - 1);
    for (int r = 1; r < g_ranks; ++r) blocks.push_back(rows_of(a, first_row(r, n_), first_row(r + 1, n_), new_index_));
    send_command({op, id_});
    std::vector<MPI_Request> requests;
    for (int r = 1; r < g_ranks; ++r) {
      const std::vector<MPI_Request> more = send_rows(blocks[r - 1], r);
      requests.insert(requests.end(), more.begin(), more.end());
    }
    Rows own = rows_of(a, 0, first_row(1, n_), new_index_);
    MPI_Waitall(static_cast<int>(requests.size()), requests.data(), MPI_STATUSES_IGNORE);
    return own;
  }

  // nullopt when PCG stops short of the tolerance and `throw_if_unconverged` is false.
  std::optional<Eigen::VectorXd> pcg_solve(const Eigen::VectorXd& rhs, bool throw_if_unconverged) {
    // the caller's start (a nonlinear loop's last iterate), else zero; both in the new numbering
    const bool started = initial_guess_.size() == static_cast<size_t>(rhs.size());
    std::vector<double> b(n_), x0(started ? n_ : 0);
    for (HYPRE_BigInt k = 0; k < n_; ++k) b[k] = rhs[old_of(k)];
    if (started)
      for (HYPRE_BigInt k = 0; k < n_; ++k) x0[k] = initial_guess_[old_of(k)];
    send_command({Op::Solve, id_, started ? 1 : 0});
    for (int r = 1; r < g_ranks; ++r) {
      const HYPRE_BigInt lo = first_row(r, n_), count = first_row(r + 1, n_) - lo;
      MPI_Send(b.data() + lo, static_cast<int>(count), MPI_DOUBLE, r, kDataTag, MPI_COMM_WORLD);
      if (started) MPI_Send(x0.data() + lo, static_cast<int>(count), MPI_DOUBLE, r, kDataTag, MPI_COMM_WORLD);
    }
    SolveOutcome out = local_->solve(b.data(), started ? x0.data() : nullptr);
    std::vector<double>& x_new = b;  // b is spent
    std::copy(out.x.begin(), out.x.end(), x_new.begin());
    for (int r = 1; r < g_ranks; ++r) {
      const HYPRE_BigInt lo = first_row(r, n_), count = first_row(r + 1, n_) - lo;
      MPI_Recv(x_new.data() + lo, static_cast<int>(count), MPI_DOUBLE, r, kDataTag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    }
    Eigen::VectorXd x(rhs.size());
    for (HYPRE_BigInt k = 0; k < n_; ++k) x[old_of(k)] = x_new[k];
    timings_.iterations = std::max(timings_.iterations, out.iterations);
    if (!(out.residual <= tol_ * 10)) {
      if (!throw_if_unconverged) return std::nullopt;
      throw std::runtime_error("AMG-PCG did not converge: relative residual " + std::to_string(out.residual) +
                               " after " + std::to_string(out.iterations) + " iterations");
    }
    initial_guess_.clear();
    return x;
  }

  double tol_;
  int32_t id_ = -1;
  HYPRE_BigInt n_ = 0;
  // the unknowns' numbering in hypre (breadth_first_numbering) and its inverse
  std::vector<int64_t> new_index_, old_index_;
  std::unique_ptr<RankSolver> local_;  // made on the first analyse
  bool stale_ = false;
};

// A solver rank: takes rank 0's commands until Quit.
void serve_rank_zero() {
  std::map<int32_t, std::unique_ptr<RankSolver>> solvers;
  for (;;) {
    const Command c = wait_command();
    switch (c.op) {
      case Op::New: solvers[c.id] = std::make_unique<RankSolver>(c.value); break;
      case Op::Factorize: solvers.at(c.id)->factorize(receive_rows()); break;
      case Op::Update: solvers.at(c.id)->update(receive_rows()); break;
      case Op::Rebuild: solvers.at(c.id)->rebuild(); break;
      case Op::SetTolerance: solvers.at(c.id)->set_tolerance(c.value); break;
      case Op::SetMaxIter: solvers.at(c.id)->set_max_iterations(static_cast<HYPRE_Int>(c.value)); break;
      case Op::Solve: {
        // this rank's rows (the solver knows them from its last load)
        RankSolver& s = *solvers.at(c.id);
        MPI_Status status;
        MPI_Probe(0, kDataTag, MPI_COMM_WORLD, &status);
        int count = 0;
        MPI_Get_count(&status, MPI_DOUBLE, &count);
        std::vector<double> b(count), x0(c.n ? count : 0);
        MPI_Recv(b.data(), count, MPI_DOUBLE, 0, kDataTag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
        if (c.n) MPI_Recv(x0.data(), count, MPI_DOUBLE, 0, kDataTag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
        const SolveOutcome out = s.solve(b.data(), c.n ? x0.data() : nullptr);
        MPI_Send(out.x.data(), count, MPI_DOUBLE, 0, kDataTag, MPI_COMM_WORLD);
        break;
      }
      case Op::Destroy: solvers.erase(c.id); break;
      case Op::Peak: {
        const long kib = peak_rss_kib();
        MPI_Send(&kib, 1, MPI_LONG, 0, kDataTag, MPI_COMM_WORLD);
        break;
      }
      case Op::Quit: return;
    }
  }
}

}  // namespace

}  // namespace gk

// The module's exported symbols (everything else is hidden).
extern "C" __attribute__((visibility("default"))) gk::LinearSolver* gk_amg_solver_create(double tolerance) {
  return new gk::AmgSolver(tolerance);
}

// Under mpirun: starts MPI on every rank. Rank 0 returns -1 and goes on with the program; a
// solver rank serves rank 0 until it quits, then returns 0 (its exit status).
extern "C" __attribute__((visibility("default"))) int gk_amg_join_ranks() {
  gk::ensure_mpi();
  if (gk::g_rank == 0) return -1;
  gk::serve_rank_zero();
  return 0;
}

// The sum of the solver ranks' peak resident memory, in KiB (0 on one rank).
extern "C" __attribute__((visibility("default"))) long gk_amg_solver_ranks_peak_kib() {
  int up = 0;
  MPI_Initialized(&up);
  if (!up || gk::g_ranks == 1) return 0;
  gk::send_command({gk::Op::Peak});
  long sum = 0;
  for (int r = 1; r < gk::g_ranks; ++r) {
    long kib = 0;
    MPI_Recv(&kib, 1, MPI_LONG, r, gk::kDataTag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    sum += kib;
  }
  return sum;
}
