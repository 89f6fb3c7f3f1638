// partitioned-bob: each pair owns the gas of the radical face it shares (no gas counted twice,
// the corner gas included), crossed by axial flux tubes; the neck and near-gap field of the
// FEM unit (thermal chi-table) is added where the tubes cannot see it; the grains' solid is
// shared between their faces so that the network is exact to first order in alpha - 1.
// Equations P1-P5 of docs/thermal-model.md ("partitioned-bob").
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <unordered_map>

#include "gk/bob_formulas.hpp"
#include "gk/chi_provider.hpp"
#include "gk/conductance_model.hpp"
#include "gk/error.hpp"
#include "gk/face_tubes.hpp"
#include "gk/voronoi.hpp"
#include "gk/pair.hpp"
#include "gk/unit_table.hpp"
#include "gk/vec3.hpp"

namespace gk {

namespace {

// One face with the geometry the formulas need, seen from grain i towards the other site.
struct FaceGeometry {
  face::Polygon polygon;
  face::TubeSides sides;
  double area = 0;
  Vec3 direction{0, 0, 0};  // unit vector from grain i to the other site
};

uint64_t pair_key(uint32_t a, uint32_t b) {
  return (uint64_t(std::min(a, b)) << 32) | std::max(a, b);
}

class PartitionedBobModel : public ConductanceModel {
 public:
  PartitionedBobModel(const ThermalConfig& cfg, const Snapshot& s, const HertzRescaling& rescaling)
      : cfg_(cfg), rescaling_(rescaling), domain_(s.container), position_(s.position), vacuum_(cfg.gas.is_vacuum()), table_(cfg.unit_table, "model.unit_table", false),
        gamma_(vacuum_ ? 0.0 : bob::gamma_coefficient(cfg.material.molar_mass, cfg.gas.molar_mass)) {
    build_faces(s);
    unit_excess_contact_ = tabulate_unit_excess(true);
    unit_excess_gap_ = tabulate_unit_excess(false);
  }

  std::string name() const override { return model_choices().name(ModelKind::PartitionedBob); }
  // Every pair with a face is a unit: look as far as radical neighbours reach (in a vacuum
  // only touching pairs conduct).
  double gap_reach(double configured_cutoff) const override {
    return vacuum_ ? 0.0 : std::max(configured_cutoff, kFaceReach);
  }

  std::vector<double> conductances(const std::vector<ContactUnit>& units, double pressure, ModelStats& stats,
                                   const UnitProperties* props) const override {
    std::vector<double> g(units.size(), 0.0);
    // Each face's quadrature nodes are cached for the one unit that owns it (the first to claim it;
    // a lattice or packing has one unit per face, and any other claimant computes them afresh).
    std::vector<int> face_of(units.size());
    std::vector<char> used(faces_.size(), 0), owner(units.size(), 0);
    for (size_t u = 0; u < units.size(); ++u) {
      face_of[u] = find_face(units[u]);
      if (face_of[u] >= 0 && !used[size_t(face_of[u])]) used[size_t(face_of[u])] = owner[u] = 1;
    }
    std::vector<double> alpha(units.size(), 0.0);  // summed in order after the loop: the same bits every run
    size_t without_face = 0;
    bool failed = false;
    // Units are independent (each writes its g and its own face's cache): two cores halve the
    // face integrals, the model's cost (issue 19).
#pragma omp parallel for reduction(+ : without_face) reduction(|| : failed) schedule(dynamic, 256) if (units.size() > 2000)
    for (size_t u = 0; u < units.size(); ++u) {
      const ContactUnit& c = units[u];
      const int f = face_of[u];
      if (f < 0) {
        ++without_face;  // no shared face: its gas belongs to other pairs
        continue;
      }
      const FaceGeometry& fg = faces_[size_t(f)];
      const double r_cont = neck_radius(c);
      const double k_s = props ? props->k_s[u] : cfg_.material.k_s;
      const double k_g = vacuum_ ? 0.0
                                 : unit_gas_conductivity(cfg_, gamma_, c, r_cont, pressure, props ? props->k_g[u] : cfg_.k_gas(),
                                                         props ? props->temperature[u] : cfg_.temperature);
      if (!vacuum_) alpha[u] = k_s / k_g;
      // A plate unit is half of the pair of the grain and its mirror image (the plate is the
      // face plane, at the unit's temperature): twice that pair's conductance.
      const double c_share = c.is_wall() ? solid_share_[size_t(c.i)]
                                         : 0.5 * (solid_share_[size_t(c.i)] + solid_share_[size_t(c.j)]);
      const double r_unit = c.is_wall() ? c.r_i : c.r_eff();
      const double gap_unit = c.is_wall() ? 2 * c.gap() : c.gap();
      const face::TubeSides sides = relaxed(fg.sides, c, r_cont);
      FaceNodes scratch;
      FaceNodes& nodes = owner[u] ? node_cache_[size_t(f)] : scratch;
      if (!nodes.ready) nodes = tabulate_nodes(fg, sides, r_unit);
      const double h =
          pair_conductance(fg, sides, nodes, k_s, k_g, c_share, r_unit, c.is_contact(), r_cont, gap_unit);
      g[u] = c.is_wall() ? 2 * h : h;
      if (!(g[u] >= 0) || !std::isfinite(g[u])) failed = true;
    }
    double sum_alpha = 0;
    for (double a : alpha) sum_alpha += a;
    if (failed)
      for (size_t u = 0; u < units.size(); ++u)
        if (!(g[u] >= 0) || !std::isfinite(g[u]))
          throw std::runtime_error("partitioned-bob: conductance " + std::to_string(g[u]) + " of unit " +
                                   std::to_string(units[u].i) + "-" + std::to_string(units[u].j));
    double area = 0, area_unused = 0;
    for (size_t k = 0; k < faces_.size(); ++k) {
      area += faces_[k].area;
      if (!used[k]) area_unused += faces_[k].area;
    }
    stats.has_gas = !vacuum_;
    stats.mean_alpha = vacuum_ || units.size() == without_face ? 0 : sum_alpha / double(units.size() - without_face);
    stats.mean_chi = 0;
    stats.units_with_cylinders = 0;
    stats.contact_radius_factor = 1;
    stats.note = "partitioned-bob: " + std::to_string(faces_.size()) + " radical faces, " +
                 std::to_string(without_face) + " units without a face (no conductance), " +
                 fmt::format("{:.2g} %", area > 0 ? 100 * area_unused / area : 0.0) + " of the face area beyond the units (no conductance), unit table " +
                 table_.path() + (vacuum_ ? ", vacuum" : cfg_.smoluchowski ? ", smoluchowski on" : ", smoluchowski off");
    return g;
  }

 private:
  // Radical neighbours in a packing lie within about one radius of each other's surface;
  // the faces beyond are counted in the note (their gas is left out).
  static constexpr double kFaceReach = 1.0;
  // Faces below this share of r_i r_j are where four or more cells meet along an edge (cubic
  // lattices): round-off slivers, no face.
  static constexpr double kSliverArea = 1e-8;

  // The neck radius a of a contacting unit: as modified-bob takes it, except that geometric
  // overlaps (a lattice) give the lens, the geometry itself, whatever contact_radius says.
  double neck_radius(const ContactUnit& c) const {
    return unit_contact_radius(c, cfg_.contact_radius == ContactRadius::Lens || rescaling_.geometric, rescaling_.factor);
  }

  // The face's tubes with the two spheres moved apart along the line of centres until their
  // lens is the neck radius a (a soft DEM's overlap overstates the real one): each side then
  // reaches its face plane at d = sqrt(r^2 - a^2). Unchanged for gaps and lens necks.
  static face::TubeSides relaxed(const face::TubeSides& t, const ContactUnit& c, double a) {
    if (!c.is_contact()) return t;
    face::TubeSides out = t;
    out.d_i = std::max(t.d_i, std::sqrt(std::max(0.0, t.r_i * t.r_i - a * a)));
    out.d_j = std::max(t.d_j, std::sqrt(std::max(0.0, t.r_j * t.r_j - a * a)));
    return out;
  }

  // A face's quadrature (P1-P3), geometry alone and so the same at every pressure: below the
  // larger radius R each node's gas share of the tube, gamma = gas length / D, and its weights in
  // the face integral (w L(rho)) and in the disc's (w 2 pi rho); the nodes inside the disc of
  // radius r_unit come first. Beyond R both sides are gas (f = k_g / D, no excess): the face
  // there needs only its area. Stored as float (the integrals keep ~1e-7).
  struct FaceNodes {
    bool ready = false;
    std::vector<float> gas_share, face_weight;
    size_t inner = 0;                 // nodes [0, inner): on the disc inside the face, disc weight = face weight
    std::vector<float> disc_weight;   // of the next nodes, those still inside the disc
    double face_in_disc = 0;  // the face's area inside the disc
    double face_beyond = 0;   // the face's area beyond R
  };

  // `t`: the face's tube sides, relaxed to the unit's neck.
  static FaceNodes tabulate_nodes(const FaceGeometry& fg, const face::TubeSides& t, double r_unit) {
    FaceNodes nodes;
    auto gas_share = [&](double rho) { return float(face::tube_gas_share(t, rho)); };
    const double neck = t.d_i < t.r_i ? std::sqrt(t.r_i * t.r_i - t.d_i * t.d_i) : 0.0;
    const double inner = std::min(fg.polygon.inradius, r_unit);
    const double outer = fg.polygon.outradius, R = std::max(t.r_i, t.r_j);
    // [0, inner] lies in the face and in the disc: graded towards the neck rim (or a gap's axis)
    face::for_each_node(face::quadrature_pieces(nullptr, 0, inner, {neck, t.r_i, t.r_j}, neck), [&](double rho, double w) {
      nodes.gas_share.push_back(gas_share(rho));
      nodes.face_weight.push_back(float(w * 2 * M_PI * rho));
    });
    nodes.inner = nodes.gas_share.size();
    nodes.face_in_disc = M_PI * inner * inner;
    // beyond it, to R (or the face's end) and to the disc's rim
    const double end = std::max(std::min(outer, R), r_unit);
    face::for_each_node(face::quadrature_pieces(&fg.polygon, inner, end, {neck, t.r_i, t.r_j, r_unit, outer}, -1),
                        [&](double rho, double w) {
                          const double l = rho < outer ? face::arc_length_inside(fg.polygon, rho) : 0.0;
                          nodes.gas_share.push_back(gas_share(rho));
                          nodes.face_weight.push_back(float(w * l));
                          if (rho < r_unit) {
                            nodes.disc_weight.push_back(float(w * 2 * M_PI * rho));
                            nodes.face_in_disc += w * l;
                          }
                        });
    if (outer > R) nodes.face_beyond = face::area_inside_disc(fg.polygon, outer) - face::area_inside_disc(fg.polygon, R);
    nodes.ready = true;
    return nodes;
  }

  // Eq. P5: H = G_F + (T_F - G_F) - (1 - c) Q_F + w dH, with G_F = k_g A_F / D the face's gas alone,
  // T_F the tube integral over the face (P3 with P1), c the grains' solid share (P4) and Q_F the
  // face integral of the tubes' excess times P4's weight, dH = H_unit - T_unit
  // the FEM unit's excess over the tubes of its own geometry (equal spheres of radius r_ij, the
  // table's neck or gap, disc of radius r_ij), and w the share of the pair's tube excess on that
  // disc that lies inside this face.
  double pair_conductance(const FaceGeometry& fg, const face::TubeSides& t, const FaceNodes& nodes, double k_s,
                          double k_g, double c_share, double r_unit, bool contact, double r_cont, double gap) const {
    const double D = t.length(), kgd = k_g / D;
    const size_t n = nodes.gas_share.size(), n_inner = nodes.inner, n_disc = n_inner + nodes.disc_weight.size();
    const float* a = nodes.face_weight.data();
    const float* b = nodes.disc_weight.data();
    double t_disc = 0, t_face_disc = 0, t_face = 0;
    double q_face = 0;  // the face integral of the tubes' excess weighted as P4 wants
    // node k's tube (eq. P3), its weighted excess added to q_face
    auto tube = [&](size_t k) {
      const face::TubeConductance c = face::tube_conductance(nodes.gas_share[k], D, k_s, k_g);
      q_face += a[k] * (c.f - kgd) * face::twice_counted_solid_weight(c.x);
      return c.f;
    };
    for (size_t k = 0; k < n_inner; ++k) t_face_disc += a[k] * tube(k);  // in the face and the disc
    t_disc = t_face_disc;
    for (size_t k = n_inner; k < n_disc; ++k) {  // the disc's own weights from here
      const double f = tube(k);
      t_face_disc += a[k] * f;
      t_disc += b[k - n_inner] * f;
    }
    for (size_t k = n_disc; k < n; ++k) t_face += a[k] * tube(k);  // the face beyond the disc
    t_face += t_face_disc + kgd * nodes.face_beyond;
    // the excess over the gas alone (k_g / D per area) on the disc and on face and disc
    const double x_disc = t_disc - kgd * M_PI * r_unit * r_unit;
    const double x_face_disc = t_face_disc - kgd * nodes.face_in_disc;
    // alpha = 1 has no excess to share: share by area
    const double w = x_disc > 0 ? std::clamp(x_face_disc / x_disc, 0.0, 1.0)
                                : std::min(1.0, nodes.face_in_disc / (M_PI * r_unit * r_unit));
    const double g_face = k_g * fg.area / D;
    // P4 with its weight: H's tube part is T_F - G_F - (1 - c) q_face (c = 1: no solid counted twice).
    const double shared = t_face - g_face - (1 - c_share) * q_face;
    return g_face + shared + w * unit_excess(k_s, k_g, r_unit, contact, r_cont, gap);
  }

  // dH of eq. P5 for a unit of radius r: the table's grid of dH / (k_s r) interpolated
  // bilinearly in (ln alpha, ln ratio), clamped to its range; a vacuum is its largest alpha
  // (1e6 in the shipped table: the gas then carries ~1e-5 of a neck's heat).
  double unit_excess(double k_s, double k_g, double r, bool contact, double r_cont, double gap) const {
    if (vacuum_ && !contact) return 0;
    const double alpha = vacuum_ ? table_.max_alpha() : k_s / k_g;
    const UnitTable::Grid& g = table_.grid(contact);
    const std::vector<double>& dh = contact ? unit_excess_contact_ : unit_excess_gap_;
    auto at = [&](double ratio) {
      return bilinear_clamped(g.ln_alpha, g.ln_ratio, dh, std::log(alpha), std::log(std::max(ratio, 1e-300)));
    };
    const double ratio = contact ? r_cont / r : gap / r;
    // necks below the table: linear in a from its two smallest (dH -> the touching unit's as a ->
    // 0; a vacuum neck's 2 k_s a is linear), not clamped, which would give a small neck a big one's
    if (contact && g.ln_ratio.size() > 1 && ratio < std::exp(g.ln_ratio[0])) {
      const double a0 = std::exp(g.ln_ratio[0]), a1 = std::exp(g.ln_ratio[1]);
      return k_s * r * (at(a0) + (ratio - a0) * (at(a1) - at(a0)) / (a1 - a0));
    }
    return k_s * r * at(ratio);
  }

  // At every node of the table: the FEM unit (equal spheres of radius 1, k_s = 1, cylinder of
  // radius 1, centre planes isothermal) less the tubes of eq. P3 on the same disc. Zero at
  // alpha = 1 (both are pi / D there), so the interpolation keeps alpha = 1 exact.
  std::vector<double> tabulate_unit_excess(bool contact) const {
    const UnitTable::Grid& g = table_.grid(contact);
    std::vector<double> out;
    for (size_t k = 0; k < g.ln_alpha.size(); ++k)
      for (size_t l = 0; l < g.ln_ratio.size(); ++l) {
        const double alpha = std::exp(g.ln_alpha[k]), ratio = std::exp(g.ln_ratio[l]);
        const double d = contact ? std::sqrt(1 - ratio * ratio) : 1 + ratio / 2;
        const face::TubeSides unit{1, d, 1, d};
        auto tube = [&](double rho) { return face::tube_conductance_per_area(unit, 1, 1 / alpha, rho); };
        const double neck = contact ? ratio : 0.0;
        out.push_back(std::exp(g.ln_h_fem[k * g.ln_ratio.size() + l]) - face::integrate(tube, nullptr, 0, 1, {neck}, neck));
      }
    return out;
  }

  void build_faces(const Snapshot& s) {
    const PowerCells cells = radical_cells(s, 3.0, true);
    const size_t n = s.size();
    std::vector<double> measure(n, 0.0), solid(n, 0.0);
    for (size_t i = 0; i < n; ++i) solid[i] = sphere_volume(s.radius[i]);
    for (const CellFace& cf : cells.face_list) {
      const uint32_t i = cf.grain, j = cf.other;
      const double r_i = s.radius[i], r_j = s.radius[j];
      const Vec3 d = sub(cf.other_centre, cf.grain_centre);
      const double distance = std::sqrt(dot(d, d));
      FaceGeometry fg;
      fg.direction = {d[0] / distance, d[1] / distance, d[2] / distance};
      const double d_i = (distance * distance + r_i * r_i - r_j * r_j) / (2 * distance);
      fg.sides = {r_i, d_i, r_j, distance - d_i};
      const Vec3 foot = {cf.grain_centre[0] + d_i * fg.direction[0], cf.grain_centre[1] + d_i * fg.direction[1],
                         cf.grain_centre[2] + d_i * fg.direction[2]};
      std::vector<Vec3> ring(cells.face_vertices.begin() + cf.first_vertex,
                             cells.face_vertices.begin() + cf.first_vertex + cf.n_vertices);
      try {
        fg.polygon = face::polygon_about_foot(ring, foot, fg.direction);
      } catch (const std::invalid_argument&) {
        continue;  // a sliver the line of centres misses: no tubes through it
      }
      fg.area = cf.area;
      if (!(fg.area > kSliverArea * r_i * r_j)) continue;  // an edge of a degenerate lattice, not a face
      // Eq. P4's measure: the solid length of each side's tubes integrated over its faces.
      auto add_side = [&](uint32_t g, double r, double dd) {
        measure[g] += face::solid_under_face(fg.polygon, r, dd);
        solid[g] -= sphere_cap_volume(r, dd);
      };
      add_side(i, r_i, d_i);
      const bool other_real = !cf.other_copy && !cf.other_wall;
      if (other_real) add_side(j, r_j, distance - d_i);
      // Units: grain pairs (periodic copies included) and each grain's face with its own
      // mirror image in a plate.
      uint64_t key;
      if (!cf.other_wall) {
        key = pair_key(i, j);
      } else {
        const bool plate = j == i && std::fabs(fg.direction[2]) > 1 - 1e-9 && s.container.has_plates();
        if (!plate) continue;  // lateral walls are adiabatic; faces with other grains' images carry nothing
        key = pair_key(i, uint32_t(fg.direction[2] < 0 ? kBottomPlate : kTopPlate));
      }
      auto& entries = index_[key];
      // a face across a periodic boundary comes twice, once from each grain: keep one
      const bool twin = cf.other_copy && std::any_of(entries.begin(), entries.end(), [&](const auto& e) {
        return e.second == j && dot(faces_[e.first].direction, fg.direction) < -0.99999;
      });
      if (twin) continue;
      entries.push_back({faces_.size(), i});
      faces_.push_back(std::move(fg));
    }
    node_cache_.assign(faces_.size(), {});
    solid_share_.assign(n, 1.0);
    for (size_t i = 0; i < n; ++i)
      if (measure[i] > 0) solid_share_[i] = solid[i] / (measure[i] / 3);
  }

  // The face of a unit: same grains, and the direction of the unit's normal (periodic copies
  // of one pair have several faces).
  int find_face(const ContactUnit& c) const {
    const uint32_t i = uint32_t(c.i);
    const uint32_t j = uint32_t(c.j);  // a plate's sentinel as a key (above every grain row)
    const auto it = index_.find(pair_key(i, j));
    if (it == index_.end()) return -1;
    const Vec3 normal = unit_normal(domain_, position_, c);
    int best = -1;
    double best_align = 0.99;
    for (const auto& [k, from] : it->second) {
      const double align = (from == i ? 1.0 : -1.0) * dot(faces_[k].direction, normal);
      if (align > best_align) {
        best_align = align;
        best = int(k);
      }
    }
    return best;
  }

  const ThermalConfig& cfg_;
  HertzRescaling rescaling_;
  Domain domain_;  // copies for the units' normals (the problem that owns this model may move)
  std::vector<Vec3> position_;
  bool vacuum_;
  UnitTable table_;
  double gamma_;
  std::vector<FaceGeometry> faces_;
  mutable std::vector<FaceNodes> node_cache_;  // per face, filled by its owner unit on the first call
  std::vector<double> solid_share_;  // eq. P4 per grain
  std::vector<double> unit_excess_contact_, unit_excess_gap_;  // dH / (k_s r) on the table's grid
  std::unordered_map<uint64_t, std::vector<std::pair<size_t, uint32_t>>> index_;  // faces of a pair, seen from
};

}  // namespace

std::unique_ptr<ConductanceModel> make_partitioned_bob_model(const ThermalConfig& cfg, const Snapshot& snapshot,
                                                             const std::string& packing_file) {
  return std::make_unique<PartitionedBobModel>(cfg, snapshot, hertz_rescaling(cfg, snapshot, packing_file));
}

void validate_partitioned_bob_config(const ThermalConfig& cfg, const std::string& file) {
  refuse_cylinder_keys(cfg, file, "its grains' bulk is in its flux tubes");
}

}  // namespace gk
