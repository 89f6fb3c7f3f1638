// granular_keff: the stage libraries on numpy arrays (issue 22). A thin layer: every number comes
// from the functions the CLIs call (gk::read_snapshot, gk::write_packing, gk::ThermalProblem,
// gk::solve_tensor_sweep, gk::analyse_structure), so results match theirs bit for bit. Every
// gk::InputError becomes granular_keff.InputError; solves and the Voronoi step run without the GIL.
#include <dlfcn.h>
#include <fmt/format.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <memory>
#include <string>
#include <type_traits>
#include <variant>
#include <vector>

#include "gk/error.hpp"
#include "gk/overlap.hpp"
#include "gk/packing.hpp"
#include "gk/path_guard.hpp"
#include "gk/provenance.hpp"
#include "gk/structure.hpp"
#include "gk/structure_io.hpp"
#include "gk/thermal_config.hpp"
#include "gk/thermal_solve.hpp"
#include "gk/thermal_tensor.hpp"
#include "gk/xdmf.hpp"

namespace py = pybind11;
namespace fs = std::filesystem;
using namespace py::literals;

namespace {

// ---- errors ------------------------------------------------------------------------------------

PyObject* g_input_error = nullptr;  // granular_keff.InputError, kept for the life of the process

// A bad argument of this layer, named like the readers name the field.
[[noreturn]] void refuse(const std::string& field, const std::string& problem, const std::string& fix = "") {
  throw gk::InputError("", field, problem, fix);
}

void raise_input_error(const gk::InputError& e) {
  // The message is printable already; the parts may echo bytes of a damaged file.
  const auto text = [](const std::string& s) { return py::str(gk::InputError::printable(s)); };
  py::object err = py::reinterpret_borrow<py::object>(g_input_error)(py::str(e.what()));
  err.attr("file") = text(e.file());
  err.attr("field") = text(e.field());
  err.attr("problem") = text(e.problem());
  err.attr("fix") = text(e.fix());
  PyErr_SetObject(g_input_error, err.ptr());
}

// ---- arrays ------------------------------------------------------------------------------------

// A read-only numpy view of memory owned by `owner`; the view keeps the owner alive.
py::array view(const py::dtype& dtype, const void* data, std::vector<py::ssize_t> shape, py::handle owner,
               std::vector<py::ssize_t> strides = {}) {
  py::array a(dtype, std::move(shape), std::move(strides), data, owner);
  a.attr("flags").attr("writeable") = false;
  return a;
}

template <class T>
py::array vector_view(const std::vector<T>& v, py::handle owner) {
  return view(py::dtype::of<T>(), v.data(), {py::ssize_t(v.size())}, owner);
}

// 0/1 bytes as numpy booleans.
py::array flag_view(const std::vector<uint8_t>& v, py::handle owner) {
  return view(py::dtype("bool"), v.data(), {py::ssize_t(v.size())}, owner);
}

py::array rows3_view(const std::vector<gk::Vec3>& v, py::handle owner) {
  return view(py::dtype::of<double>(), v.empty() ? nullptr : v.front().data(), {py::ssize_t(v.size()), 3}, owner);
}

// Eigen stores column-major: element (i, j) at 8 i + 24 j bytes.
py::array matrix_view(const Eigen::Matrix3d& m, py::handle owner) {
  return view(py::dtype::of<double>(), m.data(), {3, 3}, owner, {8, 24});
}

py::array vector3_view(const Eigen::Vector3d& v, py::handle owner) {
  return view(py::dtype::of<double>(), v.data(), {3}, owner);
}

py::array view_of(const std::vector<gk::Vec3>& v, py::handle owner) { return rows3_view(v, owner); }
py::array view_of(const Eigen::Matrix3d& m, py::handle owner) { return matrix_view(m, owner); }
py::array view_of(const Eigen::Vector3d& v, py::handle owner) { return vector3_view(v, owner); }
template <class T>
py::array view_of(const std::vector<T>& v, py::handle owner) {
  return vector_view(v, owner);
}

// Property getters: the read-only view of the array get(object), or of 0/1 bytes as booleans.
template <class Class, class Get>
auto array_of(Get get) {
  return [get](py::object self) { return view_of(get(self.cast<Class&>()), self); };
}
template <class Class, class Get>
auto flags_of(Get get) {
  return [get](py::object self) { return flag_view(get(self.cast<Class&>()), self); };
}
template <class Class, class M>
auto member_array(M Class::*member) {
  return array_of<Class>([member](const Class& c) -> const M& { return c.*member; });
}
template <class Class>
auto member_flags(std::vector<uint8_t> Class::*member) {
  return flags_of<Class>([member](const Class& c) -> const std::vector<uint8_t>& { return c.*member; });
}

std::string shape_text(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t k = 0; k < a.ndim(); ++k) s += (k ? ", " : "") + std::to_string(a.shape(k));
  return s + (a.ndim() == 1 ? ",)" : ")");
}

using FloatArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

FloatArray float_array(py::handle o, const std::string& field, const std::string& arg) {
  FloatArray a = FloatArray::ensure(o);
  if (!a) refuse(field, arg + " is not an array of numbers", "pass a numpy array (or nested lists) of floats");
  return a;
}

// Whole numbers only: a float array would be truncated silently.
std::vector<int64_t> integer_values(py::handle o, const std::string& field, const std::string& arg) {
  py::array a = py::array::ensure(o);
  const char kind = a ? a.dtype().kind() : 'O';
  if (!a || a.ndim() != 1 || (a.size() > 0 && kind != 'i' && kind != 'u'))
    refuse(field,
           arg + " must be a 1-D array of integers" +
               (a ? ", got dtype " + std::string(py::str(a.dtype())) + " and shape " + shape_text(a) : std::string()),
           "pass e.g. numpy.arange(1, N + 1)");
  if (kind == 'u' && a.size() > 0 && a.attr("max")().cast<uint64_t>() > uint64_t(std::numeric_limits<int64_t>::max()))
    refuse(field, arg + " holds a value beyond the int64 range");
  const auto v = py::array_t<int64_t, py::array::c_style | py::array::forcecast>::ensure(a);
  return {v.data(), v.data() + v.size()};
}

// ---- paths and the database --------------------------------------------------------------------

// str or os.PathLike.
std::string path_text(py::handle o, const std::string& field) {
  if (!py::isinstance<py::str>(o) && !py::hasattr(o, "__fspath__"))
    refuse(field, "must be a path (str or os.PathLike), got " + std::string(py::str(o.get_type().attr("__name__"))));
  py::object p = py::module_::import("os").attr("fsdecode")(o);
  return p.cast<std::string>();
}

// The materials and gases database: from the build tree the source tree's configs/ (what the CLIs
// read), from an installed module the copy installed beside it (GK_PY_DATABASE_FROM_MODULE).
std::string default_database() {
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&default_database), &info) == 0 || !info.dli_fname)
    return gk::default_database_dir();
  std::error_code ec;
  const fs::path dir = fs::weakly_canonical(fs::path(info.dli_fname).parent_path(), ec);
  if (dir == fs::weakly_canonical(GK_PY_BUILD_DIR, ec)) return gk::default_database_dir();
  const fs::path installed = (dir / GK_PY_DATABASE_FROM_MODULE).lexically_normal();
  return fs::is_regular_file(installed / "materials.toml", ec) ? installed.string() : gk::default_database_dir();
}

// A Domain of six bounds (m), checked as the readers check a file's container.
template <gk::Domain (*make)(double, double, double, double, double, double)>
gk::Domain checked_box(double x0, double x1, double y0, double y1, double z0, double z1) {
  gk::Domain d = make(x0, x1, y0, y1, z0, z1);
  gk::validate_domain(d, "", "");
  return d;
}

// ---- snapshots ---------------------------------------------------------------------------------

// A validated snapshot and the packing file it came from (named in messages; empty for arrays).
struct PySnapshot {
  gk::Snapshot snapshot;
  std::string source;
};

std::shared_ptr<PySnapshot> make_snapshot(py::object positions, py::object radii, const gk::Domain& domain,
                                          py::object ids, py::object material, const std::string& label,
                                          double sim_time, const std::string& dem_material, double youngs_modulus,
                                          double poisson_ratio) {
  auto p = std::make_shared<PySnapshot>();
  gk::Snapshot& s = p->snapshot;
  const FloatArray pos = float_array(positions, "position", "positions");
  if (pos.ndim() != 2 || pos.shape(1) != 3)
    refuse("position", "positions must have shape (N, 3), got " + shape_text(pos),
           "pass an N x 3 array of centres in m");
  const FloatArray rad = float_array(radii, "radius", "radii");
  if (rad.ndim() != 1) refuse("radius", "radii must have shape (N,), got " + shape_text(rad), "pass a 1-D array in m");
  s.position.resize(size_t(pos.shape(0)));
  for (size_t i = 0; i < s.position.size(); ++i) s.position[i] = {pos.at(i, 0), pos.at(i, 1), pos.at(i, 2)};
  s.radius.assign(rad.data(), rad.data() + rad.size());
  if (ids.is_none()) {  // 1..N in row order, as `packer import` numbers a table
    s.id.resize(s.radius.size());
    for (size_t i = 0; i < s.id.size(); ++i) s.id[i] = int64_t(i + 1);
  } else {
    s.id = integer_values(ids, "id", "ids");
  }
  if (!material.is_none())
    for (int64_t m : integer_values(material, "material", "material")) {
      if (m > std::numeric_limits<int32_t>::max())
        refuse("material", "material index " + std::to_string(m) + " is too large");
      s.material.push_back(int32_t(std::max<int64_t>(m, -1)));  // a negative index is validate()'s to name
    }
  s.container = domain;
  s.label = label;
  s.sim_time = sim_time;
  s.dem.material = dem_material;
  s.dem.youngs_modulus = youngs_modulus;
  s.dem.poisson_ratio = poisson_ratio;
  gk::validate(s, "", "");  // exactly the readers' checks
  return p;
}

// 0, 1, ..., -1 (the last) or a label, as the CLIs' --snapshot.
std::string snapshot_selector(py::handle which) {
  if (py::isinstance<py::str>(which)) return which.cast<std::string>();
  if (py::isinstance<py::bool_>(which) || !PyIndex_Check(which.ptr()))
    refuse("snapshot", "must be an index or a label", "give 0, 1, ..., -1 for the last, or a label");
  const auto i = py::reinterpret_steal<py::int_>(PyNumber_Index(which.ptr())).cast<long long>();
  if (i < -1)
    refuse("snapshot", std::to_string(i) + " counts from the end, which only -1 (the last) does",
           "give 0, 1, ..., -1 for the last, or a label");
  return std::to_string(i);
}

std::shared_ptr<PySnapshot> read_packing(py::object path, py::object which) {
  auto p = std::make_shared<PySnapshot>();
  p->source = path_text(path, "path");
  const std::string selector = snapshot_selector(which);
  py::gil_scoped_release release;
  p->snapshot = gk::read_snapshot(p->source, selector);
  return p;
}

void write_packing(py::object path, py::object snapshots, const std::string& generator, const std::string& config_text,
                   int64_t seed, double max_overlap, bool allow_overlap) {
  const std::string out = path_text(path, "path");
  if (out.empty()) refuse("path", "is empty", "give the packing file to write, e.g. packing.h5");
  std::vector<std::shared_ptr<PySnapshot>> list;
  if (py::isinstance<PySnapshot>(snapshots)) {
    list.push_back(snapshots.cast<std::shared_ptr<PySnapshot>>());
  } else if (py::isinstance<py::sequence>(snapshots) && !py::isinstance<py::str>(snapshots)) {
    for (py::handle item : snapshots) {
      if (!py::isinstance<PySnapshot>(item))
        refuse("snapshot", "item " + std::to_string(list.size()) + " is not a granular_keff.Snapshot");
      list.push_back(item.cast<std::shared_ptr<PySnapshot>>());
    }
  } else {
    refuse("snapshot", "must be a granular_keff.Snapshot or a list of them");
  }
  if (list.empty()) refuse("snapshot", "no snapshot to write", "pass at least one Snapshot");
  if (!(max_overlap >= 0 && max_overlap < 1))
    refuse("max_overlap", fmt::format("{:g} is outside [0, 1)", max_overlap),
           "a share of the smaller diameter; the default is 0.05");
  const gk::OverlapLimit limit{max_overlap, allow_overlap};
  py::gil_scoped_release release;
  std::vector<gk::NamedPath> inputs;
  for (const auto& s : list) inputs.push_back({"packing the snapshot was read from", s->source});
  gk::check_output_paths(inputs, {{"path", out}, {"XDMF beside path", gk::xdmf_path_for(out)}});
  gk::require_parent_dir(out, "path");
  gk::PackingFile f;
  f.provenance = gk::make_provenance(generator, config_text, seed);
  for (const auto& s : list) {
    gk::check_overlaps(s->snapshot, limit, s->source);  // as `packer import` and `packer lattice` do
    f.snapshots.push_back(s->snapshot);
  }
  gk::write_packing(out, f);
}

// ---- thermal -----------------------------------------------------------------------------------

// What a thermal run reads, converted while the GIL is held.
struct RunInputs {
  std::string config_path, database;
  std::vector<std::string> overrides;  // "section.key=value", as --set
  std::vector<double> pressures;       // empty: the config's
};

// A Python value in the --set spelling: TOML where it is one, a bare word for a string.
std::string set_value(py::handle v, const std::string& key) {
  if (py::isinstance<py::bool_>(v)) return v.cast<bool>() ? "true" : "false";
  if (py::isinstance<py::str>(v)) return v.cast<std::string>();
  if (PyIndex_Check(v.ptr()))
    return py::str(py::reinterpret_steal<py::int_>(PyNumber_Index(v.ptr()))).cast<std::string>();
  // repr of a float is the shortest text that reads back to the same double (and TOML reads it).
  if (py::isinstance(v, py::module_::import("numbers").attr("Real")))
    return py::repr(py::float_(py::reinterpret_borrow<py::object>(v))).cast<std::string>();
  if (py::isinstance<py::list>(v) || py::isinstance<py::tuple>(v)) {
    std::string s = "[";
    for (py::handle item : v) {
      if (py::isinstance<py::str>(item))
        refuse(key, "lists take numbers only", "e.g. {\"sweep.pressures\": [10, 1e3, 1e5]}");
      s += (s.size() > 1 ? ", " : "") + set_value(item, key);
    }
    return s + "]";
  }
  refuse(key,
         "has a value of type " + std::string(py::str(v.get_type().attr("__name__"))) + " that no config key takes",
         "give a str, a number, a bool or a list of numbers");
}

// {"gas.name": "helium"} or {"gas": {"name": "helium"}} -> "gas.name=helium".
void collect_overrides(py::handle d, const std::string& prefix, std::vector<std::string>& out) {
  for (auto [k, v] : py::reinterpret_borrow<py::dict>(d)) {
    if (!py::isinstance<py::str>(k)) refuse("config", "keys must be strings such as \"gas.name\"");
    const std::string key = prefix + k.cast<std::string>();
    if (py::isinstance<py::dict>(v))
      collect_overrides(v, key + ".", out);
    else
      out.push_back(key + "=" + set_value(v, key));
  }
}

RunInputs run_inputs(py::handle config, py::handle pressures, py::handle overrides, py::handle database) {
  RunInputs in;
  if (py::isinstance<py::dict>(config))
    collect_overrides(config, "", in.overrides);
  else if (!config.is_none())
    in.config_path = path_text(config, "config");
  if (!overrides.is_none()) {
    if (!py::isinstance<py::dict>(overrides))
      refuse("overrides", "must be a dict of config keys", "e.g. {\"gas.name\": \"helium\"}");
    collect_overrides(overrides, "", in.overrides);
  }
  in.database = database.is_none() ? default_database() : path_text(database, "database");
  if (!pressures.is_none()) {
    const FloatArray p = float_array(pressures, "pressures", "pressures");
    if (p.ndim() > 1)
      refuse("pressures", "must be a number or a 1-D sequence of numbers (Pa), got shape " + shape_text(p));
    if (p.size() == 0) refuse("pressures", "is empty", "give at least one pressure in Pa, or None for the config's");
    in.pressures.assign(p.data(), p.data() + p.size());
  }
  return in;
}

// The config and pressures exactly as `thermal solve|tensor` resolve them.
struct Run {
  gk::ThermalConfig config;
  std::vector<double> pressures;
};
Run load_run(const RunInputs& in) {
  Run r{gk::load_thermal_config(in.config_path, in.overrides, in.database), {}};
  r.pressures = gk::run_pressures(r.config, in.pressures, "pressures");
  return r;
}

std::vector<gk::SolveResult> solve(const PySnapshot& s, py::object config, py::object pressures, py::object overrides,
                                   py::object database) {
  const RunInputs in = run_inputs(config, pressures, overrides, database);
  py::gil_scoped_release release;
  const Run run = load_run(in);
  gk::check_solve_domain(s.snapshot.container, s.source);
  const gk::ThermalProblem problem(s.snapshot, run.config, s.source);
  return problem.solve(run.pressures);
}

std::vector<gk::TensorResult> tensor(const PySnapshot& s, py::object config, py::object pressures, py::object overrides,
                                     py::object database) {
  const RunInputs in = run_inputs(config, pressures, overrides, database);
  py::gil_scoped_release release;
  const Run run = load_run(in);
  const gk::TensorCell cell = gk::check_tensor_domain(s.snapshot.container, s.source);
  gk::check_tensor_config(cell, run.config);
  const gk::ThermalProblem problem(s.snapshot, run.config, s.source);
  return gk::solve_tensor_sweep(problem, run.pressures, s.source);
}

// What SolveResult and TensorResult tell alike of the network.
template <class T>
void def_network(py::class_<T>& c, const char* excluded_doc) {
  c.def_readonly("excluded_grains", &T::excluded_grains, excluded_doc)
      .def_readonly("excluded_clusters", &T::excluded_clusters, "Clusters those grains form.")
      .def_readonly("solver", &T::solver, "Linear solver used.")
      .def_property_readonly(
          "units",
          [](const T& r) {
            return py::dict("pair_contact"_a = r.units.pair_contact, "pair_gap"_a = r.units.pair_gap,
                            "wall_contact"_a = r.units.wall_contact, "wall_gap"_a = r.units.wall_gap);
          },
          "Contact units: dict of pair_contact, pair_gap, wall_contact, wall_gap counts.");
}

// ---- structure ---------------------------------------------------------------------------------

gk::StructureResult analyse(const PySnapshot& s, double threshold, int ordered_s6, double gap_epsilon,
                            double wall_exclusion, double max_overlap, bool allow_overlap) {
  gk::StructureOptions o;
  o.s6_threshold = threshold;
  o.ordered_s6 = ordered_s6;
  o.gap_epsilon = gap_epsilon;
  o.wall_exclusion_diameters = wall_exclusion;
  o.overlap = {max_overlap, allow_overlap};
  gk::check_structure_options(o, gk::OptionSpelling::Python);
  py::gil_scoped_release release;
  gk::StructureResult r = gk::analyse_structure(s.snapshot, o, s.source);
  gk::check_interior_left(r, s.source, gk::OptionSpelling::Python);
  return r;
}

// K and its eigen-analysis, which TensorResult and BulkTensor name alike.
template <class T>
void def_tensor(py::class_<T>& c, const char* k_doc) {
  c.def_property_readonly("K", member_array(&T::k), k_doc)
      .def_property_readonly("eigenvalues", member_array(&T::eigenvalues),
                             "Eigenvalues of (K + K^T) / 2, ascending, W/(m K).")
      .def_property_readonly("principal_directions", member_array(&T::principal), "Columns: unit principal directions.")
      .def_readonly("asymmetry", &T::asymmetry, "||K - K^T||_F / ||K||_F.")
      .def_readonly("anisotropy", &T::anisotropy, "Largest / smallest eigenvalue.");
}

// ---- docstrings --------------------------------------------------------------------------------

constexpr const char* kModuleDoc = R"(granular_keff: effective thermal conductivity of granular media on numpy arrays.

Build a packing from arrays (or read one), then compute, and get numpy arrays back:

    import numpy as np, granular_keff as gk
    dom = gk.Domain.box(0, 4e-3, 0, 4e-3, 0, 4e-3)
    snap = gk.Snapshot(positions, radii, dom)          # N x 3 and N, in m
    for r in gk.solve(snap, {"gas.name": "helium"}, pressures=[10, 1e3, 1e5]):
        print(r.pressure, r.k_eff_flux)                # Pa, W/(m K)
    s = gk.analyse_structure(snap)                     # radical cells, phi_V, S6, q6
    gk.write_packing("packing.h5", snap)               # the CLIs' format, XDMF beside it

The numbers are those of the command-line stages (`thermal solve`, `thermal tensor`,
`structure analyse`) on the same packing, bit for bit: both call the same library functions.
Units are SI throughout: m, Pa, K, W, W/(m K). Every array returned is a read-only numpy view
that keeps its owner alive. Bad input raises InputError (a ValueError) naming the file, the field
and a fix; nothing is written then.
)";

constexpr const char* kInputErrorDoc = R"(Bad input: a packing, config, option or array that cannot be right.

A ValueError. Attributes (str, empty when not known): file (the file concerned, or '' for an
argument), field (the dataset, config key or argument, e.g. 'radius', 'gas.name',
'/snapshots/000/position'), problem (what is wrong), fix (what to do).)";

constexpr const char* kConfigArgs = R"(
snapshot: a Snapshot.
config: None (the built-in defaults), the path of a thermal TOML config (as `thermal --config`),
    or a dict of config keys as `thermal --set` takes them, e.g.
    {"gas.name": "helium", "model.contact_radius": "overlap", "packing.max_overlap": 0.1};
    nested dicts ({"gas": {"name": "helium"}}) work too.
pressures: gas pressures in Pa (a number or a sequence), as `--pressures`; None: the config's
    sweep.pressures, else gas.pressure.
overrides: a dict of config keys applied on top of a TOML `config` (as --set with --config).
database: directory with materials.toml and gases.toml (default: the project's configs/).
)";

}  // namespace

PYBIND11_MODULE(granular_keff, m) {
  m.doc() = kModuleDoc;
  m.attr("__version__") = gk::project_version();
  m.attr("git_revision") = gk::git_revision();
  m.def(
      "default_database", &default_database,
      "The directory whose materials.toml and gases.toml solve and tensor read unless given `database`: the "
      "source tree's configs/ for the module of a build tree (as the CLIs), the installed copy for an installed one.");

  py::dict attrs("file"_a = "", "field"_a = "", "problem"_a = "", "fix"_a = "");
  g_input_error = PyErr_NewExceptionWithDoc("granular_keff.InputError", kInputErrorDoc, PyExc_ValueError, attrs.ptr());
  if (!g_input_error) throw py::error_already_set();
  m.add_object("InputError", py::handle(g_input_error));
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const gk::InputError& e) {
      raise_input_error(e);
    } catch (const py::builtin_exception&) {
      throw;                                 // pybind11's own (TypeError, StopIteration, ...): its translator's
    } catch (const std::runtime_error& e) {  // HDF5, file system: the CLIs' exit 1
      PyErr_SetString(PyExc_RuntimeError, gk::InputError::printable(e.what()).c_str());
    }
  });

  // ---- Domain
  py::class_<gk::Domain>(m, "Domain", R"(The simulation domain: a cylinder or a box with its axis along z.

Plates (the thermal boundary) lie at z_bottom and z_top unless z is periodic; the hot plate is
the top one. Make one with Domain.box, Domain.cylinder, Domain.laterally_periodic or
Domain.periodic; lengths in m.)")
      .def_static("box", &checked_box<&gk::Domain::box>, "x0"_a, "x1"_a, "y0"_a, "y1"_a, "z_bottom"_a, "z_top"_a,
                  "A walled box x0..x1, y0..y1 (m) between plates at z_bottom and z_top (m).")
      .def_static(
          "cylinder",
          [](double radius, double zb, double zt, std::array<double, 2> center) {
            gk::Domain d = gk::Domain::cylinder(center[0], center[1], radius, zb, zt);
            gk::validate_domain(d, "", "");
            return d;
          },
          "radius"_a, "z_bottom"_a, "z_top"_a, "center"_a = std::array<double, 2>{0, 0},
          "A cylinder of `radius` (m) about the vertical axis through `center` (x, y in m), between plates "
          "at z_bottom and z_top (m).")
      .def_static("laterally_periodic", &checked_box<&gk::Domain::laterally_periodic_box>, "x0"_a, "x1"_a, "y0"_a,
                  "y1"_a, "z_bottom"_a, "z_top"_a,
                  "A box periodic along x (x0..x1) and y (y0..y1), in m, between plates at z_bottom and z_top (m) "
                  "(LIGGGHTS `boundary p p f`). Centres must lie in [x0, x1) and [y0, y1): see Domain.wrap.")
      .def_static("periodic", &checked_box<&gk::Domain::periodic_box>, "x0"_a, "x1"_a, "y0"_a, "y1"_a, "z0"_a, "z1"_a,
                  "A cell periodic along x, y and z (m), without plates: a bulk sample for `tensor`.")
      .def_property_readonly("kind", &gk::Domain::kind_name, "'cylinder', 'box' or 'periodic-box' (the file's kind).")
      .def_property_readonly(
          "periodic_axes",
          [](const gk::Domain& d) { return py::make_tuple(d.periodic(0), d.periodic(1), d.periodic(2)); },
          "(x, y, z): which axes are periodic.")
      .def_property_readonly("has_plates", &gk::Domain::has_plates, "True unless z is periodic.")
      .def_property_readonly("lower", &gk::Domain::lower, "Lower corner of the bounding box (x, y, z), m.")
      .def_property_readonly("upper", &gk::Domain::upper, "Upper corner of the bounding box (x, y, z), m.")
      .def_property_readonly("lengths", &gk::Domain::lengths, "Edge lengths of the bounding box, m.")
      .def_property_readonly(
          "z_bottom", [](const gk::Domain& d) { return d.z_bottom; }, "Bottom plate (or lower z bound), m.")
      .def_property_readonly(
          "z_top", [](const gk::Domain& d) { return d.z_top; }, "Top plate (or upper z bound), m.")
      .def_property_readonly("height", &gk::Domain::height, "z_top - z_bottom, m.")
      .def_property_readonly(
          "radius", [](const gk::Domain& d) { return d.is_cylinder() ? py::object(py::float_(d.radius)) : py::none(); },
          "Cylinder radius in m (None for a box).")
      .def_property_readonly(
          "center", [](const gk::Domain& d) { return py::make_tuple(d.axis_x(), d.axis_y()); },
          "Centre of the cross-section (x, y), m.")
      .def_property_readonly("cross_section", &gk::Domain::cross_section, "Cross-section area, m^2.")
      .def_property_readonly("volume", &gk::Domain::volume, "Volume, m^3.")
      .def(
          "wrap",
          [](const gk::Domain& d, py::object points) {
            const FloatArray p = float_array(points, "points", "points");
            if (p.ndim() != 2 || p.shape(1) != 3) refuse("points", "must have shape (N, 3), got " + shape_text(p));
            py::array_t<double> out({p.shape(0), py::ssize_t(3)});
            auto o = out.mutable_unchecked<2>();
            for (py::ssize_t i = 0; i < p.shape(0); ++i) {
              const gk::Vec3 w = d.wrap({p.at(i, 0), p.at(i, 1), p.at(i, 2)});
              for (int k = 0; k < 3; ++k) o(i, k) = w[k];
            }
            return out;
          },
          "points"_a, "A new N x 3 array: `points` (m) moved by whole periods into [min, max) along periodic axes.")
      .def("__repr__", [](const gk::Domain& d) { return "<granular_keff.Domain " + d.describe() + ">"; });

  // ---- Snapshot
  py::class_<PySnapshot, std::shared_ptr<PySnapshot>>(m, "Snapshot", R"(Grains in a domain: centres, radii, ids.

Snapshot(positions, radii, domain, ids=None, material=None, *, label='', sim_time=0.0,
         dem_material='unknown', youngs_modulus=0.0, poisson_ratio=0.0)

positions: N x 3 centres, m. radii: N radii, m. domain: a Domain. ids: N distinct integers
(default 1..N). material: N material indices >= 0 (optional). label, sim_time (s): what the
packing file records. dem_material, youngs_modulus (Pa) and poisson_ratio: the DEM's, used by the
contact radius rule model.contact_radius = "hertz-rescaled" (the default; 0 = unknown).

The arrays are copied and checked exactly as the packing readers check a file (InputError naming
the field: NaN or non-positive radii, grains outside the domain, duplicate ids, ...).)")
      .def(py::init(&make_snapshot), "positions"_a, "radii"_a, "domain"_a, "ids"_a = py::none(),
           "material"_a = py::none(), py::kw_only(), "label"_a = "", "sim_time"_a = 0.0, "dem_material"_a = "unknown",
           "youngs_modulus"_a = 0.0, "poisson_ratio"_a = 0.0)
      .def_property_readonly(
          "positions", array_of<PySnapshot>([](const PySnapshot& s) -> const auto& { return s.snapshot.position; }),
          "Grain centres, N x 3, m (read-only view).")
      .def_property_readonly("radii",
                             array_of<PySnapshot>([](const PySnapshot& s) -> const auto& { return s.snapshot.radius; }),
                             "Grain radii, N, m (read-only view).")
      .def_property_readonly("ids",
                             array_of<PySnapshot>([](const PySnapshot& s) -> const auto& { return s.snapshot.id; }),
                             "Grain ids, N (read-only view).")
      .def_property_readonly(
          "material",
          [](py::object self) -> py::object {
            const auto& s = self.cast<PySnapshot&>().snapshot;
            return s.material.empty() ? py::none() : py::object(vector_view(s.material, self));
          },
          "Material index per grain (read-only view), or None for a single material.")
      .def_property_readonly(
          "domain", [](const PySnapshot& s) { return s.snapshot.container; }, "The Domain (a copy).")
      .def_property_readonly(
          "label", [](const PySnapshot& s) { return s.snapshot.label; }, "Snapshot label.")
      .def_property_readonly(
          "sim_time", [](const PySnapshot& s) { return s.snapshot.sim_time; }, "Simulated time, s.")
      .def_property_readonly(
          "dem_material", [](const PySnapshot& s) { return s.snapshot.dem.material; },
          "Material name recorded by the DEM.")
      .def_property_readonly(
          "youngs_modulus", [](const PySnapshot& s) { return s.snapshot.dem.youngs_modulus; },
          "Young's modulus used in the DEM, Pa (0 = unknown).")
      .def_property_readonly(
          "poisson_ratio", [](const PySnapshot& s) { return s.snapshot.dem.poisson_ratio; },
          "Poisson ratio used in the DEM (0 = unknown).")
      .def_property_readonly(
          "source", [](const PySnapshot& s) { return s.source; },
          "The packing file it was read from ('' when built from arrays).")
      .def_property_readonly(
          "packing_fraction", [](const PySnapshot& s) { return gk::container_packing_fraction(s.snapshot); },
          "Solid volume / domain volume (no wall correction).")
      .def("__len__", [](const PySnapshot& s) { return s.snapshot.size(); })
      .def("__repr__", [](const PySnapshot& s) {
        return fmt::format("<granular_keff.Snapshot '{}': {} grains in {}>", s.snapshot.label, s.snapshot.size(),
                           s.snapshot.container.describe());
      });

  m.def("read_packing", &read_packing, "path"_a, "snapshot"_a = -1,
        R"(Read one snapshot of a packing file (HDF5, the format of `packer`; docs/packing-format.md).

path: the file. snapshot: index 0, 1, ... (-1 = the last) or a label. The snapshot is validated
as every stage validates it; InputError names the file and the dataset otherwise.)");
  m.def("write_packing", &write_packing, "path"_a, "snapshot"_a, py::kw_only(),
        "generator"_a = "granular_keff.write_packing", "config_text"_a = "", "seed"_a = 0, "max_overlap"_a = 0.05,
        "allow_overlap"_a = false,
        R"(Write a packing file (HDF5) and its XDMF description beside it, as `packer` writes them.

path: the .h5 file. snapshot: a Snapshot or a list of them (one group each). generator,
config_text, seed: recorded in the file's provenance. max_overlap: largest grain-grain or
grain-plate overlap as a share of the smaller diameter (default 0.05); allow_overlap=True accepts
larger ones (artificial media), as `packer --max-overlap/--allow-overlap`.

Refused before anything is written (InputError): a path that is one of the packings the
snapshots were read from, a directory, a missing parent directory, overlaps beyond the limit.
The file is written to a temporary sibling and renamed into place.)");

  // ---- solve
  py::class_<gk::SolveResult> solve_result(m, "SolveResult",
                                           "One steady solve of the network at one gas pressure (see solve).");
  def_network(solve_result, "Grains without a thermal path to a plate.");
  solve_result.def_readonly("pressure", &gk::SolveResult::pressure, "Gas pressure, Pa.")
      .def_readonly("k_eff_flux", &gk::SolveResult::k_eff_flux, "k_eff from the plate heat flow (eq. 2-13), W/(m K).")
      .def_readonly("k_eff_gradient", &gk::SolveResult::k_eff_gradient,
                    "k_eff from the fitted interior gradient (eq. 2-14), W/(m K); NaN for a bed too thin for the fit.")
      .def_readonly("gradient", &gk::SolveResult::gradient, "Fitted dT/dz of eq. 2-14, K/m (NaN without a fit).")
      .def_readonly("heat_in", &gk::SolveResult::heat_in, "Heat from the hot plate, W.")
      .def_readonly("heat_out", &gk::SolveResult::heat_out, "Heat into the cold plate, W.")
      .def_readonly("heat_balance", &gk::SolveResult::heat_balance, "|heat_in - heat_out| / heat_in.")
      .def_readonly("residual", &gk::SolveResult::residual, "True relative residual of the linear solve.")
      .def_readonly("length", &gk::SolveResult::length, "L of eq. 2-13 (plate separation), m.")
      .def_readonly("delta_t", &gk::SolveResult::delta_t, "Plate temperature difference, K.")
      .def_property_readonly(
          "alpha_mean",
          [](const gk::SolveResult& r) {
            return r.model.has_gas ? py::object(py::float_(r.model.mean_alpha)) : py::none();
          },
          "Mean k_s / k'_g over the units with gas (None in a vacuum).")
      .def_property_readonly(
          "chi_mean", [](const gk::SolveResult& r) { return r.model.mean_chi; },
          "Mean chi over the units that used cylinders.")
      .def_property_readonly(
          "iterations", [](const gk::SolveResult& r) { return r.timings.iterations; },
          "Iterations of an iterative solver (0 for a direct one).")
      .def_property_readonly(
          "time_s",
          [](const gk::SolveResult& r) {
            return r.build_s + r.timings.analyse_s + r.timings.factorize_s + r.timings.solve_s;
          },
          "Wall time of this solve, s.")
      // The operating point (issue 20): absolute temperatures, k(T), radiation, heat sources.
      .def_readonly("absolute", &gk::SolveResult::absolute,
                    "True for an operating-point solve: temperatures in K (else K above the cold plate).")
      .def_readonly("mean_temperature", &gk::SolveResult::mean_temperature, "Mean plate temperature, K.")
      .def_readonly("picard_iterations", &gk::SolveResult::iterations,
                    "Nonlinear (Picard) iterations; 0 for the linear solve.")
      .def_readonly("heated", &gk::SolveResult::heated, "True with a heat source (k_eff is then NaN).")
      .def_readonly("power_generated", &gk::SolveResult::power_generated, "Heat generated in the grains, W.")
      .def_readonly("heat_out_bottom", &gk::SolveResult::heat_out_bottom, "Heat leaving through the bottom plate, W.")
      .def_readonly("heat_out_top", &gk::SolveResult::heat_out_top, "Heat leaving through the top plate, W.")
      .def_readonly("t_max", &gk::SolveResult::t_max, "Hottest grain's temperature, K (heated beds).")
      .def_readonly("k_slab", &gk::SolveResult::k_slab,
                    "Conductivity of a uniform slab with the same source and plates peaking at t_max, W/(m K).")
      .def_readonly("radiative_share", &gk::SolveResult::radiative_share,
                    "Share of the heat carried by radiation (mid-plane; heated: at the plates); NaN without.")
      .def_property_readonly("temperature", member_array(&gk::SolveResult::temperature),
                             "Grain temperatures, K above the cold plate (absolute: in K), per grain (NaN where excluded).")
      .def_property_readonly("heat_flow", member_array(&gk::SolveResult::heat_flow),
                             "H_flow per grain: the sum of its outflows, W.")
      .def_property_readonly("heat_moment", member_array(&gk::SolveResult::heat_moment),
                             "sum_c x_c H_c per grain, N x 3, W m.")
      .def_property_readonly("included", member_flags(&gk::SolveResult::included),
                             "Per grain: True where solved for (not excluded, not held in a grain layer).")
      .def("__repr__", [](const gk::SolveResult& r) {
        return fmt::format("<granular_keff.SolveResult P={:g} Pa k_eff_flux={:.6g} W/(m K)>", r.pressure, r.k_eff_flux);
      });

  m.def("solve", &solve, "snapshot"_a, "config"_a = py::none(), "pressures"_a = py::none(), py::kw_only(),
        "overrides"_a = py::none(), "database"_a = py::none(),
        (std::string(R"(Steady heat conduction through the packing between its plates (`thermal solve`).

Returns a list of SolveResult, one per pressure in order, each with k_eff_flux and
k_eff_gradient (W/(m K)), the per-grain arrays temperature (K), heat_flow (W), included, the unit
counts, residual and heat_balance. The network is built once; the GIL is released meanwhile.
)") + kConfigArgs +
         "\nRaises InputError for a bad config or packing, a periodic cell (use tensor), or a result that cannot be "
         "right.")
            .c_str());

  // ---- tensor
  py::class_<gk::BulkTensor> bulk(m, "BulkTensor",
                                  "The bulk tensor of a laterally periodic bed: flux and gradient "
                                  "averaged over the interior slab of eq. 2-14, K = -F G^-1.");
  bulk.def_readonly("valid", &gk::BulkTensor::valid, "False when the bed has no bulk tensor (see absent_reason).")
      .def_readonly("absent_reason", &gk::BulkTensor::absent_reason, "Why valid is False ('' otherwise).")
      .def_property_readonly(
          "slab", [](const gk::BulkTensor& b) { return py::make_tuple(b.slab.z_a, b.slab.z_b); },
          "Interior slab (z_a, z_b), m.")
      .def_property_readonly("flux", member_array(&gk::BulkTensor::flux),
                             "Columns: slab mean flux of each problem, W/m^2.")
      .def_property_readonly("gradient", member_array(&gk::BulkTensor::gradient),
                             "Columns: slab mean gradient of each problem, K/m.");
  def_tensor(bulk, "K_bulk, 3 x 3, W/(m K).");

  py::class_<gk::TensorResult> tensor_result(m, "TensorResult",
                                             "The effective conductivity tensor at one gas pressure (see tensor).");
  def_tensor(tensor_result, "K, 3 x 3, W/(m K): column a is -<q> for a unit gradient along a.");
  def_network(tensor_result, "Grains in finite clusters (no loop around the cell), left out.");
  tensor_result.def_readonly("pressure", &gk::TensorResult::pressure, "Gas pressure, Pa.")
      .def_property_readonly(
          "cell",
          [](const gk::TensorResult& r) {
            return r.cell == gk::TensorCell::FullyPeriodic ? "fully-periodic" : "laterally-periodic";
          },
          "'fully-periodic' or 'laterally-periodic'.")
      .def_property_readonly("K_grain_moment", member_array(&gk::TensorResult::k_grain_moment),
                             "The volume mean of the grain tensor (eq. 4-2), 3 x 3, W/(m K).")
      .def_property_readonly(
          "heat_balance",
          [](const gk::TensorResult& r) {
            return std::array<double, 3>{r.axes[0].heat_balance, r.axes[1].heat_balance, r.axes[2].heat_balance};
          },
          "Heat balance of the x, y, z problems.")
      .def_property_readonly(
          "residual",
          [](const gk::TensorResult& r) {
            return std::array<double, 3>{r.axes[0].residual, r.axes[1].residual, r.axes[2].residual};
          },
          "Relative residual of the x, y, z problems.")
      .def_readonly("bonds", &gk::TensorResult::bonds, "Units of the jump network.")
      .def_readonly("factorizations", &gk::TensorResult::factorizations, "Matrix factorisations made.")
      .def_property_readonly(
          "theta", member_array(&gk::TensorResult::theta),
          "Periodic temperature part per grain, N x 3 (per 1 K/m along x, y, z), K m; NaN where excluded.")
      .def_property_readonly("included", member_flags(&gk::TensorResult::included),
                             "Per grain: True where solved for in every column.")
      .def_property_readonly(
          "plate",
          [](const gk::TensorResult& r) -> py::object {
            if (r.cell != gk::TensorCell::LaterallyPeriodic) return py::none();
            const gk::PlateColumn& p = r.plate;
            return py::dict("k_eff_flux"_a = p.k_eff_flux, "k_eff_gradient"_a = p.k_eff_gradient,
                            "kzz_vs_k_eff_gradient"_a = p.gradient_gap, "kzz_vs_k_eff_flux"_a = p.flux_gap,
                            "plate_heat_balance"_a = p.plate_heat_balance, "nominal_gradient"_a = p.nominal_gradient,
                            "interior_gradient"_a = p.interior_gradient);
          },
          "Laterally periodic beds: the z plate problem as `thermal solve` reports it (dict; W/(m K), K/m), else None.")
      .def_property_readonly(
          "bulk",
          [](py::object self) -> py::object {
            const auto& r = self.cast<gk::TensorResult&>();
            if (r.cell != gk::TensorCell::LaterallyPeriodic) return py::none();
            return py::cast(&r.bulk, py::return_value_policy::reference_internal, self);
          },
          "Laterally periodic beds: the BulkTensor of the interior slab (check .valid), else None.")
      .def("__repr__", [](const gk::TensorResult& r) {
        return fmt::format("<granular_keff.TensorResult P={:g} Pa eigenvalues=({:.6g}, {:.6g}, {:.6g}) W/(m K)>",
                           r.pressure, r.eigenvalues[0], r.eigenvalues[1], r.eigenvalues[2]);
      });

  m.def("tensor", &tensor, "snapshot"_a, "config"_a = py::none(), "pressures"_a = py::none(), py::kw_only(),
        "overrides"_a = py::none(), "database"_a = py::none(),
        (std::string(R"(The effective conductivity tensor K by homogenisation (`thermal tensor`).

For a fully periodic cell (Domain.periodic) and a laterally periodic bed between plates
(Domain.laterally_periodic). Returns a list of TensorResult, one per pressure, with K (3 x 3,
W/(m K)), eigenvalues, principal_directions and, for a bed between plates, the bulk tensor of
the interior slab (.bulk) and the plate problem (.plate). The GIL is released meanwhile.
)") + kConfigArgs +
         "\nRaises InputError for another domain, a network that does not percolate, or a result that cannot be right.")
            .c_str());

  // ---- structure
  auto structure = py::class_<gk::StructureResult>(m, "StructureResult",
                                                   R"(Per-grain structure and the global means (see analyse_structure).

Per grain (read-only arrays): volume (radical cell, m^3; NaN when unbounded or hidden), phi_V,
S6, q6, faces, contacts, gap_neighbours, interior, near_wall, cell_flags. Means over the interior
grains: mean_phi_V, mean_S6, mean_q6, ordered_fraction, mean_coordination, mean_gap_neighbours;
container_packing_fraction; the exclusion counts grains_interior, grains_near_wall, ... (also all
in .globals).)");
  const auto grain_field = [&](const char* name, auto member, const char* doc) {
    structure.def_property_readonly(
        name, array_of<gk::StructureResult>([member](const gk::StructureResult& r) -> const auto& {
          return r.grains.*member;
        }),
        doc);
  };
  const auto grain_flag = [&](const char* name, std::vector<uint8_t> gk::GrainStructure::*member, const char* doc) {
    structure.def_property_readonly(
        name, flags_of<gk::StructureResult>([member](const gk::StructureResult& r) -> const auto& {
          return r.grains.*member;
        }),
        doc);
  };
  for (const gk::StructureField& f : gk::kStructureFields)  // the grains' radius lives in the Snapshot
    std::visit(
        [&](const auto& c) {
          using C = std::decay_t<decltype(c)>;
          if constexpr (std::is_same_v<C, gk::ByteColumn>) {
            if (c.max == 1) grain_flag(f.name, c.member, f.description);
            else grain_field(f.name, c.member, f.description);
          } else if constexpr (!std::is_same_v<C, gk::GrainRadius>) {
            grain_field(f.name, c, f.description);
          }
        },
        f.column);
  const auto globals = [](const gk::StructureResult& r) {
    py::dict d("grains"_a = r.globals.grains);
    for (const auto& [k, v] : gk::structure_global_values(r.globals)) d[k] = v;
    gk::ExclusionCounts c = r.globals.counts;
    for (const auto& [k, v] : gk::structure_count_fields(c)) d[k] = *v;
    return d;
  };
  structure.def_property_readonly("globals", globals,
                                  "Means and exclusion counts by the names of the JSON line (dict).");
  py::dict names = globals(gk::StructureResult{});
  for (const auto& item : names) {
    const std::string key = item.first.cast<std::string>();
    structure.def_property_readonly(
        key.c_str(), [globals, key](const gk::StructureResult& r) -> py::object { return globals(r)[key.c_str()]; },
        ("Global value " + key + " (see .globals).").c_str());
  }
  structure.def("__repr__", [](const gk::StructureResult& r) {
    return fmt::format("<granular_keff.StructureResult {} grains, {} interior, mean phi_V {:.6g}, mean S6 {:.6g}>",
                       r.globals.grains, r.globals.counts.interior, r.globals.mean_phi_v, r.globals.mean_s6);
  });

  m.def("analyse_structure", &analyse, "snapshot"_a, py::kw_only(), "threshold"_a = 0.7, "ordered_s6"_a = 10,
        "gap_epsilon"_a = 0.5, "wall_exclusion"_a = 1.0, "max_overlap"_a = 0.05, "allow_overlap"_a = false,
        R"(Radical Voronoi cells, bond order S6/q6, contacts and the global means (`structure analyse`).

threshold: d6 above this is an ordered bond (paper 0.7). ordered_s6: grains with S6 >= this
count in ordered_fraction. gap_epsilon: gaps h <= eps r_ij count as gap neighbours.
wall_exclusion: grains within this many of their diameters of a wall are not interior.
max_overlap, allow_overlap: the overlap limit, as in write_packing.

Returns a StructureResult. The Voronoi step runs without the GIL. Raises InputError for
options that cannot mean anything, fewer than 13 grains, coincident centres, overlaps beyond the
limit, or no interior grain left.)");
}
