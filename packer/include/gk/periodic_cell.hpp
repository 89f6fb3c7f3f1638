#pragma once
// `packer cell`: a random, fully periodic cell of grains (x, y and z periodic, no walls, no
// gravity) jammed by an isotropic DEM compression in LIGGGHTS, for the continuum FEM
// (`thermal-fem cell`) and `thermal tensor`. Friction sets the packing fraction at which the
// grains jam (frictionless ~0.64, mu = 0.3 ~0.60, mu >= 1 ~0.56); the compression stops once the
// mean pair overlap reaches a target, so the necks come from the DEM, not from a chosen size.
#include <mpi.h>

#include <string>

#include "gk/packing.hpp"

namespace gk {

struct PeriodicCellSpec {
  int count = 40;
  double radius = 1e-3;          // m; three sizes r (1 - spread), r, r (1 + spread) in equal numbers
  double spread = 0.05;
  double friction = 0.3;         // during the compression (sets the jamming fraction)
  double restitution = 0.5;
  double youngs_modulus = 5e6;   // Pa: only the time scale, the overlaps are the target's
  double poisson = 0.24;
  double density = 2500;         // kg/m^3
  std::string material = "glass";
  double target_overlap = 1e-3;  // mean pair overlap / mean diameter at which compression stops
  double start_fraction = 0.05;  // solid fraction of the box at insertion (the insertion region, a radius inside, holds more)
  double strain_rate = 0.2;      // 1/s, of each box edge (small against 1 / collision time)
  double max_time = 60;          // s of simulated time for compression and rest together
  long seed = 1;
};

struct PeriodicCellResult {
  Snapshot snapshot;
  std::string script;            // LIGGGHTS commands issued
  double sim_seconds = 0, wall_seconds = 0;
  long steps = 0;
  double packing_fraction = 0, mean_overlap = 0, max_overlap = 0, coordination = 0, ke_ratio = 0;
  int compressions = 0;          // compress-and-rest cycles until the rested bed held the target
};

// Throws gk::InputError naming the option of a bad spec (before any MPI or LIGGGHTS work).
void validate_cell_spec(const PeriodicCellSpec& spec);

// Validates, then runs. Throws gk::InputError for a bad spec (naming the option), std::runtime_error when LIGGGHTS
// does not reach the target within max_time.
PeriodicCellResult run_periodic_cell(const PeriodicCellSpec& spec, const std::string& work_dir, MPI_Comm comm);

}  // namespace gk
