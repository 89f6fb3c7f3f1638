#include "gk/run_output.hpp"

#include <fmt/core.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "gk/atomic_file.hpp"
#include "gk/error.hpp"
#include "gk/number_text.hpp"
#include "gk/provenance.hpp"

namespace gk {
namespace {
// NaN has no JSON spelling: null.
nlohmann::json finite_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }
}  // namespace

RunOutputPaths run_output_paths(const std::string& packing_path) {
  const std::string ext = ".h5";
  if (packing_path.size() <= ext.size() || packing_path.compare(packing_path.size() - ext.size(), ext.size(), ext) != 0)
    throw InputError(packing_path, "--out", "the packing file must end in .h5", "e.g. --out runs/small.h5");
  const std::string stem = packing_path.substr(0, packing_path.size() - ext.size());
  return {packing_path, stem + ".in", stem + ".run.json", stem + ".liggghts"};
}

void write_run_outputs(const RunOutputPaths& paths, const RunConfig& c, RunResult& r, int ranks) {
  const std::string script = "# LIGGGHTS 3.8.0 commands issued by `packer run`; replay from the directory packer ran in:\n"
                             "#   liggghts -in " + paths.script + "\n" + r.script;
  r.packing.provenance = make_provenance("packer run", c.text + "\n# ---- LIGGGHTS script ----\n" + script, c.seed);
  r.packing.provenance.mpi_ranks = ranks;
  nlohmann::json j;
  j["config"] = c.file;
  j["mpi_ranks"] = ranks;
  j["material"] = c.material.name;
  j["real_youngs_modulus"] = c.material.youngs_modulus;
  j["soft_youngs_modulus"] = c.soft_modulus;
  j["stiff_youngs_modulus"] = c.stiff_modulus;
  j["soft_timestep"] = r.soft_timestep;
  j["stiff_timestep"] = r.stiff_timestep;
  j["wall_seconds"] = r.wall_seconds;
  j["liggghts_seconds"] = r.engine_seconds;
  for (const auto& f : r.facts)
    j["snapshots"].push_back({{"label", f.label}, {"pressure", f.pressure}, {"target_pressure", f.target_pressure},
                              {"max_overlap_over_d", f.max_overlap}, {"mean_overlap_over_d", f.mean_overlap},
                              {"max_plate_overlap_over_d", f.max_plate_overlap}, {"packing_fraction", f.packing_fraction},
                              {"interior_packing_fraction", f.interior_packing_fraction},
                              {"ke_ratio", f.ke_ratio}, {"youngs_modulus", f.youngs_modulus}, {"wall_seconds", f.wall_seconds},
                              {"mean_S6", finite_or_null(f.mean_s6)}, {"mean_S6_sem", finite_or_null(f.sem_s6)},
                              {"mean_phi_V", finite_or_null(f.mean_phi_v)},
                              {"fraction_S6_ge_8", finite_or_null(f.fraction_s6_ge_8)},
                              {"ordered_fraction", finite_or_null(f.ordered_fraction)},
                              {"interior_grains", f.interior_grains}, {"S6_change", finite_or_null(f.s6_change)}});
  if (!r.vibration_stop.empty()) {
    j["vibration"] = {{"stop", r.vibration_stop}, {"until_steady", c.until_steady}, {"s6_tolerance", c.s6_tolerance},
                      {"max_duration", c.until_steady ? nlohmann::json(c.max_duration) : nlohmann::json()}};
  }
  for (const auto& t : r.times)
    j["stages"].push_back({{"stage", t.stage}, {"wall_seconds", t.wall_seconds}, {"sim_seconds", t.sim_seconds}, {"steps", t.steps}});
  // The script and sidecar first: the packing is the file whose presence means success.
  write_text_atomic(paths.script, script);
  write_text_atomic(paths.sidecar, j.dump(2) + "\n");
  write_packing(paths.packing, r.packing);
}

std::string run_summary(const RunResult& r) {
  std::string out = fmt::format("{:<20} {:>11} {:>11} {:>10} {:>10} {:>8} {:>8} {:>9} {:>7} {:>7} {:>8}\n", "snapshot", "P/Pa",
                                "target/Pa", "max ov/d", "mean ov/d", "phi", "phi_in", "E/Pa", "S6", "S6>=8", "phi_V");
  for (const auto& f : r.facts)
    // S6 and phi_V are undefined without interior grains (the JSON has null): "-", never nan.
    out += fmt::format("{:<20} {:>11.4g} {:>11.4g} {:>10.3e} {:>10.3e} {:>8.4f} {:>8} {:>9.3g} {:>7} {:>7} {:>8}\n",
                       f.label, f.pressure, f.target_pressure, f.max_overlap, f.mean_overlap, f.packing_fraction,
                       number_or_dash(f.interior_packing_fraction, "{:.4f}"), f.youngs_modulus,
                       number_or_dash(f.mean_s6, "{:.3f}"), number_or_dash(f.fraction_s6_ge_8, "{:.3f}"),
                       number_or_dash(f.mean_phi_v, "{:.4f}"));
  if (!r.vibration_stop.empty()) out += "vibration stopped: " + r.vibration_stop + "\n";
  out += fmt::format("{:<28} {:>10} {:>10} {:>10}\n", "stage", "wall/s", "sim/s", "steps");
  for (const auto& t : r.times)
    out += fmt::format("{:<28} {:>10.2f} {:>10.4f} {:>10}\n", t.stage, t.wall_seconds, t.sim_seconds, t.steps);
  out += fmt::format("total wall {:.2f} s, inside LIGGGHTS {:.2f} s ({:.2f} % outside)\n", r.wall_seconds, r.engine_seconds,
                     r.wall_seconds > 0 ? 100 * (r.wall_seconds - r.engine_seconds) / r.wall_seconds : 0);
  return out;
}

}  // namespace gk
