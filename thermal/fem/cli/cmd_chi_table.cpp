// thermal-fem chi-table (also `thermal chi-table`): FEM units over the paper's grid, the
// chi = a alpha^b fits (Fig. 3), and the table file that model.chi = "fem" reads.
#include <fmt/core.h>

#include <chrono>
#include <cmath>
#include <memory>

#include "fem_cli.hpp"
#include "gk/atomic_file.hpp"
#include "gk/chi_table.hpp"
#include "gk/number_text.hpp"
#include "gk/cli_main.hpp"
#include "gk/elapsed.hpp"
#include "gk/path_guard.hpp"

namespace gk::fem::cli {

Run add_chi_table(CLI::App& table) {
  struct Options {
    ChiGrid grid;
    std::string out;
  };
  auto o = std::make_shared<Options>();
  table.add_option("--out", o->out, "table HDF5 file (OUT.units.tsv and OUT.fit.tsv go next to it)")->required();
  table.add_option("--alphas", o->grid.alphas, "alphas, comma separated")->delimiter(',');
  table.add_option("--contact-radii", o->grid.contact_radii, "r_cont / r_c, comma separated")->delimiter(',');
  table.add_option("--gaps", o->grid.gaps, "h / r_c, comma separated")->delimiter(',');
  table.add_option("--tolerance", o->grid.tolerance, "refine until H_FEM changes by less than this");

  return [o](int argc, char** argv) {
    const ChiGrid& grid = o->grid;
    const std::string& out = o->out;
    if (!(grid.tolerance > 0 && grid.tolerance < 1))
      throw InputError("thermal chi-table", "--tolerance", "must be in (0, 1)", "e.g. 1e-3");
    require_parent_dir(out, "--out");
    check_output_paths({}, {{"--out", out}, {"units table beside --out", sibling_path(out, ".units.tsv")},
                            {"fit table beside --out", sibling_path(out, ".fit.tsv")}});
    const auto t0 = std::chrono::steady_clock::now();
    const auto units = compute_chi_table(grid, [](size_t done, size_t total, const ConvergedUnit& u, double elapsed) {
      const double eta = elapsed / done * (total - done);
      fmt::print(stderr, "[chi-table] {:3d}/{} {:28s} H_FEM {:.5e} chi {:>8} {}{:.1f} s, ETA {:.0f} s\n", done, total,
                 u.geometry.describe(), u.h_fem, number_or_dash(u.chi, "{:.4f}"), u.converged ? "" : "NOT CONVERGED ",
                 u.seconds, eta);
    });
    const std::vector<PowerFit> fits = standard_fits(units);
    const double seconds = seconds_since(t0);
    write_chi_table(out, grid, units, fits, command_line(argc, argv), seconds);
    write_text_atomic(sibling_path(out, ".units.tsv"), chi_units_tsv(units));
    write_text_atomic(sibling_path(out, ".fit.tsv"), chi_fit_tsv(fits));
    for (const auto& f : fits)
      fmt::print("fit ({:17s}): chi = ({:.4f} +- {:.4f}) alpha^({:.4f} +- {:.4f}); chi(10) = {:.3f}, chi(120) = {:.3f}\n",
                 f.rule, f.a, f.a_err, f.b, f.b_err, f.at(10), f.at(120));
    fmt::print("paper (eq. 2-5): chi = 1.3121 alpha^-0.19; chi(10) = 0.847, chi(120) = 0.528\n");
    fmt::print("{} units in {:.1f} s -> {}\n", units.size(), seconds, out);
    return 0;
  };
}

}  // namespace gk::fem::cli
