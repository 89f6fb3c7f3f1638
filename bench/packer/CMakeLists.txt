# LIGGGHTS heat reference against the thermal stage (issue 4): not a test; run
# `build/bench/packer/liggghts_heat_bench` from the repository root (or `make bench`).
add_executable(liggghts_heat_bench liggghts_heat_bench.cpp)
target_link_libraries(liggghts_heat_bench PRIVATE gk_packer_run gk_packer gk_thermal fmt::fmt)
