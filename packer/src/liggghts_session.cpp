#include "gk/liggghts_session.hpp"

#include <liggghts/library.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <stdexcept>

namespace gk {
namespace {

std::string g_screen_file;   // screen of the live instance; empty when none is running
bool g_handler_installed = false;

// LIGGGHTS' Error::all() prints to its screen file and calls exit(1): recover the message.
void print_liggghts_error_at_exit() {
  if (g_screen_file.empty()) return;
  std::ifstream in(g_screen_file);
  std::string line, error;
  while (std::getline(in, line))
    if (line.rfind("ERROR", 0) == 0) error = line;
  int rank = 0;
  int initialized = 0;
  MPI_Initialized(&initialized);
  int finalized = 0;
  MPI_Finalized(&finalized);
  if (initialized && !finalized) MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  if (rank == 0 && !error.empty())
    std::fprintf(stderr, "error: LIGGGHTS: %s (full log: %s; no packing was written)\n", error.c_str(),
                 g_screen_file.c_str());
}

}  // namespace

void report_liggghts_errors_from(const std::string& screen_file) {
  g_screen_file = screen_file;
  if (!g_handler_installed) {
    std::atexit(print_liggghts_error_at_exit);
    g_handler_installed = true;
  }
}

LiggghtsSession::LiggghtsSession(MPI_Comm comm, const std::string& screen_file) {
  MPI_Comm_rank(comm, &rank_);
  MPI_Comm_size(comm, &nranks_);
  // LIGGGHTS opens the screen file on rank 0 only; "-screen none" would crash once an STL is read.
  std::vector<std::string> args = {"liggghts", "-log", "none", "-echo", "screen", "-screen", screen_file};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  report_liggghts_errors_from(screen_file);
  lammps_open(static_cast<int>(argv.size()), argv.data(), comm, &lmp_);
  if (!lmp_) throw std::runtime_error("LIGGGHTS could not be started");
}

LiggghtsSession::~LiggghtsSession() {
  if (lmp_) lammps_close(lmp_);
}

void LiggghtsSession::command(const std::string& line) {
  script_ += line + "\n";
  const double t0 = MPI_Wtime();
  lammps_command(lmp_, line.c_str());
  engine_seconds_ += MPI_Wtime() - t0;
}

void LiggghtsSession::comment(const std::string& text) { script_ += "# " + text + "\n"; }

int LiggghtsSession::natoms() { return lammps_get_natoms(lmp_); }

void LiggghtsSession::gather(std::vector<int64_t>& id, std::vector<Vec3>& pos, std::vector<double>& radius) {
  const int n = natoms();
  std::vector<double> x(3 * static_cast<size_t>(n)), r(n);
  lammps_gather_atoms(lmp_, const_cast<char*>("x"), 1, 3, x.data());
  lammps_gather_atoms(lmp_, const_cast<char*>("radius"), 1, 1, r.data());
  id.resize(n);
  pos.resize(n);
  radius.assign(r.begin(), r.end());
  for (int i = 0; i < n; ++i) {
    id[i] = i + 1;
    pos[i] = {x[3 * i], x[3 * i + 1], x[3 * i + 2]};
  }
}

double LiggghtsSession::compute_scalar(const std::string& cid) {
  auto* v = static_cast<double*>(lammps_extract_compute(lmp_, const_cast<char*>(cid.c_str()), 0, 0));
  if (!v) throw std::runtime_error("LIGGGHTS compute '" + cid + "' has no scalar");
  return *v;
}

int LiggghtsSession::nlocal() { return *static_cast<int*>(lammps_extract_global(lmp_, "nlocal")); }

const int* LiggghtsSession::local_ids() { return static_cast<const int*>(lammps_extract_atom(lmp_, "id")); }

double** LiggghtsSession::local_positions() { return static_cast<double**>(lammps_extract_atom(lmp_, "x")); }

double* LiggghtsSession::fix_atom_vector(const std::string& fid) {
  // style 1 = per-atom, type 1 = vector (this LAMMPS generation numbers vector 1)
  auto* v = static_cast<double*>(lammps_extract_fix(lmp_, fid.c_str(), 1, 1, 0, 0));
  if (!v && nlocal() > 0) throw std::runtime_error("LIGGGHTS fix '" + fid + "' has no per-atom vector");
  return v;
}

double LiggghtsSession::fix_vector(const std::string& fid, int index) {
  auto* v = static_cast<double*>(lammps_extract_fix(lmp_, const_cast<char*>(fid.c_str()), 0, 1, index, 0));
  if (!v) throw std::runtime_error("LIGGGHTS fix '" + fid + "' has no vector element " + std::to_string(index));
  const double value = *v;
  lammps_free(v);  // extract_fix copies global values into new memory
  return value;
}

namespace {
double global_double(void* lmp, const char* name) {
  auto* v = static_cast<double*>(lammps_extract_global(lmp, name));
  if (!v) throw std::runtime_error(std::string("LIGGGHTS has no global '") + name + "'");
  return *v;
}
}  // namespace

Vec3 LiggghtsSession::box_lo() {
  return {global_double(lmp_, "boxxlo"), global_double(lmp_, "boxylo"), global_double(lmp_, "boxzlo")};
}

Vec3 LiggghtsSession::box_hi() {
  return {global_double(lmp_, "boxxhi"), global_double(lmp_, "boxyhi"), global_double(lmp_, "boxzhi")};
}

}  // namespace gk
