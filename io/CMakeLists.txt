add_library(gk_io
  src/atomic_file.cpp src/domain.cpp src/h5.cpp src/materials.cpp src/toml_reader.cpp src/neighbour_query.cpp src/overlap.cpp src/packing.cpp src/path_guard.cpp
  src/provenance.cpp src/thermal_result.cpp src/xdmf.cpp
  ${GK_REVISION_CPP})
add_dependencies(gk_io gk_revision_stamp)
set_source_files_properties(${GK_REVISION_CPP} PROPERTIES GENERATED TRUE)
target_include_directories(gk_io PUBLIC include)
target_link_libraries(gk_io PUBLIC gk::hdf5 tomlplusplus::tomlplusplus)  # gk/toml_reader.hpp
