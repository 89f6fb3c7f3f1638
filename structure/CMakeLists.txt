# Structure stage: radical Voronoi cells (CGAL), bond order S6/q6, maps, grain tensor.
find_package(Boost REQUIRED)

# Radical cells come from gk_geometry (geometry/), which thermal shares.
add_library(gk_structure
  src/neighbours.cpp src/bond_order.cpp
  src/structure.cpp src/structure_io.cpp src/grid_map.cpp src/grain_tensor.cpp src/statistics.cpp)
target_include_directories(gk_structure PUBLIC include)
target_link_libraries(gk_structure PUBLIC gk_io gk_geometry PRIVATE Boost::headers
  nlohmann_json::nlohmann_json fmt::fmt)

add_executable(structure src/structure_main.cpp)
target_include_directories(structure PRIVATE ${CLI11_INCLUDE_DIR})
target_link_libraries(structure PRIVATE gk_structure nlohmann_json::nlohmann_json fmt::fmt)

if(GK_BUILD_TESTS)
  add_subdirectory(tests)
endif()
