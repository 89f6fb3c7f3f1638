#include "gk/heat_reference.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <stdexcept>

#include "gk/atomic_file.hpp"
#include "gk/error.hpp"
#include "gk/h5.hpp"
#include "gk/liggghts_session.hpp"
#include "gk/liggghts_stl.hpp"
#include "gk/pair.hpp"
#include "gk/provenance.hpp"
#include "gk/run_checks.hpp"

namespace gk {
namespace {

// LIGGGHTS only sees a wall temperature above 0 (FixWallGran::wall_temperature_unique), so the
// cold plate is at 1 K and the hot one at 2 K; results are reported relative to the cold plate.
constexpr double kColdPlate = 1.0;
constexpr double kHotPlate = 2.0;
// Only dt / c_p enters the explicit update T += dt q / (m c_p): any step works, 1 s keeps c_p
// of order 10-1000 J/(kg K), far above LIGGGHTS' SMALL cut-off for capacities.
constexpr double kTimestep = 1.0;

// The network LIGGGHTS will step, with LIGGGHTS' contact conductance (gk/pair.hpp; equal
// conductivities: 2 k sqrt(A)) on the lens areas. Used here only to choose
// the heat capacity; the reference values come from LIGGGHTS.
struct Network {
  std::vector<size_t> i, j;
  std::vector<double> g;         // pair conductances, W/K
  std::vector<double> g_bottom;  // per grain, W/K (0 = no contact)
  std::vector<double> g_top;
};

Network liggghts_network(const Snapshot& s, double k) {
  Network n;
  n.g_bottom.assign(s.size(), 0.0);
  n.g_top.assign(s.size(), 0.0);
  for_each_overlapping_pair(s, [&](size_t a, size_t b, double d) {
    const double ra = s.radius[a], rb = s.radius[b];
    n.i.push_back(a);
    n.j.push_back(b);
    n.g.push_back(liggghts_contact_conductance(k, k, lens_contact_radius(ra, rb, pair_overlap(ra, rb, d))));
  });
  for (size_t a = 0; a < s.size(); ++a) {
    const double r = s.radius[a];
    const double db = s.position[a][2] - s.container.z_bottom, dt = s.container.z_top - s.position[a][2];
    n.g_bottom[a] = liggghts_contact_conductance(k, k, plane_lens_contact_radius(r, plate_overlap(r, db)));
    n.g_top[a] = liggghts_contact_conductance(k, k, plane_lens_contact_radius(r, plate_overlap(r, dt)));
  }
  return n;
}

// Largest eigenvalue of M^-1 L (L: Laplacian with the plates as Dirichlet nodes, M: masses) by
// power iteration on the symmetric M^-1/2 L M^-1/2, and Gershgorin's bound max 2 D_i / m_i.
// The explicit step is stable while dt lambda_max / c_p < 2.
double largest_rate(const Network& n, const std::vector<double>& mass, double* gershgorin) {
  const size_t N = mass.size();
  std::vector<double> diag(N);
  for (size_t a = 0; a < N; ++a) diag[a] = n.g_bottom[a] + n.g_top[a];
  for (size_t e = 0; e < n.g.size(); ++e) {
    diag[n.i[e]] += n.g[e];
    diag[n.j[e]] += n.g[e];
  }
  *gershgorin = 0;
  for (size_t a = 0; a < N; ++a) *gershgorin = std::max(*gershgorin, 2 * diag[a] / mass[a]);
  std::vector<double> v(N), w(N), inv_sqrt_m(N);
  for (size_t a = 0; a < N; ++a) {
    inv_sqrt_m[a] = 1 / std::sqrt(mass[a]);
    v[a] = ((a * 2654435761u) % 1000) / 1000.0 - 0.5;  // deterministic, rich in short waves
  }
  double lambda = 0;
  for (int it = 0; it < 2000; ++it) {
    double norm = 0;
    for (double x : v) norm += x * x;
    norm = std::sqrt(norm);
    if (norm == 0) return 0;
    for (double& x : v) x /= norm;
    for (size_t a = 0; a < N; ++a) w[a] = diag[a] * inv_sqrt_m[a] * v[a];
    for (size_t e = 0; e < n.g.size(); ++e) {
      const size_t a = n.i[e], b = n.j[e];
      w[a] -= n.g[e] * inv_sqrt_m[b] * v[b];
      w[b] -= n.g[e] * inv_sqrt_m[a] * v[a];
    }
    double rq = 0;
    for (size_t a = 0; a < N; ++a) {
      w[a] *= inv_sqrt_m[a];
      rq += v[a] * w[a];
    }
    const bool settled = it > 50 && std::abs(rq - lambda) < 1e-10 * rq;
    lambda = rq;
    v.swap(w);
    if (settled) break;
  }
  return lambda;
}

void write_data_file(const std::string& path, const Snapshot& s, double density, const double lo[3], const double hi[3]) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write LIGGGHTS data file " + path);
  out << fmt::format("LIGGGHTS data file written by packer heat-reference\n\n{} atoms\n1 atom types\n\n", s.size());
  out << fmt::format("{:.17g} {:.17g} xlo xhi\n{:.17g} {:.17g} ylo yhi\n{:.17g} {:.17g} zlo zhi\n\nAtoms\n\n", lo[0], hi[0],
                     lo[1], hi[1], lo[2], hi[2]);
  // Full precision: LIGGGHTS must see exactly the positions and radii the thermal stage reads.
  for (size_t a = 0; a < s.size(); ++a)
    out << fmt::format("{} 1 {:.17g} {:.17g} {:.17g} {:.17g} {:.17g}\n", a + 1, 2 * s.radius[a], density, s.position[a][0],
                       s.position[a][1], s.position[a][2]);
  if (!out) throw std::runtime_error("cannot write LIGGGHTS data file " + path);
}

void validate_options(const HeatReferenceOptions& o) {
  const std::string f = "heat-reference";
  if (!(o.conductivity > 0) || !std::isfinite(o.conductivity))
    throw InputError(f, "--conductivity", fmt::format("must be a positive number, got {}", o.conductivity),
                     "pass --conductivity K or --material NAME");
  if (!(o.density > 0)) throw InputError(f, "density", "must be positive");
  if (!(o.balance_tolerance > 0 && o.balance_tolerance < 1))
    throw InputError(f, "--tolerance", fmt::format("must lie in (0, 1), got {}", o.balance_tolerance));
  if (o.start != "uniform" && o.start != "linear")
    throw InputError(f, "--start", fmt::format("must be uniform or linear, got '{}'", o.start));
  if (!(o.temperature_tolerance > 0 && o.temperature_tolerance < 1))
    throw InputError(f, "--temperature-tolerance", fmt::format("must lie in (0, 1), got {}", o.temperature_tolerance));
  if (!(o.stability > 0 && o.stability < 1))
    throw InputError(f, "stability", fmt::format("must lie in (0, 1), got {}", o.stability));
  if (o.max_steps < 1 || o.check_every < 1) throw InputError(f, "--max-steps", "must be at least 1");
}

// What the plates exchange with the grains now, from LIGGGHTS' per-atom temperature and
// wall conductance (fix property/atom wallHeattransferCoeff, set by FixWallGran::addHeatFlux).
struct PlateFlows {
  double heat_in = 0, heat_out = 0;
  long bottom = 0, top = 0;
};

PlateFlows plate_flows(LiggghtsSession& lg, double z_mid, MPI_Comm comm) {
  const int n = lg.nlocal();
  double** x = lg.local_positions();
  const double* T = lg.fix_atom_vector("Temp");
  const double* hcw = lg.fix_atom_vector("gk_hcw");
  double local[4] = {0, 0, 0, 0}, total[4];
  for (int a = 0; a < n; ++a) {
    if (!(hcw[a] > 0)) continue;
    if (x[a][2] > z_mid) {
      local[0] += hcw[a] * (kHotPlate - T[a]);
      local[3] += 1;
    } else {
      local[1] += hcw[a] * (T[a] - kColdPlate);
      local[2] += 1;
    }
  }
  MPI_Allreduce(local, total, 4, MPI_DOUBLE, MPI_SUM, comm);
  return {total[0], total[1], static_cast<long>(total[2]), static_cast<long>(total[3])};
}

// Temperatures by LIGGGHTS id (1..N) on every rank.
std::vector<double> gather_temperatures(LiggghtsSession& lg, size_t count, MPI_Comm comm) {
  const int n = lg.nlocal();
  const int* id = lg.local_ids();
  const double* T = lg.fix_atom_vector("Temp");
  std::vector<double> local(count, 0.0), all(count, 0.0);
  for (int a = 0; a < n; ++a) local[id[a] - 1] = T[a];
  MPI_Allreduce(local.data(), all.data(), static_cast<int>(count), MPI_DOUBLE, MPI_SUM, comm);
  return all;
}

}  // namespace

HeatReference run_heat_reference(const Snapshot& s, const HeatReferenceOptions& o, const std::string& work_dir,
                                 MPI_Comm comm) {
  const double t0 = MPI_Wtime();
  validate_options(o);
  if (s.size() == 0) throw InputError("heat-reference", "snapshot", "has no grains");
  HeatReference r;
  const Domain& c = s.container;
  const double k = o.conductivity;

  const Network net = liggghts_network(s, k);
  r.pair_contacts = static_cast<long>(net.g.size());
  std::vector<double> mass(s.size());
  double r_min = INFINITY, r_max = 0;
  for (size_t a = 0; a < s.size(); ++a) {
    mass[a] = o.density * sphere_volume(s.radius[a]);
    r_min = std::min(r_min, s.radius[a]);
    r_max = std::max(r_max, s.radius[a]);
  }
  double gershgorin = 0;
  const double lambda = largest_rate(net, mass, &gershgorin);
  // Power iteration approaches lambda_max from below: 2 % margin, never above Gershgorin's bound.
  r.lambda_max = std::min(gershgorin, 1.02 * lambda);
  if (!(r.lambda_max > 0))
    throw InputError("heat-reference", "snapshot", "no grain touches a plate or a neighbour",
                     "use a compressed snapshot (overlapping grains and plates)");
  r.timestep = kTimestep;
  r.heat_capacity = r.timestep * r.lambda_max / (2 * o.stability);

  LiggghtsSession lg(comm, work_dir + "/liggghts.screen");
  r.ranks = lg.ranks();
  const double margin = 2 * r_max;
  const double reach = plate_triangle_circumradius(c, r_max) + margin;
  const double cx = c.axis_x(), cy = c.axis_y();
  const double lo[3] = {cx - reach, cy - reach, c.z_bottom - margin};
  const double hi[3] = {cx + reach, cy + reach, c.z_top + margin};
  if (lg.rank() == 0) {
    write_data_file(work_dir + "/grains.data", s, o.density, lo, hi);
    write_single_triangle_plate_stl(work_dir + "/bottom.stl", c, c.z_bottom, r_max);
    write_single_triangle_plate_stl(work_dir + "/top.stl", c, c.z_top, r_max);
  }
  MPI_Barrier(comm);

  const double E = s.dem.youngs_modulus > 0 ? s.dem.youngs_modulus : 5e6;  // forces are never used: nothing moves
  const double nu = s.dem.poisson_ratio > 0 ? s.dem.poisson_ratio : 0.25;
  lg.comment(fmt::format("granular-keff packer heat-reference: {} grains, k = {} W/mK, plates {} K and {} K", s.size(), k,
                         kColdPlate, kHotPlate));
  for (const char* line : {"atom_style granular", "atom_modify map array", "boundary f f f", "newton off",
                           "communicate single vel yes", "units si", "hard_particles yes", "processors * * 1"})
    lg.command(line);
  lg.command("read_data " + work_dir + "/grains.data");
  if (lg.natoms() != static_cast<int>(s.size()))
    throw std::runtime_error(fmt::format("LIGGGHTS read {} of {} grains", lg.natoms(), s.size()));
  lg.comment("no integrator: the grains stay where the packing put them; overlaps are the stored ones");
  lg.command(fmt::format("neighbor {:.10g} bin", 0.2 * r_min));
  lg.command("neigh_modify delay 0");
  lg.command(fmt::format("fix gk_E all property/global youngsModulus peratomtype {:.10g}", E));
  lg.command(fmt::format("fix gk_nu all property/global poissonsRatio peratomtype {:.10g}", nu));
  lg.command("fix gk_e all property/global coefficientRestitution peratomtypepair 1 0.9");
  lg.command("fix gk_mu all property/global coefficientFriction peratomtypepair 1 0.3");
  lg.comment("one atom type for grains and plates: the wall conductivity is the grain's");
  lg.command(fmt::format("fix gk_k all property/global thermalConductivity peratomtype {:.17g}", k));
  lg.comment(fmt::format("heat capacity scaled down to {:.3g} of the explicit stability limit", o.stability));
  lg.command(fmt::format("fix gk_cp all property/global thermalCapacity peratomtype {:.17g}", r.heat_capacity));
  lg.command("pair_style gran model hertz tangential history");
  lg.command("pair_coeff * *");
  lg.command(fmt::format("fix gk_bottom all mesh/surface file {}/bottom.stl type 1 temperature {}", work_dir, kColdPlate));
  lg.command(fmt::format("fix gk_top all mesh/surface file {}/top.stl type 1 temperature {}", work_dir, kHotPlate));
  lg.command("fix gk_walls all wall/gran model hertz tangential history mesh n_meshes 2 meshes gk_bottom gk_top");
  lg.command("fix gk_hcw all property/atom wallHeattransferCoeff scalar no no no 0");
  lg.comment("overlap contact area, no area correction (no youngsModulusOriginal): A = pi a^2 of the stored overlap");
  const bool linear = o.start == "linear";
  lg.command(fmt::format("fix gk_heat all heat/gran/conduction initial_temperature {} contact_area overlap area_correction no",
                         linear ? 0.5 * (kColdPlate + kHotPlate) : kColdPlate));
  lg.command(fmt::format("timestep {:.17g}", r.timestep));
  lg.command("run 0");
  if (linear) {
    lg.comment("start from the conduction profile of a uniform bed (linear in z); the steady state does not depend on it");
    lg.command(fmt::format("variable gk_T0 atom {:.17g}+(z-({:.17g}))/{:.17g}", kColdPlate, c.z_bottom, c.height()));
    lg.command("set group all property/atom Temp v_gk_T0");
  } else {
    lg.comment("start: every grain at the cold plate temperature, heated from the top plate (the paper's route)");
  }

  const double z_mid = 0.5 * (c.z_bottom + c.z_top);
  const double w0 = MPI_Wtime();
  double last_print = w0;
  int good = 0;
  PlateFlows f;
  std::vector<double> T_last;
  const double dT = kHotPlate - kColdPlate;
  while (r.steps < o.max_steps) {
    const long n = std::min(o.check_every, o.max_steps - r.steps);
    lg.command(fmt::format("run {} {}post no", n, r.steps == 0 ? "" : "pre no "));
    r.steps += n;
    f = plate_flows(lg, z_mid, comm);
    r.balance = std::abs(f.heat_in - f.heat_out) / std::abs(f.heat_in);
    if (!std::isfinite(r.balance) || std::abs(f.heat_in) > 1e6 * k * c.height())
      throw std::runtime_error(fmt::format("heat-reference diverged after {} steps (H_in = {:.3g} W): the heat capacity "
                                           "{:.4g} J/(kg K) is below the stability limit; lower the stability factor",
                                           r.steps, f.heat_in, r.heat_capacity));
    bool steady = r.balance < o.balance_tolerance;
    if (steady) {  // temperatures are gathered only once the plate flows balance
      std::vector<double> T = gather_temperatures(lg, s.size(), comm);
      r.last_change = INFINITY;
      if (T_last.size() == T.size()) {
        r.last_change = 0;
        for (size_t a = 0; a < T.size(); ++a) r.last_change = std::max(r.last_change, std::abs(T[a] - T_last[a]));
      }
      T_last = std::move(T);
      steady = r.last_change < o.temperature_tolerance * dT;
    } else {
      T_last.clear();
    }
    good = steady ? good + 1 : 0;
    const double now = MPI_Wtime();
    const bool done = good >= 2;  // twice in a row: not a crossing of H_in and H_out
    if (o.progress && lg.rank() == 0 && (done || now - last_print > 5)) {
      fmt::print("[heat-reference] step {:9d}  H_in={:.9e} W  H_out={:.9e} W  balance={:.3e}  max dT/check={:.2e} K  "
                 "{:.0f} steps/s\n",
                 r.steps, f.heat_in, f.heat_out, r.balance, T_last.empty() ? NAN : r.last_change, r.steps / (now - w0));
      std::fflush(stdout);
      last_print = now;
    }
    if (done) break;
  }
  r.converged = good >= 2;
  r.heat_in = f.heat_in;
  r.heat_out = f.heat_out;
  r.bottom_contacts = f.bottom;
  r.top_contacts = f.top;
  const std::vector<double> T = gather_temperatures(lg, s.size(), comm);
  r.id = s.id;
  r.temperature.resize(s.size());
  for (size_t a = 0; a < s.size(); ++a) r.temperature[a] = T[a] - kColdPlate;
  r.script = lg.script();
  r.engine_seconds = lg.engine_seconds();
  r.wall_seconds = MPI_Wtime() - t0;
  return r;
}

void write_heat_reference(const std::string& path, const HeatReference& r, const std::string& packing_file,
                          const std::string& snapshot_label, const HeatReferenceOptions& o) {
  AtomicOutput out(path);
  {
    h5::Handle file = h5::create_file(out.temp_path());
    h5::set_attr(file.id(), "format", kHeatReferenceFormat);
    h5::set_attr(file.id(), "format_version", int64_t{1});
    h5::Handle gg = h5::create_group(file.id(), "grains");
    h5::write(gg.id(), "id", r.id);
    h5::Handle g = h5::create_group(file.id(), "reference");
    h5::write(g.id(), "temperature", r.temperature);
    h5::write_unit(g.id(), "temperature", "K above the cold plate");
    h5::set_attr(g.id(), "heat_in", r.heat_in);
    h5::set_attr(g.id(), "heat_out", r.heat_out);
    h5::set_attr(g.id(), "heat_balance", r.balance);
    h5::set_attr(g.id(), "converged", static_cast<int64_t>(r.converged));
    h5::set_attr(g.id(), "steps", static_cast<int64_t>(r.steps));
    h5::set_attr(g.id(), "wall_seconds", r.wall_seconds);
    h5::set_attr(g.id(), "liggghts_seconds", r.engine_seconds);
    h5::set_attr(g.id(), "heat_capacity", r.heat_capacity);
    h5::set_attr(g.id(), "timestep", r.timestep);
    h5::set_attr(g.id(), "lambda_max", r.lambda_max);
    h5::set_attr(g.id(), "conductivity", o.conductivity);
    h5::set_attr(g.id(), "balance_tolerance", o.balance_tolerance);
    h5::set_attr(g.id(), "temperature_tolerance", o.temperature_tolerance);
    h5::set_attr(g.id(), "start", o.start);
    h5::set_attr(g.id(), "last_temperature_change", r.last_change);
    h5::set_attr(g.id(), "stability", o.stability);
    h5::set_attr(g.id(), "pair_contacts", static_cast<int64_t>(r.pair_contacts));
    h5::set_attr(g.id(), "bottom_contacts", static_cast<int64_t>(r.bottom_contacts));
    h5::set_attr(g.id(), "top_contacts", static_cast<int64_t>(r.top_contacts));
    h5::set_attr(g.id(), "mpi_ranks", static_cast<int64_t>(r.ranks));
    h5::set_attr(g.id(), "packing_file", packing_file);
    h5::set_attr(g.id(), "packing_snapshot", snapshot_label);
    h5::set_attr(g.id(), "liggghts_script", r.script);
    h5::set_attr(g.id(), "created", now_utc_iso());
  }
  out.commit();
}

HeatReference read_heat_reference(const std::string& path) {
  HeatReference r;
  const std::string fix = "give the file written by `packer heat-reference`, or run it again";
  h5::Handle file = h5::open_input(path, kHeatReferenceFormat, "heat reference file", fix);
  h5::Handle gg = h5::open_group(file.id(), "grains");
  if (h5::dims(gg.id(), "id").size() != 1) throw InputError(path, "/grains/id", "must be one-dimensional (N)", fix);
  r.id = h5::read_int64(gg.id(), "id");
  h5::Handle g = h5::open_group(file.id(), "reference");
  r.temperature = h5::read_rows(g.id(), "temperature", r.id.size(), 0);
  for (size_t a = 0; a < r.temperature.size(); ++a)
    if (!std::isfinite(r.temperature[a]))
      throw InputError(path, "/reference/temperature", "NaN or infinite (grain id " + std::to_string(r.id[a]) + ")", fix);
  r.heat_in = h5::get_double(g.id(), "heat_in").value_or(NAN);
  r.heat_out = h5::get_double(g.id(), "heat_out").value_or(NAN);
  r.balance = h5::get_double(g.id(), "heat_balance").value_or(NAN);
  r.converged = h5::get_int(g.id(), "converged").value_or(0) != 0;
  r.steps = h5::get_int(g.id(), "steps").value_or(0);
  r.wall_seconds = h5::get_double(g.id(), "wall_seconds").value_or(NAN);
  r.engine_seconds = h5::get_double(g.id(), "liggghts_seconds").value_or(NAN);
  r.heat_capacity = h5::get_double(g.id(), "heat_capacity").value_or(NAN);
  r.timestep = h5::get_double(g.id(), "timestep").value_or(NAN);
  r.lambda_max = h5::get_double(g.id(), "lambda_max").value_or(NAN);
  r.ranks = static_cast<int>(h5::get_int(g.id(), "mpi_ranks").value_or(1));
  for (const auto& [name, v] : {std::pair{"heat_in", r.heat_in}, {"heat_out", r.heat_out}})
    if (!std::isfinite(v)) throw InputError(path, std::string("/reference/") + name, "missing or not finite (W)", fix);
  return r;
}

HeatComparison compare_heat(const HeatReference& ref, const std::vector<int64_t>& id, const std::vector<double>& temperature,
                            double heat_in, double heat_out) {
  if (id != ref.id || temperature.size() != id.size())
    throw InputError("heat comparison", "grains/id", "the reference and the solve list different grains",
                     "run both on the same snapshot of the same packing");
  HeatComparison c;
  c.heat_in_error = std::abs(ref.heat_in - heat_in) / std::abs(heat_in);
  c.heat_out_error = std::abs(ref.heat_out - heat_out) / std::abs(heat_out);
  for (size_t a = 0; a < id.size(); ++a) {
    if (std::isnan(temperature[a])) {
      ++c.excluded;
      continue;
    }
    ++c.compared;
    const double e = std::abs(ref.temperature[a] - temperature[a]);
    if (!(e <= c.max_temperature_error)) {
      c.max_temperature_error = e;
      c.worst_id = id[a];
    }
  }
  return c;
}

}  // namespace gk
