# Structure stage: radical Voronoi cells (CGAL), bond order S6/q6, maps, grain tensor.
find_package(CGAL REQUIRED)
find_package(Boost REQUIRED)

# CGAL is header-heavy: it lives in these translation units behind a plain interface.
add_library(gk_voronoi_cgal STATIC src/voronoi_cgal.cpp src/voronoi_periodic_cgal.cpp)
target_include_directories(gk_voronoi_cgal PUBLIC include)
target_link_libraries(gk_voronoi_cgal PUBLIC gk_io PRIVATE CGAL::CGAL)

add_library(gk_structure
  src/wall_images.cpp src/voronoi_periodic.cpp src/neighbours.cpp src/bond_order.cpp
  src/structure.cpp src/structure_io.cpp src/grid_map.cpp src/grain_tensor.cpp src/statistics.cpp)
target_include_directories(gk_structure PUBLIC include)
target_link_libraries(gk_structure PUBLIC gk_io PRIVATE gk_voronoi_cgal Boost::headers
  nlohmann_json::nlohmann_json fmt::fmt)

add_executable(structure src/structure_main.cpp)
target_include_directories(structure PRIVATE ${CLI11_INCLUDE_DIR})
target_link_libraries(structure PRIVATE gk_structure nlohmann_json::nlohmann_json fmt::fmt)

if(GK_BUILD_TESTS)
  add_subdirectory(tests)
endif()
