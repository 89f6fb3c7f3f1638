#include "gk/h5.hpp"

#include <algorithm>
#include <stdexcept>

#include "gk/error.hpp"

namespace gk::h5 {
namespace {

struct SilenceHdf5Errors {
  SilenceHdf5Errors() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }
} silence_hdf5_errors;

constexpr const char* kDamagedFix =
    "the file is damaged or was not written by granular-keff: write it again with the stage that made it";

// The most specific line of the current HDF5 error stack (e.g. "incorrect metadata checksum").
std::string hdf5_reason() {
  std::string reason;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_DOWNWARD,
           [](unsigned, const H5E_error2_t* e, void* out) -> herr_t {
             if (e->desc && *e->desc) *static_cast<std::string*>(out) = e->desc;
             return 0;
           },
           &reason);
  return reason.empty() ? "" : " (HDF5: " + reason + ")";
}

// "/snapshots/000" + "radius" -> "/snapshots/000/radius", for messages.
std::string object_path(hid_t loc, const std::string& name) {
  std::string base;
  ssize_t n = H5Iget_name(loc, nullptr, 0);
  if (n > 0) {
    base.assign(static_cast<size_t>(n), '\0');
    H5Iget_name(loc, base.data(), base.size() + 1);
  }
  if (name.empty()) return base.empty() ? "/" : base;
  if (!name.empty() && name[0] == '/') return name;
  return (base.empty() || base.back() != '/' ? base + "/" : base) + name;
}

std::string file_name(hid_t loc) {
  ssize_t n = H5Fget_name(loc, nullptr, 0);
  if (n <= 0) return "";
  std::string s(static_cast<size_t>(n), '\0');
  H5Fget_name(loc, s.data(), s.size() + 1);
  return s;
}

// Read-side failures are bad input: they name the file and the object, never a bare "HDF5: ...".
[[noreturn]] void input_error(hid_t loc, const std::string& name, const std::string& problem,
                              const std::string& fix = kDamagedFix) {
  const std::string reason = hdf5_reason();  // before any other call clears the stack
  throw InputError(file_name(loc), object_path(loc, name), problem + reason, fix);
}

// H5Dopen2 / H5Gopen2 failed: "missing" when there is no such link, else why HDF5 could not
// open it (the reason is taken before the existence check clears the error stack).
[[noreturn]] void open_failed(hid_t loc, const std::string& name, const std::string& kind,
                              const std::string& fix) {
  const std::string reason = hdf5_reason();
  if (!exists(loc, name)) throw InputError(file_name(loc), object_path(loc, name), "missing " + kind, fix);
  throw InputError(file_name(loc), object_path(loc, name), "cannot open " + kind + reason, kDamagedFix);
}

void check(herr_t rc, const std::string& what) {
  if (rc < 0) throw std::runtime_error("HDF5: " + what + hdf5_reason());
}

hid_t checked(hid_t id, const std::string& what) {
  if (id < 0) throw std::runtime_error("HDF5: " + what + hdf5_reason());
  return id;
}

template <class T>
void write_impl(hid_t loc, const std::string& name, const std::vector<T>& v, size_t cols,
                hid_t type) {
  std::vector<hsize_t> d;
  if (cols == 0) {
    d = {v.size()};
  } else {
    if (v.size() % cols != 0) throw std::logic_error("h5::write: size not a multiple of cols");
    d = {v.size() / cols, cols};
  }
  Handle space(checked(H5Screate_simple(static_cast<int>(d.size()), d.data(), nullptr),
                       "dataspace " + name), H5Sclose);
  // Contiguous and uncompressed: deflate cost more than the solve and saves little on floats.
  Handle ds(checked(H5Dcreate2(loc, name.c_str(), type, space.id(), H5P_DEFAULT, H5P_DEFAULT,
                               H5P_DEFAULT), "create dataset " + name), H5Dclose);
  if (!v.empty())
    check(H5Dwrite(ds.id(), type, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()), "write " + name);
}

Handle open_dataset(hid_t loc, const std::string& name) {
  hid_t id = H5Dopen2(loc, name.c_str(), H5P_DEFAULT);
  if (id < 0) open_failed(loc, name, "dataset", "see docs/packing-format.md for the layout");
  return Handle(id, H5Dclose);
}

// Bytes the dataset claims against bytes it stores: a damaged or hostile shape must not make
// us allocate memory the file never held.
void check_stored_size(hid_t ds, hid_t loc, const std::string& name, hsize_t npoints, size_t type_size) {
  const hsize_t logical = npoints * type_size;
  const hsize_t stored = H5Dget_storage_size(ds);
  Handle dcpl(H5Dget_create_plist(ds), H5Pclose);
  const bool contiguous = dcpl.valid() && H5Pget_layout(dcpl.id()) == H5D_CONTIGUOUS;
  // Compressed chunks may legitimately store far less than they hold; cap the ratio.
  const bool ok = contiguous ? stored >= logical : logical <= 10000 * stored + (1u << 20);
  if (!ok)
    input_error(loc, name, "declares " + std::to_string(npoints) + " values but stores only " +
                               std::to_string(stored) + " bytes");
}

template <class T>
std::vector<T> read_impl(hid_t loc, const std::string& name, hid_t type, bool integer) {
  Handle ds = open_dataset(loc, name);
  Handle ftype(H5Dget_type(ds.id()), H5Tclose);
  const H5T_class_t cls = ftype.valid() ? H5Tget_class(ftype.id()) : H5T_NO_CLASS;
  if (integer ? cls != H5T_INTEGER : (cls != H5T_FLOAT && cls != H5T_INTEGER))
    input_error(loc, name, integer ? "must hold integers" : "must hold numbers",
                "see docs/packing-format.md for the datasets and their types");
  Handle space(H5Dget_space(ds.id()), H5Sclose);
  const hssize_t n = space.valid() ? H5Sget_simple_extent_npoints(space.id()) : -1;
  if (n < 0) input_error(loc, name, "unreadable dataspace");
  if (n == 0) return {};
  check_stored_size(ds.id(), loc, name, static_cast<hsize_t>(n), H5Tget_size(ftype.id()));
  std::vector<T> v(static_cast<size_t>(n));
  if (H5Dread(ds.id(), type, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) < 0)
    input_error(loc, name, "cannot read dataset");
  return v;
}

// Opens an attribute that holds one value of class `want` (several allowed for numbers).
Handle open_scalar_attr(hid_t loc, const std::string& name, std::initializer_list<H5T_class_t> want,
                        const std::string& kind) {
  Handle a(H5Aopen(loc, name.c_str(), H5P_DEFAULT), H5Aclose);
  if (!a.valid()) input_error(loc, name, "cannot open attribute");
  Handle type(H5Aget_type(a.id()), H5Tclose);
  const H5T_class_t cls = type.valid() ? H5Tget_class(type.id()) : H5T_NO_CLASS;
  if (std::find(want.begin(), want.end(), cls) == want.end())
    input_error(loc, name, "attribute must be " + kind, "see docs/packing-format.md for the attributes");
  Handle space(H5Aget_space(a.id()), H5Sclose);
  if (!space.valid() || H5Sget_simple_extent_npoints(space.id()) != 1)
    input_error(loc, name, "attribute must hold a single value", "see docs/packing-format.md for the attributes");
  return a;
}

void write_attr(hid_t loc, const std::string& name, hid_t type, const void* data) {
  if (H5Aexists(loc, name.c_str()) > 0) H5Adelete(loc, name.c_str());
  Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  Handle a(checked(H5Acreate2(loc, name.c_str(), type, space.id(), H5P_DEFAULT, H5P_DEFAULT),
                   "create attribute " + name), H5Aclose);
  check(H5Awrite(a.id(), type, data), "write attribute " + name);
}

}  // namespace

Handle& Handle::operator=(Handle&& o) noexcept {
  if (this != &o) {
    if (id_ >= 0 && closer_) closer_(id_);
    id_ = o.id_;
    closer_ = o.closer_;
    o.id_ = H5I_INVALID_HID;
  }
  return *this;
}

Handle::~Handle() {
  if (id_ >= 0 && closer_) closer_(id_);
}

Handle create_file(const std::string& path) {
  // The newest format: checksummed superblock, object headers, B-trees and heaps, so damaged
  // metadata is refused on open instead of being followed (docs/packing-format.md).
  Handle fapl(checked(H5Pcreate(H5P_FILE_ACCESS), "file access list"), H5Pclose);
  check(H5Pset_libver_bounds(fapl.id(), H5F_LIBVER_LATEST, H5F_LIBVER_LATEST), "format bounds");
  return Handle(checked(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl.id()),
                        "cannot create file " + path), H5Fclose);
}

Handle open_read(const std::string& path) {
  if (H5Fis_hdf5(path.c_str()) <= 0)
    throw std::runtime_error("not an HDF5 file (or missing)" + hdf5_reason());
  return Handle(checked(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), "cannot open"),
                H5Fclose);
}

Handle open_input(const std::string& path, const std::string& format, const std::string& what,
                  const std::string& fix) {
  Handle file;
  try {
    file = open_read(path);
  } catch (const std::exception& e) {
    throw InputError(path, "/", "cannot open " + what + ": " + e.what(), fix);
  }
  if (get_string(file.id(), "format").value_or("") != format)
    throw InputError(path, "/format", "not a " + what + " (format attribute is not '" + format + "')", fix);
  return file;
}

Handle create_group(hid_t loc, const std::string& name) {
  return Handle(checked(H5Gcreate2(loc, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                        "create group " + name), H5Gclose);
}

Handle open_group(hid_t loc, const std::string& name) {
  hid_t id = H5Gopen2(loc, name.c_str(), H5P_DEFAULT);
  if (id < 0) open_failed(loc, name, "group", "see docs/packing-format.md for the layout");
  return Handle(id, H5Gclose);
}

bool exists(hid_t loc, const std::string& path) {
  // Walk each component: H5Lexists fails on a nested path whose parent is missing.
  size_t pos = 0;
  while (true) {
    size_t next = path.find('/', pos);
    std::string prefix = path.substr(0, next);
    const htri_t there = prefix.empty() ? 1 : H5Lexists(loc, prefix.c_str(), H5P_DEFAULT);
    // An error (not "no") means a damaged group: say so rather than report the link missing.
    if (there < 0) input_error(loc, prefix, "cannot read the group's links");
    if (there == 0) return false;
    if (next == std::string::npos) return true;
    pos = next + 1;
  }
}

std::vector<std::string> list_children(hid_t loc) {
  H5G_info_t info;
  if (H5Gget_info(loc, &info) < 0) input_error(loc, "", "cannot list the group");
  std::vector<std::string> names;
  for (hsize_t i = 0; i < info.nlinks; ++i) {
    ssize_t len = H5Lget_name_by_idx(loc, ".", H5_INDEX_NAME, H5_ITER_INC, i, nullptr, 0,
                                     H5P_DEFAULT);
    if (len < 0) input_error(loc, "", "cannot read the name of link " + std::to_string(i));
    std::string s(static_cast<size_t>(len), '\0');
    H5Lget_name_by_idx(loc, ".", H5_INDEX_NAME, H5_ITER_INC, i, s.data(), s.size() + 1,
                       H5P_DEFAULT);
    names.push_back(s);
  }
  std::sort(names.begin(), names.end());
  return names;
}

void write(hid_t loc, const std::string& name, const std::vector<double>& v, size_t cols) {
  write_impl(loc, name, v, cols, H5T_NATIVE_DOUBLE);
}
void write(hid_t loc, const std::string& name, const std::vector<int64_t>& v, size_t cols) {
  write_impl(loc, name, v, cols, H5T_NATIVE_INT64);
}
void write(hid_t loc, const std::string& name, const std::vector<int32_t>& v, size_t cols) {
  write_impl(loc, name, v, cols, H5T_NATIVE_INT32);
}
void write(hid_t loc, const std::string& name, const std::vector<uint8_t>& v, size_t cols) {
  write_impl(loc, name, v, cols, H5T_NATIVE_UINT8);
}

void write_unit(hid_t loc, const std::string& name, const std::string& unit) {
  Handle ds(checked(H5Dopen2(loc, name.c_str(), H5P_DEFAULT), "open " + name), H5Dclose);
  set_attr(ds.id(), "unit", unit);
}

std::vector<hsize_t> dims(hid_t loc, const std::string& name) {
  Handle ds = open_dataset(loc, name);
  Handle space(H5Dget_space(ds.id()), H5Sclose);
  int rank = space.valid() ? H5Sget_simple_extent_ndims(space.id()) : -1;
  if (rank < 0) input_error(loc, name, "unreadable dataspace");
  std::vector<hsize_t> d(static_cast<size_t>(rank));
  if (rank > 0) H5Sget_simple_extent_dims(space.id(), d.data(), nullptr);
  return d;
}

std::vector<double> read_doubles(hid_t loc, const std::string& name) {
  return read_impl<double>(loc, name, H5T_NATIVE_DOUBLE, false);
}
std::vector<int64_t> read_int64(hid_t loc, const std::string& name) {
  return read_impl<int64_t>(loc, name, H5T_NATIVE_INT64, true);
}
std::vector<int32_t> read_int32(hid_t loc, const std::string& name) {
  return read_impl<int32_t>(loc, name, H5T_NATIVE_INT32, true);
}

std::vector<double> read_rows(hid_t loc, const std::string& name, size_t rows, size_t cols) {
  const auto d = dims(loc, name);
  const bool shape_ok = cols == 0 ? d.size() == 1 && d[0] == rows
                                  : d.size() == 2 && d[0] == rows && d[1] == cols;
  if (!shape_ok) {
    std::string got;
    for (hsize_t x : d) got += (got.empty() ? "" : " x ") + std::to_string(x);
    input_error(loc, name,
                "must have shape " + std::to_string(rows) + (cols ? " x " + std::to_string(cols) : "") +
                    ", has " + (d.empty() ? "a scalar" : got),
                "one row per grain: write the file again with the stage that made it");
  }
  return read_doubles(loc, name);
}

void set_attr(hid_t loc, const std::string& name, double v) {
  write_attr(loc, name, H5T_NATIVE_DOUBLE, &v);
}
void set_attr(hid_t loc, const std::string& name, int64_t v) {
  write_attr(loc, name, H5T_NATIVE_INT64, &v);
}
void set_attr(hid_t loc, const std::string& name, const std::string& v) {
  // Fixed length: variable-length strings live in the global heap, which carries no checksum
  // and which libhdf5 follows blindly (a flipped byte there crashed or hung the readers).
  Handle type(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(type.id(), std::max<size_t>(v.size(), 1));
  H5Tset_strpad(type.id(), H5T_STR_NULLPAD);
  H5Tset_cset(type.id(), H5T_CSET_UTF8);
  std::string padded = v;
  padded.resize(std::max<size_t>(v.size(), 1), '\0');
  write_attr(loc, name, type.id(), padded.data());
}

bool has_attr(hid_t loc, const std::string& name) {
  const htri_t there = H5Aexists(loc, name.c_str());
  // An error (not "no") means a damaged object header: a checksum failure must not read as absent.
  if (there < 0) input_error(loc, name, "cannot read the object's attributes");
  return there > 0;
}

std::optional<double> get_double(hid_t loc, const std::string& name) {
  if (!has_attr(loc, name)) return std::nullopt;
  Handle a = open_scalar_attr(loc, name, {H5T_FLOAT, H5T_INTEGER}, "a number");
  double v = 0;
  if (H5Aread(a.id(), H5T_NATIVE_DOUBLE, &v) < 0) input_error(loc, name, "cannot read attribute");
  return v;
}

std::optional<int64_t> get_int(hid_t loc, const std::string& name) {
  if (!has_attr(loc, name)) return std::nullopt;
  Handle a = open_scalar_attr(loc, name, {H5T_INTEGER}, "an integer");
  int64_t v = 0;
  if (H5Aread(a.id(), H5T_NATIVE_INT64, &v) < 0) input_error(loc, name, "cannot read attribute");
  return v;
}

std::optional<std::string> get_string(hid_t loc, const std::string& name) {
  if (!has_attr(loc, name)) return std::nullopt;
  Handle a = open_scalar_attr(loc, name, {H5T_STRING}, "a string");
  Handle ftype(H5Aget_type(a.id()), H5Tclose);
  if (H5Tis_variable_str(ftype.id()) > 0) {
    // Files written before fixed-length strings; their global heap is not checksummed.
    Handle mtype(H5Tcopy(H5T_C_S1), H5Tclose);
    H5Tset_size(mtype.id(), H5T_VARIABLE);
    H5Tset_cset(mtype.id(), H5Tget_cset(ftype.id()));
    char* p = nullptr;
    if (H5Aread(a.id(), mtype.id(), &p) < 0) input_error(loc, name, "cannot read attribute");
    std::string s = p ? p : "";
    Handle space(H5Aget_space(a.id()), H5Sclose);
    H5Dvlen_reclaim(mtype.id(), space.id(), H5P_DEFAULT, &p);
    return s;
  }
  size_t n = H5Tget_size(ftype.id());
  std::string s(n, '\0');
  if (n == 0 || H5Aread(a.id(), ftype.id(), s.data()) < 0) input_error(loc, name, "cannot read attribute");
  s.erase(s.find_last_not_of('\0') + 1);
  return s;
}

}  // namespace gk::h5
