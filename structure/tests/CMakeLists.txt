find_package(GTest REQUIRED)
include(GoogleTest)
add_executable(structure_test structure_test.cpp thermal_structure_test.cpp cli_test.cpp structure_fields_test.cpp)
target_link_libraries(structure_test PRIVATE gk_structure gk_packer Boost::headers
  nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(structure_test PRIVATE GK_STRUCTURE_BIN="$<TARGET_FILE:structure>")
gtest_discover_tests(structure_test WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
add_dependencies(structure_test structure)

# Periodic radical cells: its own small executable (no packer, no CLI).
add_executable(structure_periodic_test voronoi_periodic_test.cpp)
target_link_libraries(structure_periodic_test PRIVATE gk_structure GTest::gtest_main)
gtest_discover_tests(structure_periodic_test)

# Radical cells pinned bit for bit (volumes, faces, flags) on every domain kind.
add_executable(structure_cells_pin_test radical_cells_pin_test.cpp)
target_link_libraries(structure_cells_pin_test PRIVATE gk_structure TBB::tbb GTest::gtest_main)
target_compile_definitions(structure_cells_pin_test PRIVATE GK_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
gtest_discover_tests(structure_cells_pin_test)
