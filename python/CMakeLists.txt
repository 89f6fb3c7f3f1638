# The Python module `granular_keff` (issue 22): a thin pybind11 layer over gk_io, gk_thermal and
# gk_structure, built into build/python/ and tested with pytest under Debian's /usr/bin/python3.
# Debian's interpreter, never the first python3 on PATH (that may lack Debian's numpy and pybind11).
if(NOT Python3_EXECUTABLE)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module NumPy)
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 CONFIG REQUIRED)
include(GNUInstallDirs)

# A shared module links the stage libraries, so they are position independent.
set_target_properties(gk_io gk_thermal gk_structure gk_geometry PROPERTIES POSITION_INDEPENDENT_CODE ON)

# Where `make install` puts the module: a directory Debian's python3 searches.
if(CMAKE_INSTALL_PREFIX STREQUAL "/usr")
  set(_gk_py_dir lib/python3/dist-packages)
else()
  set(_gk_py_dir lib/python3.${Python3_VERSION_MINOR}/dist-packages)
endif()
set(GK_PYTHON_INSTALL_DIR ${_gk_py_dir} CACHE STRING "Install directory of the granular_keff module (below the prefix)")
set(GK_DATA_INSTALL_DIR ${CMAKE_INSTALL_DATADIR}/granular-keff)
# The installed module finds the installed database by this path relative to itself.
file(RELATIVE_PATH _gk_db_rel ${CMAKE_INSTALL_PREFIX}/${GK_PYTHON_INSTALL_DIR} ${CMAKE_INSTALL_PREFIX}/${GK_DATA_INSTALL_DIR})

pybind11_add_module(granular_keff MODULE NO_EXTRAS granular_keff.cpp)
target_link_libraries(granular_keff PRIVATE gk_thermal gk_structure fmt::fmt)
target_compile_definitions(granular_keff PRIVATE GK_PY_BUILD_DIR="${CMAKE_BINARY_DIR}/python"
                                                 GK_PY_DATABASE_FROM_MODULE="${_gk_db_rel}")
# Only the libraries the module calls into are loaded at import (gk_thermal also links the FEM
# libraries, which the module never calls).
target_link_options(granular_keff PRIVATE -Wl,--as-needed)
set_target_properties(granular_keff PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)

install(TARGETS granular_keff LIBRARY DESTINATION ${GK_PYTHON_INSTALL_DIR})
install(FILES ${CMAKE_SOURCE_DIR}/configs/materials.toml ${CMAKE_SOURCE_DIR}/configs/gases.toml ${CMAKE_SOURCE_DIR}/configs/unit_table.h5
        DESTINATION ${GK_DATA_INSTALL_DIR})

# pytest under Debian's interpreter, one ctest entry per file (they run in parallel with -j).
if(GK_BUILD_TESTS)
  set(_gk_py_env "PYTHONPATH=${CMAKE_BINARY_DIR}/python" "GK_BIN=${CMAKE_BINARY_DIR}" "GK_SOURCE=${CMAKE_SOURCE_DIR}"
                 "PYTHONDONTWRITEBYTECODE=1" "MPLBACKEND=Agg" "OMPI_ALLOW_RUN_AS_ROOT=1" "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
  file(GLOB _gk_py_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_*.py)
  foreach(_t ${_gk_py_tests})
    get_filename_component(_name ${_t} NAME_WE)
    add_test(NAME python_${_name}
             COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider --basetemp=${CMAKE_CURRENT_BINARY_DIR}/pytest_${_name} ${_t}
             WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
    set_tests_properties(python_${_name} PROPERTIES ENVIRONMENT "${_gk_py_env}" TIMEOUT 600)
  endforeach()
endif()
