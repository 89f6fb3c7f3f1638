find_package(GTest REQUIRED)
include(GoogleTest)
add_executable(packer_run_test run_config_test.cpp run_end_to_end_test.cpp)
target_link_libraries(packer_run_test PRIVATE gk_packer_run nlohmann_json::nlohmann_json GTest::gtest_main)
# Unit tests without DEM: the order measurement (gk_structure) and the vibration stopping rule.
add_executable(packer_order_test run_order_test.cpp)
target_link_libraries(packer_order_test PRIVATE gk_packer_run gk_packer gk_structure GTest::gtest_main)
gtest_discover_tests(packer_order_test WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} DISCOVERY_TIMEOUT 60)
# One DEM run of the small config on 2 ranks, shared by the end-to-end tests (each discovered
# test is its own process, so running it per test would multiply the cost).
set(GK_SMALL_RUN ${CMAKE_BINARY_DIR}/packer_test_runs/small.h5)
set(GK_MPI_ENV "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
add_test(NAME packer_run_small
         COMMAND ${CMAKE_COMMAND} -E env ${GK_MPI_ENV} ${MPIEXEC_EXECUTABLE} --oversubscribe ${MPIEXEC_NUMPROC_FLAG} 2
                 $<TARGET_FILE:packer> run configs/packer/small.toml --out ${GK_SMALL_RUN}
         WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
set_tests_properties(packer_run_small PROPERTIES FIXTURES_SETUP packer_small TIMEOUT 900)
# One ENVIRONMENT entry only: a ;-list here is split into separate PROPERTIES arguments. The
# tests find the shared run at $GK_BIN/packer_test_runs/small.h5 and set the OpenMPI variables.
gtest_discover_tests(packer_run_test WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} DISCOVERY_TIMEOUT 60
                     PROPERTIES ENVIRONMENT "GK_BIN=${CMAKE_BINARY_DIR}" FIXTURES_REQUIRED packer_small TIMEOUT 900)
add_dependencies(packer_run_test structure thermal)  # the end-to-end tests call both CLIs
# The vibration stopping rule through LIGGGHTS on a 400-grain bed (1 rank; measured below a
# minute): a DEM test of its own, not tied to the small-config fixture.
add_executable(packer_steady_test run_steady_test.cpp)
target_link_libraries(packer_steady_test PRIVATE gk_packer_run gk_io nlohmann_json::nlohmann_json GTest::gtest_main)
add_dependencies(packer_steady_test packer)
gtest_discover_tests(packer_steady_test WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} DISCOVERY_TIMEOUT 60
                     PROPERTIES ENVIRONMENT "GK_BIN=${CMAKE_BINARY_DIR}" TIMEOUT 300)
# container.kind = "periodic-box" through LIGGGHTS on 2 ranks (300 grains, about 10 s).
add_executable(packer_periodic_test run_periodic_test.cpp)
target_link_libraries(packer_periodic_test PRIVATE gk_io nlohmann_json::nlohmann_json GTest::gtest_main)
add_dependencies(packer_periodic_test packer)
gtest_discover_tests(packer_periodic_test WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} DISCOVERY_TIMEOUT 60
                     PROPERTIES ENVIRONMENT "GK_BIN=${CMAKE_BINARY_DIR}" TIMEOUT 300)
# packer cell: fully periodic isotropic compression through LIGGGHTS (30 grains, a few seconds)
# and the meshable-radii step.
add_executable(packer_cell_test periodic_cell_test.cpp)
target_link_libraries(packer_cell_test PRIVATE gk_packer gk_io GTest::gtest_main)
add_dependencies(packer_cell_test packer)
gtest_discover_tests(packer_cell_test WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} DISCOVERY_TIMEOUT 60
                     PROPERTIES ENVIRONMENT "GK_BIN=${CMAKE_BINARY_DIR}" TIMEOUT 300)
