// Mutation harness (issue 10, "Prove it"): valid packing, structure, thermal-result,
// heat-reference, xyzr-table and thermal-config files, made by the project's own CLIs and
// writers, are mutated (truncation, byte flips, zeroed blocks, deleted / renamed / retyped /
// reshaped datasets and attributes, NaN / inf / huge / negative values, empty and non-UTF-8
// strings, duplicate and misspelt TOML keys) and fed to the readers in process (one forked
// child per case, so a crash or a hang is counted, not fatal) and to the CLIs (10 s limit).
// A case passes with a valid result or a named gk::InputError (exit 2); anything else -- a
// signal, a hang, exit 1, an unnamed error, non-finite output, a changed input, a leftover
// temporary -- fails the run. Deterministic: case i uses an RNG seeded from (seed, i).
//
//   fuzz_inputs --bin BUILD --source SRC --work DIR [--seed S] [--readers N] [--clis M] [--case I]
#include <fcntl.h>
#include <hdf5.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "gk/error.hpp"
#include "gk/h5.hpp"
#include "gk/heat_reference.hpp"
#include "gk/packing.hpp"
#include "gk/structure_io.hpp"
#include "gk/thermal_config.hpp"
#include "gk/thermal_result.hpp"

namespace fs = std::filesystem;

namespace {

// ---- small utilities --------------------------------------------------------------------

std::string slurp(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(f), {});
}

void spit(const std::string& path, const std::string& data) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  f << data;
}

uint64_t fnv1a(const std::string& data) {
  uint64_t h = 1469598103934665603ull;
  for (unsigned char c : data) h = (h ^ c) * 1099511628211ull;
  return h;
}

uint64_t file_hash(const std::string& path) { return fs::exists(path) ? fnv1a(slurp(path)) : 0; }

struct Rng {
  std::mt19937_64 g;
  Rng(uint64_t seed, uint64_t index) : g(seed * 0x9e3779b97f4a7c15ull ^ (index + 1) * 0xbf58476d1ce4e5b9ull) {}
  uint64_t below(uint64_t n) { return n == 0 ? 0 : std::uniform_int_distribution<uint64_t>(0, n - 1)(g); }
  bool chance(double p) { return std::uniform_real_distribution<double>(0, 1)(g) < p; }
  template <class T>
  const T& pick(const std::vector<T>& v) { return v[below(v.size())]; }
};

bool printable(const std::string& s) { return gk::InputError::printable(s) == s; }

// ---- byte-level mutations (any file) ----------------------------------------------------

std::string mutate_bytes(std::string d, Rng& r, std::string& what) {
  if (d.empty()) return d;
  // Half the time aim at the first 4 KiB: superblock, root group and its attributes.
  const size_t span = r.chance(0.5) ? std::min<size_t>(d.size(), 4096) : d.size();
  switch (r.below(4)) {
    case 0: {
      const size_t at = r.below(d.size());
      what = "truncate at " + std::to_string(at) + " of " + std::to_string(d.size());
      d.resize(at);
      break;
    }
    case 1: {
      const int n = 1 + static_cast<int>(r.below(4));
      what = "flip " + std::to_string(n) + " bit(s) at";
      for (int k = 0; k < n; ++k) {
        const size_t at = r.below(span);
        d[at] = static_cast<char>(d[at] ^ (1 << r.below(8)));
        what += " " + std::to_string(at);
      }
      break;
    }
    case 2: {
      const size_t len = 1 + r.below(1024), at = r.below(span);
      what = "zero " + std::to_string(len) + " bytes at " + std::to_string(at);
      for (size_t k = at; k < std::min(d.size(), at + len); ++k) d[k] = 0;
      break;
    }
    default: {
      const size_t len = 1 + r.below(16), at = r.below(span);
      what = "random " + std::to_string(len) + " bytes at " + std::to_string(at);
      for (size_t k = at; k < std::min(d.size(), at + len); ++k) d[k] = static_cast<char>(r.below(256));
      break;
    }
  }
  return d;
}

// ---- HDF5 structural mutations ----------------------------------------------------------

struct H5Target {
  std::string object;  // path of a group or dataset
  std::string attr;    // empty: the object itself
  bool dataset = false;
};

std::vector<H5Target> list_targets(const std::string& path) {
  std::vector<H5Target> out;
  hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  std::vector<std::string> objects{"/"};
  H5Lvisit(f, H5_INDEX_NAME, H5_ITER_INC,
           [](hid_t, const char* name, const H5L_info_t*, void* data) -> herr_t {
             static_cast<std::vector<std::string>*>(data)->push_back(std::string("/") + name);
             return 0;
           },
           &objects);
  for (const auto& o : objects) {
    H5O_info_t info;
    H5Oget_info_by_name(f, o.c_str(), &info, H5P_DEFAULT);
    const bool ds = info.type == H5O_TYPE_DATASET;
    if (o != "/") out.push_back({o, "", ds});
    hid_t obj = H5Oopen(f, o.c_str(), H5P_DEFAULT);
    std::vector<std::string> attrs;
    H5Aiterate2(obj, H5_INDEX_NAME, H5_ITER_INC, nullptr,
                [](hid_t, const char* name, const H5A_info_t*, void* data) -> herr_t {
                  static_cast<std::vector<std::string>*>(data)->push_back(name);
                  return 0;
                },
                &attrs);
    for (const auto& a : attrs) out.push_back({o, a, ds});
    H5Oclose(obj);
  }
  H5Fclose(f);
  return out;
}

const std::vector<double>& special_values() {
  static const std::vector<double> v{std::nan(""), INFINITY, -INFINITY, 1e308, -1e308, -1.0, 0.0,
                                     1e-300, 9.007199254740993e15, -2.5e9, 1e6};
  return v;
}

std::string misspell(std::string s, Rng& r) {
  if (s.empty()) return "x";
  const size_t at = r.below(s.size());
  switch (r.below(3)) {
    case 0: s[at] = static_cast<char>(s[at] == 'x' ? 'y' : 'x'); break;
    case 1: s.erase(at, 1); break;
    default: s.insert(at, 1, s[at]); break;
  }
  return s.empty() ? "x" : s;
}

std::string parent_of(const std::string& p) {
  const size_t slash = p.find_last_of('/');
  return slash == 0 ? "/" : p.substr(0, slash);
}

void write_string_attr(hid_t obj, const std::string& name, const std::string& v, bool variable) {
  hid_t t = H5Tcopy(H5T_C_S1);
  H5Tset_size(t, variable ? H5T_VARIABLE : std::max<size_t>(v.size(), 1));
  hid_t sp = H5Screate(H5S_SCALAR);
  hid_t a = H5Acreate2(obj, name.c_str(), t, sp, H5P_DEFAULT, H5P_DEFAULT);
  const char* p = v.c_str();
  std::string padded = v;
  padded.resize(std::max<size_t>(v.size(), 1), '\0');
  H5Awrite(a, t, variable ? static_cast<const void*>(&p) : padded.data());
  H5Aclose(a);
  H5Sclose(sp);
  H5Tclose(t);
}

void write_numeric_attr(hid_t obj, const std::string& name, hid_t type, const std::vector<double>& v) {
  hsize_t n = v.size();
  hid_t sp = n == 1 ? H5Screate(H5S_SCALAR) : H5Screate_simple(1, &n, nullptr);
  hid_t a = H5Acreate2(obj, name.c_str(), type, sp, H5P_DEFAULT, H5P_DEFAULT);
  H5Awrite(a, H5T_NATIVE_DOUBLE, v.data());  // HDF5 converts (and clips) to `type`
  H5Aclose(a);
  H5Sclose(sp);
}

void mutate_attribute(hid_t f, const H5Target& t, Rng& r, std::string& what) {
  hid_t obj = H5Oopen(f, t.object.c_str(), H5P_DEFAULT);
  hid_t a = H5Aopen(obj, t.attr.c_str(), H5P_DEFAULT);
  hid_t type = H5Aget_type(a);
  const bool is_string = H5Tget_class(type) == H5T_STRING;
  H5Tclose(type);
  H5Aclose(a);
  const std::string where = t.object + "@" + t.attr;
  const uint64_t op = r.below(8);
  if (op == 0) {
    what = "delete attribute " + where;
    H5Adelete(obj, t.attr.c_str());
  } else if (op == 1) {
    const std::string to = misspell(t.attr, r);
    what = "rename attribute " + where + " -> " + to;
    if (!H5Aexists(obj, to.c_str())) H5Arename(obj, t.attr.c_str(), to.c_str());
  } else {
    H5Adelete(obj, t.attr.c_str());
    if (op == 2) {  // the other class
      if (is_string) {
        const double v = r.pick(special_values());
        what = "string attribute " + where + " -> double " + std::to_string(v);
        write_numeric_attr(obj, t.attr, H5T_NATIVE_DOUBLE, {v});
      } else {
        what = "numeric attribute " + where + " -> string";
        write_string_attr(obj, t.attr, r.chance(0.5) ? "1.5" : "abc", false);
      }
    } else if (op == 3) {  // an array where a scalar belongs
      what = "attribute " + where + " -> array of 3";
      if (is_string) {
        hsize_t n = 3;
        hid_t st = H5Tcopy(H5T_C_S1);
        H5Tset_size(st, 8);
        hid_t sp = H5Screate_simple(1, &n, nullptr);
        hid_t na = H5Acreate2(obj, t.attr.c_str(), st, sp, H5P_DEFAULT, H5P_DEFAULT);
        const char data[24] = "abcdefgh" "ijklmnop" "qrstuvw";
        H5Awrite(na, st, data);
        H5Aclose(na);
        H5Sclose(sp);
        H5Tclose(st);
      } else {
        write_numeric_attr(obj, t.attr, H5T_NATIVE_DOUBLE, {1, 2, 3});
      }
    } else if (is_string) {
      static const std::vector<std::string> strings{"", "\xff\xfe\x80 bad utf-8", std::string(20000, 'a'),
                                                    "ctrl\x01\x1b[31m", "cylinder ", "top", "9999999999999999999999",
                                                    "-1", "granular-keff/packing"};
      const std::string v = r.pick(strings);
      const bool variable = r.chance(0.3);  // the old (global heap) encoding must still read
      what = "string attribute " + where + " -> '" + gk::InputError::printable(v.substr(0, 30)) + "'" +
             (variable ? " (variable length)" : "");
      write_string_attr(obj, t.attr, v, variable);
    } else {
      const double v = r.pick(special_values());
      const bool as_int = r.chance(0.3);
      what = "numeric attribute " + where + " -> " + std::to_string(v) + (as_int ? " (int64)" : "");
      write_numeric_attr(obj, t.attr, as_int ? H5T_NATIVE_INT64 : H5T_NATIVE_DOUBLE, {v});
    }
  }
  H5Oclose(obj);
}

void mutate_dataset(hid_t f, const H5Target& t, Rng& r, std::string& what) {
  hid_t ds = H5Dopen2(f, t.object.c_str(), H5P_DEFAULT);
  hid_t type = H5Dget_type(ds);
  const H5T_class_t cls = H5Tget_class(type);
  const bool is_int = cls == H5T_INTEGER;
  hid_t space = H5Dget_space(ds);
  const int rank = H5Sget_simple_extent_ndims(space);
  std::vector<hsize_t> dims(static_cast<size_t>(std::max(rank, 0)));
  H5Sget_simple_extent_dims(space, dims.data(), nullptr);
  hssize_t n = H5Sget_simple_extent_npoints(space);
  std::vector<double> v(static_cast<size_t>(std::max<hssize_t>(n, 0)));
  if (!v.empty() && cls != H5T_STRING) H5Dread(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
  H5Sclose(space);
  H5Tclose(type);
  H5Dclose(ds);
  auto recreate = [&](hid_t file_type, const std::vector<hsize_t>& d, const std::vector<double>* data) {
    H5Ldelete(f, t.object.c_str(), H5P_DEFAULT);
    hid_t sp = d.empty() ? H5Screate(H5S_SCALAR) : H5Screate_simple(static_cast<int>(d.size()), d.data(), nullptr);
    hid_t nd = H5Dcreate2(f, t.object.c_str(), file_type, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    if (data) H5Dwrite(nd, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, data->data());
    H5Dclose(nd);
    H5Sclose(sp);
  };
  const uint64_t op = r.below(7);
  if (op == 0) {
    what = "delete dataset " + t.object;
    H5Ldelete(f, t.object.c_str(), H5P_DEFAULT);
  } else if (op == 1) {
    const std::string name = t.object.substr(t.object.find_last_of('/') + 1);
    const std::string to = parent_of(t.object) + (parent_of(t.object) == "/" ? "" : "/") + misspell(name, r);
    what = "rename dataset " + t.object + " -> " + to;
    H5Lmove(f, t.object.c_str(), f, to.c_str(), H5P_DEFAULT, H5P_DEFAULT);
  } else if (op == 2) {  // wrong dtype
    if (r.chance(0.4)) {
      what = "dataset " + t.object + " -> fixed strings";
      H5Ldelete(f, t.object.c_str(), H5P_DEFAULT);
      hid_t st = H5Tcopy(H5T_C_S1);
      H5Tset_size(st, 8);
      hsize_t m = std::max<hsize_t>(1, static_cast<hsize_t>(v.size()));
      hid_t sp = H5Screate_simple(1, &m, nullptr);
      hid_t nd = H5Dcreate2(f, t.object.c_str(), st, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
      std::string data(8 * m, 'z');
      H5Dwrite(nd, st, H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data());
      H5Dclose(nd);
      H5Sclose(sp);
      H5Tclose(st);
    } else {
      what = "dataset " + t.object + (is_int ? " -> float64" : " -> int8 (clipped)");
      recreate(is_int ? H5T_IEEE_F64LE : H5T_STD_I8LE, dims, v.empty() ? nullptr : &v);
    }
  } else if (op == 3) {  // wrong shape
    std::vector<std::vector<hsize_t>> shapes{{}, {0}};
    if (!dims.empty()) {
      std::vector<hsize_t> more = dims, fewer = dims, wider = dims;
      more[0] += 1;
      fewer[0] = fewer[0] > 0 ? fewer[0] - 1 : 0;
      wider.push_back(2);
      shapes.insert(shapes.end(), {more, fewer, wider, {static_cast<hsize_t>(v.size())}});
      if (dims.size() == 2) shapes.push_back({dims[0], dims[1] + 1});
      if (dims.size() == 1) shapes.push_back({dims[0], 3});
    }
    const std::vector<hsize_t> d = r.pick(shapes);
    hsize_t m = 1;
    for (hsize_t x : d) m *= x;
    std::vector<double> data(static_cast<size_t>(m), 0.5e-3);
    for (size_t k = 0; k < data.size() && k < v.size(); ++k) data[k] = v[k];
    std::string dd;
    for (hsize_t x : d) dd += (dd.empty() ? "" : "x") + std::to_string(x);
    what = "dataset " + t.object + " reshaped to [" + (d.empty() ? "scalar" : dd) + "]";
    recreate(is_int ? H5T_STD_I64LE : H5T_IEEE_F64LE, d, m ? &data : nullptr);
  } else if (op == 4) {  // declared huge, nothing stored
    std::vector<hsize_t> d = dims.empty() ? std::vector<hsize_t>{1} : dims;
    d[0] = hsize_t{1} << (30 + r.below(10));
    what = "dataset " + t.object + " declared with " + std::to_string(d[0]) + " rows, unwritten";
    recreate(is_int ? H5T_STD_I64LE : H5T_IEEE_F64LE, d, nullptr);
  } else if (!v.empty()) {  // special values, one or all
    const double s = is_int ? r.pick(std::vector<double>{-1, 0, 255, 256, 4e9, -9.2e18, 9.2e18}) : r.pick(special_values());
    const bool all = op == 6;
    if (all) std::fill(v.begin(), v.end(), s);
    else v[r.below(v.size())] = s;
    what = "dataset " + t.object + (all ? " all = " : " one value = ") + std::to_string(s);
    hid_t d2 = H5Dopen2(f, t.object.c_str(), H5P_DEFAULT);
    H5Dwrite(d2, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
    H5Dclose(d2);
  } else {
    what = "delete empty dataset " + t.object;
    H5Ldelete(f, t.object.c_str(), H5P_DEFAULT);
  }
}

void mutate_group(hid_t f, const H5Target& t, Rng& r, std::string& what) {
  if (r.chance(0.5)) {
    what = "delete group " + t.object;
    H5Ldelete(f, t.object.c_str(), H5P_DEFAULT);
  } else {
    const std::string name = t.object.substr(t.object.find_last_of('/') + 1);
    const std::string to = parent_of(t.object) + (parent_of(t.object) == "/" ? "" : "/") + misspell(name, r);
    what = "rename group " + t.object + " -> " + to;
    H5Lmove(f, t.object.c_str(), f, to.c_str(), H5P_DEFAULT, H5P_DEFAULT);
  }
}

// Structural mutation of an HDF5 copy, through the library (so the file stays well-formed).
void mutate_hdf5(const std::string& path, const std::vector<H5Target>& targets, Rng& r, std::string& what) {
  hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  const int count = r.chance(0.8) ? 1 : 2;
  for (int k = 0; k < count; ++k) {
    const H5Target& t = r.pick(targets);
    std::string w;
    // A target may be gone after the first mutation of a pair.
    const bool there = H5Lexists(f, t.object.c_str(), H5P_DEFAULT) > 0 || t.object == "/";
    if (!there) continue;
    if (!t.attr.empty()) {
      hid_t obj = H5Oopen(f, t.object.c_str(), H5P_DEFAULT);
      const bool has = H5Aexists(obj, t.attr.c_str()) > 0;
      H5Oclose(obj);
      if (!has) continue;
      mutate_attribute(f, t, r, w);
    } else if (t.dataset) {
      mutate_dataset(f, t, r, w);
    } else {
      mutate_group(f, t, r, w);
    }
    what += (what.empty() ? "" : "; ") + w;
  }
  H5Fclose(f);
  if (what.empty()) what = "no-op (target already gone)";
}

// ---- text mutations (TOML, xyzr tables) --------------------------------------------------

std::vector<std::string> split_lines(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream in(s);
  std::string line;
  while (std::getline(in, line)) out.push_back(line);
  return out;
}

std::string mutate_text(const std::string& text, bool toml, Rng& r, std::string& what) {
  std::vector<std::string> lines = split_lines(text);
  std::vector<size_t> data;  // lines holding a value
  for (size_t i = 0; i < lines.size(); ++i)
    if (toml ? lines[i].find('=') != std::string::npos && lines[i][0] != '#' : !lines[i].empty() && lines[i][0] != '#')
      data.push_back(i);
  const uint64_t op = r.below(7);
  if (op == 6 || data.empty()) {
    std::string bytes = mutate_bytes(text, r, what);
    return bytes;
  }
  const size_t li = r.pick(data);
  std::string& line = lines[li];
  const std::string at = " (line " + std::to_string(li + 1) + ")";
  static const std::vector<std::string> toml_values{
      "nan", "inf", "-inf", "+inf", "-1", "0", "1e308", "-1e308", "1e-320", "\"\"", "\"x\"", "true", "[]",
      "[1, \"a\"]", "{ a = 1 }", "1979-05-27", "\"\xff\xfe\"", "\"\xc3\xa9\"", "9223372036854775807",
      "99999999999999999999", "\"1bar\"", "1e5 1e5", "\"ctrl\\u0001\""};
  static const std::vector<std::string> xyzr_values{"nan", "inf", "-inf", "-1", "0", "1e308", "x", "", "1e-300",
                                                    "\xff", "1,2", "0x10"};
  switch (op) {
    case 0:
      what = "delete" + at;
      lines.erase(lines.begin() + static_cast<long>(li));
      break;
    case 1:
      what = "duplicate" + at;
      lines.insert(lines.begin() + static_cast<long>(li), line);
      break;
    case 2: {
      if (toml) {
        const size_t eq = line.find('=');
        std::string key = line.substr(0, eq);
        while (!key.empty() && key.back() == ' ') key.pop_back();
        what = "misspell key '" + key + "'" + at;
        line = misspell(key, r) + " " + line.substr(eq);
      } else {
        what = "drop a column" + at;
        line = line.substr(0, line.find_last_of(' '));
      }
      break;
    }
    case 3: {
      if (toml) {
        const std::string v = r.pick(toml_values);
        what = "value -> " + gk::InputError::printable(v) + at;
        line = line.substr(0, line.find('=') + 1) + " " + v;
      } else {
        std::vector<std::string> cols;
        std::stringstream ls(line);
        std::string c;
        while (ls >> c) cols.push_back(c);
        const size_t k = r.below(std::max<size_t>(cols.size(), 1));
        const std::string v = r.pick(xyzr_values);
        what = "column " + std::to_string(k) + " -> '" + gk::InputError::printable(v) + "'" + at;
        if (k < cols.size()) cols[k] = v;
        line.clear();
        for (const auto& x : cols) line += (line.empty() ? "" : " ") + x;
      }
      break;
    }
    case 4:
      if (toml) {
        what = "unknown key / section" + at;
        lines.insert(lines.begin() + static_cast<long>(li), r.chance(0.5) ? "mystery = 1" : "[mystery]");
      } else {
        what = "copy of the first grain appended";
        lines.push_back(lines[data.front()]);
      }
      break;
    default: {
      // Duplicate a section header (TOML: redefinition) or mangle a line's bytes.
      size_t header = lines.size();
      for (size_t i = 0; toml && i < lines.size(); ++i)
        if (!lines[i].empty() && lines[i][0] == '[') header = i;
      if (toml && header < lines.size()) {
        what = "duplicate section " + lines[header];
        lines.push_back(lines[header]);
      } else {
        what = "invalid UTF-8 in" + at;
        line += " \xc3\x28\xa0";
      }
      break;
    }
  }
  std::string out;
  for (const auto& l : lines) out += l + "\n";
  return out;
}

// ---- outcomes ---------------------------------------------------------------------------

enum Outcome {
  kOk = 10,           // valid result
  kNamed,             // gk::InputError naming the input file, a field, with a fix
  kNamedNoFix,        // named, but no "(fix: ...)": counted, not a failure
  kBadUnnamed,        // an InputError naming no input file or no field
  kBadException,      // any other exception (exit 1 in a CLI)
  kBadInvalid,        // returned, but the result breaks its invariants / is not finite
  kBadLeak,           // HDF5 objects left open after the reader returned or threw
  kBadUnprintable,    // message with raw non-UTF-8 or control bytes
  kBadSignal,
  kBadHang,
  kBadExit,           // a CLI exit code other than 0 and 2 (or 2 without a named message)
  kBadChangedInput,
  kBadLeftover,       // a temporary output left behind
  kOkNotComputed,     // CLI exit 0 whose JSON has null ("not computed", e.g. a Pearson r of constant data)
  kOutcomes
};

const char* outcome_name(int o) {
  static const std::map<int, const char*> names{
      {kOk, "valid result"}, {kNamed, "named error"}, {kNamedNoFix, "named error without fix"},
      {kBadUnnamed, "BAD: unnamed InputError"}, {kBadException, "BAD: other exception"},
      {kBadInvalid, "BAD: invalid or non-finite result"}, {kBadLeak, "BAD: HDF5 objects left open"},
      {kBadUnprintable, "BAD: unprintable message"}, {kBadSignal, "BAD: signal"}, {kBadHang, "BAD: hang (10 s)"},
      {kBadExit, "BAD: exit status"}, {kBadChangedInput, "BAD: input changed"},
      {kBadLeftover, "BAD: temporary left behind"}, {kOkNotComputed, "valid, a value not computed (JSON null)"}};
  auto it = names.find(o);
  return it == names.end() ? "BAD: child died (sanitizer report?)" : it->second;
}

bool is_bad(int o) { return o != kOk && o != kNamed && o != kNamedNoFix && o != kOkNotComputed; }

int classify_error(const gk::InputError& e, const std::vector<std::string>& inputs) {
  if (!printable(e.what())) return kBadUnprintable;
  bool names_input = false;
  for (const auto& p : inputs) names_input = names_input || e.file() == p;
  if (!names_input || e.field().empty()) return kBadUnnamed;
  return std::string(e.what()).find("(fix: ") == std::string::npos ? kNamedNoFix : kNamed;
}

bool finite_config(const gk::ThermalConfig& c) {
  const gk::Material& m = c.material;
  for (double v : {m.k_s, m.molar_mass, m.youngs_modulus, m.poisson_ratio, m.density, c.pressure, c.temperature,
                   c.k_gas(), c.original_bob_above_alpha, c.gap_cutoff, c.amg_tolerance, c.gas.molar_mass,
                   c.gas.molecular_diameter})
    if (!std::isfinite(v)) return false;
  for (double p : c.sweep_pressures)
    if (!std::isfinite(p) || !(p > 0)) return false;
  return c.k_gas() > 0 && c.auto_amg_above > 0;
}

// ---- the cases --------------------------------------------------------------------------

struct Base {
  std::string dir, packing, structure, result, heatref, xyzr, config, db;
  std::map<std::string, std::vector<H5Target>> targets;  // per HDF5 base file
};

std::string g_bin, g_source;

struct Case {
  std::string kind, what;
  std::vector<std::string> inputs;  // files the case reads (hashed before and after)
};

// The reader for `kind`, in the child; prints what went wrong for bad outcomes.
int read_case(const std::string& kind, const Case& c) {
  const std::string& p = c.inputs.front();
  const ssize_t open_before = H5Fget_obj_count(H5F_OBJ_ALL, H5F_OBJ_ALL);
  int code = kOk;
  std::string message;
  try {
    if (kind == "packing") {
      const gk::PackingFile f = gk::read_packing(p);
      const gk::Snapshot s = gk::read_snapshot(p, "-1");
      gk::read_provenance(p);
      for (size_t i = 0; i < f.snapshots.size(); ++i) gk::validate(f.snapshots[i], p, "re-check");
      if (s.size() == 0) code = kBadInvalid;
    } else if (kind == "structure") {
      const gk::StructureFile sf = gk::read_structure(p);
      if (sf.id.size() != sf.result.grains.volume.size()) code = kBadInvalid;
    } else if (kind == "result") {
      const gk::ThermalResult r = gk::read_thermal_result(p);
      for (const auto& s : r.solves)
        if (!std::isfinite(s.k_eff_flux) || s.temperature.size() != r.id.size()) code = kBadInvalid;
    } else if (kind == "heatref") {
      const gk::HeatReference h = gk::read_heat_reference(p);
      if (h.temperature.size() != h.id.size() || !std::isfinite(h.heat_in)) code = kBadInvalid;
    } else {  // config: inputs are the TOML file and the database directory's two files
      const gk::ThermalConfig cfg = gk::load_thermal_config(p, {}, fs::path(c.inputs[1]).parent_path().string());
      if (!finite_config(cfg)) code = kBadInvalid;
    }
  } catch (const gk::InputError& e) {
    code = classify_error(e, c.inputs);
    message = e.what();
  } catch (const std::exception& e) {
    code = kBadException;
    message = e.what();
  }
  if (H5Fget_obj_count(H5F_OBJ_ALL, H5F_OBJ_ALL) > open_before) code = kBadLeak;
  if (is_bad(code) || (code == kNamedNoFix && std::getenv("FUZZ_VERBOSE")))
    std::fprintf(stderr, "  %s: %s\n    -> %s\n", kind.c_str(), c.what.c_str(),
                 gk::InputError::printable(message).c_str());
  return code;
}

std::string copy_base(const std::string& from, const std::string& to) {
  fs::copy_file(from, to, fs::copy_options::overwrite_existing);
  return to;
}

// Makes the mutated copy for a reader or CLI case of `kind`.
Case make_case(const std::string& kind, const Base& b, const std::string& dir, Rng& r) {
  Case c;
  c.kind = kind;
  auto hdf5 = [&](const std::string& base, const std::string& name) {
    const std::string p = copy_base(base, dir + "/" + name);
    if (r.chance(0.5)) {
      mutate_hdf5(p, b.targets.at(base), r, c.what);
    } else {
      spit(p, mutate_bytes(slurp(p), r, c.what));
    }
    c.inputs.push_back(p);
  };
  if (kind == "packing") hdf5(b.packing, "packing.h5");
  else if (kind == "structure") hdf5(b.structure, "structure.h5");
  else if (kind == "result") hdf5(b.result, "result.h5");
  else if (kind == "heatref") hdf5(b.heatref, "heatref.h5");
  else if (kind == "xyzr") {
    c.inputs.push_back(dir + "/table.xyzr");
    spit(c.inputs.back(), mutate_text(slurp(b.xyzr), false, r, c.what));
  } else {  // config: the thermal TOML or one of the two databases it reads
    const std::string db = dir + "/db";
    fs::create_directories(db);
    c.inputs = {copy_base(b.config, dir + "/thermal.toml"), copy_base(b.db + "/materials.toml", db + "/materials.toml"),
                copy_base(b.db + "/gases.toml", db + "/gases.toml")};
    const uint64_t which = r.chance(0.6) ? 0 : 1 + r.below(2);
    const std::string& target = c.inputs[which];
    spit(target, mutate_text(slurp(target), true, r, c.what));
    c.what = fs::path(target).filename().string() + ": " + c.what;
  }
  return c;
}

// Reader cases run in forked workers, many cases per worker (a fork per case cost more than
// the reads). A worker reports "started i" and "i -> outcome" through a pipe; when it dies, the
// case it had started is the one that crashed or hung (10 s alarm), and a new worker goes on.
struct Record {
  int32_t index, outcome;  // outcome 0: started
};

void reader_worker(int fd, long first, long last, long only, uint64_t seed, const Base& b, const std::string& work,
                   const std::vector<std::string>& kinds) {
  for (long i = first; i < last; ++i) {
    if (only >= 0 && i != only) continue;
    Record start{static_cast<int32_t>(i), 0};
    if (write(fd, &start, sizeof start) != sizeof start) _exit(1);
    alarm(10);
    Rng r(seed, static_cast<uint64_t>(i));
    const std::string& kind = kinds[static_cast<size_t>(i) % kinds.size()];
    const std::string dir = work + "/r" + std::to_string(i % 8);
    fs::remove_all(dir);
    fs::create_directories(dir);
    Case c = make_case(kind, b, dir, r);
    c.what = "case " + std::to_string(i) + ": " + c.what;
    spit(work + "/current_case", kind + ": " + c.what);  // for the parent, should this case kill us
    std::vector<uint64_t> before;
    for (const auto& p : c.inputs) before.push_back(file_hash(p));
    int o = read_case(kind, c);
    for (size_t k = 0; k < c.inputs.size(); ++k)
      if (file_hash(c.inputs[k]) != before[k]) o = kBadChangedInput;
    alarm(0);
    Record done{static_cast<int32_t>(i), o};
    if (write(fd, &done, sizeof done) != sizeof done) _exit(1);
  }
  std::fflush(nullptr);
  _exit(0);
}

// Runs reader cases [0, n); returns the outcome of each (signal / hang for the cases that killed
// their worker).
std::vector<int> run_reader_cases(long n, long only, uint64_t seed, const Base& b, const std::string& work,
                                  const std::vector<std::string>& kinds) {
  std::vector<int> outcome(static_cast<size_t>(n), -1);
  long next = 0;
  while (next < n) {
    int fds[2];
    if (pipe(fds) != 0) std::exit(3);
    std::fflush(nullptr);
    const pid_t pid = fork();
    if (pid == 0) {
      close(fds[0]);
      reader_worker(fds[1], next, n, only, seed, b, work, kinds);
    }
    close(fds[1]);
    long started = -1;
    Record rec;
    while (read(fds[0], &rec, sizeof rec) == sizeof rec) {
      if (rec.outcome == 0) {
        started = rec.index;
      } else {
        outcome[static_cast<size_t>(rec.index)] = rec.outcome;
        started = -1;
      }
    }
    close(fds[0]);
    int status = 0;
    waitpid(pid, &status, 0);
    if (started < 0) break;  // the worker finished its range
    const bool hang = WIFSIGNALED(status) && WTERMSIG(status) == SIGALRM;
    outcome[static_cast<size_t>(started)] = WIFSIGNALED(status) ? (hang ? kBadHang : kBadSignal) : kOutcomes;
    std::fprintf(stderr, "  reader case %ld killed its worker (%s): %s\n", started,
                 WIFSIGNALED(status) ? strsignal(WTERMSIG(status)) : "exit", slurp(work + "/current_case").c_str());
    next = started + 1;
  }
  return outcome;
}

// ---- CLI runs -----------------------------------------------------------------------------

struct Run {
  int status = 0;  // exit code, or -signal, or -1000 on timeout
  std::string out, err;
};

Run run_cli(const std::vector<std::string>& argv, const std::string& dir) {
  const std::string out_path = dir + "/stdout", err_path = dir + "/stderr";
  std::fflush(nullptr);
  pid_t pid = fork();
  if (pid == 0) {
    int o = open(out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    int e = open(err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(o, 1);
    dup2(e, 2);
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    execv(args[0], args.data());
    _exit(127);
  }
  Run run;
  const auto start = std::chrono::steady_clock::now();
  int status = 0;
  while (waitpid(pid, &status, WNOHANG) == 0) {
    if (std::chrono::steady_clock::now() - start > std::chrono::seconds(10)) {
      kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
      run.status = -1000;
      break;
    }
    usleep(2000);
  }
  if (run.status != -1000) run.status = WIFSIGNALED(status) ? -WTERMSIG(status) : WEXITSTATUS(status);
  run.out = slurp(out_path);
  run.err = slurp(err_path);
  return run;
}

// Counts the nulls in a JSON value (the stages' spelling of "not computed").
size_t json_nulls(const nlohmann::json& j) {
  if (j.is_null()) return 1;
  size_t n = 0;
  if (j.is_structured())
    for (const auto& x : j) n += json_nulls(x);
  return n;
}

// The last line of stdout that is a JSON object: kOk, kOkNotComputed (has nulls) or kBadInvalid.
int last_json(const std::string& out) {
  const auto lines = split_lines(out);
  for (auto it = lines.rbegin(); it != lines.rend(); ++it) {
    if (it->empty() || (*it)[0] != '{') continue;
    const auto j = nlohmann::json::parse(*it, nullptr, false);  // JSON has no NaN or inf literal
    if (j.is_discarded()) return kBadInvalid;
    return json_nulls(j) ? kOkNotComputed : kOk;
  }
  return kBadInvalid;
}

struct CliCase {
  std::string name, input_kind;  // what is mutated
  std::function<std::vector<std::string>(const Case&, const Base&, const std::string& out_dir)> argv;
  std::function<bool(const std::string& out_dir)> outputs_valid;  // after exit 0
  bool stdout_json = true;  // prints a one-line JSON summary, whose numbers must be finite
};

int cli_case(const CliCase& k, const Case& c, const Base& b, const std::string& dir, std::string& message) {
  const std::string out_dir = dir + "/out";
  fs::create_directories(out_dir);
  std::vector<std::string> inputs = c.inputs;
  for (const auto& p : {b.packing, b.structure, b.result, b.config}) inputs.push_back(p);
  std::vector<uint64_t> before;
  for (const auto& p : inputs) before.push_back(file_hash(p));
  const Run run = run_cli(k.argv(c, b, out_dir), dir);
  for (size_t i = 0; i < inputs.size(); ++i)
    if (file_hash(inputs[i]) != before[i]) {
      message = "changed " + inputs[i];
      return kBadChangedInput;
    }
  for (const auto& e : fs::directory_iterator(out_dir))
    if (e.path().filename().string().find(".tmp.") != std::string::npos) {
      message = "left " + e.path().string();
      return kBadLeftover;
    }
  message = run.err;
  if (run.status == -1000) return kBadHang;
  if (run.status < 0) return kBadSignal;
  if (run.status == 0) {
    if (!k.outputs_valid(out_dir)) return kBadInvalid;
    return k.stdout_json ? last_json(run.out) : kOk;
  }
  if (run.status != 2) return kBadExit;
  if (!printable(run.err.substr(0, run.err.size() - 1))) return kBadUnprintable;
  // "error: FILE: field: problem (fix: ...)" with FILE one of the inputs.
  for (const auto& p : inputs)
    if (run.err.rfind("error: " + p + ": ", 0) == 0)
      return run.err.find("(fix: ") == std::string::npos ? kNamedNoFix : kNamed;
  return kBadUnnamed;
}

template <class F>
bool returns(F&& f) {
  try {
    f();
    return true;
  } catch (const std::exception&) {
    return false;
  }
}

std::vector<CliCase> cli_cases() {
  const std::string thermal = g_bin + "/thermal/thermal", structure = g_bin + "/structure/structure",
                    packer = g_bin + "/packer/packer", gkpipe = g_bin + "/pipeline/gkpipe";
  auto result_ok = [](const std::string& o) { return returns([&] { gk::read_thermal_result(o + "/r.h5"); }); };
  auto structure_ok = [](const std::string& o) { return returns([&] { gk::read_structure(o + "/s.h5"); }); };
  auto packing_ok = [](const std::string& o) { return returns([&] { gk::read_packing(o + "/p.h5"); }); };
  auto exists = [](const std::string& o) { return fs::exists(o + "/t.h5"); };
  return {
      {"thermal solve (packing)", "packing",
       [=](const Case& c, const Base& b, const std::string& o) {
         return std::vector<std::string>{thermal, "solve", c.inputs[0], "--config", b.config, "--out", o + "/r.h5", "--quiet"};
       },
       result_ok},
      {"thermal solve (config)", "config",
       [=](const Case& c, const Base& b, const std::string& o) {
         return std::vector<std::string>{thermal, "solve", b.packing, "--config", c.inputs[0], "--database",
                                         fs::path(c.inputs[1]).parent_path().string(), "--out", o + "/r.h5", "--quiet"};
       },
       result_ok},
      {"structure analyse", "packing",
       [=](const Case& c, const Base&, const std::string& o) {
         return std::vector<std::string>{structure, "analyse", c.inputs[0], "--out", o + "/s.h5"};
       },
       structure_ok},
      {"structure correlate (structure)", "structure",
       [=](const Case& c, const Base& b, const std::string& o) {
         return std::vector<std::string>{structure, "correlate", c.inputs[0], b.result, "--out", o + "/t.h5"};
       },
       exists},
      {"structure correlate (result)", "result",
       [=](const Case& c, const Base& b, const std::string& o) {
         return std::vector<std::string>{structure, "correlate", b.structure, c.inputs[0], "--out", o + "/t.h5"};
       },
       exists},
      {"structure map (structure)", "structure",
       [=](const Case& c, const Base& b, const std::string& o) {
         return std::vector<std::string>{structure, "map", c.inputs[0], "--result", b.result, "--field", "phi_V",
                                         "--field", "k_zz", "--out", o + "/m.h5", "--csv", o + "/m.csv"};
       },
       [](const std::string& o) { return fs::exists(o + "/m.h5") && fs::exists(o + "/m.csv"); }},
      {"structure map (result)", "result",
       [=](const Case& c, const Base& b, const std::string& o) {
         return std::vector<std::string>{structure, "map", b.structure, "--result", c.inputs[0], "--field", "k_zz",
                                         "--field", "temperature", "--out", o + "/m.h5"};
       },
       [](const std::string& o) { return fs::exists(o + "/m.h5"); }},
      {"packer import (xyzr)", "xyzr",
       [=](const Case& c, const Base&, const std::string& o) {
         return std::vector<std::string>{packer, "import", c.inputs[0], "--format", "xyzr", "--out", o + "/p.h5"};
       },
       packing_ok, false},
      {"gkpipe scale-radii", "packing",
       [=](const Case& c, const Base&, const std::string& o) {
         return std::vector<std::string>{gkpipe, "scale-radii", c.inputs[0], "--factor", "0.99", "--out", o + "/p.h5"};
       },
       packing_ok},
  };
}

// ---- base files ---------------------------------------------------------------------------

void must(const Run& r, const std::string& what) {
  if (r.status != 0) {
    std::fprintf(stderr, "fuzz_inputs: making the base files failed at %s (exit %d):\n%s%s\n", what.c_str(),
                 r.status, r.out.c_str(), r.err.c_str());
    std::exit(3);
  }
}

Base make_base(const std::string& work, uint64_t seed) {
  Base b;
  b.dir = work + "/base";
  fs::create_directories(b.dir);
  b.db = b.dir + "/db";
  fs::create_directories(b.db);
  fs::copy_file(g_source + "/configs/materials.toml", b.db + "/materials.toml", fs::copy_options::overwrite_existing);
  fs::copy_file(g_source + "/configs/gases.toml", b.db + "/gases.toml", fs::copy_options::overwrite_existing);
  // A jittered 4 x 4 x 4 SC lattice with 1 % gaps: interior grains, S6 and phi_V that vary.
  const double r = 1e-3, g = 2e-5, d = 2 * r + g;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> jitter(-g / 4, g / 4);
  std::ostringstream t;
  t.precision(17);
  t << "# x y z r (m)\n";
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      for (int k = 0; k < 4; ++k)
        t << r + g / 2 + i * d + jitter(rng) << " " << r + g / 2 + j * d + jitter(rng) << " "
          << r + g / 2 + k * d + jitter(rng) << " " << r << "\n";
  b.xyzr = b.dir + "/table.xyzr";
  spit(b.xyzr, t.str());
  const std::string L = std::to_string(4 * d);
  b.packing = b.dir + "/packing.h5";
  must(run_cli({g_bin + "/packer/packer", "import", b.xyzr, "--format", "xyzr", "--box", "0," + L + ",0," + L,
                "--z-bottom", "0", "--z-top", L, "--material", "SiO2", "--youngs-modulus", "72e9", "--poisson", "0.17",
                "--out", b.packing},
               b.dir),
       "packer import");
  b.config = b.dir + "/thermal.toml";
  spit(b.config,
       "# fuzz base: every section of configs/thermal/default.toml\n"
       "[material]\nname = \"SiO2\"\n\n[gas]\nname = \"helium\"\npressure = 1e5\ntemperature = 293.15\n\n"
       "[model]\nname = \"modified-bob\"\ncylinders = \"auto\"\noriginal_bob_above_alpha = 1e4\nsmoluchowski = true\n"
       "contact_radius = \"hertz-rescaled\"\ngap_cutoff = 0.5\n\n"
       "[solver]\nname = \"cholmod\"\ntolerance = 1e-12\nauto_amg_above = 50000\n\n"
       "[sweep]\npressures = [100, 1e5]\n\n[output]\nunits = false\n\n[packing]\nsnapshot = -1\n");
  b.result = b.dir + "/result.h5";
  must(run_cli({g_bin + "/thermal/thermal", "solve", b.packing, "--config", b.config, "--database", b.db, "--out",
                b.result, "--quiet"},
               b.dir),
       "thermal solve");
  b.structure = b.dir + "/structure.h5";
  must(run_cli({g_bin + "/structure/structure", "analyse", b.packing, "--out", b.structure}, b.dir),
       "structure analyse");
  // The heat reference needs LIGGGHTS to compute; its file format only needs its writer.
  {
    const gk::Snapshot s = gk::read_snapshot(b.packing);
    gk::HeatReference h;
    h.id = s.id;
    for (const auto& p : s.position) h.temperature.push_back(p[2] / (4 * d));
    h.heat_in = 1.0e-3;
    h.heat_out = 0.999e-3;
    h.balance = 1e-3;
    h.converged = true;
    h.steps = 1000;
    h.script = "# synthetic";
    b.heatref = b.dir + "/heatref.h5";
    gk::write_heat_reference(b.heatref, h, b.packing, s.label, gk::HeatReferenceOptions{});
  }
  for (const auto& p : {b.packing, b.structure, b.result, b.heatref}) b.targets[p] = list_targets(p);
  return b;
}

}  // namespace

int main(int argc, char** argv) {
  std::string work = "fuzz_work";
  uint64_t seed = 20261215;
  long readers = 2400, clis = 240, only = -1;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i], v = argv[i + 1];
    if (a == "--bin") g_bin = v;
    else if (a == "--source") g_source = v;
    else if (a == "--work") work = v;
    else if (a == "--seed") seed = std::stoull(v);
    else if (a == "--readers") readers = std::stol(v);
    else if (a == "--clis") clis = std::stol(v);
    else if (a == "--case") only = std::stol(v);
  }
  setenv("OMPI_ALLOW_RUN_AS_ROOT", "1", 1);
  setenv("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1", 1);
  const auto t0 = std::chrono::steady_clock::now();
  fs::remove_all(work);
  fs::create_directories(work);
  const Base base = make_base(fs::absolute(work).string(), seed);
  const auto t1 = std::chrono::steady_clock::now();

  std::map<std::string, std::map<int, long>> counts;  // group -> outcome -> cases
  long bad = 0;
  // Reader cases: a fixed mix of file kinds.
  const std::vector<std::pair<std::string, int>> mix{{"packing", 7}, {"structure", 5}, {"result", 5},
                                                     {"heatref", 2}, {"config", 5}};
  std::vector<std::string> kinds;
  for (const auto& [k, w] : mix) kinds.insert(kinds.end(), static_cast<size_t>(w), k);
  const std::vector<int> outcomes = run_reader_cases(readers, only, seed, base, work, kinds);
  for (long i = 0; i < readers; ++i) {
    const int o = outcomes[static_cast<size_t>(i)];
    if (o < 0) continue;  // not run (--case)
    ++counts["reader " + kinds[static_cast<size_t>(i) % kinds.size()]][o];
    bad += is_bad(o);
  }
  const auto t2 = std::chrono::steady_clock::now();
  const std::vector<CliCase> cli = cli_cases();
  for (long i = 0; i < clis; ++i) {
    if (only >= 0 && i + readers != only) continue;
    Rng r(seed, static_cast<uint64_t>(readers + i));
    const CliCase& k = cli[static_cast<size_t>(i) % cli.size()];
    const std::string dir = work + "/c" + std::to_string(i % 8);
    fs::remove_all(dir);
    fs::create_directories(dir);
    Case c = make_case(k.input_kind, base, dir, r);
    std::string message;
    const int o = cli_case(k, c, base, dir, message);
    if (is_bad(o) || (o == kNamedNoFix && std::getenv("FUZZ_VERBOSE")))
      std::fprintf(stderr, "  %s: case %ld: %s -> %s\n    %s\n", k.name.c_str(), readers + i, c.what.c_str(),
                   outcome_name(o), gk::InputError::printable(message.substr(0, 400)).c_str());
    ++counts["cli " + k.name][o];
    bad += is_bad(o);
  }
  const auto t3 = std::chrono::steady_clock::now();
  auto secs = [](auto a, auto b) { return std::chrono::duration<double>(b - a).count(); };

  std::printf("fuzz_inputs: seed %llu, %ld reader cases, %ld CLI cases\n", static_cast<unsigned long long>(seed),
              readers, clis);
  std::map<int, long> total_reader, total_cli;
  for (const auto& [group, m] : counts) {
    std::printf("  %-36s", group.c_str());
    for (const auto& [o, n] : m) {
      std::printf("  %s %ld;", outcome_name(o), n);
      (group.rfind("cli", 0) == 0 ? total_cli : total_reader)[o] += n;
    }
    std::printf("\n");
  }
  for (const auto& [label, m] : {std::pair{"readers", total_reader}, {"CLIs", total_cli}}) {
    std::printf("  total %-30s", label);
    for (const auto& [o, n] : m) std::printf("  %s %ld;", outcome_name(o), n);
    std::printf("\n");
  }
  std::printf("  time: base files %.1f s, readers %.1f s, CLIs %.1f s\n", secs(t0, t1), secs(t1, t2), secs(t2, t3));
  std::printf("fuzz_inputs: %ld bad case(s)\n", bad);
  return bad == 0 ? 0 : 1;
}
