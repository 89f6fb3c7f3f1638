# Every third-party library comes from Debian packages (see Makefile DEPS).
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(fmt REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(MPI REQUIRED COMPONENTS C CXX)
find_package(Threads REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
# TBB (libtbb-dev): CGAL's parallel regular triangulation and the per-grain loops of the radical
# cells (geometry/src/voronoi_cgal.cpp); its tests set the thread count with a task_arena.
find_package(TBB REQUIRED)

find_path(CLI11_INCLUDE_DIR CLI/CLI.hpp REQUIRED)

# SuiteSparse/CHOLMOD (64-bit cholmod_l interface); BLAS resolves to OpenBLAS via
# Debian's libblas.so.3 alternative once libopenblas-dev is installed.
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(CHOLMOD_LIBRARY cholmod REQUIRED)
find_library(SUITESPARSECONFIG_LIBRARY suitesparseconfig REQUIRED)
add_library(gk::cholmod INTERFACE IMPORTED)
target_include_directories(gk::cholmod INTERFACE ${CHOLMOD_INCLUDE_DIR})
target_link_libraries(gk::cholmod INTERFACE ${CHOLMOD_LIBRARY} ${SUITESPARSECONFIG_LIBRARY})

# hypre (BoomerAMG), built by Debian against OpenMPI.
find_path(HYPRE_INCLUDE_DIR HYPRE.h PATH_SUFFIXES hypre REQUIRED)
find_library(HYPRE_LIBRARY HYPRE REQUIRED)
add_library(gk::hypre INTERFACE IMPORTED)
target_include_directories(gk::hypre INTERFACE ${HYPRE_INCLUDE_DIR})
target_link_libraries(gk::hypre INTERFACE ${HYPRE_LIBRARY} MPI::MPI_C)

add_library(gk::hdf5 INTERFACE IMPORTED)
target_include_directories(gk::hdf5 INTERFACE ${HDF5_INCLUDE_DIRS})
target_link_libraries(gk::hdf5 INTERFACE ${HDF5_C_LIBRARIES})
target_compile_definitions(gk::hdf5 INTERFACE ${HDF5_DEFINITIONS})

# Finite-element contact units (thermal unit / chi-table): gmsh meshes (its OpenCASCADE kernel
# comes with Debian's libgmsh), GetFEM assembles. Neither ships a pkg-config file or CMake config.
find_path(GMSH_INCLUDE_DIR gmsh.h REQUIRED)
find_library(GMSH_LIBRARY gmsh REQUIRED)
add_library(gk::gmsh INTERFACE IMPORTED)
target_include_directories(gk::gmsh INTERFACE ${GMSH_INCLUDE_DIR})
target_link_libraries(gk::gmsh INTERFACE ${GMSH_LIBRARY})

find_path(GETFEM_INCLUDE_DIR getfem/getfem_generic_assembly.h REQUIRED)
find_library(GETFEM_LIBRARY getfem REQUIRED)
add_library(gk::getfem INTERFACE IMPORTED)
target_include_directories(gk::getfem INTERFACE ${GETFEM_INCLUDE_DIR})
target_link_libraries(gk::getfem INTERFACE ${GETFEM_LIBRARY})
