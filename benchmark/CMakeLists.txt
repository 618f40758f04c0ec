# One executable per benchmark/*.cpp (only with -DLC3_BUILD_BENCHMARKS=ON).
# bench_*.cpp are Google Benchmark programs (they define their own
# BENCHMARK_MAIN and link benchmark::benchmark); the others, e.g.
# benchmark_cleaving.cpp, are plain programs with their own main().
find_package(benchmark REQUIRED)
file(GLOB LC3_BENCHMARK_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(source ${LC3_BENCHMARK_SOURCES})
  get_filename_component(name ${source} NAME_WE)
  lc3_add_executable(${name} ${source})
  if(name MATCHES "^bench_")
    target_link_libraries(${name} PRIVATE benchmark::benchmark)
  endif()
  target_compile_definitions(${name} PRIVATE
    LC3_SHARED_DATA_DIR="${CMAKE_SOURCE_DIR}/../shared/data"
    LC3_TEST_DATA_DIR="${CMAKE_SOURCE_DIR}/test/data")
endforeach()
