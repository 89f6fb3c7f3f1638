add_library(gk_thermal
  src/bob_formulas.cpp
  src/thermal_config.cpp
  src/gas_database.cpp
  src/contact_units.cpp
  src/conductance_model.cpp
  src/model_modified_bob.cpp
  src/model_liggghts_contact.cpp
  src/network.cpp
  src/linear_solver.cpp
  src/solver_cholmod.cpp
  src/solver_amg.cpp
  src/solver_pcg.cpp
  src/thermal_solve.cpp
  src/thermal_output.cpp
  src/thermal_tensor.cpp
  src/thermal_tensor_output.cpp
  src/fem_unit_mesh.cpp
  src/fem_unit_solve.cpp
  src/fem_unit_output.cpp
  src/fem_chi_table.cpp
  src/chi_provider.cpp
  src/composite_bounds.cpp
  src/fem_cell_mesh.cpp
  src/fem_cell_solve.cpp
  src/fem_cell_output.cpp)
target_include_directories(gk_thermal PUBLIC include)
target_compile_definitions(gk_thermal PRIVATE GK_CONFIG_DIR="${CMAKE_SOURCE_DIR}/configs")
find_package(OpenMP REQUIRED)
target_link_libraries(gk_thermal PUBLIC gk_io Eigen3::Eigen gk::cholmod gk::hypre MPI::MPI_CXX OpenMP::OpenMP_CXX
  PRIVATE gk::gmsh gk::getfem tomlplusplus::tomlplusplus fmt::fmt nlohmann_json::nlohmann_json)

add_executable(thermal src/thermal_main.cpp)
target_include_directories(thermal PRIVATE ${CLI11_INCLUDE_DIR})
target_link_libraries(thermal PRIVATE gk_thermal fmt::fmt)
