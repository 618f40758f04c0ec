# The Python package lattice_cleaving (LC3_BUILD_PYTHON): one pybind11
# translation unit (lattice_cleaving.cpp -> lattice_cleaving/_core*.so) and
# the pure-Python front (lattice_cleaving/__init__.py), laid out in
# build/python/lattice_cleaving so that the tests import it from the build
# tree. Interpreter: Debian's /usr/bin/python3 (pybind11-dev).
set(PYBIND11_FINDPYTHON ON)
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python 3 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG REQUIRED)

set(LC3_PYTHON_PACKAGE_DIR ${CMAKE_BINARY_DIR}/python/lattice_cleaving)
# NO_EXTRAS: no LTO (one TU gains nothing from it and it doubles the link).
pybind11_add_module(lattice_cleaving_core MODULE NO_EXTRAS lattice_cleaving.cpp)
set_target_properties(lattice_cleaving_core PROPERTIES
  OUTPUT_NAME _core
  LIBRARY_OUTPUT_DIRECTORY ${LC3_PYTHON_PACKAGE_DIR}
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)
target_link_libraries(lattice_cleaving_core PRIVATE LatticeCleaving3::LatticeCleaving3 lc3_warnings)

# The pure-Python part is copied next to the module at build time.
set(lc3_python_sources lattice_cleaving/__init__.py)
set(lc3_python_outputs)
foreach(f ${lc3_python_sources})
  add_custom_command(OUTPUT ${CMAKE_BINARY_DIR}/python/${f}
    COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/${f} ${CMAKE_BINARY_DIR}/python/${f}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${f})
  list(APPEND lc3_python_outputs ${CMAKE_BINARY_DIR}/python/${f})
endforeach()
add_custom_target(lattice_cleaving ALL DEPENDS ${lc3_python_outputs} lattice_cleaving_core)

# Installed into <prefix>/lib/python3.X/site-packages/lattice_cleaving
# (component "python"). With --prefix ~/.local that is the user site
# directory, on sys.path of Debian's python3 (and of any CPython 3.X) as is;
# for Debian's /usr/local (on its sys.path as dist-packages) configure with
# -DLC3_PYTHON_INSTALL_DIR=lib/python3.11/dist-packages (doc/python.md).
set(LC3_PYTHON_INSTALL_DIR
  "lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/site-packages"
  CACHE STRING "Where cmake --install puts the lattice_cleaving package (relative to the prefix)")
install(TARGETS lattice_cleaving_core LIBRARY DESTINATION ${LC3_PYTHON_INSTALL_DIR}/lattice_cleaving
  COMPONENT python)
install(FILES ${lc3_python_sources} DESTINATION ${LC3_PYTHON_INSTALL_DIR}/lattice_cleaving COMPONENT python)

if(LC3_BUILD_TESTS)
  add_test(NAME python_lattice_cleaving
    COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python_lattice_cleaving PROPERTIES
    ENVIRONMENT "LC3_PYTHON_BUILD_DIR=${CMAKE_BINARY_DIR}/python;LC3_CLEAVE3=$<TARGET_FILE:cleave3>;LC3_SOURCE_DIR=${CMAKE_SOURCE_DIR}"
    TIMEOUT 600)
endif()
