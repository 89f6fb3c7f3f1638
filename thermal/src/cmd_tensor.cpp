// thermal tensor: the effective conductivity tensor K of a fully periodic cell or a laterally
// periodic bed between plates (homogenisation), one per pressure.
#include "gk/thermal_solve.hpp"
#include "gk/thermal_tensor.hpp"
#include "thermal_cli.hpp"

namespace gk::thermal_cli {

CommandRun add_tensor(CLI::App& tensor) {
  const auto a = add_network_options(tensor, "result HDF5 file (a JSON file goes next to it)");
  tensor.add_flag("--progress", a->progress, "one line per pressure on stderr (default: on for a sweep)");
  return [a](int argc, char** argv) {
    const NetworkInput in = read_network_input(*a, false, argc, argv);
    const TensorCell cell = check_tensor_domain(in.snap.container, a->packing);  // before any geometry
    check_tensor_config(cell, in.cfg);
    const ThermalProblem problem(in.snap, in.cfg, a->packing);
    const std::vector<TensorResult> r = solve_tensor_sweep(
        problem, in.pressures, a->packing,
        progress_lines("tensor", a->progress || (in.pressures.size() > 1 && !a->quiet)));
    write_tensor_result(a->out, problem, r, in.prov);
    return finish(*a, tensor_json(problem, r), tensor_table(problem, r));
  };
}

}  // namespace gk::thermal_cli
