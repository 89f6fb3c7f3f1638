#include "gk/packing.hpp"
#include "gk/pair.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

#include "gk/atomic_file.hpp"
#include "gk/error.hpp"
#include "gk/h5.hpp"
#include "gk/xdmf.hpp"

namespace gk {

namespace {
constexpr const char* kFormat = "granular-keff/packing";
constexpr int64_t kFormatVersion = 2;  // 2: periodic boxes (version 1 still read)
constexpr const char* kPeriodicAttr[3] = {"periodic_x", "periodic_y", "periodic_z"};
constexpr double kMaxRadius = 1.0;  // m: larger radii almost surely mean mm or um were given
// A grain may press into a wall (DEM overlap) but not by more than this share of its radius.
constexpr double kMaxWallPenetration = 0.5;

std::string snapshot_group_name(size_t i) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%03zu", i);
  return buf;
}

// The optional dem/ attributes by name: one list serves writing (const) and reading.
template <class Dem>
auto optional_dem_facts(Dem& d) {
  using Ptr = decltype(&d.plate_force);
  return std::array<std::pair<const char*, Ptr>, 8>{{{"soft_youngs_modulus", &d.soft_youngs_modulus},
                                                     {"stiff_youngs_modulus", &d.stiff_youngs_modulus},
                                                     {"real_youngs_modulus", &d.real_youngs_modulus},
                                                     {"plate_force", &d.plate_force},
                                                     {"plate_pressure", &d.plate_pressure},
                                                     {"target_pressure", &d.target_pressure},
                                                     {"max_overlap", &d.max_overlap},
                                                     {"mean_overlap", &d.mean_overlap}}};
}

bool finite3(const Vec3& p) {
  return std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]);
}

// where/field, or the bare field for an empty `where` (a Snapshot built in memory).
std::string field_in(const std::string& where, const std::string& f) { return where.empty() ? f : where + "/" + f; }

// Bounds of the container's own shape; periodicity only on a box.
void validate_domain_shape(const Domain& c, const std::string& file, const std::string& where) {
  const auto field = [&](const std::string& f) { return field_in(where, f); };
  auto finite = [](double v) { return std::isfinite(v); };
  if (c.is_cylinder()) {
    if (!finite(c.radius) || !finite(c.center_x) || !finite(c.center_y) || !(c.radius > 0))
      throw InputError(file, field("container/radius"), "cylinder radius must be positive and finite");
    if (c.any_periodic())
      throw InputError(file, field("container/kind"), "a cylinder cannot be periodic",
                       "use kind 'periodic-box' for periodic boundaries");
  } else {
    if (!finite(c.x_min) || !finite(c.x_max) || !finite(c.y_min) || !finite(c.y_max) ||
        !(c.x_max > c.x_min) || !(c.y_max > c.y_min))
      throw InputError(file, field("container"), "box bounds must be finite with max > min");
  }
}

bool inside_periodic_cell(const Domain& c, const Vec3& p, int axis) {
  return p[axis] >= c.lower()[axis] && p[axis] < c.upper()[axis];
}

// A periodic length below two diameters would let a grain touch two images of one neighbour:
// the minimum-image displacement would then miss a contact.
void validate_periodic_lengths(const Snapshot& s, const std::string& file, const std::string& where) {
  const double d_max = 2 * *std::max_element(s.radius.begin(), s.radius.end());
  const Vec3 len = s.container.lengths();
  for (int k = 0; k < 3; ++k)
    if (s.container.periodic(k) && !(len[k] > 2 * d_max))
      throw InputError(file, where,
                       "periodic length along " + std::string(1, "xyz"[k]) + " (" + std::to_string(len[k]) +
                           " m) is not more than two grain diameters (" + std::to_string(2 * d_max) + " m)",
                       "enlarge the periodic box");
}
}  // namespace

void validate_domain(const Domain& c, const std::string& file, const std::string& where) {
  const auto field = [&](const std::string& f) { return field_in(where, f); };
  auto finite = [](double v) { return std::isfinite(v); };
  if (!finite(c.z_bottom) || !finite(c.z_top))
    throw InputError(file, field("container"), "plate heights are not finite");
  if (!(c.z_top > c.z_bottom))
    throw InputError(file, field("container/z_top"),
                     "top plate (" + std::to_string(c.z_top) + " m) is not above bottom plate (" +
                         std::to_string(c.z_bottom) + " m)",
                     "give z_top > z_bottom");
  validate_domain_shape(c, file, where);
}

void validate(const Snapshot& s, const std::string& file, const std::string& where) {
  const auto field = [&](const std::string& f) { return field_in(where, f); };
  const Domain& c = s.container;
  auto finite = [](double v) { return std::isfinite(v); };
  validate_domain(c, file, where);

  if (!finite(s.sim_time)) throw InputError(file, field("sim_time"), "is not finite");
  {
    const DemInfo& d = s.dem;
    if (!finite(d.youngs_modulus) || d.youngs_modulus < 0)
      throw InputError(file, field("dem/youngs_modulus"), "must be finite and >= 0 (Pa; 0 = unknown)");
    if (!(d.poisson_ratio >= 0 && d.poisson_ratio < 0.5))
      throw InputError(file, field("dem/poisson_ratio"), "must lie in [0, 0.5)");
    for (const auto& [name, value] : optional_dem_facts(d))
      if (!finite(*value) || *value < 0)
        throw InputError(file, field(std::string("dem/") + name), "must be finite and >= 0 (0 = not recorded)");
    if (d.overlaps != "dem" && d.overlaps != "geometric")
      throw InputError(file, field("dem/overlaps"), "must be 'dem' or 'geometric' (got '" + d.overlaps + "')",
                       "'geometric' for a generated lattice, 'dem' (or no attribute) for a DEM packing");
  }
  const size_t n = s.radius.size();
  if (n == 0) throw InputError(file, field("radius"), "snapshot holds no grains");
  if (s.position.size() != n)
    throw InputError(file, field("position"),
                     "has " + std::to_string(s.position.size()) + " rows but radius has " +
                         std::to_string(n));
  if (s.id.size() != n)
    throw InputError(file, field("id"),
                     "has " + std::to_string(s.id.size()) + " entries but radius has " +
                         std::to_string(n));
  if (!s.material.empty() && s.material.size() != n)
    throw InputError(file, field("material"), "length differs from radius");
  for (int32_t m : s.material)
    if (m < 0) throw InputError(file, field("material"), "negative material index");
  if (!s.power.empty() && s.power.size() != n)
    throw InputError(file, field("power"), "length differs from radius", "one value per grain, W");
  for (size_t i = 0; i < s.power.size(); ++i)
    if (!std::isfinite(s.power[i]) || s.power[i] < 0)
      throw InputError(file, field("power"), "must be finite and >= 0 W (grain id " + std::to_string(s.id[i]) + ")",
                       "heat sinks are not modelled");

  {
    std::vector<int64_t> ids = s.id;
    std::sort(ids.begin(), ids.end());
    auto dup = std::adjacent_find(ids.begin(), ids.end());
    if (dup != ids.end())
      throw InputError(file, field("id"), "duplicate grain id " + std::to_string(*dup));
  }
  for (size_t i = 0; i < n; ++i) {
    const std::string grain = " (grain id " + std::to_string(s.id[i]) + ", row " +
                              std::to_string(i) + ")";
    for (int k = 0; k < 3; ++k)  // before any test of the container: NaN is not "outside"
      if (!std::isfinite(s.position[i][k]))
        throw InputError(file, field("position"),
                         std::string("NaN or infinite coordinate ") + "xyz"[k] + " = " + std::to_string(s.position[i][k]) +
                             grain);
    const double r = s.radius[i];
    if (!std::isfinite(r)) throw InputError(file, field("radius"), "NaN or infinite" + grain);
    if (!(r > 0)) throw InputError(file, field("radius"), "non-positive radius" + grain);
    if (r > kMaxRadius)
      throw InputError(file, field("radius"),
                       "radius " + std::to_string(r) + " m is implausible" + grain,
                       "radii are in metres: convert mm or um");
    const Vec3& p = s.position[i];
    for (int k = 0; k < 3; ++k)
      if (c.periodic(k) && !inside_periodic_cell(c, p, k))
        throw InputError(file, field("position"),
                         std::string(1, "xyz"[k]) + " = " + std::to_string(p[k]) +
                             " m lies outside the periodic box [min, max)" + grain,
                         "wrap the coordinate into [min, max) before writing (gk::Domain::wrap)");
    const double tol = kMaxWallPenetration * r;
    const bool through_plate = c.has_plates() && (p[2] - c.z_bottom < r - tol || c.z_top - p[2] < r - tol);
    if (through_plate || c.lateral_clearance(p) < r - tol)
      throw InputError(file, field("position"),
                       "grain outside the container (or pressed into a wall by more than half "
                       "its radius)" + grain,
                       "check the container geometry and units");
  }
  validate_periodic_lengths(s, file, field("container"));
}

double container_packing_fraction(const Snapshot& s) {
  double v = 0;
  for (double r : s.radius) v += sphere_volume(r);
  return v / s.container.volume();
}

// ---- writing --------------------------------------------------------------------------

namespace {

void write_snapshot(hid_t file, const Snapshot& s, size_t index) {
  const std::string name = snapshot_group_name(index);
  h5::Handle g = h5::create_group(file, "snapshots/" + name);
  h5::set_attr(g.id(), "label", s.label);
  h5::set_attr(g.id(), "sim_time", s.sim_time);
  h5::set_attr(g.id(), "count", static_cast<int64_t>(s.size()));
  h5::write(g.id(), "id", s.id);
  std::vector<double> pos(s.size() * 3);
  for (size_t i = 0; i < s.size(); ++i)
    for (int k = 0; k < 3; ++k) pos[3 * i + k] = s.position[i][k];
  h5::write(g.id(), "position", pos, 3);
  h5::write_unit(g.id(), "position", "m");
  h5::write(g.id(), "radius", s.radius);
  h5::write_unit(g.id(), "radius", "m");
  if (!s.material.empty()) h5::write(g.id(), "material", s.material);
  if (!s.power.empty()) {
    h5::write(g.id(), "power", s.power);
    h5::write_unit(g.id(), "power", "W");
  }

  h5::Handle c = h5::create_group(g.id(), "container");
  const Domain& k = s.container;
  h5::set_attr(c.id(), "kind", k.kind_name());
  h5::set_attr(c.id(), "axis", "z");
  if (k.is_cylinder()) {
    h5::set_attr(c.id(), "center_x", k.center_x);
    h5::set_attr(c.id(), "center_y", k.center_y);
    h5::set_attr(c.id(), "radius", k.radius);
  } else {
    h5::set_attr(c.id(), "x_min", k.x_min);
    h5::set_attr(c.id(), "x_max", k.x_max);
    h5::set_attr(c.id(), "y_min", k.y_min);
    h5::set_attr(c.id(), "y_max", k.y_max);
    for (int axis = 0; axis < 3; ++axis) h5::set_attr(c.id(), kPeriodicAttr[axis], int64_t{k.periodic(axis)});
  }
  h5::set_attr(c.id(), "z_bottom", k.z_bottom);
  h5::set_attr(c.id(), "z_top", k.z_top);
  h5::set_attr(c.id(), "hot_plate", std::string(plate_name(k.hot_plate)));
  h5::set_attr(c.id(), "cold_plate", std::string(plate_name(other_plate(k.hot_plate))));

  h5::Handle d = h5::create_group(g.id(), "dem");
  h5::set_attr(d.id(), "material", s.dem.material);
  h5::set_attr(d.id(), "youngs_modulus", s.dem.youngs_modulus);
  h5::set_attr(d.id(), "poisson_ratio", s.dem.poisson_ratio);
  for (const auto& [name, value] : optional_dem_facts(s.dem))
    if (*value != 0) h5::set_attr(d.id(), name, *value);
  if (s.dem.overlaps != "dem") h5::set_attr(d.id(), "overlaps", s.dem.overlaps);  // absent = "dem"
}

void write_provenance(hid_t file, const Provenance& p) {
  h5::Handle g = h5::create_group(file, "provenance");
  h5::set_attr(g.id(), "generator", p.generator);
  h5::set_attr(g.id(), "config_text", p.config_text);
  h5::set_attr(g.id(), "seed", p.seed);
  h5::set_attr(g.id(), "tool_versions", p.tool_versions);
  h5::set_attr(g.id(), "git_revision", p.git_revision);
  h5::set_attr(g.id(), "created", p.created);
  h5::set_attr(g.id(), "mpi_ranks", p.mpi_ranks);
}

}  // namespace

void write_packing(const std::string& path, const PackingFile& f) {
  for (size_t i = 0; i < f.snapshots.size(); ++i)
    validate(f.snapshots[i], path, "/snapshots/" + snapshot_group_name(i));
  AtomicOutput out(path);
  {
    h5::Handle file = h5::create_file(out.temp_path());
    h5::set_attr(file.id(), "format", kFormat);
    h5::set_attr(file.id(), "format_version", kFormatVersion);
    write_provenance(file.id(), f.provenance);
    h5::Handle snaps = h5::create_group(file.id(), "snapshots");
    h5::set_attr(snaps.id(), "count", static_cast<int64_t>(f.snapshots.size()));
    for (size_t i = 0; i < f.snapshots.size(); ++i) write_snapshot(file.id(), f.snapshots[i], i);
  }
  std::vector<XdmfGrid> grids;
  for (size_t i = 0; i < f.snapshots.size(); ++i) {
    const std::string base = "/snapshots/" + snapshot_group_name(i);
    XdmfGrid g{f.snapshots[i].label.empty() ? snapshot_group_name(i) : f.snapshots[i].label,
               f.snapshots[i].size(), base + "/position", f.snapshots[i].sim_time, {}};
    g.fields.push_back({"radius", base + "/radius"});
    g.fields.push_back({"id", base + "/id", 1, "Int", 8});
    grids.push_back(g);
  }
  out.commit();  // the data first: an XDMF never points at a missing file
  write_xdmf(xdmf_path_for(path), file_name_of(path), grids);
}

// ---- reading --------------------------------------------------------------------------

namespace {

double need_double(hid_t loc, const std::string& name, const std::string& file,
                   const std::string& where) {
  auto v = h5::get_double(loc, name);
  if (!v) throw InputError(file, where + "/" + name, "missing attribute", "see docs/packing-format.md");
  return *v;
}

// Version 1 knows only "cylinder" and "box" (walled); version 2 adds "periodic-box" with
// periodic_x/y/z flags.
Domain read_domain(hid_t c, const std::string& kind, int64_t version, const std::string& path,
                   const std::string& cw) {
  auto need = [&](const char* name) { return need_double(c, name, path, cw); };
  if (kind == "cylinder")
    return Domain::cylinder(need("center_x"), need("center_y"), need("radius"), need("z_bottom"), need("z_top"));
  const bool periodic_kind = version >= 2 && kind == "periodic-box";
  if (kind != "box" && !periodic_kind)
    throw InputError(path, cw + "/kind", "unknown container kind '" + kind + "'",
                     version >= 2 ? "use 'cylinder', 'box' or 'periodic-box'" : "use 'cylinder' or 'box' (format version 1)");
  Domain d = Domain::box(need("x_min"), need("x_max"), need("y_min"), need("y_max"), need("z_bottom"), need("z_top"));
  if (version < 2) return d;  // version 1 has no periodic flags: walled
  for (int axis = 0; axis < 3; ++axis) {
    const int64_t flag = h5::get_int(c, kPeriodicAttr[axis]).value_or(0);
    if (flag != 0 && flag != 1)
      throw InputError(path, cw + "/" + kPeriodicAttr[axis], "must be 0 or 1");
    d.periodic_axes[axis] = flag == 1;
  }
  if (d.any_periodic() != periodic_kind)
    throw InputError(path, cw + "/kind",
                     periodic_kind ? "kind 'periodic-box' but no axis is periodic" : "kind 'box' with a periodic axis",
                     "set periodic_x/periodic_y/periodic_z to match: 'box' has none, 'periodic-box' at least one");
  return d;
}

Snapshot read_one(hid_t file, const std::string& name, int64_t version, const std::string& path) {
  const std::string where = "/snapshots/" + name;
  h5::Handle g = h5::open_group(file, "snapshots/" + name);
  Snapshot s;
  s.label = h5::get_string(g.id(), "label").value_or(name);
  s.sim_time = h5::get_double(g.id(), "sim_time").value_or(0.0);

  for (const char* ds : {"position", "radius", "id"})
    if (!h5::exists(g.id(), ds))
      throw InputError(path, where + "/" + ds, "missing dataset", "see docs/packing-format.md");
  auto pd = h5::dims(g.id(), "position");
  if (pd.size() != 2 || pd[1] != 3)
    throw InputError(path, where + "/position", "must have shape N x 3");
  auto rd = h5::dims(g.id(), "radius");
  if (rd.size() != 1) throw InputError(path, where + "/radius", "must be one-dimensional (N)");
  if (h5::dims(g.id(), "id").size() != 1)
    throw InputError(path, where + "/id", "must be one-dimensional (N)");

  auto pos = h5::read_doubles(g.id(), "position");
  s.position.resize(pd[0]);
  for (size_t i = 0; i < pd[0]; ++i) s.position[i] = {pos[3 * i], pos[3 * i + 1], pos[3 * i + 2]};
  s.radius = h5::read_doubles(g.id(), "radius");
  s.id = h5::read_int64(g.id(), "id");
  if (h5::exists(g.id(), "material")) s.material = h5::read_int32(g.id(), "material");
  if (h5::exists(g.id(), "power")) s.power = h5::read_doubles(g.id(), "power");

  if (!h5::exists(g.id(), "container"))
    throw InputError(path, where + "/container", "missing group", "see docs/packing-format.md");
  h5::Handle c = h5::open_group(g.id(), "container");
  const std::string cw = where + "/container";
  auto kind = h5::get_string(c.id(), "kind");
  if (!kind) throw InputError(path, cw + "/kind", "missing attribute");
  s.container = read_domain(c.id(), *kind, version, path, cw);
  const auto hot = plate_from_name(h5::get_string(c.id(), "hot_plate").value_or("top"));
  const auto cold = plate_from_name(h5::get_string(c.id(), "cold_plate").value_or("bottom"));
  if (!hot || !cold || *hot == *cold)
    throw InputError(path, cw + "/hot_plate", "hot and cold plates must be 'top' and 'bottom' (one each)");
  s.container.hot_plate = *hot;

  if (h5::exists(g.id(), "dem")) {
    h5::Handle d = h5::open_group(g.id(), "dem");
    s.dem.material = h5::get_string(d.id(), "material").value_or("unknown");
    s.dem.youngs_modulus = h5::get_double(d.id(), "youngs_modulus").value_or(0.0);
    s.dem.poisson_ratio = h5::get_double(d.id(), "poisson_ratio").value_or(0.0);
    for (const auto& [name, value] : optional_dem_facts(s.dem)) *value = h5::get_double(d.id(), name).value_or(0.0);
    s.dem.overlaps = h5::get_string(d.id(), "overlaps").value_or("dem");
  }
  validate(s, path, where);
  return s;
}

// 1 or 2; anything else is refused.
int64_t format_version(hid_t file, const std::string& path) {
  auto ver = h5::get_int(file, "format_version");
  if (!ver || *ver < 1 || *ver > kFormatVersion)
    throw InputError(path, "/format_version", "missing or unsupported format version",
                     "this build reads versions 1 and 2; write the file with this build's `packer`");
  return *ver;
}

h5::Handle open_packing(const std::string& path) {
  h5::Handle file = h5::open_input(path, kFormat, "granular-keff packing file",
                                    "write it with 'packer' or convert with 'packer import'");
  format_version(file.id(), path);
  if (!h5::exists(file.id(), "snapshots"))
    throw InputError(path, "/snapshots", "missing group");
  return file;
}

std::vector<std::string> snapshot_names(hid_t file, const std::string& path) {
  h5::Handle g = h5::open_group(file, "snapshots");
  auto names = h5::list_children(g.id());
  if (names.empty()) throw InputError(path, "/snapshots", "file holds no snapshot");
  return names;
}

}  // namespace

namespace {
Provenance read_provenance_group(hid_t file) {
  Provenance p;
  if (!h5::exists(file, "provenance")) return p;
  h5::Handle g = h5::open_group(file, "provenance");
  p.generator = h5::get_string(g.id(), "generator").value_or("");
  p.config_text = h5::get_string(g.id(), "config_text").value_or("");
  p.seed = h5::get_int(g.id(), "seed").value_or(0);
  p.tool_versions = h5::get_string(g.id(), "tool_versions").value_or("");
  p.git_revision = h5::get_string(g.id(), "git_revision").value_or("");
  p.created = h5::get_string(g.id(), "created").value_or("");
  p.mpi_ranks = h5::get_int(g.id(), "mpi_ranks").value_or(1);
  return p;
}
}  // namespace

namespace {
// Every reading error names a fix: the specific one where there is one, else this.
constexpr const char* kReadFix = "write the packing with `packer` (or `packer import`); see docs/packing-format.md";

template <class F>
auto with_fix(F&& f) {
  try {
    return f();
  } catch (const InputError& e) {
    throw e.or_fix(kReadFix);
  }
}

Snapshot read_snapshot_impl(const std::string& path, const std::string& which);
}  // namespace

Provenance read_provenance(const std::string& path) {
  return with_fix([&] {
    h5::Handle file = open_packing(path);
    return read_provenance_group(file.id());
  });
}

PackingFile read_packing(const std::string& path) {
  return with_fix([&] {
    h5::Handle file = open_packing(path);
    PackingFile f;
    f.provenance = read_provenance_group(file.id());
    const int64_t version = format_version(file.id(), path);
    for (const auto& name : snapshot_names(file.id(), path))
      f.snapshots.push_back(read_one(file.id(), name, version, path));
    return f;
  });
}

Snapshot read_snapshot(const std::string& path, const std::string& which) {
  return with_fix([&] { return read_snapshot_impl(path, which); });
}

namespace {
Snapshot read_snapshot_impl(const std::string& path, const std::string& which) {
  h5::Handle file = open_packing(path);
  auto names = snapshot_names(file.id(), path);
  const int64_t version = format_version(file.id(), path);
  if (which.empty() || which == "-1") return read_one(file.id(), names.back(), version, path);
  // by index
  bool numeric = !which.empty() && std::all_of(which.begin(), which.end(), ::isdigit);
  if (numeric) {
    // Digits only, so the only failure is a number too long for size_t: no such snapshot.
    size_t i = which.size() > 18 ? names.size() : std::stoul(which);
    if (i >= names.size())
      throw InputError(path, "/snapshots", "no snapshot " + which + " (file has " +
                                               std::to_string(names.size()) + ")");
    return read_one(file.id(), names[i], version, path);
  }
  for (const auto& n : names) {
    h5::Handle g = h5::open_group(file.id(), "snapshots/" + n);
    if (h5::get_string(g.id(), "label").value_or("") == which) return read_one(file.id(), n, version, path);
  }
  throw InputError(path, "/snapshots", "no snapshot labelled '" + which + "'",
                   "give an index (0, 1, ..., -1 for the last) or an existing label");
}
}  // namespace

}  // namespace gk
