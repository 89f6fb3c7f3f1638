add_executable(thermal_bench thermal_bench.cpp)
target_link_libraries(thermal_bench PRIVATE gk_thermal gk_packer fmt::fmt)

add_executable(fem_unit_bench fem_unit_bench.cpp)
target_link_libraries(fem_unit_bench PRIVATE gk_fem fmt::fmt)

add_subdirectory(structure)
add_subdirectory(packer)

add_executable(bob_continuity bob_continuity.cpp)
target_link_libraries(bob_continuity PRIVATE gk_thermal fmt::fmt)
