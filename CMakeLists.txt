cmake_minimum_required(VERSION 3.18)
project(granular_keff VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(GK_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(GK_BUILD_TESTS "Build the GoogleTest suite" ON)
option(GK_BUILD_BENCH "Build the benchmarks" ON)
option(GK_BUILD_PYTHON "Build the granular_keff Python module (python/)" ON)

add_compile_options(-Wall -Wextra)
if(GK_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(GkDependencies)
include(GkRevision)

if(GK_BUILD_TESTS)
  enable_testing()  # before the stages, which register their own tests
endif()

add_subdirectory(io)
add_subdirectory(geometry)
add_subdirectory(packer)
add_subdirectory(thermal)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/structure/CMakeLists.txt)
  add_subdirectory(structure)
endif()
add_subdirectory(pipeline)
# Not under the sanitizers: an ASan-built module does not load into Debian's python3.
if(GK_BUILD_PYTHON AND NOT GK_SANITIZE)
  add_subdirectory(python)
endif()

if(GK_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(GK_BUILD_BENCH AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()
