// `packer cell`: insert grains into a fully periodic box at a low solid fraction, shrink the box
// (fix deform, affine remap) until the mean pair overlap reaches the target, let the grains come
// to rest at that box, and repeat while resting relaxed the overlaps below half the target.
#include "gk/periodic_cell.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>

#include "gk/error.hpp"
#include "gk/liggghts_session.hpp"
#include "gk/overlap.hpp"
#include "gk/pair.hpp"
#include "gk/run_config.hpp"
#include "gk/run_protocol.hpp"

namespace gk {

namespace {

constexpr int kChunk = 200;           // steps between overlap checks (a cell has tens of grains)
constexpr double kTimestepShare = 0.2;  // of the Rayleigh time
constexpr double kRestKe = 1e-4;      // rest: mean grain speed below 1 % of the compression speed
constexpr double kRestMaxTime = 2.0;  // s per rest
// Viscous drag (fix viscous) with relaxation time m / gamma: far longer than a collision
// (~1e-4 s), far shorter than the compression (1 / strain rate): it drains the kinetic energy
// that collisions at a soft modulus would otherwise turn into transient overlaps of the
// target's size, so the compression is quasi-static and a rest does not unjam the bed.
constexpr double kDragTime = 0.02;  // s

}  // namespace

void validate_cell_spec(const PeriodicCellSpec& c) {
  const std::string src = "packer cell";
  if (c.count < 2 || c.count > 1000) throw InputError(src, "--count", fmt::format("{} grains", c.count), "use 2 ... 1000");
  if (!(c.radius > 0) || !std::isfinite(c.radius)) throw InputError(src, "--radius", "must be positive", "e.g. 1e-3");
  if (!(c.spread >= 0 && c.spread < 0.5)) throw InputError(src, "--spread", "must be in [0, 0.5)", "e.g. 0.05");
  if (!(c.friction >= 0) || !std::isfinite(c.friction)) throw InputError(src, "--friction", "must be >= 0", "e.g. 0.3");
  if (!(c.restitution > 0 && c.restitution <= 1)) throw InputError(src, "--restitution", "must be in (0, 1]", "e.g. 0.5");
  if (!(c.youngs_modulus > 0) || !std::isfinite(c.youngs_modulus))
    throw InputError(src, "--youngs-modulus", "must be positive", "e.g. 5e6");
  if (!(c.poisson >= 0 && c.poisson < 0.5)) throw InputError(src, "--poisson", "must be in [0, 0.5)", "e.g. 0.24");
  if (!(c.density > 0) || !std::isfinite(c.density)) throw InputError(src, "--density", "must be positive", "e.g. 2500");
  if (!(c.target_overlap > 0 && c.target_overlap < 0.05))
    throw InputError(src, "--overlap", "the mean overlap / diameter must be in (0, 0.05)", "e.g. 1e-3");
  if (!(c.start_fraction > 0 && c.start_fraction <= 0.3))
    throw InputError(src, "--start-fraction", "must be in (0, 0.3] (insert/pack needs room)", "e.g. 0.05");
  if (!(c.strain_rate > 0) || !std::isfinite(c.strain_rate))
    throw InputError(src, "--strain-rate", "must be positive", "e.g. 0.2");
  if (!(c.max_time > 0) || !std::isfinite(c.max_time)) throw InputError(src, "--max-time", "must be positive", "e.g. 60");
}

namespace {

class CellProtocol {
 public:
  CellProtocol(const PeriodicCellSpec& c, const std::string& dir, MPI_Comm comm)
      : c_(c), s_(comm, dir + "/liggghts.screen") {
    radii_ = c.spread > 0 ? std::vector<double>{c.radius * (1 - c.spread), c.radius, c.radius * (1 + c.spread)}
                          : std::vector<double>{c.radius};
    double v = 0, m = 0;
    for (double r : radii_) v += sphere_volume(r) / radii_.size();
    m = c.density * v;
    mass_ = m;
    edge_ = std::cbrt(c.count * v / c.start_fraction);
    dt_ = kTimestepShare * rayleigh_time(radii_.front(), c.density, c.poisson, c.youngs_modulus);
    // Kinetic energy of every grain moving at the box face's compression speed.
    ke_scale_ = c.count * 0.5 * m * std::pow(c.strain_rate * edge_, 2);
  }

  PeriodicCellResult run() {
    const double w0 = MPI_Wtime();
    set_up();
    insert();
    for (;;) {
      ++r_.compressions;
      compress();
      rest();
      if (stats_.mean_pair >= 0.5 * c_.target_overlap) break;
      if (s_.rank() == 0)
        fmt::print("[cell] resting relaxed the mean overlap to {:.3g} of the diameter (target {:.3g}): compressing again\n",
                   stats_.mean_pair, c_.target_overlap);
    }
    r_.snapshot = current("jammed");
    r_.snapshot.dem = {c_.material, c_.youngs_modulus, c_.poisson};
    r_.snapshot.dem.overlaps = "geometric";  // the target's overlaps, not a load's: nothing to rescale
    r_.snapshot.dem.max_overlap = stats_.max_pair;
    r_.snapshot.dem.mean_overlap = stats_.mean_pair;
    r_.packing_fraction = container_packing_fraction(r_.snapshot);
    r_.mean_overlap = stats_.mean_pair;
    r_.max_overlap = stats_.max_pair;
    r_.coordination = 2.0 * stats_.contacts / c_.count;
    r_.script = s_.script();
    r_.sim_seconds = steps_ * dt_;
    r_.steps = steps_;
    r_.wall_seconds = MPI_Wtime() - w0;
    return r_;
  }

 private:
  void set_up() {
    s_.comment(fmt::format("granular-keff packer cell: {} grains, fully periodic, friction {}, seed {}", c_.count,
                           c_.friction, c_.seed));
    s_.command("atom_style granular");
    s_.command("atom_modify map array");
    s_.command("boundary p p p");
    s_.command("newton off");
    s_.command("communicate single vel yes");
    s_.command("units si");
    s_.command(fmt::format("region gk_domain block 0 {0:.12g} 0 {0:.12g} 0 {0:.12g} units box", edge_));
    s_.command("create_box 1 gk_domain");
    s_.command(fmt::format("neighbor {:.10g} bin", 0.4 * 2 * radii_.front()));
    s_.command("neigh_modify delay 0");
    s_.command(fmt::format("fix gk_nu all property/global poissonsRatio peratomtype {:.10g}", c_.poisson));
    s_.command(fmt::format("fix gk_e all property/global coefficientRestitution peratomtypepair 1 {:.10g}", c_.restitution));
    s_.command(fmt::format("fix gk_mu all property/global coefficientFriction peratomtypepair 1 {:.10g}", c_.friction));
    s_.command(fmt::format("fix gk_E all property/global youngsModulus peratomtype {:.10g}", c_.youngs_modulus));
    s_.command(fmt::format("timestep {:.12g}", dt_));
    s_.command(fmt::format("fix gk_dt all check/timestep/gran {} {:.4g} 0.5", kChunk, kTimestepShare * 1.02));
    s_.command("pair_style gran model hertz tangential history");
    s_.command("pair_coeff * *");
    s_.command("fix gk_nve all nve/sphere");
    s_.command(fmt::format("fix gk_drag all viscous {:.10g}", mass_ / kDragTime));
    s_.command("compute gk_ke all ke");
    s_.command("thermo_style custom step atoms c_gk_ke vol");
    s_.command(fmt::format("thermo {}", kChunk));
    s_.command("thermo_modify lost error");
  }

  long seed(long k) const { return next_prime(10007 + 100003 * (c_.seed % 10000) + 1009 * k); }

  void insert() {
    // insert/pack does not look across periodic faces: the region keeps a radius from them.
    const double m = 1.05 * radii_.back();
    s_.command(fmt::format("region gk_ins block {0:.12g} {1:.12g} {0:.12g} {1:.12g} {0:.12g} {1:.12g} units box", m,
                           edge_ - m));
    double mass_total = 0;
    for (double r : radii_) mass_total += r * r * r;
    std::string dist = fmt::format("fix gk_pdd all particledistribution/discrete {} {}", seed(1), radii_.size());
    for (size_t i = 0; i < radii_.size(); ++i) {
      s_.command(fmt::format("fix gk_pts{} all particletemplate/sphere {} atom_type 1 density constant {:.10g} radius "
                             "constant {:.12g}",
                             i, seed(10 + long(i)), c_.density, radii_[i]));
      // Equal numbers of each size: LIGGGHTS distributes by mass.
      dist += fmt::format(" gk_pts{} {:.12g}", i, std::pow(radii_[i], 3) / mass_total);
    }
    s_.command(dist);
    s_.command(fmt::format("fix gk_ins all insert/pack seed {} distributiontemplate gk_pdd vel constant 0 0 0 "
                           "insert_every once overlapcheck yes all_in yes particles_in_region {} region gk_ins ntry_mc 10000",
                           seed(2), c_.count));
    s_.command("run 1");
    s_.command("unfix gk_ins");
    ++steps_;
    if (s_.natoms() != c_.count)
      throw std::runtime_error(fmt::format("fix insert/pack placed {} of {} grains; lower --start-fraction (now {})",
                                           s_.natoms(), c_.count, c_.start_fraction));
  }

  Snapshot current(const std::string& label) {
    Snapshot s;
    s.label = label;
    s.sim_time = steps_ * dt_;
    s_.gather(s.id, s.position, s.radius);
    const Vec3 lo = s_.box_lo(), hi = s_.box_hi();
    s.container = Domain::periodic_box(lo[0], hi[0], lo[1], hi[1], lo[2], hi[2]);
    for (Vec3& p : s.position) p = s.container.wrap(p);
    return s;
  }

  void check_time() const {
    if (steps_ * dt_ > c_.max_time)
      throw std::runtime_error(fmt::format("packer cell: {} s of simulated time without a bed at rest holding the "
                                           "mean overlap {:.3g} (now {:.3g}); raise --max-time or --strain-rate",
                                           c_.max_time, c_.target_overlap, stats_.mean_pair));
  }

  void chunk() {
    s_.command(fmt::format("run {} post no", kChunk));
    steps_ += kChunk;
    const double rayleigh = s_.fix_vector("gk_dt", 0), hertz = s_.fix_vector("gk_dt", 1);
    if (rayleigh > kTimestepShare * 1.02 || hertz > 0.5)
      throw std::runtime_error(fmt::format("packer cell: time step {:.3g} s is {:.3g} of the Rayleigh time and {:.3g} "
                                           "of the Hertz time; lower --overlap",
                                           dt_, rayleigh, hertz));
    const Snapshot s = current("");
    stats_ = overlap_stats(s);
    phi_ = container_packing_fraction(s);
    ke_ratio_ = s_.compute_scalar("gk_ke") / ke_scale_;
    check_time();
  }

  void progress(const char* stage, bool last) {
    if (s_.rank() != 0) return;
    const double now = MPI_Wtime();
    if (!last && now - last_print_ < 2.0) return;
    last_print_ = now;
    fmt::print("[cell {:<8}] t={:7.3f} s  phi={:.4f}  contacts/grain={:5.2f}  mean overlap/d={:9.3e} (target {:.3g})  "
               "KE ratio={:9.3e}{}\n",
               stage, steps_ * dt_, phi_, 2.0 * stats_.contacts / c_.count, stats_.mean_pair, c_.target_overlap,
               ke_ratio_, last ? "  done" : "");
    std::fflush(stdout);
  }

  void compress() {
    s_.command(fmt::format("fix gk_deform all deform 1 x trate {0:.10g} y trate {0:.10g} z trate {0:.10g} remap x",
                           -c_.strain_rate));
    do {
      chunk();
      progress("compress", false);
    } while (stats_.mean_pair < c_.target_overlap);
    progress("compress", true);
    s_.command("unfix gk_deform");
  }

  void rest() {
    const long start = steps_;
    do {
      chunk();
      progress("rest", false);
    } while (ke_ratio_ > kRestKe && (steps_ - start) * dt_ < kRestMaxTime);
    progress("rest", true);
  }

  const PeriodicCellSpec& c_;
  LiggghtsSession s_;
  std::vector<double> radii_;
  double edge_ = 0, mass_ = 0, dt_ = 0, ke_scale_ = 1, phi_ = 0, ke_ratio_ = 0, last_print_ = 0;
  long steps_ = 0;
  OverlapStats stats_;
  PeriodicCellResult r_;
};

}  // namespace

PeriodicCellResult run_periodic_cell(const PeriodicCellSpec& spec, const std::string& work_dir, MPI_Comm comm) {
  validate_cell_spec(spec);
  CellProtocol p(spec, work_dir, comm);
  return p.run();
}

}  // namespace gk
