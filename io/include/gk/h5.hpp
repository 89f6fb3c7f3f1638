#pragma once
// Thin RAII layer over the HDF5 C API: just what the project's formats need.
#include <hdf5.h>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace gk::h5 {

class Handle {
 public:
  Handle() = default;
  Handle(hid_t id, herr_t (*closer)(hid_t)) : id_(id), closer_(closer) {}
  Handle(Handle&& o) noexcept : id_(o.id_), closer_(o.closer_) { o.id_ = H5I_INVALID_HID; }
  Handle& operator=(Handle&& o) noexcept;
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  ~Handle();
  hid_t id() const { return id_; }
  bool valid() const { return id_ >= 0; }

 private:
  hid_t id_ = H5I_INVALID_HID;
  herr_t (*closer_)(hid_t) = nullptr;
};

// Files. create_file writes the newest (checksummed) format. open_read throws
// std::runtime_error when the file is missing or not HDF5.
Handle create_file(const std::string& path);
Handle open_read(const std::string& path);
// Opens one of the project's files for reading and checks its root `format` attribute; a
// missing, foreign or mislabelled file becomes a gk::InputError naming the path and `fix`.
// `what` names the kind of file in the message (e.g. "structure file").
Handle open_input(const std::string& path, const std::string& format, const std::string& what,
                  const std::string& fix);

// Everything that reads (open_group, dims, read_*, get_*, list_children) reports a missing,
// damaged or mistyped object as gk::InputError naming the file and the object's path.
Handle create_group(hid_t loc, const std::string& name);
Handle open_group(hid_t loc, const std::string& name);
bool exists(hid_t loc, const std::string& path);   // link exists (nested paths allowed)
std::vector<std::string> list_children(hid_t loc);  // sorted by name

// Datasets: 1-D vectors or row-major matrices (rows x cols).
void write(hid_t loc, const std::string& name, const std::vector<double>& v, size_t cols = 0);
void write(hid_t loc, const std::string& name, const std::vector<int64_t>& v, size_t cols = 0);
void write(hid_t loc, const std::string& name, const std::vector<int32_t>& v, size_t cols = 0);
void write(hid_t loc, const std::string& name, const std::vector<uint8_t>& v, size_t cols = 0);
void write_unit(hid_t loc, const std::string& name, const std::string& unit);  // attr "unit"

std::vector<hsize_t> dims(hid_t loc, const std::string& name);
std::vector<double> read_doubles(hid_t loc, const std::string& name);
std::vector<int64_t> read_int64(hid_t loc, const std::string& name);
std::vector<int32_t> read_int32(hid_t loc, const std::string& name);
// A dataset of exactly `rows` values (cols = 0) or rows x cols, as flat doubles.
std::vector<double> read_rows(hid_t loc, const std::string& name, size_t rows, size_t cols);

// Attributes (scalar). Strings are written fixed-length (no global heap); both kinds are read.
// A present attribute of the wrong class or shape is an InputError, never a silent default.
void set_attr(hid_t loc, const std::string& name, double v);
void set_attr(hid_t loc, const std::string& name, int64_t v);
void set_attr(hid_t loc, const std::string& name, const std::string& v);
inline void set_attr(hid_t loc, const std::string& name, const char* v) {
  set_attr(loc, name, std::string(v));
}
bool has_attr(hid_t loc, const std::string& name);
std::optional<double> get_double(hid_t loc, const std::string& name);
std::optional<int64_t> get_int(hid_t loc, const std::string& name);
std::optional<std::string> get_string(hid_t loc, const std::string& name);

}  // namespace gk::h5
