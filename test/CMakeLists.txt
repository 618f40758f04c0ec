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
