// thermal solve: the steady network of one packing snapshot (one solve per pressure and temperature).
#include "gk/thermal_output.hpp"
#include "gk/thermal_solve.hpp"
#include "thermal_cli.hpp"

namespace gk::thermal_cli {

CommandRun add_solve(CLI::App& solve) {
  const auto a = add_network_options(solve, "result HDF5 file (an XDMF and a JSON file go next to it)");
  solve.add_flag("--units", a->units, "store every unit (endpoints, kind, conductance, heat flow)");
  solve.add_flag("--progress", a->progress, "stage lines on stderr (default: on above 1e5 grains)");
  return [a](int argc, char** argv) {
    const NetworkInput in = read_network_input(*a, true, argc, argv);
    check_solve_domain(in.snap.container, a->packing);
    const ThermalProblem problem(in.snap, in.cfg, a->packing);
    const bool sweep = in.pressures.size() * in.temperatures.size() > 1;
    auto results = problem.solve(in.pressures, in.temperatures,
                                 progress_lines("thermal", a->progress || in.snap.size() > 100000 ||
                                                               (sweep && in.cfg.nonlinear() && !a->quiet)));
    write_thermal_result(a->out, problem, results, in.prov);
    return finish(*a, summary_json(problem, results), summary_table(problem, results));
  };
}

}  // namespace gk::thermal_cli
