# Geometry shared by the stages (below structure and thermal): radical (power) cells and the
# faces two grains share, from CGAL's regular triangulation, for any Domain.
find_package(CGAL REQUIRED)
# The slabs of voronoi_cgal.cpp (one sequential CGAL triangulation and per-grain walk each) run
# on TBB (found in cmake/GkDependencies.cmake); their results do not depend on the thread count.
include(CGAL_TBB_support)

# CGAL is header-heavy: it lives in these translation units behind a plain interface.
add_library(gk_geometry STATIC
  src/voronoi_cgal.cpp src/voronoi_periodic_cgal.cpp src/radical_cells.cpp)
target_include_directories(gk_geometry PUBLIC include)
target_link_libraries(gk_geometry PUBLIC gk_io PRIVATE CGAL::CGAL CGAL::TBB_support)
set_target_properties(gk_geometry PROPERTIES POSITION_INDEPENDENT_CODE ON)
