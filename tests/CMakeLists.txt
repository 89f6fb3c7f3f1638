find_package(GTest REQUIRED)
include(GoogleTest)
add_executable(io_test io_test.cpp)
target_link_libraries(io_test PRIVATE gk_packer GTest::gtest_main)
gtest_discover_tests(io_test WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} PROPERTIES ENVIRONMENT "GK_BIN=${CMAKE_BINARY_DIR}")

add_executable(thermal_formulas_test thermal_formulas_test.cpp)
target_link_libraries(thermal_formulas_test PRIVATE gk_thermal GTest::gtest_main)
gtest_discover_tests(thermal_formulas_test WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})

add_executable(thermal_network_test thermal_network_test.cpp)
target_link_libraries(thermal_network_test PRIVATE gk_thermal gk_packer GTest::gtest_main)
gtest_discover_tests(thermal_network_test WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})

add_executable(thermal_cli_test thermal_cli_test.cpp)
target_link_libraries(thermal_cli_test PRIVATE gk_packer GTest::gtest_main)
add_dependencies(thermal_cli_test thermal packer)
gtest_discover_tests(thermal_cli_test WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} PROPERTIES ENVIRONMENT "GK_BIN=${CMAKE_BINARY_DIR}")

add_executable(output_clash_test output_clash_test.cpp)
target_link_libraries(output_clash_test PRIVATE gk_io GTest::gtest_main)
add_dependencies(output_clash_test packer thermal structure gkpipe)
gtest_discover_tests(output_clash_test WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} PROPERTIES ENVIRONMENT "GK_BIN=${CMAKE_BINARY_DIR}")

add_executable(thermal_checks_test thermal_checks_test.cpp)
target_link_libraries(thermal_checks_test PRIVATE gk_thermal GTest::gtest_main)
gtest_discover_tests(thermal_checks_test WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})

add_executable(overlap_test overlap_test.cpp)
target_link_libraries(overlap_test PRIVATE gk_packer GTest::gtest_main)
add_dependencies(overlap_test packer thermal structure)
gtest_discover_tests(overlap_test WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} PROPERTIES ENVIRONMENT "GK_BIN=${CMAKE_BINARY_DIR}")

add_executable(thermal_fem_unit_test thermal_fem_unit_test.cpp)
target_link_libraries(thermal_fem_unit_test PRIVATE gk_fem GTest::gtest_main)
gtest_discover_tests(thermal_fem_unit_test WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} DISCOVERY_TIMEOUT 60)

add_executable(thermal_chi_table_test thermal_chi_table_test.cpp)
target_link_libraries(thermal_chi_table_test PRIVATE gk_fem gk_packer GTest::gtest_main)
add_dependencies(thermal_chi_table_test thermal)
gtest_discover_tests(thermal_chi_table_test WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} PROPERTIES ENVIRONMENT "GK_BIN=${CMAKE_BINARY_DIR}")

# Issue 21: the light thermal loads no FEM library; unit / chi-table forward to thermal-fem.
add_executable(thermal_fem_split_test thermal_fem_split_test.cpp)
target_link_libraries(thermal_fem_split_test PRIVATE GTest::gtest_main)
add_dependencies(thermal_fem_split_test thermal thermal-fem gk_amg)
gtest_discover_tests(thermal_fem_split_test WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} PROPERTIES ENVIRONMENT "GK_BIN=${CMAKE_BINARY_DIR}")

add_executable(cli_options_test cli_options_test.cpp)
target_link_libraries(cli_options_test PRIVATE GTest::gtest_main)
add_dependencies(cli_options_test packer thermal structure gkpipe)
gtest_discover_tests(cli_options_test WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} PROPERTIES ENVIRONMENT "GK_BIN=${CMAKE_BINARY_DIR}")

# Mutation harness (issue 10): >= 2000 mutated files through the readers, >= 200 through the
# CLIs; prints the count per outcome and fails on any crash, hang, unnamed error or bad output.
add_executable(fuzz_inputs fuzz_inputs.cpp)
target_link_libraries(fuzz_inputs PRIVATE gk_structure gk_thermal gk_packer gk_packer_run nlohmann_json::nlohmann_json)
add_dependencies(fuzz_inputs thermal structure packer gkpipe)
add_test(NAME fuzz_inputs
  COMMAND fuzz_inputs --bin ${CMAKE_BINARY_DIR} --source ${CMAKE_SOURCE_DIR}
          --work ${CMAKE_CURRENT_BINARY_DIR}/fuzz_work --seed 20261215 --readers 2400 --clis 240)
set_tests_properties(fuzz_inputs PROPERTIES TIMEOUT 300)

add_executable(file_format_test file_format_test.cpp)
target_link_libraries(file_format_test PRIVATE gk_packer gk_packer_run GTest::gtest_main)
gtest_discover_tests(file_format_test WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})

# Issue 13: Domain, the shared neighbour query, packing format version 2.
add_executable(domain_test domain_test.cpp)
target_link_libraries(domain_test PRIVATE gk_thermal GTest::gtest_main)
gtest_discover_tests(domain_test WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})

# Issue 13: the homogenised conductivity tensor of fully periodic cells (thermal tensor).
add_executable(thermal_tensor_test thermal_tensor_test.cpp)
target_link_libraries(thermal_tensor_test PRIVATE gk_thermal gk_packer nlohmann_json::nlohmann_json GTest::gtest_main)
add_dependencies(thermal_tensor_test thermal packer)
gtest_discover_tests(thermal_tensor_test WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} PROPERTIES ENVIRONMENT "GK_BIN=${CMAKE_BINARY_DIR}")
# Issue 13, second step: the tensor of laterally periodic beds between plates.
add_executable(thermal_tensor_lateral_test thermal_tensor_lateral_test.cpp)
target_link_libraries(thermal_tensor_lateral_test PRIVATE gk_thermal gk_packer nlohmann_json::nlohmann_json GTest::gtest_main)
add_dependencies(thermal_tensor_lateral_test thermal packer)
gtest_discover_tests(thermal_tensor_lateral_test WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} PROPERTIES ENVIRONMENT "GK_BIN=${CMAKE_BINARY_DIR}")

# Every shipped config parses (packer and thermal).
add_executable(shipped_configs_test shipped_configs_test.cpp)
target_link_libraries(shipped_configs_test PRIVATE gk_thermal gk_packer_run GTest::gtest_main)
gtest_discover_tests(shipped_configs_test WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} DISCOVERY_TIMEOUT 60)

add_executable(thermal_fem_cell_test thermal_fem_cell_test.cpp)
target_link_libraries(thermal_fem_cell_test PRIVATE gk_fem GTest::gtest_main)
gtest_discover_tests(thermal_fem_cell_test DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

# partitioned-bob (issue 19): face formulas by hand, lattices against the continuum FEM
add_executable(thermal_partitioned_test thermal_partitioned_test.cpp)
target_link_libraries(thermal_partitioned_test PRIVATE gk_thermal gk_packer nlohmann_json::nlohmann_json GTest::gtest_main)
add_dependencies(thermal_partitioned_test thermal packer)
gtest_discover_tests(thermal_partitioned_test WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} PROPERTIES ENVIRONMENT "GK_BIN=${CMAKE_BINARY_DIR}")

# Issue 20: k_s(T) laws and emissivities of the materials database.
add_executable(materials_test materials_test.cpp)
target_link_libraries(materials_test PRIVATE gk_io GTest::gtest_main)
gtest_discover_tests(materials_test WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})

# Radiation (issue 20, part 3): Monte Carlo view factors between grains, plates and images.
add_executable(thermal_view_factors_test thermal_view_factors_test.cpp)
target_link_libraries(thermal_view_factors_test PRIVATE gk_thermal gk_packer GTest::gtest_main)
gtest_discover_tests(thermal_view_factors_test WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})

# Issue 20: operating points (absolute temperatures, k(T), Picard, heat sources).
add_executable(thermal_nonlinear_test thermal_nonlinear_test.cpp)
target_link_libraries(thermal_nonlinear_test PRIVATE gk_thermal gk_packer GTest::gtest_main)
add_dependencies(thermal_nonlinear_test thermal packer)
gtest_discover_tests(thermal_nonlinear_test WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} PROPERTIES ENVIRONMENT "GK_BIN=${CMAKE_BINARY_DIR}")
# Issue 20: radiation (radiosity network, view factors in the solve and the tensor).
add_executable(thermal_radiation_test thermal_radiation_test.cpp)
target_link_libraries(thermal_radiation_test PRIVATE gk_thermal gk_packer GTest::gtest_main)
gtest_discover_tests(thermal_radiation_test WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})

# Issue 21: one registry per option family; --help, the config and the docs read it.
add_executable(config_registry_test config_registry_test.cpp)
target_link_libraries(config_registry_test PRIVATE gk_thermal GTest::gtest_main)
add_dependencies(config_registry_test thermal)
gtest_discover_tests(config_registry_test WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} PROPERTIES ENVIRONMENT "GK_BIN=${CMAKE_BINARY_DIR}")

# Issue 21: the one TOML reader (io) and packer run --set.
add_executable(toml_reader_test toml_reader_test.cpp)
target_link_libraries(toml_reader_test PRIVATE gk_packer_run GTest::gtest_main)
add_dependencies(toml_reader_test packer)
gtest_discover_tests(toml_reader_test WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} PROPERTIES ENVIRONMENT "GK_BIN=${CMAKE_BINARY_DIR}")

# The pair header (io/include/gk/pair.hpp) against values worked out by hand.
add_executable(pair_test pair_test.cpp)
target_link_libraries(pair_test PRIVATE gk_io GTest::gtest_main)
gtest_discover_tests(pair_test)

# Issue 21: AMG solves spread over mpirun's ranks (rank 0 runs the command).
add_executable(thermal_ranks_test thermal_ranks_test.cpp)
target_link_libraries(thermal_ranks_test PRIVATE gk_packer nlohmann_json::nlohmann_json GTest::gtest_main)
add_dependencies(thermal_ranks_test thermal gk_amg)
gtest_discover_tests(thermal_ranks_test WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} PROPERTIES ENVIRONMENT "GK_BIN=${CMAKE_BINARY_DIR}")
add_executable(thermal_unknown_order_test thermal_unknown_order_test.cpp)
target_link_libraries(thermal_unknown_order_test PRIVATE gk_thermal GTest::gtest_main)
gtest_discover_tests(thermal_unknown_order_test)
