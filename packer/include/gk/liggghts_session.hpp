#pragma once
// One LIGGGHTS instance driven through its library interface. Every command issued is kept, so
// the run can be saved as a LIGGGHTS input script and replayed by `liggghts -in`.
#include <mpi.h>

#include <string>
#include <vector>

#include "gk/packing.hpp"

namespace gk {

class LiggghtsSession {
 public:
  // screen_file receives LIGGGHTS' screen output (-screen none crashes once an STL is read).
  LiggghtsSession(MPI_Comm comm, const std::string& screen_file);
  ~LiggghtsSession();
  LiggghtsSession(const LiggghtsSession&) = delete;
  LiggghtsSession& operator=(const LiggghtsSession&) = delete;

  void command(const std::string& line);
  void comment(const std::string& text);  // goes into the script only
  // Throws away the current instance state (LIGGGHTS `clear`).
  void clear() { command("clear"); }

  const std::string& script() const { return script_; }
  int rank() const { return rank_; }
  int ranks() const { return nranks_; }
  double engine_seconds() const { return engine_seconds_; }  // wall time inside LIGGGHTS

  int natoms();
  // Positions and radii ordered by atom id (ids must be 1..N); valid on every rank.
  void gather(std::vector<int64_t>& id, std::vector<Vec3>& pos, std::vector<double>& radius);
  double compute_scalar(const std::string& id);
  // This rank's atoms (valid until the next command): count, ids, positions, a per-atom fix vector.
  int nlocal();
  const int* local_ids();
  double** local_positions();
  double* fix_atom_vector(const std::string& id);
  double fix_vector(const std::string& id, int index);  // 0-based
  // The simulation box now (it moves under fix deform).
  Vec3 box_lo();
  Vec3 box_hi();

 private:
  void* lmp_ = nullptr;
  std::string script_;
  int rank_ = 0, nranks_ = 1;
  double engine_seconds_ = 0;
};

// If LIGGGHTS aborts (it calls exit()), print its ERROR line from this screen file to stderr.
void report_liggghts_errors_from(const std::string& screen_file);

}  // namespace gk
