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
  src/chi_provider.cpp)
target_include_directories(gk_thermal PUBLIC include)
target_compile_definitions(gk_thermal PRIVATE GK_CONFIG_DIR="${CMAKE_SOURCE_DIR}/configs")
find_package(OpenMP REQUIRED)
target_link_libraries(gk_thermal PUBLIC gk_io Eigen3::Eigen gk::cholmod gk::hypre MPI::MPI_CXX OpenMP::OpenMP_CXX
  PRIVATE tomlplusplus::tomlplusplus fmt::fmt nlohmann_json::nlohmann_json)

# FEM commands: thermal/fem (gk_fem, thermal-fem). The light thermal sees only their list.
add_subdirectory(fem)

add_executable(thermal src/thermal_main.cpp)
target_include_directories(thermal PRIVATE ${CLI11_INCLUDE_DIR} fem/include)
target_link_libraries(thermal PRIVATE gk_thermal fmt::fmt)
add_dependencies(thermal thermal-fem)  # it runs thermal-fem for unit / chi-table
