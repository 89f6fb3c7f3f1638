add_library(gk_packer src/lattice.cpp src/import.cpp src/meshable_cell.cpp)
target_include_directories(gk_packer PUBLIC include)
target_link_libraries(gk_packer PUBLIC gk_io PRIVATE fmt::fmt)

# DEM protocol through the LIGGGHTS library (Debian libliggghts-dev; headers in /usr/include/liggghts).
find_library(LIGGGHTS_LIBRARY liggghts REQUIRED)
find_path(LIGGGHTS_INCLUDE_DIR liggghts/library.h REQUIRED)
add_library(gk_packer_run src/run_config.cpp src/run_protocol.cpp src/run_checks.cpp src/run_output.cpp
                          src/liggghts_session.cpp src/liggghts_stl.cpp src/heat_reference.cpp src/run_order.cpp
                          src/periodic_cell.cpp)
target_include_directories(gk_packer_run PUBLIC include PRIVATE ${LIGGGHTS_INCLUDE_DIR})
# gk_structure: the snapshots' S6 and phi_V come from the structure stage's one implementation.
target_link_libraries(gk_packer_run PUBLIC gk_io MPI::MPI_CXX PRIVATE gk_structure ${LIGGGHTS_LIBRARY} tomlplusplus::tomlplusplus
                      fmt::fmt nlohmann_json::nlohmann_json)

# One file per subcommand, src/cmd_<id>.cpp (picked up here by name), listed in packer_main.cpp.
file(GLOB GK_PACKER_COMMAND_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/cmd_*.cpp)
add_executable(packer src/packer_main.cpp src/packer_cli.cpp ${GK_PACKER_COMMAND_SOURCES})
target_include_directories(packer PRIVATE ${CLI11_INCLUDE_DIR})
target_link_libraries(packer PRIVATE gk_packer gk_packer_run fmt::fmt)

if(GK_BUILD_TESTS)
  add_subdirectory(tests)
endif()
