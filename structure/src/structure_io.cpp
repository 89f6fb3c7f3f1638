#include "gk/structure_io.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <type_traits>
#include <variant>

#include "gk/atomic_file.hpp"
#include "gk/error.hpp"
#include "gk/h5.hpp"
#include "gk/number_text.hpp"
#include "gk/statistics.hpp"
#include "gk/xdmf.hpp"

namespace gk {
namespace {

std::vector<double> flatten(const std::vector<Vec3>& v) {
  std::vector<double> out(v.size() * 3);
  for (size_t i = 0; i < v.size(); ++i)
    for (int k = 0; k < 3; ++k) out[3 * i + k] = v[i][k];
  return out;
}

std::vector<std::pair<const char*, double*>> option_fields(StructureOptions& o) {
  return {{"s6_threshold", &o.s6_threshold},
          {"gap_epsilon", &o.gap_epsilon},
          {"wall_exclusion_diameters", &o.wall_exclusion_diameters},
          {"image_depth_diameters", &o.image_depth_diameters}};
}

constexpr const char* kFix = "give the output of `structure analyse`, or analyse again";

// Calls visit(values) with field f's vector: the grains' radius or its GrainStructure member.
template <class Radius, class Grains, class Visit>
void with_values(const StructureField& f, Radius& radius, Grains& g, Visit&& visit) {
  std::visit(
      [&](const auto& c) {
        using C = std::decay_t<decltype(c)>;
        if constexpr (std::is_same_v<C, GrainRadius>) visit(radius);
        else if constexpr (std::is_same_v<C, ByteColumn>) visit(g.*(c.member));
        else visit(g.*c);
      },
      f.column);
}

// XDMF lists floats, then counts, then bytes (the order of every structure file so far).
struct XdmfType {
  int group;
  const char* number_type;
  int precision;
};
XdmfType xdmf_type(const StructureField& f) {
  if (std::holds_alternative<CountColumn>(f.column)) return {1, "Int", 4};
  if (std::holds_alternative<ByteColumn>(f.column)) return {2, "UChar", 1};
  return {0, "Float", 8};
}

std::string require_string(hid_t loc, const std::string& file, const std::string& name) {
  auto v = h5::get_string(loc, name);
  if (!v) throw InputError(file, "/" + name, "missing attribute", kFix);
  return *v;
}

// Values a damaged file could hold that the map and correlation code would turn into NaN,
// huge allocations or wrapped counts.
void validate_structure(const StructureFile& sf) {
  const std::string& path = sf.path;
  const GrainStructure& g = sf.result.grains;
  const StructureOptions& o = sf.result.options;
  auto bad = [&](const std::string& field, const std::string& problem) { throw InputError(path, field, problem, kFix); };
  if (!std::isfinite(sf.sim_time)) bad("/sim_time", "is not finite");
  if (!(o.s6_threshold > -1 && o.s6_threshold <= 1)) bad("/options/s6_threshold", "must lie in (-1, 1]");
  for (const auto& [k, v] : {std::pair{"gap_epsilon", o.gap_epsilon}, {"wall_exclusion_diameters", o.wall_exclusion_diameters},
                             {"image_depth_diameters", o.image_depth_diameters}})
    if (!std::isfinite(v) || v < 0) bad(std::string("/options/") + k, "must be finite and >= 0");
  if (o.ordered_s6 < 0 || o.ordered_s6 > 64) bad("/options/ordered_s6", "must lie in [0, 64]");
  const size_t n = sf.id.size();
  if (n == 0) bad("/grains/id", "holds no grain");
  if (sf.result.globals.grains != n) bad("/globals/grains", "differs from the number of rows in /grains");
  std::vector<int64_t> ids = sf.id;
  std::sort(ids.begin(), ids.end());
  if (std::adjacent_find(ids.begin(), ids.end()) != ids.end()) bad("/grains/id", "ids repeat");
  for (size_t i = 0; i < n; ++i) {
    const std::string grain = " (grain id " + std::to_string(sf.id[i]) + ")";
    for (int k = 0; k < 3; ++k)
      if (!std::isfinite(sf.position[i][k])) bad("/grains/position", "NaN or infinite" + grain);
    if (!std::isfinite(sf.radius[i]) || !(sf.radius[i] > 0)) bad("/grains/radius", "must be positive and finite" + grain);
    // NaN marks a cell that could not be bounded; anything else must be a real positive value.
    for (const auto& [k, v] : {std::pair{"volume", g.volume[i]}, {"phi_V", g.phi_v[i]}})
      if (std::isinf(v) || v <= 0) bad(std::string("/grains/") + k, "must be positive, or NaN for an unbounded cell" + grain);
    if (g.interior[i] && !(std::isfinite(g.volume[i]) && std::isfinite(g.phi_v[i])))
      bad("/grains/volume", "an interior grain has no cell volume" + grain);
    if (std::isinf(g.q6[i]) || g.q6[i] < 0 || g.q6[i] > 1) bad("/grains/q6", "must lie in [0, 1], or be NaN" + grain);
    for (const StructureField& f : kStructureFields)
      if (const auto* c = std::get_if<CountColumn>(&f.column))
        if (const int32_t v = (g.*(*c))[i]; v < 0 || v > 100000)
          bad(std::string("/grains/") + f.name, "must be a count in [0, 100000]" + grain);
  }
}

// Flag datasets are stored as bytes; read as int32 so a value out of 0..max is refused, not wrapped.
std::vector<uint8_t> read_flags(hid_t gi, const std::string& path, const std::string& name, int max) {
  std::vector<uint8_t> out;
  for (int32_t v : h5::read_int32(gi, name)) {
    if (v < 0 || v > max)
      throw InputError(path, "/grains/" + name, "flag " + std::to_string(v) + " outside [0, " + std::to_string(max) + "]", kFix);
    out.push_back(static_cast<uint8_t>(v));
  }
  return out;
}

}  // namespace

// Attribute names of the globals, in output order, with their values.
std::vector<std::pair<const char*, double>> structure_global_values(const StructureGlobals& g) {
  return {{"container_packing_fraction", g.container_packing_fraction},
          {"mean_phi_V", g.mean_phi_v},
          {"mean_S6", g.mean_s6},
          {"mean_q6", g.mean_q6},
          {"ordered_fraction", g.ordered_fraction},
          {"mean_coordination", g.mean_coordination},
          {"mean_gap_neighbours", g.mean_gap_neighbours}};
}
std::vector<std::pair<const char*, size_t*>> structure_count_fields(ExclusionCounts& c) {
  return {{"grains_unbounded", &c.unbounded}, {"grains_cut_by_wall", &c.cut_by_wall},
          {"grains_cell_outside", &c.outside}, {"grains_hidden", &c.hidden},
          {"grains_near_wall", &c.near_wall},  {"grains_excluded", &c.excluded},
          {"grains_interior", &c.interior}};
}

void write_structure(const std::string& path, const Snapshot& s, const StructureResult& r,
                     const Provenance& prov, const std::string& source_packing,
                     const std::string& snapshot_index) {
  const GrainStructure& g = r.grains;
  AtomicOutput out(path);
  {
    h5::Handle file = h5::create_file(out.temp_path());
    const hid_t f = file.id();
    h5::set_attr(f, "format", kStructureFormat);
    h5::set_attr(f, "format_version", int64_t{1});
    h5::set_attr(f, "source_packing", std::filesystem::absolute(source_packing).string());
    h5::set_attr(f, "snapshot", snapshot_index);
    h5::set_attr(f, "label", s.label);
    h5::set_attr(f, "sim_time", s.sim_time);
    {
      h5::Handle p = h5::create_group(f, "provenance");
      for (const auto& [k, v] : {std::pair{"generator", prov.generator},
                                 {"config_text", prov.config_text},
                                 {"tool_versions", prov.tool_versions},
                                 {"git_revision", prov.git_revision},
                                 {"created", prov.created}})
        h5::set_attr(p.id(), k, v);
    }
    {
      h5::Handle o = h5::create_group(f, "options");
      StructureOptions opt = r.options;
      for (const auto& [k, v] : option_fields(opt)) h5::set_attr(o.id(), k, *v);
      h5::set_attr(o.id(), "ordered_s6", int64_t{opt.ordered_s6});
    }
    {
      h5::Handle gl = h5::create_group(f, "globals");
      for (const auto& [k, v] : structure_global_values(r.globals)) h5::set_attr(gl.id(), k, v);
      ExclusionCounts c = r.globals.counts;
      for (const auto& [k, v] : structure_count_fields(c)) h5::set_attr(gl.id(), k, int64_t(*v));
      h5::set_attr(gl.id(), "grains", int64_t(r.globals.grains));
    }
    h5::Handle gr = h5::create_group(f, "grains");
    const hid_t gi = gr.id();
    h5::write(gi, "id", s.id);
    h5::write(gi, "position", flatten(s.position), 3);
    h5::write_unit(gi, "position", "m");
    for (const StructureField& fd : kStructureFields) {
      with_values(fd, s.radius, g, [&](const auto& v) { h5::write(gi, fd.name, v); });
      if (*fd.unit) h5::write_unit(gi, fd.name, fd.unit);
    }
  }
  XdmfGrid grid{s.label.empty() ? "structure" : s.label, s.size(), "/grains/position", s.sim_time, {}};
  for (int group : {0, 1, 2})
    for (const StructureField& fd : kStructureFields)
      if (const XdmfType t = xdmf_type(fd); t.group == group)
        grid.fields.push_back({fd.name, std::string("/grains/") + fd.name, 1, t.number_type, t.precision});
  out.commit();  // the data first: an XDMF never points at a missing file
  write_xdmf(xdmf_path_for(path), file_name_of(path), {grid});
}

StructureFile read_structure(const std::string& path) {
  h5::Handle file = h5::open_input(path, kStructureFormat, "structure file", kFix);
  const hid_t f = file.id();
  StructureFile sf;
  sf.path = path;
  sf.source_packing = require_string(f, path, "source_packing");
  sf.snapshot = require_string(f, path, "snapshot");
  sf.label = h5::get_string(f, "label").value_or("");
  sf.sim_time = h5::get_double(f, "sim_time").value_or(0);
  {
    h5::Handle o = h5::open_group(f, "options");
    for (const auto& [k, v] : option_fields(sf.result.options)) *v = h5::get_double(o.id(), k).value_or(*v);
    const int64_t ordered = h5::get_int(o.id(), "ordered_s6").value_or(10);
    sf.result.options.ordered_s6 = int(std::clamp<int64_t>(ordered, -1, 65));  // range-checked below
  }
  {
    h5::Handle gl = h5::open_group(f, "globals");
    StructureGlobals& g = sf.result.globals;
    g.grains = size_t(std::max<int64_t>(h5::get_int(gl.id(), "grains").value_or(0), 0));
    g.container_packing_fraction = h5::get_double(gl.id(), "container_packing_fraction").value_or(NAN);
    g.mean_phi_v = h5::get_double(gl.id(), "mean_phi_V").value_or(NAN);
    g.mean_s6 = h5::get_double(gl.id(), "mean_S6").value_or(NAN);
    g.mean_q6 = h5::get_double(gl.id(), "mean_q6").value_or(NAN);
    g.ordered_fraction = h5::get_double(gl.id(), "ordered_fraction").value_or(NAN);
    g.mean_coordination = h5::get_double(gl.id(), "mean_coordination").value_or(NAN);
    g.mean_gap_neighbours = h5::get_double(gl.id(), "mean_gap_neighbours").value_or(NAN);
    for (const auto& [k, v] : structure_count_fields(g.counts)) {
      const int64_t c = h5::get_int(gl.id(), k).value_or(0);
      if (c < 0) throw InputError(path, std::string("/globals/") + k, "negative count", kFix);
      *v = size_t(c);
    }
  }
  h5::Handle gr = h5::open_group(f, "grains");
  const hid_t gi = gr.id();
  if (h5::dims(gi, "id").size() != 1) throw InputError(path, "/grains/id", "must be one-dimensional (N)", kFix);
  sf.id = h5::read_int64(gi, "id");
  const size_t n = sf.id.size();
  const auto pos = h5::read_rows(gi, "position", n, 3);
  sf.position.resize(n);
  for (size_t i = 0; i < n; ++i) sf.position[i] = {pos[3 * i], pos[3 * i + 1], pos[3 * i + 2]};
  GrainStructure& g = sf.result.grains;
  for (const StructureField& fd : kStructureFields) {
    std::visit(
        [&](const auto& c) {
          using C = std::decay_t<decltype(c)>;
          if constexpr (std::is_same_v<C, GrainRadius>) sf.radius = h5::read_rows(gi, fd.name, n, 0);
          else if constexpr (std::is_same_v<C, FloatColumn>) g.*c = h5::read_rows(gi, fd.name, n, 0);
          else if constexpr (std::is_same_v<C, CountColumn>) g.*c = h5::read_int32(gi, fd.name);
          else g.*(c.member) = read_flags(gi, path, fd.name, c.max);
        },
        fd.column);
    with_values(fd, sf.radius, g, [&](const auto& v) {
      if (v.size() != n)
        throw InputError(path, std::string("/grains/") + fd.name,
                         fmt::format("holds {} values for {} grains (one per grain)", v.size(), n), kFix);
    });
  }
  validate_structure(sf);
  return sf;
}

Snapshot structure_snapshot(const StructureFile& f, const std::string& packing) {
  const std::string src = packing.empty() ? f.source_packing : packing;
  if (!std::filesystem::exists(src))
    throw InputError(f.path, "source_packing", "packing file '" + src + "' not found",
                     "pass --packing PACKING.h5");
  Snapshot s = read_snapshot(src, f.snapshot);
  if (s.id != f.id)
    throw InputError(src, "snapshots/" + f.snapshot + "/id",
                     "grains differ from those in " + f.path, "give the packing that was analysed");
  return s;
}

std::vector<std::string> structure_field_names() {
  std::vector<std::string> names;
  for (const StructureField& fd : kStructureFields) names.push_back(fd.name);
  return names;
}

std::vector<double> structure_field(const StructureFile& f, const std::string& name) {
  std::vector<double> out;
  for (const StructureField& fd : kStructureFields)
    if (name == fd.name) with_values(fd, f.radius, f.result.grains, [&](const auto& v) { out = as_doubles(v); });
  return out;
}

std::string structure_summary_text(const StructureResult& r) {
  const auto& g = r.globals;
  const auto& c = g.counts;
  return fmt::format(
      "grains                      {}\n"
      "container packing fraction  {:.5f}\n"
      "mean phi_V (interior)       {}\n"
      "mean S6 (interior)          {}   (threshold d6 > {})\n"
      "mean q6 (interior)          {}\n"
      "ordered fraction S6 >= {}   {}\n"
      "mean coordination           {}   (+ {} gap neighbours, eps = {})\n"
      "interior grains             {}\n"
      "excluded grains             {}: unbounded cell {}, cut by wall {}, cell outside {}, "
      "hidden {}, within {} diameter(s) of a wall {}\n",
      // a mean over no grain (q6 of grains without neighbours is NaN) prints "-", never nan
      g.grains, g.container_packing_fraction, number_or_dash(g.mean_phi_v, "{:.5f}"),
      number_or_dash(g.mean_s6, "{:.3f}"), r.options.s6_threshold, number_or_dash(g.mean_q6, "{:.5f}"),
      r.options.ordered_s6, number_or_dash(g.ordered_fraction, "{:.4f}"), number_or_dash(g.mean_coordination, "{:.3f}"),
      number_or_dash(g.mean_gap_neighbours, "{:.3f}"), r.options.gap_epsilon, c.interior, c.excluded, c.unbounded,
      c.cut_by_wall, c.outside, c.hidden, r.options.wall_exclusion_diameters, c.near_wall);
}

std::string structure_summary_json(const StructureResult& r, const std::string& out_path) {
  nlohmann::json j;
  j["stage"] = "structure";
  j["output"] = out_path;
  j["grains"] = r.globals.grains;
  // NaN has no JSON spelling: null.
  for (const auto& [k, v] : structure_global_values(r.globals)) j[k] = std::isfinite(v) ? nlohmann::json(v) : nlohmann::json();
  ExclusionCounts c = r.globals.counts;
  for (const auto& [k, v] : structure_count_fields(c)) j[k] = *v;
  StructureOptions o = r.options;
  for (const auto& [k, v] : option_fields(o)) j[k] = *v;
  return j.dump();
}

}  // namespace gk
