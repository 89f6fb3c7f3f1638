find_package(GTest REQUIRED)
include(GoogleTest)
add_executable(packer_run_test run_config_test.cpp run_end_to_end_test.cpp)
target_link_libraries(packer_run_test PRIVATE gk_packer_run GTest::gtest_main)
gtest_discover_tests(packer_run_test WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} DISCOVERY_TIMEOUT 60
                     PROPERTIES ENVIRONMENT "GK_BIN=${CMAKE_BINARY_DIR};OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1"
                     TIMEOUT 900)
