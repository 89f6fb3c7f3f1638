# The FEM side of thermal: gk_fem (contact units, chi table, periodic cells) is the only library that links
# gmsh (with OpenCASCADE and FLTK) and GetFEM, and thermal-fem the only executable. The light
# `thermal` forwards unit / chi-table to the thermal-fem beside it, so it is built there.
add_library(gk_fem
  src/fem_unit_mesh.cpp
  src/fem_unit_solve.cpp
  src/fem_unit_output.cpp
  src/fem_chi_table.cpp
  src/fem_cell_mesh.cpp
  src/fem_cell_solve.cpp
  src/fem_cell_output.cpp
  src/fem_common.cpp)
target_include_directories(gk_fem PUBLIC include)
target_link_libraries(gk_fem PUBLIC gk_thermal PRIVATE gk::gmsh gk::getfem fmt::fmt nlohmann_json::nlohmann_json)

# One file per subcommand, cli/cmd_<id>.cpp (picked up here by name), registered by its line in
# gk/fem_commands.hpp.
file(GLOB GK_FEM_COMMAND_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/cmd_*.cpp)
add_executable(thermal-fem cli/thermal_fem_main.cpp ${GK_FEM_COMMAND_SOURCES})
target_include_directories(thermal-fem PRIVATE ${CLI11_INCLUDE_DIR})
target_link_libraries(thermal-fem PRIVATE gk_fem fmt::fmt)
set_target_properties(thermal-fem PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/..)
