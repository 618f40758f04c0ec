# Lattice Cleaving 3: header-only CGAL-style multi-material tetrahedral mesher.
cmake_minimum_required(VERSION 3.16)

# Before project(): an unset build type would give unoptimised binaries, and
# meshing without optimisation is an order of magnitude slower.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type (Release, RelWithDebInfo, Debug)" FORCE)
endif()

# The version lives in one place: include/CGAL/Lattice_cleaving_3/version.h.
file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/include/CGAL/Lattice_cleaving_3/version.h lc3_version_line
  REGEX "^#define LC3_VERSION_STRING ")
string(REGEX REPLACE "^#define LC3_VERSION_STRING \"([0-9.]+)\".*$" "\\1" lc3_version "${lc3_version_line}")
project(LatticeCleaving3 VERSION ${lc3_version} LANGUAGES CXX)

option(LC3_BUILD_TESTS "Build the GoogleTest suite" ON)
option(LC3_BUILD_EXAMPLES "Build the examples" ON)
option(LC3_BUILD_BENCHMARKS "Build the Google Benchmark programs" OFF)
option(LC3_BUILD_FUZZERS "Build the libFuzzer targets of the image readers (Clang only)" OFF)
option(LC3_BUILD_PYTHON "Build the Python package lattice_cleaving (pybind11, Debian's python3)" OFF)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

find_package(CGAL REQUIRED)
find_package(ZLIB REQUIRED)
# Every stage runs on TBB (issue #14, doc/parallel.md); Debian's libtbb-dev.
find_package(TBB REQUIRED)

include(GNUInstallDirs)

# The library: headers only. CGAL::CGAL brings Boost, GMP/MPFR and
# -frounding-math (needed by the exact predicates with GCC).
add_library(LatticeCleaving3 INTERFACE)
add_library(LatticeCleaving3::LatticeCleaving3 ALIAS LatticeCleaving3)
target_include_directories(LatticeCleaving3 INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(LatticeCleaving3 INTERFACE cxx_std_17)
target_link_libraries(LatticeCleaving3 INTERFACE CGAL::CGAL ZLIB::ZLIB TBB::tbb)

# Settings for our own executables only (never exported): warnings are bugs.
# CGAL and Boost headers come in as system includes through imported targets.
add_library(lc3_warnings INTERFACE)
target_compile_options(lc3_warnings INTERFACE
  $<$<CXX_COMPILER_ID:GNU,Clang,AppleClang>:-Wall -Wextra>)
if(CMAKE_BUILD_TYPE STREQUAL "Release")
  # CMake's Release default is -O3 -DNDEBUG; keep that, but guarantee >= -O2
  # if someone passes CMAKE_CXX_FLAGS_RELEASE without an -O level.
  if(NOT CMAKE_CXX_FLAGS_RELEASE MATCHES "-O[23s]")
    string(APPEND CMAKE_CXX_FLAGS_RELEASE " -O2")
  endif()
endif()

# Adds an executable of ours linked to the library, with warnings on.
function(lc3_add_executable name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE LatticeCleaving3::LatticeCleaving3 lc3_warnings)
endfunction()

# The command-line program build/bin/cleave3.
# One translation unit per part; only cleave3_domain.cpp instantiates the
# mesher, so a change elsewhere recompiles in seconds.
lc3_add_executable(cleave3
  tools/cleave3.cpp
  tools/cleave3_check.cpp
  tools/cleave3_checks.cpp
  tools/cleave3_common.cpp
  tools/cleave3_criteria.cpp
  tools/cleave3_domain.cpp
  tools/cleave3_info.cpp
  tools/cleave3_meshing.cpp
  tools/cleave3_outputs.cpp
  tools/cleave3_plot.cpp)
target_include_directories(cleave3 PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/tools)
# `cleave3 --plot` runs tools/cleave3_plot_histogram.py (installed to
# share/LatticeCleaving3/) with Debian's python3 (matplotlib); CLEAVE3_PYTHON
# overrides the interpreter at run time.
find_program(LC3_PYTHON_EXECUTABLE NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT LC3_PYTHON_EXECUTABLE)
  set(LC3_PYTHON_EXECUTABLE /usr/bin/python3)
endif()
target_compile_definitions(cleave3 PRIVATE
  LC3_PYTHON_EXECUTABLE="${LC3_PYTHON_EXECUTABLE}"
  LC3_PLOT_SCRIPT_SOURCE="${CMAKE_CURRENT_SOURCE_DIR}/tools/cleave3_plot_histogram.py")

if(LC3_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(LC3_BUILD_TESTS)
  enable_testing()
  add_subdirectory(test)
endif()
if(LC3_BUILD_PYTHON)
  add_subdirectory(python)
endif()
if(LC3_BUILD_BENCHMARKS)
  add_subdirectory(benchmark)
endif()
if(LC3_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()

# The reference manual (Doxygen, from the public headers and doc/doxygen/):
# `cmake --build build --target doc` writes build/doc/html/index.html. Any
# Doxygen warning fails the target (WARN_AS_ERROR in doc/Doxyfile.in).
find_package(Doxygen QUIET)
if(DOXYGEN_FOUND)
  set(LC3_DOC_OUTPUT_DIR ${CMAKE_CURRENT_BINARY_DIR}/doc)
  configure_file(doc/Doxyfile.in ${CMAKE_CURRENT_BINARY_DIR}/Doxyfile @ONLY)
  add_custom_target(doc
    COMMAND ${CMAKE_COMMAND} -E make_directory ${LC3_DOC_OUTPUT_DIR}
    COMMAND Doxygen::doxygen ${CMAKE_CURRENT_BINARY_DIR}/Doxyfile
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}
    COMMENT "Reference manual: ${LC3_DOC_OUTPUT_DIR}/html/index.html"
    VERBATIM)
endif()

# Installation: headers, cleave3, and a CMake package so that downstream
# projects can find_package(LatticeCleaving3).
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS cleave3 RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(PROGRAMS tools/cleave3_plot_histogram.py DESTINATION ${CMAKE_INSTALL_DATADIR}/LatticeCleaving3)
install(TARGETS LatticeCleaving3 EXPORT LatticeCleaving3Targets)
set(LC3_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/LatticeCleaving3)
install(EXPORT LatticeCleaving3Targets
  NAMESPACE LatticeCleaving3::
  DESTINATION ${LC3_CMAKE_DIR})
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/LatticeCleaving3Config.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/LatticeCleaving3Config.cmake
  INSTALL_DESTINATION ${LC3_CMAKE_DIR})
# Header-only: any architecture can use the package.
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/LatticeCleaving3ConfigVersion.cmake
  VERSION ${PROJECT_VERSION}
  COMPATIBILITY SameMinorVersion
  ARCH_INDEPENDENT)
install(FILES
  ${CMAKE_CURRENT_BINARY_DIR}/LatticeCleaving3Config.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/LatticeCleaving3ConfigVersion.cmake
  DESTINATION ${LC3_CMAKE_DIR})
