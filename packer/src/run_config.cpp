#include "gk/run_config.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "gk/error.hpp"
#include "gk/materials.hpp"
#include "gk/pair.hpp"
#include "gk/toml_reader.hpp"

namespace gk {
namespace {

constexpr double kDensestFraction = 0.7405;  // FCC: no packing of spheres holds more

// Tables and keys the config may contain; anything else is a typo and is refused.
const std::map<std::string, std::set<std::string>> kSchema = {
    {"run", {"seed", "materials", "material", "stop_after", "processors_x"}},
    {"container", {"kind", "diameter", "size_x", "size_y", "height"}},
    {"grains", {"count", "radius", "radii", "number_fractions"}},
    {"dem", {"soft_youngs_modulus", "stiff_youngs_modulus", "timestep_safety",
             "insertion_volume_fraction", "insertion_velocity"}},
    {"settle", {"ke_ratio", "max_time"}},
    {"compress", {"target_pressure", "sweep", "tolerance", "ke_ratio", "vel_max", "kp", "max_time"}},
    {"vibrate", {"frequency", "amplitude", "gamma", "durations", "until_steady", "first_duration", "max_duration",
                 "s6_tolerance"}},
};

// The packer config's reader: the shared one (gk/toml_reader.hpp).
using Reader = TomlReader;

void require_positive(const std::string& file, const std::string& field, double v, const std::string& fix = "") {
  check_range(file, field, v, Range::positive(""), fix);
}

void require_range(const std::string& file, const std::string& field, double v, double lo, double hi) {
  check_range(file, field, v, Range{lo, hi});
}

}  // namespace

MaterialProps read_material(const std::string& materials_path, const std::string& name, const std::string& config_file) {
  const MaterialDatabase db = read_material_database(materials_path);
  const MaterialRecord* r = db.find(name);
  if (!r)
    throw InputError(config_file, "run.material", "material '" + name + "' not in " + materials_path,
                     "use one of: " + db.names());
  auto need = [&](const std::optional<double>& v, const char* key) {
    if (!v) throw InputError(materials_path, name + "." + key, "missing (the packer needs it)", "add " + std::string(key) + " = ...");
    return *v;
  };
  MaterialProps m;
  m.name = name;
  m.youngs_modulus = need(r->youngs_modulus, "youngs_modulus");
  m.poisson_ratio = need(r->poisson_ratio, "poisson_ratio");
  m.density = need(r->density, "density");
  m.restitution = need(r->restitution, "restitution");
  m.friction = need(r->friction, "friction");
  m.thermal_conductivity = need(r->k_s, "k_s");
  return m;
}

namespace {

Stage parse_stage(const std::string& file, const std::string& s) {
  for (Stage st : {Stage::Insert, Stage::Settle, Stage::Compress, Stage::Vibrate})
    if (s == stage_name(st)) return st;
  throw InputError(file, "run.stop_after", "unknown stage '" + s + "'", "use insert, settle, compress or vibrate");
}

void read_grains(const Reader& r, RunConfig& c) {
  const std::string& f = r.file();
  if (!r.has("grains", "count")) throw InputError(f, "grains.count", "is missing", "give count = NUMBER of grains");
  c.count = static_cast<int>(r.integer("grains", "count", 0, 1, 10'000'000));
  if (r.has("grains", "radius") == r.has("grains", "radii"))
    throw InputError(f, "grains.radius", "give either radius (mono-disperse) or radii + number_fractions");
  if (r.has("grains", "radius")) {
    c.radii = {r.number("grains", "radius", 0)};
    c.number_fractions = {1.0};
  } else {
    c.radii = r.numbers("grains", "radii");
    c.number_fractions = r.numbers("grains", "number_fractions");
    if (c.radii.empty() || c.radii.size() != c.number_fractions.size())
      throw InputError(f, "grains.number_fractions", "needs one fraction per radius");
    double sum = 0;
    for (double w : c.number_fractions) {
      require_positive(f, "grains.number_fractions", w);
      sum += w;
    }
    if (std::abs(sum - 1) > 1e-6) throw InputError(f, "grains.number_fractions", "must sum to 1");
  }
  for (double rad : c.radii)
    require_positive(f, c.radii.size() == 1 ? "grains.radius" : "grains.radii", rad, "radii are in metres and positive");
  if (c.r_max() > 0.5) throw InputError(f, "grains.radius", "radius above 0.5 m", "radii are in metres (2.3 mm grains: 0.00115)");
}

// Shortest periodic length, in grain diameters, a periodic-box accepts.
constexpr double kLeastPeriodicDiameters = 4;

void read_container(const Reader& r, RunConfig& c) {
  const std::string& f = r.file();
  const std::string kind = r.text("container", "kind", "cylinder");
  c.height = r.number("container", "height", 0);
  require_positive(f, "container.height", c.height);
  const double d = 2 * c.r_max();
  if (kind == "cylinder") {
    const double diameter = r.number("container", "diameter", 0);
    require_positive(f, "container.diameter", diameter);
    if (diameter <= d) throw InputError(f, "container.diameter", "smaller than one grain", "make it several grain diameters");
    c.container = Domain::cylinder(0, 0, diameter / 2, 0, c.height);
  } else if (kind == "box" || kind == "periodic-box") {
    const bool periodic = kind == "periodic-box";
    const double size_x = r.number("container", "size_x", 0), size_y = r.number("container", "size_y", 0);
    require_positive(f, "container.size_x", size_x);
    require_positive(f, "container.size_y", size_y);
    // A periodic length must hold a grain and its neighbour shell once: the DEM's neighbour
    // list and the stages' minimum-image bonds need more than two diameters.
    const double least = periodic ? kLeastPeriodicDiameters * d : d;
    const std::string need = periodic ? "at most " + std::to_string(int(kLeastPeriodicDiameters)) + " grain diameters"
                                      : "smaller than one grain";
    if (size_x <= least) throw InputError(f, "container.size_x", need, "make it several grain diameters");
    if (size_y <= least) throw InputError(f, "container.size_y", need, "make it several grain diameters");
    c.container = periodic ? Domain::laterally_periodic_box(-size_x / 2, size_x / 2, -size_y / 2, size_y / 2, 0, c.height)
                           : Domain::box(-size_x / 2, size_x / 2, -size_y / 2, size_y / 2, 0, c.height);
  } else {
    throw InputError(f, "container.kind", "unknown kind '" + kind + "'", "use cylinder, box or periodic-box");
  }
  if (c.height <= d) throw InputError(f, "container.height", "lower than one grain", "make it several grain diameters");
  const double needed = c.count * c.mean_grain_volume() / (kDensestFraction * c.cross_section());
  if (needed > c.height)
    throw InputError(f, "grains.count", "more grains than fit: even at the densest packing they fill " +
                                            std::to_string(needed * 1e3) + " mm of the " + std::to_string(c.height * 1e3) + " mm container",
                     "reduce grains.count or enlarge the container");
}

void read_dem(const Reader& r, RunConfig& c) {
  const std::string& f = r.file();
  c.soft_modulus = r.number("dem", "soft_youngs_modulus", c.soft_modulus);
  require_positive(f, "dem.soft_youngs_modulus", c.soft_modulus);
  if (r.table()["dem"]["stiff_youngs_modulus"].is_string()) {
    if (r.text("dem", "stiff_youngs_modulus", "") != "real")
      throw InputError(f, "dem.stiff_youngs_modulus", "must be a number (Pa) or \"real\"");
    c.stiff_modulus = c.material.youngs_modulus;
  } else {
    c.stiff_modulus = r.number("dem", "stiff_youngs_modulus", c.stiff_modulus);
  }
  require_positive(f, "dem.stiff_youngs_modulus", c.stiff_modulus);
  if (c.stiff_modulus < 1e9)
    throw InputError(f, "dem.stiff_youngs_modulus", "below 1 GPa: overlaps at the target load would be too large", "use >= 1e9 or \"real\"");
  if (c.soft_modulus > c.stiff_modulus)
    throw InputError(f, "dem.soft_youngs_modulus", "above the stiff modulus", "soften the fill modulus (e.g. 5e6)");
  c.timestep_safety = r.number("dem", "timestep_safety", c.timestep_safety);
  require_range(f, "dem.timestep_safety", c.timestep_safety, 0.01, 0.3);
  c.insertion_fraction = r.number("dem", "insertion_volume_fraction", c.insertion_fraction);
  require_range(f, "dem.insertion_volume_fraction", c.insertion_fraction, 0.01, 0.3);
  c.insertion_velocity = r.number("dem", "insertion_velocity", c.insertion_velocity);
  require_range(f, "dem.insertion_velocity", c.insertion_velocity, 0.0, 10.0);
}

void read_protocol(const Reader& r, RunConfig& c) {
  const std::string& f = r.file();
  c.settle_ke_ratio = r.number("settle", "ke_ratio", c.settle_ke_ratio);
  require_positive(f, "settle.ke_ratio", c.settle_ke_ratio);
  c.settle_max_time = r.number("settle", "max_time", c.settle_max_time);
  require_positive(f, "settle.max_time", c.settle_max_time);

  c.target_pressure = r.number("compress", "target_pressure", c.target_pressure);
  c.sweep = r.numbers("compress", "sweep");
  std::vector<double> loads = c.sweep;
  loads.push_back(c.target_pressure);
  for (double p : loads) {
    const std::string field = p == c.target_pressure ? "compress.target_pressure" : "compress.sweep";
    require_positive(f, field, p, "pressures are in Pa");
    const double ov = estimated_max_overlap(c, p, c.stiff_modulus);
    if (ov > 0.01)
      throw InputError(f, field, "the grains cannot carry " + std::to_string(p) + " Pa at the stiff modulus: estimated largest overlap " +
                                     std::to_string(ov * 100) + " % of the diameter (limit 1 %)",
                       "lower the load or raise dem.stiff_youngs_modulus (or \"real\")");
  }
  c.pressure_tolerance = r.number("compress", "tolerance", c.pressure_tolerance);
  require_range(f, "compress.tolerance", c.pressure_tolerance, 1e-4, 0.05);
  c.compress_ke_ratio = r.number("compress", "ke_ratio", c.compress_ke_ratio);
  require_positive(f, "compress.ke_ratio", c.compress_ke_ratio);
  c.plate_vel_max = r.number("compress", "vel_max", c.plate_vel_max);
  require_positive(f, "compress.vel_max", c.plate_vel_max);
  c.servo_kp = r.number("compress", "kp", c.servo_kp);
  require_positive(f, "compress.kp", c.servo_kp);
  c.compress_max_time = r.number("compress", "max_time", c.compress_max_time);
  require_positive(f, "compress.max_time", c.compress_max_time);

  c.frequency = r.number("vibrate", "frequency", c.frequency);
  require_positive(f, "vibrate.frequency", c.frequency);
  if (r.has("vibrate", "amplitude") && r.has("vibrate", "gamma"))
    throw InputError(f, "vibrate.gamma", "give amplitude or gamma, not both");
  const double omega = 2 * M_PI * c.frequency;
  c.amplitude = r.has("vibrate", "amplitude") ? r.number("vibrate", "amplitude", 0)
                                              : r.number("vibrate", "gamma", 2.0) * 9.81 / (omega * omega);
  require_positive(f, r.has("vibrate", "amplitude") ? "vibrate.amplitude" : "vibrate.gamma", c.amplitude);
  if (c.amplitude > c.r_min())
    throw InputError(f, "vibrate.amplitude", "larger than a grain radius", "use Gamma = A w^2/g of order 1-5");
  c.until_steady = r.flag("vibrate", "until_steady", false);
  if (c.until_steady) {
    // Quasi-equilibrium rule: snapshots at first_duration x 2^k up to max_duration, stopping
    // once the mean interior S6 changed by less than s6_tolerance over the last doubling.
    if (r.has("vibrate", "durations"))
      throw InputError(f, "vibrate.durations", "given together with until_steady = true",
                       "drop durations (until_steady makes first_duration x 2^k) or set until_steady = false");
    for (const char* k : {"first_duration", "max_duration"})
      if (!r.has("vibrate", k))
        throw InputError(f, std::string("vibrate.") + k, "missing (until_steady = true needs it)",
                         "e.g. first_duration = 0.5, max_duration = 16");
    c.first_duration = r.number("vibrate", "first_duration", 0);
    c.max_duration = r.number("vibrate", "max_duration", 0);
    require_positive(f, "vibrate.first_duration", c.first_duration);
    require_positive(f, "vibrate.max_duration", c.max_duration);
    if (c.max_duration < 2 * c.first_duration * (1 - 1e-12))
      throw InputError(f, "vibrate.max_duration", "less than twice first_duration: no doubling to judge the change of S6 over",
                       "use max_duration >= 2 x first_duration, e.g. 0.5 and 16");
    // Snapshots fall on whole periods (the plate at rest): the doublings are exact only from a whole number of periods.
    const double periods = c.first_duration * c.frequency;
    if (!(periods >= 1) || std::abs(periods - std::round(periods)) > 1e-6 * periods)
      throw InputError(f, "vibrate.first_duration",
                       fmt::format("{:g} s is {:g} periods of {:g} Hz; snapshots fall on whole periods, so the doublings "
                                   "would not be exact", c.first_duration, periods, c.frequency),
                       fmt::format("use a whole number of periods, e.g. {:g} s", std::max(1.0, std::round(periods)) / c.frequency));
    c.s6_tolerance = r.number("vibrate", "s6_tolerance", c.s6_tolerance);
    if (!(c.s6_tolerance > 0 && c.s6_tolerance < 1))
      throw InputError(f, "vibrate.s6_tolerance", "must lie in (0, 1) (a relative change)", "the issue's rule is 0.05");
    c.durations = geometric_durations(c.first_duration, c.max_duration);
  } else {
    for (const char* k : {"first_duration", "max_duration", "s6_tolerance"})
      if (r.has("vibrate", k))
        throw InputError(f, std::string("vibrate.") + k, "only read with until_steady = true",
                         "set until_steady = true or drop the key");
    c.durations = r.numbers("vibrate", "durations");
  }
  if (c.stop_after == Stage::Vibrate && c.durations.empty())
    throw InputError(f, "vibrate.durations", "no snapshot durations", "e.g. durations = [0.5, 1.0, 2.0]");
  double last = 0;
  for (double t : c.durations) {
    if (!(t > last)) throw InputError(f, "vibrate.durations", "must be positive and increasing (s)");
    last = t;
  }
}

}  // namespace

const char* stage_name(Stage s) {
  switch (s) {
    case Stage::Insert: return "insert";
    case Stage::Settle: return "settle";
    case Stage::Compress: return "compress";
    case Stage::Vibrate: return "vibrate";
  }
  return "?";
}

double RunConfig::r_min() const { return radii.empty() ? 0 : *std::min_element(radii.begin(), radii.end()); }
double RunConfig::r_max() const { return radii.empty() ? 0 : *std::max_element(radii.begin(), radii.end()); }
double RunConfig::mean_grain_volume() const {
  double v = 0;
  for (size_t i = 0; i < radii.size(); ++i) v += number_fractions[i] * sphere_volume(radii[i]);
  return v;
}
double RunConfig::cross_section() const { return container.cross_section(); }

std::vector<double> geometric_durations(double first, double cap) {
  std::vector<double> d;
  for (double t = first; t <= cap * (1 + 1e-9); t *= 2) d.push_back(t);
  return d;
}

double rayleigh_time(double radius, double density, double poisson, double E) {
  const double G = E / (2 * (1 + poisson));
  return M_PI * radius * std::sqrt(density / G) / (0.1631 * poisson + 0.8766);
}

double rayleigh_time(const RunConfig& c, double E) {
  return rayleigh_time(c.r_min(), c.material.density, c.material.poisson_ratio, E);
}

double estimated_max_overlap(const RunConfig& c, double pressure, double E) {
  const double d = 2 * c.r_max();
  const double nu = c.material.poisson_ratio;
  const double e_star = E / (2 * (1 - nu * nu));
  const double r_star = c.r_max() / 2;
  const double f_max = 4 * pressure * d * d;  // force chains carry a few times the mean force
  const double delta = std::pow(3 * f_max / (4 * e_star * std::sqrt(r_star)), 2.0 / 3.0);
  return delta / d;
}

RunConfig parse_run_config(const std::string& text, const std::string& path, const std::vector<std::string>& overrides) {
  Reader r = TomlReader::from_text(text, path);
  for (const std::string& o : overrides) r.set(o);
  r.check_schema(kSchema, "see packer/README.md for the keys");
  RunConfig c;
  c.file = path;
  c.text = text;
  // --set replaces keys of the file; the recorded text says so (the provenance names every value).
  for (const std::string& o : overrides) c.text += "\n# packer run --set " + o + "\n";
  c.seed = r.integer("run", "seed", 1, 0, 1'000'000'000);
  c.stop_after = parse_stage(path, r.text("run", "stop_after", "vibrate"));
  c.ranks_x = static_cast<int>(r.integer("run", "processors_x", 0, 0, 100'000, "0 (automatic) or a whole number of ranks"));
  namespace fs = std::filesystem;
  std::string mat_file = r.text("run", "materials", "../materials.toml");
  if (fs::path(mat_file).is_relative()) mat_file = (fs::path(path).parent_path() / mat_file).lexically_normal().string();
  c.material = read_material(mat_file, r.text("run", "material", "glass"), path);
  read_grains(r, c);
  read_container(r, c);
  read_dem(r, c);
  read_protocol(r, c);
  return c;
}

RunConfig load_run_config(const std::string& path, const std::vector<std::string>& overrides) {
  std::ifstream in(path);
  if (!in) throw InputError(path, "", "cannot open the config", "check the path");
  std::stringstream s;
  s << in.rdbuf();
  return parse_run_config(s.str(), path, overrides);
}

}  // namespace gk
