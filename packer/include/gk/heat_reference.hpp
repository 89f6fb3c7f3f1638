#pragma once
// The paper's own route to the network temperatures: LIGGGHTS `fix heat/gran/conduction` on a
// frozen packing (no integrator, so no grain moves), both plates as mesh walls at fixed
// temperatures, stepped explicitly to a steady heat balance. It is the reference for the
// thermal stage's `liggghts-contact` model, which solves the same network directly.
#include <mpi.h>

#include <string>
#include <vector>

#include "gk/packing.hpp"

namespace gk {

struct HeatReferenceOptions {
  double conductivity = 0;          // W/mK, grains and both plates (one atom type for all)
  double density = 2500;            // kg/m^3: only the product with the heat capacity matters
  double balance_tolerance = 1e-6;  // stop when |H_in - H_out| / H_in is below this twice in a row
  // ... and no grain temperature moved by more than this (in units of the plate difference)
  // since the last check: the balance sees only the plate flows, not slow grains off the paths.
  double temperature_tolerance = 1e-8;
  double stability = 0.95;          // dt * lambda_max(C^-1 L) as a fraction of the explicit limit 2
  long max_steps = 5000000;
  long check_every = 100;           // steps between heat-balance checks
  // Start: "uniform" = every grain at the cold plate temperature, heated from the top plate as
  // in the paper (sec. 2.4); "linear" = the conduction profile of a uniform bed (fewer steps).
  std::string start = "uniform";
  bool progress = true;             // progress lines on rank 0
};

struct HeatReference {
  std::vector<int64_t> id;          // snapshot order
  std::vector<double> temperature;  // K above the cold (bottom) plate; the top plate is 1 K above it
  double heat_in = 0;               // W, top plate -> grains
  double heat_out = 0;              // W, grains -> bottom plate
  double balance = 0;               // |heat_in - heat_out| / heat_in
  double last_change = 0;           // largest grain temperature change over the last check interval, K
  long steps = 0;
  bool converged = false;
  double wall_seconds = 0;          // whole reference: set-up, stepping, gathering
  double engine_seconds = 0;        // inside LIGGGHTS
  double heat_capacity = 0;         // J/(kg K) given to LIGGGHTS (scaled down to the stability limit)
  double timestep = 0;              // s
  double lambda_max = 0;            // estimate of the largest eigenvalue of M^-1 L, W/(K kg)
  long pair_contacts = 0;           // overlapping pairs (computed here, from the positions)
  long bottom_contacts = 0, top_contacts = 0;  // grains LIGGGHTS found touching each plate
  int ranks = 1;
  std::string script;               // LIGGGHTS commands issued, replayable with `liggghts -in`
};

// Throws gk::InputError when the options or the snapshot cannot give a steady state.
// work_dir receives the data file, plate meshes and the LIGGGHTS screen log.
HeatReference run_heat_reference(const Snapshot& s, const HeatReferenceOptions& o, const std::string& work_dir,
                                 MPI_Comm comm);

inline constexpr const char* kHeatReferenceFormat = "granular-keff/heat-reference";

// HDF5: root attrs format, format_version; /grains/id, /reference/temperature (K above the
// cold plate), attrs of /reference. Read through h5::open_input like every project file.
void write_heat_reference(const std::string& path, const HeatReference& r, const std::string& packing_file,
                          const std::string& snapshot_label, const HeatReferenceOptions& o);
HeatReference read_heat_reference(const std::string& path);

// The reference against a direct solve of the same network (thermal `liggghts-contact`): grains
// matched by id; grains the solve excluded (NaN: no path to a plate) are counted, not compared.
struct HeatComparison {
  double heat_in_error = 0;    // |H_in,ref - H_in| / H_in
  double heat_out_error = 0;   // |H_out,ref - H_out| / H_out
  double max_temperature_error = 0;  // K (plates 1 K apart)
  int64_t worst_id = -1;
  size_t compared = 0, excluded = 0;
  bool within(double flow_tolerance, double temperature_tolerance) const {
    return heat_in_error <= flow_tolerance && heat_out_error <= flow_tolerance &&
           max_temperature_error <= temperature_tolerance && compared > 0;
  }
};
// Throws gk::InputError when the grain ids of the two do not match.
HeatComparison compare_heat(const HeatReference& ref, const std::vector<int64_t>& id, const std::vector<double>& temperature,
                            double heat_in, double heat_out);

}  // namespace gk
