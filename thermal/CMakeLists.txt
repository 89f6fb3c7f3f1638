add_library(gk_thermal
  src/bob_formulas.cpp
  src/thermal_config.cpp
  src/gas_database.cpp
  src/contact_units.cpp
  src/conductance_model.cpp
  src/model_modified_bob.cpp
  src/model_liggghts_contact.cpp
  src/model_partitioned_bob.cpp
  src/face_tubes.cpp
  src/unit_table.cpp
  src/network.cpp
  src/linear_solver.cpp
  src/solver_cholmod.cpp
  src/solver_pcg.cpp
  src/thermal_solve.cpp
  src/thermal_nonlinear.cpp
  src/radiation_network.cpp
  src/thermal_output.cpp
  src/thermal_tensor.cpp
  src/thermal_tensor_output.cpp
  src/chi_provider.cpp
  src/composite_bounds.cpp
  src/thermal_options.cpp
  src/view_factors.cpp)
target_include_directories(gk_thermal PUBLIC include)
target_compile_definitions(gk_thermal PRIVATE GK_CONFIG_DIR="${CMAKE_SOURCE_DIR}/configs"
  GK_AMG_MODULE="$<TARGET_FILE:gk_amg>")
target_include_directories(gk_thermal PRIVATE ${HYPRE_INCLUDE_DIR})  # HYPRE_config.h: the version in the provenance
find_package(OpenMP REQUIRED)
target_link_libraries(gk_thermal PUBLIC gk_io Eigen3::Eigen gk::cholmod OpenMP::OpenMP_CXX
  PRIVATE gk_geometry tomlplusplus::tomlplusplus fmt::fmt nlohmann_json::nlohmann_json ${CMAKE_DL_LIBS})

# The amg solver (hypre BoomerAMG, Open MPI and their libraries) is a module that
# make_amg_solver loads on first use: cholmod and pcg runs never load them (issue 21).
add_library(gk_amg MODULE src/solver_amg.cpp)
target_include_directories(gk_amg PRIVATE include ${CMAKE_SOURCE_DIR}/io/include)
target_link_libraries(gk_amg PRIVATE gk::hypre Eigen3::Eigen)
set_target_properties(gk_amg PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
add_dependencies(gk_thermal gk_amg)  # every program with gk_thermal may load it

# FEM commands: thermal/fem (gk_fem, thermal-fem). The light thermal sees only their list.
add_subdirectory(fem)

# One file per subcommand, src/cmd_<id>.cpp (picked up here by name), listed in thermal_main.cpp.
file(GLOB GK_THERMAL_COMMAND_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/cmd_*.cpp)
add_executable(thermal src/thermal_main.cpp src/thermal_cli.cpp ${GK_THERMAL_COMMAND_SOURCES})
target_include_directories(thermal PRIVATE ${CLI11_INCLUDE_DIR} fem/include)
# Start-up (issue 21): LAPACK, BLAS and OpenBLAS first in the library search order. OpenBLAS
# binds ~14000 symbols to itself at load and each lookup walks the search order, where it would
# otherwise come ~40th: thermal --help 25-35 -> 18 ms of CPU. The three keep their relative order
# (CHOLMOD's dpotrf_ from liblapack.so.3, dgemm_ from libblas.so.3, as before). Skipped where
# Debian's sonames are not found.
find_library(GK_LAPACK_SO NAMES liblapack.so.3)
find_library(GK_BLAS_SO NAMES libblas.so.3)
find_library(GK_OPENBLAS_SO NAMES libopenblas.so.0)
set(GK_BLAS_FIRST "")
if(GK_LAPACK_SO AND GK_BLAS_SO AND GK_OPENBLAS_SO)
  set(GK_BLAS_FIRST -Wl,--push-state,--no-as-needed ${GK_LAPACK_SO} ${GK_BLAS_SO} ${GK_OPENBLAS_SO} -Wl,--pop-state)
endif()
target_link_libraries(thermal PRIVATE ${GK_BLAS_FIRST} gk_thermal fmt::fmt)
add_dependencies(thermal thermal-fem)  # it runs thermal-fem for unit / chi-table
