// thermal-fem unit (also `thermal unit`): one FEM contact unit of sec. 2.2, converged by
// uniform refinement; H_FEM, H_BOB and chi (eq. 2-4) as text and one JSON line.
#include <fmt/core.h>

#include <memory>

#include "fem_cli.hpp"
#include "gk/atomic_file.hpp"
#include "gk/fem_unit.hpp"
#include "gk/path_guard.hpp"

namespace gk::fem::cli {

Run add_unit(CLI::App& unit) {
  struct Options {
    UnitGeometry geometry;
    MeshOptions mesh;
    double tolerance = 1e-3;
    int max_refinements = 4;
    std::string json_path;
  };
  auto o = std::make_shared<Options>();
  unit.add_option("--alpha", o->geometry.alpha, "k_s / k_g")->required();
  auto* opt_rc = unit.add_option("--contact-radius", o->geometry.contact_radius, "r_cont / r_c (contacting unit)");
  auto* opt_h = unit.add_option("--gap", o->geometry.gap, "h / r_c (separated unit)");
  opt_rc->excludes(opt_h);
  unit.add_option("--tolerance", o->tolerance, "refine until H_FEM changes by less than this (relative)");
  unit.add_option("--max-refinements", o->max_refinements, "uniform refinements of the base mesh at most");
  unit.add_option("--json", o->json_path, "also write the JSON line here");
  unit.add_option("--neck-size", o->mesh.neck_size_factor, "element size at the neck / neck scale");
  unit.add_option("--growth", o->mesh.growth, "element size growth per unit distance from the neck");

  return [o](int, char**) {
    validate(o->geometry, "thermal unit");
    if (!o->json_path.empty()) require_parent_dir(o->json_path, "--json");
    check_output_paths({}, {{"--json", o->json_path}});
    if (!(o->tolerance > 0 && o->tolerance < 1))
      throw InputError("thermal unit", "--tolerance", "must be in (0, 1)", "e.g. 1e-3");
    if (o->max_refinements < 1 || o->max_refinements > 6)
      throw InputError("thermal unit", "--max-refinements", "must be 1 ... 6");
    const ConvergedUnit c = solve_unit_converged(o->geometry, o->tolerance, o->max_refinements, o->mesh);
    const std::string json = unit_json(c, o->tolerance);
    if (!o->json_path.empty()) write_text_atomic(o->json_path, json + "\n");
    fmt::print("{}{}\n", unit_text(c, o->tolerance), json);
    return 0;
  };
}

}  // namespace gk::fem::cli
