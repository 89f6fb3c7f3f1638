# Pipeline helpers (gkpipe) and the pipeline's tests: unit tests and the k_eff snapshot regression.
add_library(gk_pipeline src/zehner_schlunder.cpp src/pipeline_tables.cpp)
target_include_directories(gk_pipeline PUBLIC include)
target_link_libraries(gk_pipeline PUBLIC gk_io nlohmann_json::nlohmann_json PRIVATE fmt::fmt)

add_executable(gkpipe src/gkpipe_main.cpp)
target_include_directories(gkpipe PRIVATE ${CLI11_INCLUDE_DIR})
target_link_libraries(gkpipe PRIVATE gk_pipeline gk_io fmt::fmt)

if(GK_BUILD_TESTS)
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_executable(pipeline_unit_test tests/pipeline_unit_test.cpp)
  target_link_libraries(pipeline_unit_test PRIVATE gk_pipeline gk_io GTest::gtest_main)
  add_dependencies(pipeline_unit_test gkpipe packer)
  gtest_discover_tests(pipeline_unit_test WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                       PROPERTIES ENVIRONMENT "GK_BIN=${CMAKE_BINARY_DIR}")

  # Stored packings (data/regression/*.h5) recomputed through the stage CLIs: 1e-9 relative.
  add_test(NAME pipeline_regression
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tests/regress.sh check ${CMAKE_BINARY_DIR}
                   ${CMAKE_BINARY_DIR}/pipeline_regression
           WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(pipeline_regression PROPERTIES TIMEOUT 600)
  # The packer's own test fixture regenerates small.toml by DEM on 2 ranks; same seed and ranks give
  # bit-identical packings, so its k_eff, phi_V and S6 are compared at 1e-9 (expected_dem.json).
  add_test(NAME pipeline_regression_dem
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tests/regress.sh dem ${CMAKE_BINARY_DIR}
                   ${CMAKE_BINARY_DIR}/pipeline_regression_dem ${CMAKE_BINARY_DIR}/packer_test_runs/small.h5
           WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(pipeline_regression_dem PROPERTIES TIMEOUT 600 FIXTURES_REQUIRED packer_small)
  # The chain killed with SIGKILL at three points and rerun, and two chains at once: the same table.
  add_test(NAME pipeline_interrupt
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tests/interrupt_test.sh ${CMAKE_BINARY_DIR}
                   ${CMAKE_BINARY_DIR}/pipeline_interrupt_test
           WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(pipeline_interrupt PROPERTIES TIMEOUT 300)
  # `make -n GOAL` for every workflow goal runs nothing and writes nothing (fake stage binaries
  # and tools record any call; RUNS and BUILD in a scratch directory): issue 21.
  add_test(NAME pipeline_dry_run
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tests/dry_run_test.sh ${CMAKE_BINARY_DIR}
                   ${CMAKE_BINARY_DIR}/pipeline_dry_run
           WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(pipeline_dry_run PROPERTIES TIMEOUT 300)
  # The report's verdicts on synthetic tables with known answers (and flipped numbers).
  add_test(NAME pipeline_report
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/tests/report_test.sh ${CMAKE_BINARY_DIR}/pipeline_report_test
           WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(pipeline_report PROPERTIES TIMEOUT 120)
  # The verdict rules and statistics of scripts/claims.py against hand values.
  add_test(NAME pipeline_claims
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/tests/claims_test.py
           WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(pipeline_claims PROPERTIES TIMEOUT 60)
  # The two-model table of make paper-models (scripts/model_compare.py) on synthetic tables.
  add_test(NAME pipeline_model_compare
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/tests/model_compare_test.py
           WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(pipeline_model_compare PROPERTIES TIMEOUT 60)
  # The wall-effect table of make paper-periodic (scripts/wall_effect.py) against hand values.
  add_test(NAME pipeline_wall_effect
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/tests/wall_effect_test.py
           WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(pipeline_wall_effect PROPERTIES TIMEOUT 60)
endif()
