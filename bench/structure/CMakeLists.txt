# Structure-stage benchmark: phi_V (radical cells) + S6 at 1e5 and 1e6 grains, time and peak
# memory. Not a test: run `build/bench/structure/structure_bench` (or `make bench`).
add_executable(structure_bench structure_bench.cpp)
target_link_libraries(structure_bench PRIVATE gk_structure gk_packer fmt::fmt)
target_include_directories(structure_bench PRIVATE ${CLI11_INCLUDE_DIR})

add_executable(periodic_cells_bench periodic_cells_bench.cpp)
target_link_libraries(periodic_cells_bench PRIVATE gk_structure)
