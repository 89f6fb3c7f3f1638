#include "gk/h5.hpp"

#include <algorithm>
#include <stdexcept>

#include "gk/error.hpp"

namespace gk::h5 {
namespace {

struct SilenceHdf5Errors {
  SilenceHdf5Errors() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }
} silence_hdf5_errors;

void check(herr_t rc, const std::string& what) {
  if (rc < 0) throw std::runtime_error("HDF5: " + what);
}

hid_t checked(hid_t id, const std::string& what) {
  if (id < 0) throw std::runtime_error("HDF5: " + what);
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

template <class T>
std::vector<T> read_impl(hid_t loc, const std::string& name, hid_t type) {
  Handle ds(checked(H5Dopen2(loc, name.c_str(), H5P_DEFAULT), "open dataset " + name),
            H5Dclose);
  Handle space(H5Dget_space(ds.id()), H5Sclose);
  hssize_t n = H5Sget_simple_extent_npoints(space.id());
  std::vector<T> v(static_cast<size_t>(n));
  if (n > 0)
    check(H5Dread(ds.id(), type, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()), "read " + name);
  return v;
}

Handle open_attr(hid_t loc, const std::string& name) {
  return Handle(checked(H5Aopen(loc, name.c_str(), H5P_DEFAULT), "open attribute " + name),
                H5Aclose);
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
  return Handle(checked(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT),
                        "cannot create file " + path), H5Fclose);
}

Handle open_read(const std::string& path) {
  if (H5Fis_hdf5(path.c_str()) <= 0)
    throw std::runtime_error("not an HDF5 file (or missing)");
  return Handle(checked(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), "cannot open"),
                H5Fclose);
}

Handle open_input(const std::string& path, const std::string& format, const std::string& what,
                  const std::string& fix) {
  Handle file;
  try {
    file = open_read(path);
  } catch (const std::exception& e) {
    throw InputError(path, "", "cannot open " + what + ": " + e.what(), fix);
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
  return Handle(checked(H5Gopen2(loc, name.c_str(), H5P_DEFAULT), "open group " + name),
                H5Gclose);
}

bool exists(hid_t loc, const std::string& path) {
  // Walk each component: H5Lexists fails on a nested path whose parent is missing.
  size_t pos = 0;
  while (true) {
    size_t next = path.find('/', pos);
    std::string prefix = path.substr(0, next);
    if (!prefix.empty() && H5Lexists(loc, prefix.c_str(), H5P_DEFAULT) <= 0) return false;
    if (next == std::string::npos) return true;
    pos = next + 1;
  }
}

std::vector<std::string> list_children(hid_t loc) {
  H5G_info_t info;
  check(H5Gget_info(loc, &info), "group info");
  std::vector<std::string> names;
  for (hsize_t i = 0; i < info.nlinks; ++i) {
    ssize_t len = H5Lget_name_by_idx(loc, ".", H5_INDEX_NAME, H5_ITER_INC, i, nullptr, 0,
                                     H5P_DEFAULT);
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
  Handle ds(checked(H5Dopen2(loc, name.c_str(), H5P_DEFAULT), "open dataset " + name),
            H5Dclose);
  Handle space(H5Dget_space(ds.id()), H5Sclose);
  int rank = H5Sget_simple_extent_ndims(space.id());
  std::vector<hsize_t> d(static_cast<size_t>(std::max(rank, 0)));
  if (rank > 0) H5Sget_simple_extent_dims(space.id(), d.data(), nullptr);
  return d;
}

std::vector<double> read_doubles(hid_t loc, const std::string& name) {
  return read_impl<double>(loc, name, H5T_NATIVE_DOUBLE);
}
std::vector<int64_t> read_int64(hid_t loc, const std::string& name) {
  return read_impl<int64_t>(loc, name, H5T_NATIVE_INT64);
}
std::vector<int32_t> read_int32(hid_t loc, const std::string& name) {
  return read_impl<int32_t>(loc, name, H5T_NATIVE_INT32);
}

void set_attr(hid_t loc, const std::string& name, double v) {
  write_attr(loc, name, H5T_NATIVE_DOUBLE, &v);
}
void set_attr(hid_t loc, const std::string& name, int64_t v) {
  write_attr(loc, name, H5T_NATIVE_INT64, &v);
}
void set_attr(hid_t loc, const std::string& name, const std::string& v) {
  Handle type(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(type.id(), H5T_VARIABLE);
  H5Tset_cset(type.id(), H5T_CSET_UTF8);
  const char* p = v.c_str();
  write_attr(loc, name, type.id(), &p);
}

bool has_attr(hid_t loc, const std::string& name) { return H5Aexists(loc, name.c_str()) > 0; }

std::optional<double> get_double(hid_t loc, const std::string& name) {
  if (!has_attr(loc, name)) return std::nullopt;
  Handle a = open_attr(loc, name);
  double v = 0;
  check(H5Aread(a.id(), H5T_NATIVE_DOUBLE, &v), "read attribute " + name);
  return v;
}

std::optional<int64_t> get_int(hid_t loc, const std::string& name) {
  if (!has_attr(loc, name)) return std::nullopt;
  Handle a = open_attr(loc, name);
  int64_t v = 0;
  check(H5Aread(a.id(), H5T_NATIVE_INT64, &v), "read attribute " + name);
  return v;
}

std::optional<std::string> get_string(hid_t loc, const std::string& name) {
  if (!has_attr(loc, name)) return std::nullopt;
  Handle a = open_attr(loc, name);
  Handle ftype(H5Aget_type(a.id()), H5Tclose);
  if (H5Tget_class(ftype.id()) != H5T_STRING) return std::nullopt;
  if (H5Tis_variable_str(ftype.id()) > 0) {
    Handle mtype(H5Tcopy(H5T_C_S1), H5Tclose);
    H5Tset_size(mtype.id(), H5T_VARIABLE);
    H5Tset_cset(mtype.id(), H5Tget_cset(ftype.id()));
    char* p = nullptr;
    check(H5Aread(a.id(), mtype.id(), &p), "read attribute " + name);
    std::string s = p ? p : "";
    Handle space(H5Aget_space(a.id()), H5Sclose);
    H5Dvlen_reclaim(mtype.id(), space.id(), H5P_DEFAULT, &p);
    return s;
  }
  size_t n = H5Tget_size(ftype.id());
  std::string s(n, '\0');
  check(H5Aread(a.id(), ftype.id(), s.data()), "read attribute " + name);
  s.erase(s.find_last_not_of('\0') + 1);
  return s;
}

}  // namespace gk::h5
