#include "gk/import.hpp"

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include <fmt/core.h>

#include "gk/error.hpp"

namespace gk {

namespace {

std::ifstream open_text(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw InputError(path, "", "cannot open file", "check the path");
  return f;
}

bool parse_double(const std::string& tok, double& v) {
  char* end = nullptr;
  v = std::strtod(tok.c_str(), &end);
  return end != tok.c_str() && *end == '\0';
}

// "ITEM: BOX BOUNDS pp pp ff" and its three "lo hi" lines.
DumpBox read_box_bounds(std::istream& f, const std::string& header, double scale, const std::string& path,
                        size_t& lineno) {
  const std::string where = "line " + std::to_string(lineno) + " (ITEM: BOX BOUNDS)";
  std::istringstream hs(header.substr(std::string("ITEM: BOX BOUNDS").size()));
  std::vector<std::string> flags;
  for (std::string t; hs >> t;) flags.push_back(t);
  if (flags.size() != 3)
    throw InputError(path, where,
                     flags.size() == 6 ? "a triclinic box (xy xz yz tilt factors) is not supported"
                                       : "expected three boundary flags such as 'pp pp ff'",
                     "dump an orthogonal box");
  DumpBox box;
  box.present = true;
  for (int k = 0; k < 3; ++k) {
    box.periodic[k] = flags[k] == "pp";
    std::string line;
    if (!std::getline(f, line)) throw InputError(path, where, "truncated box bounds");
    ++lineno;
    std::istringstream ls(line);
    std::string lo, hi;
    double v[2];
    if (!(ls >> lo >> hi) || !parse_double(lo, v[0]) || !parse_double(hi, v[1]) || !(v[1] > v[0]))
      throw InputError(path, "line " + std::to_string(lineno), "expected box bounds 'lo hi' with lo < hi");
    box.lower[k] = v[0] * scale;
    box.upper[k] = v[1] * scale;
  }
  return box;
}

// A row's grain, scaled to metres: a coordinate must be a finite number and the radius a
// positive one (strtod reads "nan", "inf" and 1e400 as numbers). Refused here, with the line,
// before the container is derived from the grains or any neighbour search sees them.
void check_grain(const std::string& path, size_t lineno, const std::string& grain, const Vec3& p, double r) {
  for (int k = 0; k < 3; ++k)
    if (!std::isfinite(p[k]))
      throw InputError(path, "line " + std::to_string(lineno),
                       fmt::format("non-finite coordinate {} = {} ({})", "xyz"[k], p[k], grain),
                       "every coordinate must be a finite number");
  if (!(r > 0) || !std::isfinite(r))
    throw InputError(path, "line " + std::to_string(lineno), fmt::format("radius {} is not a positive finite number ({})", r, grain),
                     "every radius must be a finite number > 0");
}

}  // namespace

Domain periodic_domain_of_dump(const DumpBox& box, double z_bottom, double z_top, const std::string& path) {
  const std::string field = "ITEM: BOX BOUNDS";
  if (!box.periodic[0] || !box.periodic[1])
    throw InputError(path, field,
                     fmt::format("periodic along {}{}{} only: a domain is periodic along x and y (plates at the "
                                 "bottom and top) or along all three axes",
                                 box.periodic[0] ? "x" : "", box.periodic[1] ? "y" : "", box.periodic[2] ? "z" : ""),
                     "use boundary p p f or p p p in LIGGGHTS");
  if (box.periodic[2])
    return Domain::periodic_box(box.lower[0], box.upper[0], box.lower[1], box.upper[1], box.lower[2], box.upper[2]);
  return Domain::laterally_periodic_box(box.lower[0], box.upper[0], box.lower[1], box.upper[1], z_bottom, z_top);
}

std::vector<Snapshot> read_liggghts_dump(const std::string& path, double scale, std::vector<DumpBox>* boxes) {
  std::ifstream f = open_text(path);
  std::vector<Snapshot> frames;
  std::string line;
  size_t lineno = 0;
  long long timestep = 0;
  size_t natoms = 0;
  bool have_natoms = false;
  DumpBox box;
  auto where = [&](size_t n) { return "line " + std::to_string(n); };
  while (std::getline(f, line)) {
    ++lineno;
    if (line.rfind("ITEM: TIMESTEP", 0) == 0) {
      if (!std::getline(f, line)) throw InputError(path, where(lineno), "truncated after TIMESTEP");
      ++lineno;
      timestep = std::atoll(line.c_str());
    } else if (line.rfind("ITEM: NUMBER OF ATOMS", 0) == 0) {
      if (!std::getline(f, line)) throw InputError(path, where(lineno), "truncated");
      ++lineno;
      natoms = std::strtoull(line.c_str(), nullptr, 10);
      have_natoms = true;
    } else if (line.rfind("ITEM: BOX BOUNDS", 0) == 0) {
      box = read_box_bounds(f, line, scale, path, lineno);
    } else if (line.rfind("ITEM: ATOMS", 0) == 0) {
      if (!have_natoms) throw InputError(path, where(lineno), "ATOMS before NUMBER OF ATOMS");
      std::istringstream hs(line.substr(11));
      std::map<std::string, size_t> col;
      std::string name;
      size_t ncol = 0;
      while (hs >> name) col[name] = ncol++;
      for (const char* req : {"id", "x", "y", "z", "radius"})
        if (!col.count(req))
          throw InputError(path, where(lineno) + " (ITEM: ATOMS header)",
                           std::string("no column '") + req + "'",
                           "dump with 'dump custom ... id type x y z radius'");
      const bool has_type = col.count("type") > 0;
      Snapshot s;
      s.label = "timestep_" + std::to_string(timestep);
      s.sim_time = 0;
      s.id.reserve(natoms);
      std::vector<std::string> tok(ncol);
      for (size_t a = 0; a < natoms; ++a) {
        if (!std::getline(f, line))
          throw InputError(path, where(lineno), "file ends after " + std::to_string(a) + " of " +
                                                    std::to_string(natoms) + " atoms");
        ++lineno;
        std::istringstream ls(line);
        for (size_t c = 0; c < ncol; ++c)
          if (!(ls >> tok[c]))
            throw InputError(path, where(lineno), "expected " + std::to_string(ncol) + " columns");
        double x, y, z, r, id, type = 1;
        if (!parse_double(tok[col["id"]], id) || !parse_double(tok[col["x"]], x) ||
            !parse_double(tok[col["y"]], y) || !parse_double(tok[col["z"]], z) ||
            !parse_double(tok[col["radius"]], r) ||
            (has_type && !parse_double(tok[col["type"]], type)))
          throw InputError(path, where(lineno), "unreadable number");
        s.id.push_back(static_cast<int64_t>(id));
        s.position.push_back({x * scale, y * scale, z * scale});
        s.radius.push_back(r * scale);
        check_grain(path, lineno, "atom id " + tok[col["id"]], s.position.back(), s.radius.back());
        if (has_type) s.material.push_back(static_cast<int32_t>(type) - 1);
      }
      // A single type carries no information: drop it.
      bool all_same = true;
      for (int32_t m : s.material) all_same &= (m == s.material.front());
      if (all_same) s.material.clear();
      frames.push_back(std::move(s));
      if (boxes) boxes->push_back(box);
      have_natoms = false;
      box = DumpBox{};
    }
  }
  if (frames.empty())
    throw InputError(path, "", "no ITEM: ATOMS frame found", "is this a LIGGGHTS dump custom file?");
  return frames;
}

Snapshot read_xyzr(const std::string& path, double scale) {
  std::ifstream f = open_text(path);
  Snapshot s;
  s.label = "imported";
  std::string line;
  size_t lineno = 0, data_lines = 0;
  while (std::getline(f, line)) {
    ++lineno;
    auto hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    for (char& c : line)
      if (c == ',' || c == ';' || c == '\t') c = ' ';
    std::istringstream ls(line);
    std::vector<std::string> tok;
    std::string t;
    while (ls >> t) tok.push_back(t);
    if (tok.empty()) continue;
    double v[4];
    bool numeric = tok.size() >= 4;
    for (int k = 0; k < 4 && numeric; ++k) numeric = parse_double(tok[k], v[k]);
    if (!numeric) {
      if (data_lines == 0 && s.radius.empty() && lineno <= 1) continue;  // header line
      throw InputError(path, "line " + std::to_string(lineno),
                       "expected four numbers x y z r", "one grain per line, in metres");
    }
    ++data_lines;
    s.position.push_back({v[0] * scale, v[1] * scale, v[2] * scale});
    s.radius.push_back(v[3] * scale);
    check_grain(path, lineno, "grain " + std::to_string(data_lines), s.position.back(), s.radius.back());
    s.id.push_back(static_cast<int64_t>(data_lines));
  }
  if (s.radius.empty()) throw InputError(path, "", "no grains found");
  return s;
}

}  // namespace gk
