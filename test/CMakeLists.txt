# One GoogleTest executable per test/test_*.cpp: files added by anyone are
# picked up at the next build (CONFIGURE_DEPENDS re-globs).
find_package(GTest REQUIRED)
include(GoogleTest)

# Per-test time limit in seconds; raise it for slow machines with
# -DLC3_TEST_TIMEOUT=...
set(LC3_TEST_TIMEOUT 300 CACHE STRING "Timeout of each test in seconds")

file(GLOB LC3_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(source ${LC3_TEST_SOURCES})
  get_filename_component(name ${source} NAME_WE)
  lc3_add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    LC3_SHARED_DATA_DIR="${CMAKE_SOURCE_DIR}/../shared/data"
    LC3_TEST_DATA_DIR="${CMAKE_SOURCE_DIR}/test/data"
    LC3_BINARY_DIR="${CMAKE_BINARY_DIR}")
  # Discovery at test time (not post-build) keeps the build free of runs.
  gtest_discover_tests(${name}
    DISCOVERY_MODE PRE_TEST
    DISCOVERY_TIMEOUT 60
    PROPERTIES TIMEOUT ${LC3_TEST_TIMEOUT})
endforeach()

# The medit files we write must be readable by meshio (Debian python3-meshio).
# The script skips (exit code 77) if /usr/bin/python3 has no meshio.
find_program(LC3_SYSTEM_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(LC3_SYSTEM_PYTHON AND TARGET write_reference_mesh)
  add_test(NAME medit_meshio_compatibility
    COMMAND ${LC3_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_medit_meshio.py
            $<TARGET_FILE:write_reference_mesh> ${CMAKE_CURRENT_BINARY_DIR}/meshio_check.mesh)
  set_tests_properties(medit_meshio_compatibility PROPERTIES TIMEOUT 60 SKIP_RETURN_CODE 77)
endif()

# cleave3 command-line behaviour (exit codes and messages).
add_test(NAME cleave3_cli
  COMMAND ${CMAKE_COMMAND} -DCLEAVE3=$<TARGET_FILE:cleave3>
          -DDATA_DIR=${CMAKE_SOURCE_DIR}/test/data -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/cleave3_cli
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cleave3_cli.cmake)
set_tests_properties(cleave3_cli PROPERTIES TIMEOUT 60)

# Input and output formats end to end (every reader gives the same mesh;
# meshio reads .mesh .meshb .vtu .vtm .msh .node/.ele and the OFF surfaces
# back), Gmsh opens our .msh and .mesh (optional: skipped without gmsh), VTK
# our .vtu and .vtm (optional: skipped without python3-vtk9).
if(LC3_SYSTEM_PYTHON)
  add_test(NAME cleave3_formats_meshio
    COMMAND ${LC3_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_formats_meshio.py
            $<TARGET_FILE:cleave3> ${CMAKE_CURRENT_BINARY_DIR}/formats_meshio)
  set_tests_properties(cleave3_formats_meshio PROPERTIES TIMEOUT 120 SKIP_RETURN_CODE 77)
  add_test(NAME cleave3_gmsh
    COMMAND ${LC3_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_gmsh.py
            $<TARGET_FILE:cleave3> ${CMAKE_SOURCE_DIR}/test/data/cleaver_mickey.nrrd ${CMAKE_CURRENT_BINARY_DIR}/gmsh)
  set_tests_properties(cleave3_gmsh PROPERTIES TIMEOUT 120 SKIP_RETURN_CODE 77)
  # VTK (python3-vtk9) reads our .vtu and .vtm in every encoding (skipped without it).
  add_test(NAME cleave3_vtk
    COMMAND ${LC3_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_vtk.py
            $<TARGET_FILE:cleave3> ${CMAKE_SOURCE_DIR}/test/data/cleaver_mickey.nrrd ${CMAKE_CURRENT_BINARY_DIR}/vtk)
  set_tests_properties(cleave3_vtk PROPERTIES TIMEOUT 120 SKIP_RETURN_CODE 77)

  # Bad input: exit code 2, one "cleave3: " error line naming the file, no
  # output or temporary file left. One CTest test per case.
  foreach(case missing_file directory unknown_extension truncated_nrrd corrupt_gzip truncated_gzip
      corrupt_metaimage_zlib dims_disagree_vtk dims_disagree_mhd too_large_for_memory too_many_voxels
      float_labels unsupported_type nan_indicator inf_indicator mismatched_indicator_dims single_indicator
      single_label empty_volume cell_size_zero cell_size_negative cell_size_too_small
      unknown_output_extension output_directory_missing output_unwritable plot_without_python
      plot_without_matplotlib)
    add_test(NAME cleave3_error_${case}
      COMMAND ${LC3_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_cli_errors.py
              $<TARGET_FILE:cleave3> ${CMAKE_CURRENT_BINARY_DIR}/cli_errors ${case})
    set_tests_properties(cleave3_error_${case} PROPERTIES TIMEOUT 60)
  endforeach()

  # SIGINT, SIGTERM, SIGHUP mid-write and a failing write() leave no file.
  add_test(NAME cleave3_signals
    COMMAND ${LC3_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_signals.py
            $<TARGET_FILE:cleave3> ${CMAKE_SOURCE_DIR}/test/data/cleaver_mickey.nrrd ${CMAKE_CURRENT_BINARY_DIR}/signals)
  set_tests_properties(cleave3_signals PROPERTIES TIMEOUT 240)
endif()

# test_mesh_3_interop includes every public header of ours next to Mesh_3:
# the list is generated from include/CGAL (everything outside internal/),
# so a new header is covered at the next configure.
if(TARGET test_mesh_3_interop)
  file(GLOB_RECURSE lc3_public_headers CONFIGURE_DEPENDS RELATIVE ${PROJECT_SOURCE_DIR}/include
    ${PROJECT_SOURCE_DIR}/include/CGAL/*.h)
  list(FILTER lc3_public_headers EXCLUDE REGEX "/internal/")
  list(SORT lc3_public_headers)
  set(lc3_all_headers "// Generated by test/CMakeLists.txt: every public header.\n")
  foreach(header ${lc3_public_headers})
    string(APPEND lc3_all_headers "#include <${header}>\n")
  endforeach()
  # configure_file touches the header only when the list changed (no rebuild).
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/lc3_all_public_headers.h.in "${lc3_all_headers}")
  configure_file(${CMAKE_CURRENT_BINARY_DIR}/lc3_all_public_headers.h.in
    ${CMAKE_CURRENT_BINARY_DIR}/generated/lc3_all_public_headers.h COPYONLY)
  target_include_directories(test_mesh_3_interop PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
endif()

# Numbers quoted in README.md, doc/user_manual.md and doc/python.md (tetrahedron
# counts, angles, messages) are what cleave3 gives now: scripts/regenerate_doc_numbers.py
# rewrites them; this test fails when one is stale (times are not compared; the
# slow --improve example is left to the script).
if(LC3_SYSTEM_PYTHON)
  add_test(NAME doc_numbers
    COMMAND ${LC3_SYSTEM_PYTHON} ${CMAKE_SOURCE_DIR}/scripts/regenerate_doc_numbers.py --check --fast
            --cleave3 $<TARGET_FILE:cleave3>)
  set_tests_properties(doc_numbers PROPERTIES TIMEOUT 120)
endif()
