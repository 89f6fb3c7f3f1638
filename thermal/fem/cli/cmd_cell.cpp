// thermal-fem cell: continuum FEM of a periodic packing (lattice or random cell), the
// homogenised conductivity K / k_s per alpha, refined until K changes by less than a tolerance.
#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <memory>

#include "fem_cli.hpp"
#include "gk/atomic_file.hpp"
#include "gk/choices.hpp"
#include "gk/cli_main.hpp"
#include "gk/fem_cell.hpp"
#include "gk/packing.hpp"
#include "gk/path_guard.hpp"

namespace gk::fem::cli {

namespace {

// The named values of three options: one row each for the parser and --help.
const Choices<CellMethod>& method_choices() {
  static const Choices<CellMethod> c("--method", {{"auto", CellMethod::Auto, "mirror cell where the packing has the planes"},
                                                  {"mirror", CellMethod::Mirror, "mirror-symmetric cell"},
                                                  {"periodic", CellMethod::Periodic, "periodic fluctuation"}});
  return c;
}
const Choices<int>& mesher_choices() {  // gmsh's Mesh.Algorithm3D
  static const Choices<int> c("--mesher", {{"delaunay", 1, "gmsh's Delaunay"}, {"hxt", 10, "gmsh's parallel HXT"}});
  return c;
}
const Choices<bool>& geometry_choices() {  // CellMeshOptions::straight_edges
  static const Choices<bool> c("--geometry",
                               {{"curved", false, "P2 on curved tetrahedra"},
                                {"straight", true, "straight-sided P2: no high-order optimiser, the spheres faceted"}});
  return c;
}

}  // namespace

Run add_cell(CLI::App& cell) {
  struct Options {
    std::string packing, snapshot, method = "auto", axes = "xyz", json_path, mesher = "delaunay", geometry = "curved";
    std::vector<std::string> alphas = {"10", "100", "1000", "vacuum"};
    double tolerance = 5e-3;
    int max_levels = 3;
    CellMeshOptions mesh;
  };
  auto o = std::make_shared<Options>();
  cell.add_option("packing", o->packing, "fully periodic packing (packer lattice --periodic, periodic-box DEM)")->required();
  cell.add_option("--snapshot", o->snapshot, "index or label (default: last)");
  cell.add_option("--alphas", o->alphas, "k_s / k_g values (>= 1) or 'vacuum', comma separated")->delimiter(',');
  cell.add_option("--method", o->method, method_choices().family().described());
  cell.add_option("--axes", o->axes, "mirror cell: the diagonal entries to solve, e.g. z or xyz");
  cell.add_option("--tolerance", o->tolerance, "refine until every diagonal K changes by less than this (relative)");
  cell.add_option("--max-levels", o->max_levels, "meshes at most (each 0.75x the element size of the last)");
  cell.add_option("--scale", o->mesh.scale, "element size factor of the first mesh");
  cell.add_option("--neck-elements", o->mesh.neck_elements, "neck radius / element size at the neck ring");
  cell.add_option("--thickness-elements", o->mesh.thickness_elements, "elements per local gas-film thickness");
  cell.add_option("--growth", o->mesh.growth, "element size growth per unit distance from a film or neck ring");
  cell.add_option("--max-size", o->mesh.max_size, "largest element / mean radius");
  cell.add_option("--mesher", o->mesher, "3-D mesher: " + mesher_choices().family().described());
  cell.add_option("--geometry", o->geometry, geometry_choices().family().described());
  cell.add_option("--json", o->json_path, "also write the JSON document here");

  return [o](int argc, char** argv) {
    const std::string src = "thermal-fem cell";
    std::vector<double> alphas;
    for (const std::string& a : o->alphas) {
      if (a == "vacuum") {
        alphas.push_back(kVacuum);
        continue;
      }
      double v = 0;
      try {
        size_t used = 0;
        v = std::stod(a, &used);
        if (used != a.size()) v = NAN;
      } catch (const std::exception&) {
        v = NAN;
      }
      if (!(v >= 1) || !std::isfinite(v))
        throw InputError(src, "--alphas", fmt::format("'{}' is neither a number >= 1 nor 'vacuum'", a),
                         "e.g. --alphas 4,10,100,1000,vacuum");
      alphas.push_back(v);
    }
    if (alphas.empty()) throw InputError(src, "--alphas", "no alpha given", "e.g. --alphas 10,vacuum");
    o->mesh.method = method_choices().parse(o->method, src);
    o->mesh.algorithm3d = mesher_choices().parse(o->mesher, src);
    o->mesh.straight_edges = geometry_choices().parse(o->geometry, src);
    std::vector<int> axes;
    for (char c : o->axes) {
      const auto pos = std::string("xyz").find(c);
      if (pos == std::string::npos || std::count(o->axes.begin(), o->axes.end(), c) > 1)
        throw InputError(src, "--axes", "'" + o->axes + "' is not a set of distinct axes", "e.g. z or xyz");
      axes.push_back(static_cast<int>(pos));
    }
    if (axes.empty()) throw InputError(src, "--axes", "no axis given", "e.g. z or xyz");
    std::sort(axes.begin(), axes.end());
    if (!(o->tolerance > 0 && o->tolerance < 1))
      throw InputError(src, "--tolerance", "must be in (0, 1)", "e.g. 5e-3");
    if (o->max_levels < 1 || o->max_levels > 6) throw InputError(src, "--max-levels", "must be 1 ... 6", "e.g. 3");
    auto positive = [&](double v, const char* name, const char* fix) {
      if (!(v > 0) || !std::isfinite(v)) throw InputError(src, name, "must be positive and finite", fix);
    };
    positive(o->mesh.scale, "--scale", "e.g. 1");
    positive(o->mesh.neck_elements, "--neck-elements", "e.g. 16");
    positive(o->mesh.thickness_elements, "--thickness-elements", "e.g. 1");
    positive(o->mesh.growth, "--growth", "e.g. 0.5");
    positive(o->mesh.max_size, "--max-size", "e.g. 0.35");
    if (!o->json_path.empty()) require_parent_dir(o->json_path, "--json");
    check_output_paths({{"packing", o->packing}}, {{"--json", o->json_path}});

    const Snapshot snap = read_snapshot(o->packing, o->snapshot);
    const CellGeometry g = cell_from_snapshot(snap, o->packing);
    const int max_levels = o->max_levels;
    const ConvergedCell c = solve_cell_converged(
        g, alphas, o->tolerance, max_levels, o->mesh, axes, [max_levels](const CellSolve& s, int level, double elapsed) {
          // The next mesh has ~1 / 0.75^3 = 2.4x the elements; cost grows a little faster.
          const double next = level + 1 < max_levels ? 2.7 * (s.mesh_s + s.solve_s) : 0.0;
          fmt::print(stderr, "[cell] level {}/{}: {} tetrahedra, {} dofs, {:.1f} s elapsed{}\n", level + 1, max_levels,
                     s.tetrahedra, s.dofs, elapsed,
                     next > 0 ? fmt::format(", next level ETA {:.0f} s if needed", next) : std::string());
        });
    CellReportContext ctx;
    ctx.packing = o->packing;
    ctx.snapshot = snap.label;
    ctx.command = command_line(argc, argv);
    ctx.tolerance = o->tolerance;
    ctx.gap_range = o->mesh.gap_range;
    const std::string json = cell_json(c, g, ctx);
    if (!o->json_path.empty()) write_text_atomic(o->json_path, json + "\n");
    fmt::print("{}", cell_text(c, g, ctx));
    return 0;
  };
}

}  // namespace gk::fem::cli
