#pragma once
// `packer run`: the DEM protocol of the paper (free fall, settle, compress, vibrate with
// snapshots each compressed to the target load) driven through one LIGGGHTS instance.
#include <mpi.h>

#include <string>
#include <vector>

#include "gk/packing.hpp"
#include "gk/run_config.hpp"

namespace gk {

// Facts about one written snapshot that the packing format has no field for (sidecar JSON).
struct SnapshotFacts {
  std::string label;
  double pressure = 0;          // plate force / cross-section at the end, Pa (0 = no plate)
  double target_pressure = 0;
  double max_overlap = 0;       // / diameter
  double mean_overlap = 0;
  double max_plate_overlap = 0;
  double packing_fraction = 0;  // container between the plates
  double interior_packing_fraction = 0;  // one diameter away from every wall
  double ke_ratio = 0;
  double youngs_modulus = 0;    // used for this snapshot's final state
  double wall_seconds = 0;      // compression of this snapshot
  // Structure stage analysis of the snapshot (interior grains; gk/run_order.hpp).
  double mean_s6 = 0, sem_s6 = 0, mean_phi_v = 0, fraction_s6_ge_8 = 0, ordered_fraction = 0;
  size_t interior_grains = 0;
  double s6_change = 0;         // relative change of mean_s6 from the previous vibrated snapshot (NaN: none)
};

struct StageTime {
  std::string stage;
  double wall_seconds = 0;
  double sim_seconds = 0;
  long steps = 0;
};

struct RunResult {
  PackingFile packing;
  std::string script;           // LIGGGHTS commands issued, replayable with `liggghts -in`
  std::vector<SnapshotFacts> facts;
  std::vector<StageTime> times;
  double wall_seconds = 0, engine_seconds = 0;
  double soft_timestep = 0, stiff_timestep = 0;
  // Vibration schedule: "durations" (fixed list), "steady" (S6 rule met) or "cap" (max_duration
  // reached without meeting it); empty when the run stopped before vibrating.
  std::string vibration_stop;
};

// work_dir receives the plate meshes, data files and the LIGGGHTS screen log.
RunResult run_protocol(const RunConfig& c, const std::string& work_dir, MPI_Comm comm);

// Largest prime >= n (LIGGGHTS wants prime seeds above 10000).
long next_prime(long n);

}  // namespace gk
