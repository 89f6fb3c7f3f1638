// Monte Carlo view factors (model and estimates: gk/view_factors.hpp). Rays walk a uniform grid
// of cells about one largest radius wide (3-D DDA, Amanatides & Woo); each cell lists every
// sphere image overlapping it, so the first hit in a cell, if it lies before the cell's exit,
// is the first hit of the ray. Along periodic axes the walk goes on through the image cells.
#include "gk/view_factors.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <string>
#include <tuple>

#include "gk/contact_units.hpp"
#include "gk/elapsed.hpp"
#include "gk/error.hpp"
#include "gk/vec3.hpp"

namespace gk {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Lateral-wall re-emissions and grid cells (over all segments) a ray may take before it counts
// as escaped: both are reached only by rays along channels of a periodic cell or trapped in
// grain-free corners, and bound the cost of such rays.
constexpr int kMaxReemissions = 100;
constexpr long kMaxCellSteps = 100000;
// Origins drawn per accepted ray before a grain counts as buried (exposed share ~ 0).
constexpr long kMaxDrawsPerRay = 64;
// Beds up to this size get grid cells one radius wide, larger ones one diameter (memory).
constexpr size_t kRadiusCellsUpToGrains = 100000;
// One thread below this many rays in all: a team costs more than it saves there.
constexpr double kParallelAboveRays = 2e5;

// ---- random numbers: splitmix64 (Steele, Lea & Flood 2014), one stream per grain ----------

uint64_t mix64(uint64_t z) {
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

class Stream {
 public:
  // Seeded by a hash of (seed, grain row): streams of neighbouring rows are unrelated.
  Stream(uint64_t seed, uint64_t row) : state_(mix64(mix64(seed) ^ mix64(row + 0x632BE59BD9B4E019ULL))) {}
  // Uniform in [0, 1), 53 bits.
  double uniform() {
    state_ += 0x9E3779B97F4A7C15ULL;
    return static_cast<double>(mix64(state_) >> 11) * 0x1.0p-53;
  }

 private:
  uint64_t state_;
};

// ---- sampling formulas --------------------------------------------------------------------

// A uniform point (x, y) of the unit disk by rejection from the square (no trigonometry: cheaper
// than the polar map and just as exact); returns x^2 + y^2.
double uniform_in_disk(Stream& rng, double& x, double& y) {
  for (;;) {
    x = 2 * rng.uniform() - 1;
    y = 2 * rng.uniform() - 1;
    const double s = x * x + y * y;
    if (s < 1) return s;
  }
}

// Uniform on the unit sphere from a uniform point of the disk (Marsaglia 1972).
Vec3 uniform_unit_vector(Stream& rng) {
  double x, y;
  const double s = uniform_in_disk(rng, x, y), f = 2 * std::sqrt(1 - s);
  return {x * f, y * f, 1 - 2 * s};
}

// Two unit vectors completing the unit vector n to an orthonormal basis (Duff et al. 2017).
void orthonormal_basis(const Vec3& n, Vec3& t, Vec3& b) {
  const double sign = std::copysign(1.0, n[2]);
  const double a = -1 / (sign + n[2]), c = n[0] * n[1] * a;
  t = {1 + sign * n[0] * n[0] * a, sign * c, -sign * n[0]};
  b = {c, sign + n[1] * n[1] * a, -n[1]};
}

// Cosine-weighted direction about the unit vector n (Malley's method: a uniform point of the
// unit disk, lifted onto the hemisphere).
Vec3 cosine_direction(const Vec3& n, Stream& rng) {
  double x, y;
  const double z = std::sqrt(1 - uniform_in_disk(rng, x, y));
  Vec3 t, b;
  orthonormal_basis(n, t, b);
  return {x * t[0] + y * b[0] + z * n[0], x * t[1] + y * b[1] + z * n[1], x * t[2] + y * b[2] + z * n[2]};
}

struct Sphere {
  Vec3 centre;
  double r2;
};

// Distance along the unit direction d from o to the sphere; infinite when the ray misses it or
// starts inside it.
inline double ray_sphere(const Vec3& o, const Vec3& d, const Sphere& s) {
  const Vec3 oc = sub(o, s.centre);
  const double b = dot(oc, d), c = dot(oc, oc) - s.r2;
  if (c <= 0 || b > 0) return kInf;  // inside, or the sphere lies behind
  const double disc = b * b - c;
  return disc < 0 ? kInf : -b - std::sqrt(disc);
}

bool is_zero(const int32_t k[3]) { return k[0] == 0 && k[1] == 0 && k[2] == 0; }
// Whether an entry's image `shift`, seen from the image cell q, is the sphere itself.
bool is_origin_image(const int32_t shift[3], const int64_t q[3]) {
  return shift[0] + q[0] == 0 && shift[1] + q[1] == 0 && shift[2] + q[2] == 0;
}

int64_t floor_div(int64_t a, int64_t n) { return a >= 0 ? a / n : -((-a + n - 1) / n); }

// ---- the image key of a hit: grain row and periodic image (whole box lengths per axis) ----

struct Image {
  int32_t j = 0;
  int32_t k[3] = {0, 0, 0};
  int16_t from = 0, to = 0;  // surface patches: of the emitting grain, and of grain j where the ray lands
  bool operator==(const Image& o) const {
    return j == o.j && k[0] == o.k[0] && k[1] == o.k[1] && k[2] == o.k[2] && from == o.from && to == o.to;
  }
  bool is_origin() const { return is_zero(k); }
};

// The patch of a sphere's surface an outward normal lies on: one patch, or the cells of the
// normal's cube: face 2 a + (n_a > 0) of the dominant axis a, split into m x m cells by the
// other two components over |n_a| (6 m^2 patches).
int16_t patch_of(const Vec3& normal, int patches) {
  if (patches == 1) return 0;
  int a = 0;
  for (int b = 1; b < 3; ++b)
    if (std::abs(normal[b]) > std::abs(normal[a])) a = b;
  const int face = 2 * a + (normal[a] > 0 ? 1 : 0);
  const int m = static_cast<int>(std::lround(std::sqrt(patches / 6.0)));
  if (m == 1) return static_cast<int16_t>(face);
  auto cell = [&](int b) {  // u = n_b / |n_a| in [-1, 1] -> 0 .. m - 1
    const double u = normal[b] / std::abs(normal[a]);
    return std::clamp(static_cast<int>(std::floor(0.5 * (u + 1) * m)), 0, m - 1);
  };
  return static_cast<int16_t>(face * m * m + cell((a + 1) % 3) * m + cell((a + 2) % 3));
}

// Lexicographic order of image shifts: of k and -k exactly one is positive (k != 0).
bool positive(const int32_t k[3]) { return k[0] != 0 ? k[0] > 0 : k[1] != 0 ? k[1] > 0 : k[2] > 0; }

// ---- the enclosure: plates, lateral wall, periodic axes ----------------------------------

enum class Surface { None, Grain, BottomPlate, TopPlate, Lateral, Escaped };

struct WallHit {
  double t = kInf;
  Surface surface = Surface::None;
  int axis = -1;  // box side: the axis; -1 for the cylinder mantle
};

class Enclosure {
 public:
  explicit Enclosure(const Domain& d) : d_(d) {}

  bool contains(const Vec3& p) const {
    if (d_.has_plates() && (p[2] < d_.z_bottom || p[2] > d_.z_top)) return false;
    if (d_.is_cylinder()) {
      const double x = p[0] - d_.center_x, y = p[1] - d_.center_y;
      return x * x + y * y <= d_.radius * d_.radius;
    }
    const Vec3 lo = d_.lower(), hi = d_.upper();
    for (int a = 0; a < 2; ++a)
      if (!d_.periodic(a) && (p[a] < lo[a] || p[a] > hi[a])) return false;
    return true;
  }

  // The first plate or lateral wall along the ray from o (inside) in the unit direction d.
  WallHit first_wall(const Vec3& o, const Vec3& d) const {
    WallHit w;
    if (d_.has_plates() && d[2] != 0) {
      w.t = ((d[2] > 0 ? d_.z_top : d_.z_bottom) - o[2]) / d[2];
      w.surface = d[2] > 0 ? Surface::TopPlate : Surface::BottomPlate;
    }
    if (d_.is_cylinder()) {
      const double t = mantle_exit(o, d);
      if (t < w.t) w = {t, Surface::Lateral, -1};
      return w;
    }
    const Vec3 lo = d_.lower(), hi = d_.upper();
    for (int a = 0; a < 2; ++a) {
      if (d_.periodic(a) || d[a] == 0) continue;
      const double t = ((d[a] > 0 ? hi[a] : lo[a]) - o[a]) / d[a];
      if (t < w.t) w = {t, Surface::Lateral, a};
    }
    return w;
  }

  // Unit normal of the lateral wall at its point p, pointing into the domain.
  Vec3 inward_normal(const Vec3& p, const WallHit& w) const {
    if (w.axis >= 0) {
      Vec3 n{0, 0, 0};
      n[w.axis] = p[w.axis] > 0.5 * (d_.lower()[w.axis] + d_.upper()[w.axis]) ? -1 : 1;
      return n;
    }
    const double x = p[0] - d_.center_x, y = p[1] - d_.center_y, r = std::sqrt(x * x + y * y);
    return {-x / r, -y / r, 0};
  }

 private:
  // Distance to the cylinder mantle from a point inside it: the larger root of
  // |o_xy - axis + t d_xy| = R (also right for a point on the mantle, re-emitted inwards).
  double mantle_exit(const Vec3& o, const Vec3& d) const {
    const double x = o[0] - d_.center_x, y = o[1] - d_.center_y;
    const double a = d[0] * d[0] + d[1] * d[1];
    if (a <= 0) return kInf;
    const double b = x * d[0] + y * d[1], c = x * x + y * y - d_.radius * d_.radius;
    return (-b + std::sqrt(std::max(0.0, b * b - a * c))) / a;
  }

  const Domain& d_;
};

// ---- the ray grid -------------------------------------------------------------------------

// A sphere image in a cell: the sphere (in the frame of the primary cell) is kept apart from
// its name, so the hit tests read only spheres.
struct ImageId {
  int32_t grain;
  int32_t shift[3];  // whole box lengths from the grain's wrapped centre
};
struct Entry {
  Sphere sphere;
  ImageId id;
};

class RayGrid {
 public:
  RayGrid(const Snapshot& s, const std::vector<Vec3>& wrapped) : periodic_{false, false, false} {
    const Domain& d = s.container;
    const Vec3 lo = d.lower(), hi = d.upper();
    double r_max = 0;
    for (double r : s.radius) r_max = std::max(r_max, r);
    // Cells ~ one largest radius wide: rays in a bed end ~ a fifth of a diameter from their
    // origin, in the first cell or two, and a cell of one diameter holds twice as many sphere
    // images to test (measured on D40: 10 % more time). But a grain then lies in ~27 cells
    // (~8 at one diameter): 48 B each, 1.3 GB for 10^6 grains, so large beds take diameter
    // cells. At most ~16 cells per grain (a sparse bed in a big box).
    const double max_cells = std::max(1000.0, 16.0 * s.size());
    double target = s.size() <= kRadiusCellsUpToGrains ? r_max : 2 * r_max;
    for (;;) {
      double cells = 1;
      for (int a = 0; a < 3; ++a) {
        len_[a] = hi[a] - lo[a];
        n_[a] = std::max<int64_t>(1, static_cast<int64_t>(std::floor(len_[a] / target)));
        cells *= static_cast<double>(n_[a]);
      }
      if (cells <= max_cells) break;
      target *= 1.25;
    }
    for (int a = 0; a < 3; ++a) {
      lo_[a] = lo[a];
      width_[a] = len_[a] / n_[a];
      periodic_[a] = d.periodic(a);
    }
    fill(s, wrapped);
  }

  // Unbounded along periodic axes; clamped onto the grid along walled ones.
  int64_t coord(double x, int a) const {
    const int64_t c = static_cast<int64_t>(std::floor((x - lo_[a]) / width_[a]));
    return periodic_[a] ? c : std::clamp<int64_t>(c, 0, n_[a] - 1);
  }
  // The grid cell of unbounded cell coordinates c and the periodic image q it lies in.
  int64_t cell(const int64_t c[3], int64_t q[3]) const {
    int64_t w[3];
    for (int a = 0; a < 3; ++a) {
      q[a] = periodic_[a] ? floor_div(c[a], n_[a]) : 0;
      w[a] = c[a] - q[a] * n_[a];
    }
    return (w[2] * n_[1] + w[1]) * n_[0] + w[0];
  }
  int64_t first(int64_t cell) const { return start_[cell]; }
  int64_t last(int64_t cell) const { return start_[cell + 1]; }
  const Sphere& sphere(int64_t m) const { return spheres_[m]; }
  const ImageId& id(int64_t m) const { return ids_[m]; }

  // f(lo, hi) per axis: the unbounded cell range of the box [centre - r, centre + r].
  void cell_range(const Vec3& centre, double r, int64_t lo[3], int64_t hi[3]) const {
    for (int a = 0; a < 3; ++a) {
      lo[a] = coord(centre[a] - r, a);
      hi[a] = coord(centre[a] + r, a);
    }
  }
  // f(cell, q) for every cell of the unbounded range [lo, hi].
  template <class F>
  void for_each_cell(const int64_t lo[3], const int64_t hi[3], F&& f) const {
    int64_t c[3], q[3];
    for (c[2] = lo[2]; c[2] <= hi[2]; ++c[2])
      for (c[1] = lo[1]; c[1] <= hi[1]; ++c[1])
        for (c[0] = lo[0]; c[0] <= hi[0]; ++c[0]) {
          const int64_t k = cell(c, q);
          f(k, q);
        }
  }

  bool periodic(int a) const { return periodic_[a]; }
  double length(int a) const { return len_[a]; }
  double lower(int a) const { return lo_[a]; }
  double width(int a) const { return width_[a]; }
  int64_t cells(int a) const { return n_[a]; }

 private:
  // Every sphere image goes into each cell its bounding box overlaps (counting sort by cell).
  void fill(const Snapshot& s, const std::vector<Vec3>& wrapped) {
    const size_t total = static_cast<size_t>(n_[0] * n_[1] * n_[2]);
    std::vector<int64_t> count(total + 1, 0);
    auto each_image = [&](auto&& f) {
      for (size_t g = 0; g < s.size(); ++g) {
        int64_t lo[3], hi[3];
        cell_range(wrapped[g], s.radius[g], lo, hi);
        for_each_cell(lo, hi, [&](int64_t k, const int64_t q[3]) { f(g, k, q); });
      }
    };
    each_image([&](size_t, int64_t k, const int64_t*) { ++count[k + 1]; });
    for (size_t k = 0; k < total; ++k) count[k + 1] += count[k];
    start_ = count;
    spheres_.resize(static_cast<size_t>(count[total]));
    ids_.resize(spheres_.size());
    each_image([&](size_t g, int64_t k, const int64_t q[3]) {
      // The image of g overlapping cell k of the primary grid lies q box lengths back.
      const size_t m = static_cast<size_t>(count[k]++);
      ids_[m].grain = static_cast<int32_t>(g);
      spheres_[m].r2 = s.radius[g] * s.radius[g];
      for (int a = 0; a < 3; ++a) {
        ids_[m].shift[a] = static_cast<int32_t>(-q[a]);
        spheres_[m].centre[a] = wrapped[g][a] - static_cast<double>(q[a]) * len_[a];
      }
    });
  }

  bool periodic_[3];
  double lo_[3], len_[3], width_[3];
  int64_t n_[3];
  std::vector<int64_t> start_;
  std::vector<Sphere> spheres_;
  std::vector<ImageId> ids_;
};

// ---- one grain's rays ---------------------------------------------------------------------

struct Hit {
  Surface surface = Surface::Escaped;
  Image image;
  Vec3 normal{};  // outward normal of the grain where the ray lands (not normalised)
};

// Hits per grain image: open addressing with linear probing, at most half full (a grain of a
// dense bed reaches ~75 images with 2000 rays: a list searched per hit cost more than the rays).
class ImageCounts {
 public:
  void add(const Image& im) {
    if (2 * (used_ + 1) > slots_.size()) grow();
    Slot& s = slots_[find(im)];
    if (s.count == 0) {
      s.image = im;
      ++used_;
    }
    ++s.count;
  }
  // f(image, count) for every image hit, in slot order (a function of the images alone).
  template <class F>
  void for_each(F&& f) const {
    for (const Slot& s : slots_)
      if (s.count > 0) f(s.image, s.count);
  }
  size_t size() const { return used_; }

 private:
  struct Slot {
    Image image;
    long count = 0;
  };
  static uint64_t hash(const Image& im) {
    uint64_t h = static_cast<uint32_t>(im.j) ^ (static_cast<uint64_t>(im.from) << 40) ^ (static_cast<uint64_t>(im.to) << 48);
    for (int a = 0; a < 3; ++a) h = mix64(h ^ (static_cast<uint64_t>(static_cast<uint32_t>(im.k[a])) << (21 * a + 1)));
    return h;
  }
  size_t find(const Image& im) const {
    const size_t mask = slots_.size() - 1;
    size_t h = hash(im) & mask;
    while (slots_[h].count > 0 && !(slots_[h].image == im)) h = (h + 1) & mask;
    return h;
  }
  void grow() {
    std::vector<Slot> old(std::max<size_t>(64, 2 * slots_.size()));
    old.swap(slots_);
    for (const Slot& s : old)
      if (s.count > 0) slots_[find(s.image)] = s;
  }
  std::vector<Slot> slots_;
  size_t used_ = 0;
};

struct GrainTally {
  long drawn = 0, accepted = 0, bottom = 0, top = 0, escaped = 0, self_return = 0;
  std::array<long, kMaxPatches> patch_accepted{}, patch_bottom{}, patch_top{};  // per emitting patch
  ImageCounts hits;  // grain images (and patches)
};

class Tracer {
 public:
  Tracer(const Snapshot& s, const std::vector<Vec3>& wrapped)
      : s_(s), wrapped_(wrapped), grid_(s, wrapped), enclosure_(s.container) {}

  GrainTally grain(int32_t i, long rays, uint64_t seed, int patches) const {
    GrainTally tally;
    Stream rng(seed, static_cast<uint64_t>(i));
    const std::vector<Entry> cover = overlapping(i);
    const Vec3& c = wrapped_[i];
    const double r = s_.radius[i];
    const long max_draws = kMaxDrawsPerRay * rays + 1000;
    for (long ray = 0; ray < rays; ++ray) {
      Vec3 n, o;
      bool exposed = false;
      while (!exposed && tally.drawn < max_draws) {
        n = uniform_unit_vector(rng);
        o = {c[0] + r * n[0], c[1] + r * n[1], c[2] + r * n[2]};
        ++tally.drawn;
        exposed = is_exposed(o, cover);
      }
      if (!exposed) break;  // buried: its exposed share is below what the draws resolve
      ++tally.accepted;
      const int16_t from = patch_of(n, patches);
      ++tally.patch_accepted[size_t(from)];
      Hit hit = trace(i, o, cosine_direction(n, rng), rng);
      switch (hit.surface) {
        case Surface::BottomPlate: ++tally.bottom; ++tally.patch_bottom[size_t(from)]; break;
        case Surface::TopPlate: ++tally.top; ++tally.patch_top[size_t(from)]; break;
        case Surface::Grain:
          if (hit.image.j == i && hit.image.is_origin()) {
            ++tally.self_return;
          } else {
            hit.image.from = from;
            hit.image.to = patch_of(hit.normal, patches);
            tally.hits.add(hit.image);
          }
          break;
        default: ++tally.escaped;
      }
    }
    return tally;
  }

 private:
  // Images of other grains (and of i itself) overlapping grain i: its surface inside them is
  // no radiating surface.
  std::vector<Entry> overlapping(int32_t i) const {
    std::vector<Entry> out;
    const Vec3& c = wrapped_[i];
    const double r = s_.radius[i];
    int64_t lo[3], hi[3];
    grid_.cell_range(c, r, lo, hi);
    grid_.for_each_cell(lo, hi, [&](int64_t k, const int64_t q[3]) {
      for (int64_t m = grid_.first(k); m < grid_.last(k); ++m) {
        const Entry im = image_in(m, q);
        if (im.id.grain == i && is_zero(im.id.shift)) continue;
        const Vec3 d = sub(im.sphere.centre, c);
        const double reach = r + std::sqrt(im.sphere.r2);
        if (dot(d, d) >= reach * reach) continue;
        const bool seen = std::any_of(out.begin(), out.end(), [&](const Entry& o) {
          return o.id.grain == im.id.grain && std::equal(o.id.shift, o.id.shift + 3, im.id.shift);
        });
        if (!seen) out.push_back(im);
      }
    });
    return out;
  }

  // Grid entry m as seen from the image cell q of the grid.
  Entry image_in(int64_t m, const int64_t q[3]) const {
    Entry im{grid_.sphere(m), grid_.id(m)};
    for (int a = 0; a < 3; ++a)
      if (q[a] != 0) {
        im.id.shift[a] += static_cast<int32_t>(q[a]);
        im.sphere.centre[a] += static_cast<double>(q[a]) * grid_.length(a);
      }
    return im;
  }

  bool is_exposed(const Vec3& p, const std::vector<Entry>& cover) const {
    if (!enclosure_.contains(p)) return false;
    for (const Entry& e : cover) {
      const Vec3 d = sub(p, e.sphere.centre);
      if (dot(d, d) < e.sphere.r2) return false;
    }
    return true;
  }

  // The surface the ray from o (on grain i) along d finally reaches: lateral-wall hits are
  // re-emitted diffusely from the hit point.
  Hit trace(int32_t i, Vec3 o, Vec3 d, Stream& rng) const {
    long steps = 0;
    for (int emission = 0; emission <= kMaxReemissions; ++emission) {
      const WallHit wall = enclosure_.first_wall(o, d);
      Hit hit;
      if (!walk(emission == 0 ? i : -1, o, d, wall.t, steps, hit)) return {};  // escaped
      if (hit.surface == Surface::Grain) return hit;
      if (wall.surface != Surface::Lateral) {
        hit.surface = wall.surface;
        return hit;
      }
      const Vec3 p = {o[0] + wall.t * d[0], o[1] + wall.t * d[1], o[2] + wall.t * d[2]};
      d = cosine_direction(enclosure_.inward_normal(p, wall), rng);
      o = p;
    }
    return {};
  }

  // Walks the grid from o along d up to the wall at t_wall. Returns false when the ray runs out
  // of cell steps; otherwise `hit` is the first grain image (or Surface::None: the wall). The
  // sphere `self` (unshifted) is skipped: the ray leaves its surface.
  bool walk(int32_t self, const Vec3& o, const Vec3& d, double t_wall, long& steps, Hit& hit) const {
    int64_t c[3], step[3];
    double t_next[3], t_delta[3];
    for (int a = 0; a < 3; ++a) {
      c[a] = grid_.coord(o[a], a);
      const double w = grid_.width(a);
      if (d[a] > 0) {
        step[a] = 1;
        t_next[a] = (grid_.lower(a) + static_cast<double>(c[a] + 1) * w - o[a]) / d[a];
        t_delta[a] = w / d[a];
      } else if (d[a] < 0) {
        step[a] = -1;
        t_next[a] = (grid_.lower(a) + static_cast<double>(c[a]) * w - o[a]) / d[a];
        t_delta[a] = -w / d[a];
      } else {
        step[a] = 0;
        t_next[a] = t_delta[a] = kInf;
      }
    }
    for (; steps < kMaxCellSteps; ++steps) {
      const double t_exit = std::min({t_next[0], t_next[1], t_next[2]});
      int64_t q[3];
      const int64_t k = grid_.cell(c, q);
      // The ray as seen from the grid's own cell: o - q L.
      Vec3 oq = o;
      for (int a = 0; a < 3; ++a) oq[a] -= static_cast<double>(q[a]) * grid_.length(a);
      double best = kInf;
      int64_t best_m = -1;
      for (int64_t m = grid_.first(k), end = grid_.last(k); m < end; ++m) {
        const double t = ray_sphere(oq, d, grid_.sphere(m));
        if (t < best && !(grid_.id(m).grain == self && is_origin_image(grid_.id(m).shift, q))) {
          best = t;
          best_m = m;
        }
      }
      if (best_m >= 0) {
        const ImageId& id = grid_.id(best_m);
        hit.image.j = id.grain;
        for (int a = 0; a < 3; ++a) hit.image.k[a] = id.shift[a] + static_cast<int32_t>(q[a]);
        const Sphere& sp = grid_.sphere(best_m);
        for (int a = 0; a < 3; ++a) hit.normal[a] = oq[a] + best * d[a] - sp.centre[a];
      }
      if (best <= t_exit && best <= t_wall) {
        hit.surface = Surface::Grain;
        return true;
      }
      if (t_wall <= t_exit) {
        hit.surface = Surface::None;
        return true;
      }
      const int a = t_next[0] <= t_next[1] ? (t_next[0] <= t_next[2] ? 0 : 2) : (t_next[1] <= t_next[2] ? 1 : 2);
      c[a] += step[a];
      t_next[a] += t_delta[a];
      // Off a walled axis's grid: the wall (reached up to rounding).
      if (!grid_.periodic(a) && (c[a] < 0 || c[a] >= grid_.cells(a))) {
        hit.surface = Surface::None;
        return t_wall < kInf;
      }
    }
    return false;
  }

  const Snapshot& s_;
  const std::vector<Vec3>& wrapped_;
  RayGrid grid_;
  Enclosure enclosure_;
};

// ---- estimates and their errors -----------------------------------------------------------

// Exposed area A = 4 pi r^2 p, p = accepted / drawn, and its variance: for a draw stopped at the
// N-th acceptance, var(p) ~ p^2 (1 - p) / N.
double exposed_share(const GrainTally& t) { return t.drawn > 0 ? static_cast<double>(t.accepted) / t.drawn : 0.0; }
double share_variance(double p, long accepted) { return accepted > 0 ? p * p * (1 - p) / accepted : 0.0; }

// Variance of A F from one grain's rays: binomial count of N rays, independent area estimate.
double one_side_variance(double area, double area_variance, double f, long rays) {
  if (rays <= 0) return 0;
  f = std::clamp(f, 0.0, 1.0);
  return area * area * f * (1 - f) / static_cast<double>(rays) + f * f * area_variance;
}

// Binomial standard error of a share p of N rays.
double share_error(double p, long rays) { return rays > 0 ? std::sqrt(std::max(0.0, p * (1 - p)) / rays) : 0.0; }

struct GrainEstimate {
  double area = 0, area_variance = 0;  // exposed area A_i and its variance
  long rays = 0;
};

// One side of a link: n rays of `from` that reached the other end.
struct LinkSide {
  int32_t a = 0, b = 0;  // grain rows, a <= b
  int32_t k[3] = {0, 0, 0};
  int16_t pa = 0, pb = 0;  // the link's patch on a and on b
  bool from_b = false;  // counted by b's rays (towards a's image -k)
  long n = 0;
};

bool key_less(const LinkSide& x, const LinkSide& y) {
  if (x.a != y.a) return x.a < y.a;
  if (x.b != y.b) return x.b < y.b;
  if (!std::equal(x.k, x.k + 3, y.k)) return std::lexicographical_compare(x.k, x.k + 3, y.k, y.k + 3);
  return x.pa != y.pa ? x.pa < y.pa : x.pb < y.pb;
}
bool same_key(const LinkSide& x, const LinkSide& y) {
  return x.a == y.a && x.b == y.b && std::equal(x.k, x.k + 3, y.k) && x.pa == y.pa && x.pb == y.pb;
}

// Hits of grain i on image (j, k) as a side of the unordered link: (i, j, k) for i < j,
// (j, i, -k) for i > j; a self-image link keeps the positive one of k and -k.
LinkSide side_of(int32_t i, const Image& im, long n) {
  LinkSide s;
  s.n = n;
  // a self-image link with k = 0 cannot occur (that is a return to itself, no link)
  const bool flip = im.j < i || (im.j == i && !positive(im.k));
  s.a = flip ? im.j : i;
  s.b = flip ? i : im.j;
  s.pa = flip ? im.to : im.from;
  s.pb = flip ? im.from : im.to;
  s.from_b = flip;
  for (int a = 0; a < 3; ++a) s.k[a] = flip ? -im.k[a] : im.k[a];
  return s;
}

// A F = (A_a F_ab + A_b F_ba) / 2 and its error: each side binomial at the common pooled value.
void pair_link(const GrainEstimate& ea, const GrainEstimate& eb, long n_a, long n_b, RadiativeLink& link) {
  const double fa = ea.rays > 0 ? static_cast<double>(n_a) / ea.rays : 0.0;
  const double fb = eb.rays > 0 ? static_cast<double>(n_b) / eb.rays : 0.0;
  const double g = 0.5 * (ea.area * fa + eb.area * fb);
  const double var = 0.25 * (one_side_variance(ea.area, ea.area_variance, ea.area > 0 ? g / ea.area : 0, ea.rays) +
                             one_side_variance(eb.area, eb.area_variance, eb.area > 0 ? g / eb.area : 0, eb.rays));
  link.area_factor = g;
  link.area_factor_error = std::sqrt(var);
}

// Grain i and its image at +-k: both sides are i's rays, one multinomial category of share q.
void self_image_link(const GrainEstimate& e, long n_plus, long n_minus, RadiativeLink& link) {
  const double q = e.rays > 0 ? static_cast<double>(n_plus + n_minus) / e.rays : 0.0;
  link.area_factor = 0.5 * e.area * q;
  link.area_factor_error = 0.5 * std::sqrt(one_side_variance(e.area, e.area_variance, q, e.rays));
}

void plate_link(const GrainEstimate& e, long n, RadiativeLink& link) {
  const double f = e.rays > 0 ? static_cast<double>(n) / e.rays : 0.0;
  link.area_factor = e.area * f;
  link.area_factor_error = std::sqrt(one_side_variance(e.area, e.area_variance, f, e.rays));
}

// Grain i's part of the summed exchange E = sum_links A F: per ray 1 (plate), 1/2 (a grain
// link: half of the symmetric mean) or 0 (itself, escaped). Returns {A q, var(A q)}.
std::pair<double, double> exchange_part(const GrainEstimate& e, const GrainTally& t) {
  if (t.accepted <= 0) return {0, 0};
  long grain_hits = 0;
  t.hits.for_each([&](const Image&, long count) { grain_hits += count; });
  const double n = static_cast<double>(t.accepted), plates = static_cast<double>(t.bottom + t.top);
  const double q = (plates + 0.5 * grain_hits) / n, q2 = (plates + 0.25 * grain_hits) / n;
  const double var_q = std::max(0.0, q2 - q * q) / n;
  return {e.area * q, e.area * e.area * var_q + q * q * e.area_variance};
}

bool link_less(const RadiativeLink& x, const RadiativeLink& y) {
  if (x.i != y.i) return x.i < y.i;
  if (x.j != y.j) return x.j < y.j;
  if (x.offset != y.offset) return x.offset < y.offset;
  return x.patch_i != y.patch_i ? x.patch_i < y.patch_i : x.patch_j < y.patch_j;
}

}  // namespace

ViewFactors compute_view_factors(const Snapshot& s, const ViewFactorOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  if (!valid_patch_count(options.patches))
    throw InputError("", "radiation.patches", "must be 1 or 6 m^2 (6, 24, 54, 96), got " + std::to_string(options.patches),
                     "6 (the default) gives each grain a radiosity per face of the normal's cube; 1 one per grain");
  if (options.rays_per_grain < 1)
    throw InputError("", "radiation.rays",
                     "must be at least 1 ray per grain, got " + std::to_string(options.rays_per_grain),
                     "set radiation.rays to a positive count (default " + std::to_string(ViewFactorOptions{}.rays_per_grain) + ")");
  const Domain& d = s.container;
  const int32_t n = static_cast<int32_t>(s.size());
  ViewFactors vf;
  vf.rays_per_grain = options.rays_per_grain;
  vf.seed = options.seed;
  vf.area.resize(n);
  vf.exposed_area.resize(n);
  vf.exposed_area_error.resize(n);
  vf.sum.resize(n);
  vf.sum_error.resize(n);
  vf.returned.resize(n);
  vf.patches = options.patches;
  vf.patch_area.assign(static_cast<size_t>(n) * size_t(options.patches), 0.0);
  if (n == 0) return vf;

  std::vector<Vec3> wrapped(n);
  for (int32_t i = 0; i < n; ++i) wrapped[i] = d.wrap(s.position[i]);
  const Tracer tracer(s, wrapped);
  std::vector<GrainTally> tally(n);
  const long rays = options.rays_per_grain;
  // Each grain's rays are one stream and fill only its own tally: any schedule, same numbers.
#pragma omp parallel for schedule(dynamic, 4) if (static_cast<double>(n) * rays > kParallelAboveRays)
  for (int32_t i = 0; i < n; ++i) tally[i] = tracer.grain(i, rays, options.seed, options.patches);

  std::vector<GrainEstimate> est(n);
  long total_rays = 0, total_escaped = 0;
  double var_exchange = 0;
  for (int32_t i = 0; i < n; ++i) {
    const GrainTally& t = tally[i];
    const double full = 4 * M_PI * s.radius[i] * s.radius[i], p = exposed_share(t);
    est[i] = {full * p, full * full * share_variance(p, t.accepted), t.accepted};
    vf.area[i] = full;
    vf.exposed_area[i] = est[i].area;
    vf.exposed_area_error[i] = std::sqrt(est[i].area_variance);
    for (int p = 0; p < options.patches; ++p)  // patch areas: the exposed area in the share of its origins
      vf.patch_area[size_t(i) * size_t(options.patches) + size_t(p)] =
          t.accepted > 0 ? est[i].area * static_cast<double>(t.patch_accepted[size_t(p)]) / t.accepted : 0.0;
    const double reached = t.accepted > 0 ? static_cast<double>(t.accepted - t.escaped) / t.accepted : 0.0;
    vf.sum[i] = reached;
    vf.sum_error[i] = share_error(reached, t.accepted);
    vf.returned[i] = t.accepted > 0 ? static_cast<double>(t.self_return) / t.accepted : 0.0;
    total_rays += t.accepted;
    total_escaped += t.escaped;
    const auto [e, var] = exchange_part(est[i], t);
    vf.exchange += e;
    var_exchange += var;
  }
  vf.exchange_error = std::sqrt(var_exchange);
  vf.escaped = total_rays > 0 ? static_cast<double>(total_escaped) / total_rays : 0.0;

  // Plate links, then the grain links merged side by side in key order.
  for (int32_t i = 0; i < n; ++i)
    for (int p = 0; p < options.patches; ++p)
      for (const auto& [plate, count, z] : {std::tuple{kBottomPlate, tally[i].patch_bottom[size_t(p)], d.z_bottom},
                                           std::tuple{kTopPlate, tally[i].patch_top[size_t(p)], d.z_top}}) {
        if (count == 0) continue;
        RadiativeLink link;
        link.i = i;
        link.j = plate;
        link.patch_i = static_cast<int16_t>(p);
        link.offset = {0, 0, z - s.position[i][2]};
        plate_link(est[i], count, link);
        vf.links.push_back(link);
      }
  std::vector<LinkSide> sides;
  for (int32_t i = 0; i < n; ++i)
    tally[i].hits.for_each([&](const Image& im, long count) { sides.push_back(side_of(i, im, count)); });
  std::sort(sides.begin(), sides.end(), [](const LinkSide& x, const LinkSide& y) {
    return key_less(x, y) || (same_key(x, y) && !x.from_b && y.from_b);
  });
  for (size_t u = 0; u < sides.size();) {
    long n_a = 0, n_b = 0;
    size_t v = u;
    for (; v < sides.size() && same_key(sides[v], sides[u]); ++v) (sides[v].from_b ? n_b : n_a) += sides[v].n;
    const LinkSide& key = sides[u];
    RadiativeLink link;
    link.i = key.a;
    link.j = key.b;
    link.patch_i = key.pa;
    link.patch_j = key.pb;
    for (int a = 0; a < 3; ++a)
      link.offset[a] = wrapped[key.b][a] - wrapped[key.a][a] + (d.periodic(a) ? key.k[a] * d.lengths()[a] : 0.0);
    if (key.a == key.b) self_image_link(est[key.a], n_a, n_b, link);
    else pair_link(est[key.a], est[key.b], n_a, n_b, link);
    vf.links.push_back(link);
    u = v;
  }
  std::sort(vf.links.begin(), vf.links.end(), link_less);
  vf.seconds = seconds_since(t0);
  return vf;
}

}  // namespace gk
