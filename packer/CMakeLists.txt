add_library(gk_packer src/lattice.cpp src/import.cpp)
target_include_directories(gk_packer PUBLIC include)
target_link_libraries(gk_packer PUBLIC gk_io)

add_executable(packer src/packer_main.cpp)
target_include_directories(packer PRIVATE ${CLI11_INCLUDE_DIR})
target_link_libraries(packer PRIVATE gk_packer fmt::fmt)
