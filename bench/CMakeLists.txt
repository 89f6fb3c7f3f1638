add_executable(thermal_bench thermal_bench.cpp)
target_link_libraries(thermal_bench PRIVATE gk_thermal gk_packer fmt::fmt)

add_subdirectory(structure)
add_subdirectory(packer)
