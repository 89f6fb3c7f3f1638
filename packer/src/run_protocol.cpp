#include "gk/run_protocol.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <functional>
#include <limits>
#include <stdexcept>

#include "gk/liggghts_session.hpp"
#include "gk/liggghts_stl.hpp"
#include "gk/number_text.hpp"
#include "gk/pair.hpp"
#include "gk/run_checks.hpp"
#include "gk/run_order.hpp"

namespace gk {

long next_prime(long n) {
  auto prime = [](long v) {
    if (v < 2) return false;
    for (long d = 2; d * d <= v; ++d)
      if (v % d == 0) return false;
    return true;
  };
  while (!prime(n)) ++n;
  return n;
}

namespace {

constexpr double kG = 9.81;
constexpr int kChunk = 1000;  // steps between checks, progress lines and time-step checks
constexpr int kLoadStageChunks = 10;  // longest intermediate decade of the load-scaled stiffening

// What the controller sees after each chunk of steps.
struct Probe {
  double t = 0;          // simulated time in this stage, s
  double ke_ratio = 0;   // kinetic energy / (N m g d): 1 = every grain moving at ~sqrt(g d)
  double pressure = 0;   // top plate force / cross-section, Pa
  long steps = 0;
};

class Protocol {
 public:
  Protocol(const RunConfig& c, const std::string& dir, MPI_Comm comm)
      : c_(c), dir_(dir), comm_(comm), s_(comm, dir + "/liggghts.screen") {
    container_ = c.container;
    double m = 0, d = 0;
    for (size_t i = 0; i < c.radii.size(); ++i) {
      m += c.number_fractions[i] * c.material.density * sphere_volume(c.radii[i]);
      d += c.number_fractions[i] * 2 * c.radii[i];
    }
    ke_scale_ = c.count * m * kG * d;
    soft_dt_ = c.timestep_safety * rayleigh_time(c, c.soft_modulus);
    // Vibration needs a whole number of steps per period so that snapshots fall on the plate's rest position.
    steps_per_period_ = static_cast<long>(std::ceil(c.period() / soft_dt_));
    soft_dt_ = c.period() / steps_per_period_;
    stiff_dt_ = c.timestep_safety * rayleigh_time(c, c.stiff_modulus);
    if (s_.rank() == 0) {
      const double margin = 0.1 * c.r_max();
      write_plate_stl(dir_ + "/bottom.stl", container_, margin);
      write_plate_stl(dir_ + "/top.stl", container_, margin);
    }
    MPI_Barrier(comm);
  }

  RunResult run() {
    const double t0 = MPI_Wtime();
    insert();
    if (c_.stop_after >= Stage::Settle) settle_after_insert();
    if (c_.stop_after >= Stage::Compress) compress_loads();
    if (c_.stop_after >= Stage::Vibrate) vibrate();
    r_.script = s_.script();
    r_.times.assign(times_.begin(), times_.end());
    r_.wall_seconds = MPI_Wtime() - t0;
    r_.engine_seconds = s_.engine_seconds();
    r_.soft_timestep = soft_dt_;
    r_.stiff_timestep = stiff_dt_;
    return std::move(r_);
  }

 private:
  // ---- LIGGGHTS set-up -------------------------------------------------------------------
  void header(const std::string& data_file) {
    s_.command("atom_style granular");
    s_.command("atom_modify map array");
    // A periodic-box is LIGGGHTS `boundary p p f`: grains leave through one side face and
    // re-enter through the opposite one; the plates stay the only walls.
    s_.command(container_.periodic(0) ? "boundary p p f" : "boundary f f f");
    s_.command("newton off");
    s_.command("communicate single vel yes");
    s_.command("units si");
    s_.command("hard_particles yes");  // needed above 1 GPa
    // z is not split: a 1x1x2 split was slower in narrow containers.
    s_.command(c_.ranks_x > 0 ? fmt::format("processors {} * 1", c_.ranks_x) : "processors * * 1");
    if (data_file.empty()) {
      const double m = 2 * c_.r_max() + c_.amplitude;
      const Vec3 len = container_.lengths();
      const double xy = std::max(len[0], len[1]) / 2;
      // Periodic axes: the simulation box is the period itself.
      const Domain& d = container_;
      const double x0 = d.periodic(0) ? d.x_min : -xy - m, x1 = d.periodic(0) ? d.x_max : xy + m;
      const double y0 = d.periodic(1) ? d.y_min : -xy - m, y1 = d.periodic(1) ? d.y_max : xy + m;
      s_.command(fmt::format("region gk_domain block {:.10g} {:.10g} {:.10g} {:.10g} {:.10g} {:.10g} units box", x0, x1,
                             y0, y1, -m - c_.amplitude, domain_top()));
      s_.command("create_box 1 gk_domain");
    } else {
      s_.command("read_data " + data_file);
    }
    s_.command(fmt::format("neighbor {:.10g} bin", 0.4 * 2 * c_.r_min()));
    s_.command("neigh_modify delay 0");
    const auto& mat = c_.material;
    s_.command(fmt::format("fix gk_nu all property/global poissonsRatio peratomtype {:.10g}", mat.poisson_ratio));
    s_.command(fmt::format("fix gk_e all property/global coefficientRestitution peratomtypepair 1 {:.10g}", mat.restitution));
    s_.command(fmt::format("fix gk_mu all property/global coefficientFriction peratomtypepair 1 {:.10g}", mat.friction));
    set_modulus(c_.soft_modulus, soft_dt_);
    s_.command("pair_style gran model hertz tangential history");
    s_.command("pair_coeff * *");
    s_.command(fmt::format("fix gk_gravity all gravity {} vector 0 0 -1", kG));
    lateral_walls();
    s_.command(fmt::format("fix gk_bottom all mesh/surface file {}/bottom.stl type 1", dir_));
    s_.command("fix gk_nve all nve/sphere");
    s_.command("compute gk_ke all ke");
    s_.command("thermo_style custom step atoms c_gk_ke");
    s_.command(fmt::format("thermo {}", kChunk));
    s_.command("thermo_modify lost error");  // a grain escaping the container is a failure, not a warning
    has_top_ = false;
  }

  double domain_top() const {
    return std::max(c_.height, insertion_top()) + 10 * 2 * c_.r_max();
  }
  double insertion_bottom() const { return 1.1 * c_.r_max(); }
  // Inserted centres keep this far from the lateral wall.
  double insertion_margin() const { return 1.05 * c_.r_max(); }
  double insertion_top() const {
    // The insertion block keeps the margin from periodic faces too (insert/pack does not check
    // overlaps across them), so its area is the walled box's.
    const Domain& d = container_;
    const double m = insertion_margin();
    const double area = d.periodic(0) ? (d.x_max - d.x_min - 2 * m) * (d.y_max - d.y_min - 2 * m) : d.inner_cross_section(m);
    return insertion_bottom() + c_.count * c_.mean_grain_volume() / (c_.insertion_fraction * area) + 2 * c_.r_max();
  }

  void lateral_walls() {
    const std::string w = "wall/gran model hertz tangential history primitive type 1";
    const Domain& d = container_;
    if (d.is_cylinder()) {
      s_.command(fmt::format("fix gk_side all {} zcylinder {:.10g} 0 0", w, d.radius));
    } else if (!d.periodic(0)) {
      s_.command(fmt::format("fix gk_xlo all {} xplane {:.10g}", w, d.x_min));
      s_.command(fmt::format("fix gk_xhi all {} xplane {:.10g}", w, d.x_max));
      s_.command(fmt::format("fix gk_ylo all {} yplane {:.10g}", w, d.y_min));
      s_.command(fmt::format("fix gk_yhi all {} yplane {:.10g}", w, d.y_max));
    }
  }

  // One wall/gran fix for all meshes (compute wall/gran/local reads the last one).
  void mesh_walls(bool with_top) {
    if (walls_defined_) s_.command("unfix gk_walls");
    s_.command(std::string("fix gk_walls all wall/gran model hertz tangential history mesh n_meshes ") +
               (with_top ? "2 meshes gk_bottom gk_top" : "1 meshes gk_bottom"));
    walls_defined_ = true;
  }

  void set_modulus(double E, double dt) {
    s_.command(fmt::format("fix gk_E all property/global youngsModulus peratomtype {:.10g}", E));
    s_.command(fmt::format("timestep {:.12g}", dt));
    // Warn thresholds a little above the intended fraction; the controller enforces them.
    s_.command(fmt::format("fix gk_dt all check/timestep/gran {} {:.4g} 0.5", kChunk, c_.timestep_safety * 1.02));
    modulus_ = E;
    dt_ = dt;
  }

  // ---- controlled running -------------------------------------------------------------------
  Probe probe(double t, long steps) {
    Probe p;
    p.t = t;
    p.steps = steps;
    p.ke_ratio = s_.compute_scalar("gk_ke") / ke_scale_;
    if (has_top_) p.pressure = s_.fix_vector("gk_top", 2) / container_.cross_section();
    const double rayleigh = s_.fix_vector("gk_dt", 0), hertz = s_.fix_vector("gk_dt", 1);
    if (rayleigh > c_.timestep_safety * 1.02 || hertz > 0.5)
      throw std::runtime_error(fmt::format("time step {:.3g} s is {:.3g} of the Rayleigh time and {:.3g} of the Hertz time "
                                           "(fix check/timestep/gran); lower dem.timestep_safety",
                                           dt_, rayleigh, hertz));
    return p;
  }

  void progress(const std::string& stage, const Probe& p, double wall, double t_end, bool last) {
    if (s_.rank() != 0) return;
    const double now = MPI_Wtime();
    if (!last && now - last_print_ < 2.0) return;
    last_print_ = now;
    const double rate = wall > 0 ? p.steps / wall : 0;
    const double eta = rate > 0 ? (t_end - p.t) / dt_ / rate : 0;
    fmt::print("[{:<18}] t={:8.4f} s  KE/NmgD={:9.3e}  P={:10.4g} Pa  {:7.0f} steps/s  {} {:5.0f} s\n", stage, p.t,
               p.ke_ratio, p.pressure, rate, last ? "done" : "ETA<=", last ? wall : eta);
    std::fflush(stdout);
  }

  // Runs chunks until done(probe) or t_max of simulated time; returns the last probe.
  Probe advance(const std::string& stage, double t_max, const std::function<bool(const Probe&)>& done, StageTime* time) {
    const double w0 = MPI_Wtime();
    const long max_steps = static_cast<long>(std::llround(t_max / dt_));
    Probe p;
    long steps = 0;
    while (steps < max_steps) {
      const long n = std::min<long>(kChunk, max_steps - steps);
      s_.command(fmt::format("run {} post no", n));
      steps += n;
      p = probe(steps * dt_, steps);
      const bool finished = done(p);
      progress(stage, p, MPI_Wtime() - w0, t_max, finished || steps >= max_steps);
      if (finished) break;
    }
    if (time) {
      time->wall_seconds += MPI_Wtime() - w0;
      time->sim_seconds += steps * dt_;
      time->steps += steps;
    }
    return p;
  }

  // A deque keeps references to earlier stages valid while later ones are added.
  StageTime& stage_time(const std::string& name) {
    times_.push_back({name, 0, 0, 0});
    return times_.back();
  }

  Snapshot snapshot(const std::string& label, double sim_time, double z_top) {
    Snapshot s;
    s.label = label;
    s.sim_time = sim_time;
    s_.gather(s.id, s.position, s.radius);
    s.container = container_;
    // LIGGGHTS wraps atoms into a periodic box only when it re-neighbours: in between, a centre
    // may sit a little outside it (1.5 um past the y face in one 5000-grain run), which the
    // packing format refuses. Wrap it as the format wants (no-op without periodic axes).
    for (Vec3& p : s.position) p = s.container.wrap(p);
    double top = 0;
    for (size_t i = 0; i < s.size(); ++i) top = std::max(top, s.position[i][2] + s.radius[i]);
    s.container.z_top = z_top > 0 ? z_top : top;  // no plate: the free surface
    s.dem = {c_.material.name, modulus_, c_.material.poisson_ratio};
    return s;
  }

  void record(Snapshot s, double target, double ke_ratio, double pressure, double wall) {
    SnapshotFacts f;
    f.label = s.label;
    f.pressure = pressure;
    f.target_pressure = target;
    const OverlapStats o = overlap_stats(s);
    f.max_overlap = o.max_pair;
    f.mean_overlap = o.mean_pair;
    f.max_plate_overlap = o.max_plate;
    f.packing_fraction = container_packing_fraction(s);
    f.interior_packing_fraction = interior_packing_fraction(s, 2 * c_.r_max());
    f.ke_ratio = ke_ratio;
    f.youngs_modulus = s.dem.youngs_modulus;
    f.wall_seconds = wall;
    measure_order(s, f);
    // The same facts travel with the snapshot in the HDF5 file (dem/ attributes).
    s.dem.soft_youngs_modulus = c_.soft_modulus;
    s.dem.stiff_youngs_modulus = c_.stiff_modulus;
    s.dem.real_youngs_modulus = c_.material.youngs_modulus;
    s.dem.plate_pressure = pressure;
    s.dem.plate_force = pressure * container_.cross_section();
    s.dem.target_pressure = target;
    s.dem.max_overlap = o.max_pair;
    s.dem.mean_overlap = o.mean_pair;
    r_.facts.push_back(f);
    r_.packing.snapshots.push_back(std::move(s));
  }

  // S6 and phi_V of the snapshot by the structure stage's analysis, on rank 0 (every rank holds
  // the gathered grains), broadcast so that every rank takes the same stopping decision.
  void measure_order(const Snapshot& s, SnapshotFacts& f) {
    double v[6] = {0, 0, 0, 0, 0, 0};
    if (s_.rank() == 0) {
      const SnapshotOrder o = snapshot_order(s);
      v[0] = o.mean_s6, v[1] = o.mean_phi_v, v[2] = o.fraction_s6_ge_8, v[3] = o.ordered_fraction, v[4] = double(o.interior);
      v[5] = o.sem_s6;
      // Without interior grains the means are undefined: "-", never nan.
      fmt::print("[order {:<12}] mean interior S6 = {} (s.e. {}), S6 >= 8: {} %, S6 >= 10: {} %, phi_V = {} "
                 "({} interior grains; analysed in {:.2f} s)\n",
                 s.label, number_or_dash(o.mean_s6, "{:.3f}"), number_or_dash(o.sem_s6, "{:.3f}"),
                 number_or_dash(100 * o.fraction_s6_ge_8, "{:.1f}"), number_or_dash(100 * o.ordered_fraction, "{:.1f}"),
                 number_or_dash(o.mean_phi_v, "{:.4f}"), o.interior, o.seconds);
      std::fflush(stdout);
    }
    MPI_Bcast(v, 6, MPI_DOUBLE, 0, comm_);
    f.mean_s6 = v[0], f.mean_phi_v = v[1], f.fraction_s6_ge_8 = v[2], f.ordered_fraction = v[3];
    f.interior_grains = size_t(v[4]);
    f.sem_s6 = v[5];
    f.s6_change = std::numeric_limits<double>::quiet_NaN();
  }

  // ---- stages ----------------------------------------------------------------------------------
  void insert() {
    StageTime& time = stage_time("insert");
    const double w0 = MPI_Wtime();
    s_.comment(fmt::format("granular-keff packer run: {} grains of {} in a {} (seed {})", c_.count, c_.material.name,
                           container_.kind_name(), c_.seed));
    header("");
    mesh_walls(false);
    const Domain& d = container_;
    const double m = insertion_margin();
    if (d.is_cylinder())
      s_.command(fmt::format("region gk_ins cylinder z 0 0 {:.10g} {:.10g} {:.10g} units box", d.radius - m,
                             insertion_bottom(), insertion_top()));
    else
      s_.command(fmt::format("region gk_ins block {:.10g} {:.10g} {:.10g} {:.10g} {:.10g} {:.10g} units box",
                             d.x_min + m, d.x_max - m, d.y_min + m, d.y_max - m, insertion_bottom(), insertion_top()));
    // LIGGGHTS distributes by mass fraction: convert the configured number fractions.
    double mass_total = 0;
    for (size_t i = 0; i < c_.radii.size(); ++i) mass_total += c_.number_fractions[i] * std::pow(c_.radii[i], 3);
    std::string dist = fmt::format("fix gk_pdd all particledistribution/discrete {} {}", seed(1), c_.radii.size());
    for (size_t i = 0; i < c_.radii.size(); ++i) {
      s_.command(fmt::format("fix gk_pts{} all particletemplate/sphere {} atom_type 1 density constant {:.10g} radius constant {:.10g}",
                             i, seed(10 + static_cast<long>(i)), c_.material.density, c_.radii[i]));
      dist += fmt::format(" gk_pts{} {:.12g}", i, c_.number_fractions[i] * std::pow(c_.radii[i], 3) / mass_total);
    }
    s_.command(dist);
    s_.command(fmt::format("fix gk_ins all insert/pack seed {} distributiontemplate gk_pdd vel constant 0 0 {:.10g} "
                           "insert_every once overlapcheck yes all_in yes particles_in_region {} region gk_ins ntry_mc 10000",
                           seed(2), -c_.insertion_velocity, c_.count));
    s_.command("run 1");
    s_.command("unfix gk_ins");
    const int n = s_.natoms();
    if (n != c_.count)
      throw std::runtime_error(fmt::format("fix insert/pack placed {} of {} grains; lower dem.insertion_volume_fraction "
                                           "(now {}) so they fit in the insertion region",
                                           n, c_.count, c_.insertion_fraction));
    time.wall_seconds = MPI_Wtime() - w0;
    time.steps = 1;
    time.sim_seconds = dt_;
    t_settled_ = dt_;
    if (c_.stop_after == Stage::Insert) record(snapshot("inserted", dt_, 0), 0, 0, 0, 0);
  }

  long seed(long k) const { return next_prime(10007 + 100003 * (c_.seed % 10000) + 1009 * k); }

  void settle_after_insert() {
    StageTime& time = stage_time("settle");
    // Wait at least the free-fall time from the top of the insertion region.
    const double t_fall = std::sqrt(2 * insertion_top() / kG) + 0.05;
    const Probe p = settle("settle", t_fall, &time);
    t_settled_ += p.t;
    s_.command(fmt::format("write_data {}/settled.data", dir_));
    record(snapshot("settled", t_settled_, 0), 0, p.ke_ratio, 0, time.wall_seconds);
  }

  Probe settle(const std::string& stage, double t_min, StageTime* time) {
    const Probe p = advance(stage, c_.settle_max_time, [&](const Probe& q) { return q.t >= t_min && q.ke_ratio < c_.settle_ke_ratio; },
                            time);
    if (p.ke_ratio >= c_.settle_ke_ratio)
      throw std::runtime_error(fmt::format("{}: kinetic energy ratio {:.3g} still above settle.ke_ratio {:.3g} after "
                                           "settle.max_time = {} s; raise settle.max_time",
                                           stage, p.ke_ratio, c_.settle_ke_ratio, c_.settle_max_time));
    return p;
  }

  void compress_loads() {
    std::vector<double> loads = c_.sweep;
    loads.push_back(c_.target_pressure);
    for (double p : loads) {
      const std::string label = p == c_.target_pressure ? "compressed" : fmt::format("loaded_{:g}Pa", p);
      restart_from(dir_ + "/settled.data", false);
      compress_copy(label, p, t_settled_, false);
    }
  }

  void restart_from(const std::string& data, bool vibrating) {
    s_.clear();
    walls_defined_ = false;
    header(data);
    if (vibrating)
      s_.command(fmt::format("fix gk_vib all move/mesh mesh gk_bottom wiggle amplitude 0 0 {:.10g} period {:.12g}",
                             c_.amplitude, c_.period()));
    mesh_walls(false);
  }

  // The state in the instance is brought to rest, stiffened and pressed to `target` by the servo
  // plate; the result is a snapshot. The instance is used up (restart_from afterwards).
  void compress_copy(const std::string& label, double target, double state_time, bool vibrating) {
    StageTime& time = stage_time("compress " + label);
    const double w0 = MPI_Wtime();
    if (vibrating) {
      s_.command("unfix gk_vib");
      settle("settle " + label, 0, &time);
    }
    // Load-scaled stiffening: the plate is placed and pressed at the soft modulus, then the
    // modulus rises in decades with the target scaled by E / E_stiff. Hertz overlaps go as
    // (P/E)^(2/3), so every decade holds the same overlaps and the plate hardly moves: the
    // plate's travel and the bed's rearrangement happen at the soft time step (100x larger
    // than the stiff one) and the stiff stage only rings down. Jumps of 10x, not 1000x: a big
    // jump throws grains out.
    s_.command("velocity all set 0 0 0");
    // Start the plate just above the highest grain: from the container top it would take far
    // longer to arrive than the compression itself.
    std::vector<int64_t> id;
    std::vector<Vec3> pos;
    std::vector<double> rad;
    s_.gather(id, pos, rad);
    double top = 0;
    for (size_t i = 0; i < pos.size(); ++i) top = std::max(top, pos[i][2] + rad[i]);
    top += 0.02 * 2 * c_.r_max();
    const auto scaled_target = [&](double E) { return target * std::min(1.0, E / c_.stiff_modulus); };  // Pa
    const double area = container_.cross_section();
    s_.command(fmt::format("fix gk_top all mesh/surface/stress/servo file {}/top.stl type 1 move 0 0 {:.10g} com 0 0 {:.10g} "
                           "ctrlPV force axis 0 0 -1 target_val {:.10g} vel_max {:.10g} kp {:.10g}",
                           dir_, top, top, scaled_target(modulus_) * area, c_.plate_vel_max, c_.servo_kp));
    has_top_ = true;
    mesh_walls(true);
    std::vector<double> moduli;
    for (double E = modulus_; E < c_.stiff_modulus; E *= 10) moduli.push_back(E);
    moduli.push_back(c_.stiff_modulus);
    Probe p;
    int good = 0;
    for (size_t k = 0; k < moduli.size(); ++k) {
      const double E = moduli[k];
      const bool last = k + 1 == moduli.size();
      if (E != modulus_) set_modulus(E, last ? stiff_dt_ : c_.timestep_safety * rayleigh_time(c_, E));
      const double p_target = scaled_target(E);
      s_.command(fmt::format("fix_modify gk_top target_val {:.10g}", p_target * area));
      good = 0;
      // A scaled target below the bed's own weight is not held by the servo (it chatters): such
      // decades only pass the state on, so they get at most kLoadStageChunks checks.
      const double t_max = last ? c_.compress_max_time : std::min(c_.compress_max_time, kLoadStageChunks * kChunk * dt_);
      p = advance(fmt::format("{} E={:.2g}", last ? "compress" : "load", E), t_max, [&](const Probe& q) {
        const bool ok = std::abs(q.pressure - p_target) <= c_.pressure_tolerance * p_target && q.ke_ratio < c_.compress_ke_ratio;
        good = ok ? good + 1 : 0;
        return good >= 3;  // held within tolerance and at rest for three checks in a row
      }, &time);
    }
    if (good < 3)
      throw std::runtime_error(fmt::format("{}: plate pressure {:.4g} Pa (target {:.4g}, tolerance {}) and kinetic energy "
                                           "ratio {:.3g} not settled after compress.max_time = {} s; raise compress.max_time",
                                           label, p.pressure, target, c_.pressure_tolerance, p.ke_ratio, c_.compress_max_time));
    const double z_plate = s_.fix_vector("gk_top", 8);
    Snapshot snap = snapshot(label, state_time, z_plate);
    record(std::move(snap), target, p.ke_ratio, p.pressure, MPI_Wtime() - w0);
    (void)time;
  }

  void vibrate() {
    StageTime& vib_time = stage_time("vibrate");
    double t_done = 0;
    long periods_done = 0;
    std::string state = dir_ + "/settled.data";
    for (size_t k = 0; k < c_.durations.size(); ++k) {
      restart_from(state, true);
      // Whole periods: the bottom plate is then at its rest position and the wiggle restarts in phase.
      const long periods = std::max<long>(1, std::llround(c_.durations[k] * c_.frequency));
      const double t_run = (periods - periods_done) * c_.period();
      const double t_end = periods * c_.period();
      const std::string label = fmt::format("vibrated_{:.2f}s", t_end);
      advance("vibrate", t_run, [](const Probe&) { return false; }, &vib_time);
      periods_done = periods;
      t_done = t_end;
      state = fmt::format("{}/vibrated_{:03d}.data", dir_, k);
      s_.command("write_data " + state);
      compress_copy(label, c_.target_pressure, t_done, true);
      if (k == 0) continue;
      SnapshotFacts& now = r_.facts.back();
      const SnapshotFacts& before = r_.facts[r_.facts.size() - 2];
      now.s6_change = relative_change(before.mean_s6, now.mean_s6);
      if (!c_.until_steady) continue;
      std::vector<double> series;  // mean S6 of the vibrated snapshots, one doubling apart
      for (const SnapshotFacts& f : r_.facts)
        if (f.label.rfind("vibrated_", 0) == 0) series.push_back(f.mean_s6);
      const SteadyBy by = s6_quasi_equilibrium(series, c_.s6_tolerance);
      const bool steady = by != SteadyBy::NotYet;
      const bool flat = s6_steady(before.mean_s6, now.mean_s6, c_.s6_tolerance);
      if (s_.rank() == 0)
        fmt::print("[vibrate rule      ] S6 {} -> {} from {} to {}: change {} % ({} {:.0f} %){}\n",
                   number_or_dash(before.mean_s6, "{:.3f}"), number_or_dash(now.mean_s6, "{:.3f}"), before.label, label,
                   number_or_dash(100 * now.s6_change, "{:.1f}"), flat ? "below" : "not below", 100 * c_.s6_tolerance,
                   by == SteadyBy::Ordered ? fmt::format(" at S6 >= {:g}: quasi-equilibrium, vibration stops", kOrderedMeanS6)
                   : by == SteadyBy::TwoDoublings
                       ? ": the second doubling in a row, quasi-equilibrium, vibration stops"
                   : flat ? fmt::format(": one flat doubling below S6 {:g} may be an induction period, vibration goes on",
                                        kOrderedMeanS6)
                          : std::string());
      if (steady) {
        r_.vibration_stop = "steady";
        return;
      }
    }
    r_.vibration_stop = c_.until_steady ? "cap" : "durations";
    if (c_.until_steady && s_.rank() == 0)
      fmt::print("[vibrate rule      ] vibrate.max_duration = {} s reached before quasi-equilibrium (S6 changing by less "
                 "than {:.0f} % over a doubling at S6 >= {:g}, or over two doublings in a row)\n",
                 c_.max_duration, 100 * c_.s6_tolerance, kOrderedMeanS6);
  }

  const RunConfig& c_;
  std::string dir_;
  MPI_Comm comm_;
  LiggghtsSession s_;
  Domain container_;
  RunResult r_;
  std::deque<StageTime> times_;
  double ke_scale_ = 1, soft_dt_ = 0, stiff_dt_ = 0, dt_ = 0, modulus_ = 0;
  long steps_per_period_ = 1;
  double t_settled_ = 0, last_print_ = 0;
  bool has_top_ = false, walls_defined_ = false;
};

}  // namespace

RunResult run_protocol(const RunConfig& c, const std::string& work_dir, MPI_Comm comm) {
  Protocol p(c, work_dir, comm);
  return p.run();
}

}  // namespace gk
